//! Fuzzing the three parsers of user files with proptest: the pipeline RON (parse, resolve, and
//! compile what resolves), the scene RON (`SceneFile::parse`, then the whole `Scene::load` with its
//! mesh) and the OBJ loader. Inputs are arbitrary bytes and mutations of the shipped files
//! (deleted, duplicated and flipped bytes, spliced tokens of each format, truncations).
//!
//! What must hold: no panic (a panic fails the case), every rejection is an error whose message
//! names the file, and whatever is accepted is usable (a compiled plan, finite matrices, a mesh
//! whose indices, positions and normals are valid).
//!
//! The number of cases per property is `BOUNCE_FUZZ_CASES` (default 15000: about 40 s in all for
//! the six properties in a debug build on two cores); set it higher for a long run.

pub mod obj;
pub mod pipeline;
pub mod scene;

use crate::common::repo;
use bounce_graph::{CompileOptions, SourceFile};
use bounce_scene::{Scene, SceneFile, load_obj};
use proptest::prelude::*;
use proptest::test_runner::Config;
use std::path::{Path, PathBuf};

fn cases() -> u32 {
    std::env::var("BOUNCE_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(15_000)
}

fn config() -> Config {
    Config {
        cases: cases(),
        // Shrunk failures are printed; CI must not write regression files into the tree.
        failure_persistence: None,
        ..Config::default()
    }
}

/// One edit of a file's bytes; positions are fractions of the length at the time of the edit.
#[derive(Debug, Clone)]
enum Edit {
    Delete(f64, usize),
    Insert(f64, Vec<u8>),
    Token(f64, usize),
    Duplicate(f64, usize, f64),
    Flip(f64, u8),
    Truncate(f64),
}

fn edits(tokens: usize) -> impl Strategy<Value = Vec<Edit>> {
    let at = 0.0f64..1.0;
    let edit = prop_oneof![
        1 => (at.clone(), 1usize..64).prop_map(|(p, n)| Edit::Delete(p, n)),
        1 => (at.clone(), prop::collection::vec(any::<u8>(), 1..8))
            .prop_map(|(p, b)| Edit::Insert(p, b)),
        4 => (at.clone(), 0..tokens).prop_map(|(p, t)| Edit::Token(p, t)),
        1 => (at.clone(), 1usize..200, at.clone()).prop_map(|(p, n, q)| Edit::Duplicate(p, n, q)),
        1 => (at.clone(), any::<u8>()).prop_map(|(p, b)| Edit::Flip(p, b)),
        1 => at.prop_map(Edit::Truncate),
    ];
    prop::collection::vec(edit, 1..6)
}

fn apply(base: &str, edits: &[Edit], tokens: &[&str]) -> Vec<u8> {
    let mut bytes = base.as_bytes().to_vec();
    let at = |f: f64, len: usize| ((f * len as f64) as usize).min(len);
    for edit in edits {
        let len = bytes.len();
        match edit {
            Edit::Delete(p, n) => {
                let start = at(*p, len);
                bytes.drain(start..(start + n).min(len));
            }
            Edit::Insert(p, b) => {
                let i = at(*p, len);
                bytes.splice(i..i, b.iter().copied());
            }
            Edit::Token(p, t) => {
                let i = at(*p, len);
                bytes.splice(i..i, tokens[*t].bytes());
            }
            Edit::Duplicate(p, n, q) => {
                let start = at(*p, len);
                let piece = bytes[start..(start + n).min(len)].to_vec();
                let i = at(*q, len);
                bytes.splice(i..i, piece);
            }
            Edit::Flip(p, b) => {
                if len > 0 {
                    let i = at(*p, len - 1);
                    bytes[i] ^= b | 1;
                }
            }
            Edit::Truncate(p) => bytes.truncate(at(*p, len)),
        }
    }
    bytes
}

/// With `BOUNCE_FUZZ_STATS=1`, one line per case saying how far it got (for `sort | uniq -c`).
fn outcome(target: &str, what: &str) {
    if std::env::var("BOUNCE_FUZZ_STATS").is_ok_and(|v| v == "1") {
        eprintln!("fuzz-outcome {target}: {what}");
    }
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

fn shipped(path: &str) -> String {
    std::fs::read_to_string(repo(path)).expect("a shipped file")
}

/// A folder laid out like assets/: scenes/fuzzed.ron next to a copy of the Cornell meshes.
fn scene_dir() -> PathBuf {
    let dir = std::env::temp_dir().join(format!("bounce-hard-fuzz-{}", std::process::id()));
    if !dir.join("scenes").exists() {
        std::fs::create_dir_all(dir.join("scenes")).expect("scratch folder");
        for f in ["cornell_box_open.obj", "cornell_box.obj", "cornell_box.mtl"] {
            std::fs::copy(repo(format!("assets/{f}")), dir.join(f)).expect("copy an asset");
        }
    }
    dir
}

/// A mesh the GPU can draw: every index in range, every attribute per vertex, finite positions,
/// unit normals, finite texture coordinates, bounds that contain every drawn vertex.
fn check_mesh(
    mesh: &bounce_scene::Mesh,
    bounds: Option<&bounce_scene::Bounds>,
) -> Result<(), TestCaseError> {
    let n = mesh.positions.len();
    prop_assert_eq!(mesh.normals.len(), n);
    prop_assert_eq!(mesh.uvs.len(), n);
    prop_assert_eq!(mesh.indices.len() % 3, 0);
    prop_assert!(mesh.indices.iter().all(|&i| (i as usize) < n));
    prop_assert!(mesh.positions.iter().flatten().all(|c| c.is_finite()));
    prop_assert!(mesh.uvs.iter().flatten().all(|c| c.is_finite()));
    for normal in &mesh.normals {
        let length = normal.iter().map(|c| c * c).sum::<f32>().sqrt();
        prop_assert!((length - 1.0).abs() < 1e-4, "normal {:?}", normal);
    }
    let drawn: usize = mesh.draws.iter().map(|d| d.index_count as usize).sum();
    prop_assert_eq!(drawn, mesh.indices.len());
    match bounds {
        None => prop_assert!(mesh.indices.is_empty()),
        Some(b) => {
            prop_assert!(b.is_finite());
            for &i in &mesh.indices {
                prop_assert!(
                    b.contains(bounce_scene::glam::Vec3::from(mesh.positions[i as usize]))
                );
            }
        }
    }
    Ok(())
}

/// A rejection's message starts with one of `files`, those it can be about (a pipeline's errors
/// may be in a file it includes); `what` says which rejection.
fn names_a_file(
    e: &impl std::fmt::Display,
    files: &[&Path],
    what: &str,
) -> Result<(), TestCaseError> {
    let message = e.to_string();
    prop_assert!(
        files
            .iter()
            .any(|f| message.starts_with(&f.display().to_string())),
        "{what} without the file: {message}"
    );
    Ok(())
}
