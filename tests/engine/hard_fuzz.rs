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

fn repo(path: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(path)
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

// ---------------------------------------------------------------------------------------------
// Pipelines

const PIPELINE_TOKENS: &[&str] = &[
    "(",
    ")",
    "{",
    "}",
    "[",
    "]",
    ",",
    ":",
    "\"",
    "//",
    "/*",
    "*/",
    "\n",
    "Some(",
    "None",
    "Pipeline",
    "Raster",
    "Compute",
    "Fullscreen",
    "Texture",
    "Sampler(Linear)",
    "Uniform",
    "Builtin(Camera)",
    "Builtin(Light)",
    "Builtin(View)",
    "Param(\"rsm.enabled\")",
    "Param(\"rsm.size\")",
    "Not(Param(\"rsm.enabled\"))",
    "All([])",
    "Any([])",
    "Is(\"rsm.sampler\", \"full\")",
    "Feature(\"spot_light\")",
    "Feature(\"bogus\")",
    "Clear(\"indirect\")",
    "Forward(from: \"direct\", to: \"hdr\")",
    "Output(1.0)",
    "Output(0.0)",
    "Output(-1.0)",
    "Output(1e30)",
    "Output(NaN)",
    "Output(inf)",
    "Absolute(0, 0)",
    "Absolute(4294967295, 4294967295)",
    "Absolute(65536, 65536)",
    "Rgba32Float",
    "Rgba16Float",
    "Depth32Float",
    "R32Float",
    "Rgba8Unorm",
    "Bogus",
    "range: (5, 1)",
    "range: (-9223372036854775808, 9223372036854775807)",
    "default: 1e400",
    "default: -1",
    "default: \"nope\"",
    "options: []",
    "0",
    "-1",
    "1e999",
    "NaN",
    "inf",
    "18446744073709551616",
    "\"x\"",
    "\"hdr\"",
    "\"output\"",
    "\"@view\"",
    "\"rsm.flux\"",
    "\"gbuffer.depth\"",
    "writes: []",
    "writes: [\"hdr\", \"hdr\"]",
    "side_effect: true",
    "dispatch: Workgroups(0, 0, 0)",
    "dispatch: Workgroups(4294967295, 4294967295, 4294967295)",
    "dispatch: PerTexel(\"nope\")",
    "view: Light(Directional)",
    "view: Camera",
    "\"../shaders/display.wgsl\"",
    "\"/\"",
    "\"\"",
    "mode: Radiance",
    "mode: Position",
    "output: \"gbuffer.depth\"",
    "r#\"raw\"#",
    "'c'",
    "\\u{0}",
    "\u{feff}",
    "é",
];

fn pipeline_path() -> PathBuf {
    // In the pipelines folder, so that the shader paths of mutated files resolve as usual.
    repo("pipelines/fuzzed.ron")
}

/// Parse, resolve and, if that succeeds, compile at a few output sizes (with and without pooling,
/// for every view) and print the plan: errors must name the file, plans must be consistent.
fn check_pipeline(bytes: &[u8]) -> Result<(), TestCaseError> {
    let path = pipeline_path();
    let name = path.display().to_string();
    let source = SourceFile::new(&path, text(bytes));
    let loaded = match bounce_graph::parse(source) {
        Ok(l) => l,
        Err(e) => {
            outcome("pipeline", "parse error");
            let message = e.to_string();
            prop_assert!(
                message.starts_with(&name),
                "parse error without the file: {}",
                message
            );
            return Ok(());
        }
    };
    let graph = match bounce_graph::resolve(&loaded, &bounce_graph::SceneLight::probe()) {
        Ok(g) => g,
        Err(errors) => {
            outcome("pipeline", "resolve error");
            prop_assert!(!errors.0.is_empty(), "an empty error list");
            for e in &errors.0 {
                let message = e.to_string();
                // In the fuzzed file or one it includes (parts/*.ron).
                let files = loaded.files();
                prop_assert!(
                    files
                        .iter()
                        .any(|f| message.starts_with(&f.display().to_string())),
                    "resolve error without the file: {}",
                    message
                );
            }
            return Ok(());
        }
    };
    let views: Vec<Option<String>> = std::iter::once(None)
        .chain(
            graph
                .loaded
                .pipeline
                .views
                .keys()
                .map(|v| Some(v.to_owned())),
        )
        .take(4)
        .collect();
    for size in [(1, 1), (64, 48), (u32::MAX, 1), (u32::MAX, u32::MAX)] {
        for view in &views {
            for pooling in [true, false] {
                let mut options = CompileOptions::new(&graph, size);
                options.view = view.clone();
                options.pooling = pooling;
                match bounce_graph::compile(&graph, &options) {
                    Ok(plan) => {
                        outcome("pipeline", "compiled");
                        let _ = plan.dump(&graph);
                        let _ = bounce_graph::to_dot(&graph, &plan);
                        prop_assert!(plan.bytes_pooled() <= plan.bytes_unpooled());
                    }
                    Err(e) => {
                        outcome("pipeline", "compile error");
                        let message = e.to_string();
                        prop_assert!(
                            message.starts_with(&name),
                            "compile error without the file: {}",
                            message
                        );
                    }
                }
            }
        }
    }
    Ok(())
}

// ---------------------------------------------------------------------------------------------
// Scene files

const SCENE_TOKENS: &[&str] = &[
    "(",
    ")",
    "[",
    "]",
    ",",
    ":",
    "\"",
    "//",
    "\n",
    "Scene",
    "mesh",
    "camera",
    "lights",
    "Directional",
    "direction",
    "irradiance",
    "indirect",
    "position",
    "target",
    "up",
    "fov_y_degrees",
    "Some(",
    "None",
    "true",
    "false",
    "(0.0, 0.0, 0.0)",
    "(NaN, 0, 0)",
    "(inf, 1, 1)",
    "(0, -1, 0)",
    "(1e38, 1e38, 1e38)",
    "(1e-45, 0, 0)",
    "1e39",
    "-1",
    "0",
    "180.0",
    "179.999",
    "1e-30",
    "\"\"",
    "\"/\"",
    "\"../cornell_box_open.obj\"",
    "\"nope.obj\"",
    "\"../scenes\"",
    "\"../cornell_box.mtl\"",
    "Directional(direction: (0, 0, 0), irradiance: (1, 1, 1))",
    "camera: (position: (0, 0, 0), target: (0, 0, 0), fov_y_degrees: 40)",
    "camera: (position: (0, 1e38, 0), target: (0, -1e38, 0), fov_y_degrees: 40)",
    "up: (0, 0, 0)",
    "up: (0, 1, 0)",
    "objects",
    "name",
    "transform",
    "translation",
    "rotation_degrees",
    "scale",
    "animation",
    "objects: [(name: \"a\", mesh: \"../cornell_box_open.obj\")]",
    "(name: \"b\", mesh: \"../cornell_box.obj\", transform: (scale: (1e-6, -1, 1e6)))",
    "transform: (translation: (1e12, 0, -1e12), rotation_degrees: (1e38, 0, 0))",
    "animation: Spin(axis: (0, 1e-45, 0), degrees_per_second: 1e38)",
    "animation: Keyframes(loop: true, keys: [(time: 0), (time: 1e-45, scale: 1e-6)])",
    "é",
    "\u{0}",
];

/// A folder laid out like assets/: scenes/fuzzed.ron next to a copy of the Cornell meshes.
fn scene_dir() -> PathBuf {
    let dir = std::env::temp_dir().join(format!("bounce-hard-fuzz-{}", std::process::id()));
    if !dir.join("scenes").exists() {
        std::fs::create_dir_all(dir.join("scenes")).expect("scratch folder");
        for f in ["cornell_box_open.obj", "cornell_box.obj", "cornell_box.mtl"] {
            std::fs::copy(repo(&format!("assets/{f}")), dir.join(f)).expect("copy an asset");
        }
    }
    dir
}

fn check_scene(bytes: &[u8], file: &str) -> Result<(), TestCaseError> {
    let path = scene_dir().join("scenes").join(file);
    let name = path.display().to_string();
    let text = text(bytes);
    // The files an error may name: the scene file, or the mesh it names (whose own errors name
    // it, and its material library or texture along with it).
    let mut culprits = vec![name.clone()];
    match SceneFile::parse(&text, &path) {
        // A scene without `mesh:` (only `objects:`, or neither) names no mesh of its own: its
        // errors name the scene file.
        Ok(parsed) => culprits.extend(
            parsed
                .mesh
                .map(|mesh| path.parent().unwrap().join(mesh).display().to_string()),
        ),
        Err(e) => {
            let message = e.to_string();
            prop_assert!(
                message.starts_with(&name),
                "scene error without the file: {}",
                message
            );
        }
    }
    // The whole load: validation of the camera and lights, and the mesh it names.
    std::fs::write(&path, text.as_bytes()).expect("write the scene");
    match Scene::load(&path) {
        Ok(scene) => {
            outcome("scene", "loaded");
            check_loaded_scene(&scene)?
        }
        Err(e) => {
            outcome("scene", "load error");
            let message = e.to_string();
            prop_assert!(
                culprits.iter().any(|c| message.contains(c.as_str())),
                "scene load error naming neither {:?}: {}",
                culprits,
                message
            );
        }
    }
    Ok(())
}

/// What the renderer will do with a loaded scene: matrices, and the light fit, finite or refused.
fn check_loaded_scene(scene: &Scene) -> Result<(), TestCaseError> {
    prop_assert!(scene.camera.validate().is_ok());
    let bounds = scene.bounds.as_ref();
    for aspect in [1.0, 1e-4, 1e4] {
        prop_assert!(scene.camera.view_projection(aspect, bounds).is_finite());
    }
    for light in &scene.lights {
        prop_assert!(light.validate().is_ok());
        // The fuzzed scenes write directional lights only; spot and point views have their own
        // tests in bounce-scene.
        let bounce_scene::Light::Directional(d) = light else {
            continue;
        };
        prop_assert!((d.direction.length() - 1.0).abs() < 1e-5);
        if let Some(b) = bounds
            && let Ok(view) = d.fit(b)
        {
            prop_assert!(view.view_projection.is_finite() && view.extent.is_finite());
        }
    }
    check_mesh(&scene.mesh, scene.bounds.as_ref())
}

// ---------------------------------------------------------------------------------------------
// OBJ files

const OBJ_TOKENS: &[&str] = &[
    "v ",
    "vt ",
    "vn ",
    "f ",
    "o ",
    "g ",
    "s 1",
    "usemtl ",
    "mtllib ",
    "l 1 2",
    "p 1",
    "nan",
    "inf",
    "-inf",
    "1e39",
    "1e-45",
    "-0",
    "0",
    "1",
    "-1",
    "/",
    "//",
    " ",
    "\n",
    "\r\n",
    "\\\n",
    "#",
    "2147483647",
    "-2147483648",
    "4294967296",
    "99999999999999999999",
    "white",
    "red",
    "cornell_box.mtl",
    "nope.mtl",
    "../cornell_box.mtl",
    "f 1 2 3",
    "f -1 -2 -3",
    "f 1 1 1",
    "f 1/1/1 2/2/2 3/3/3",
    "f 1//1 2//1 3//1",
    "f 1 2 3 4 5 6 7 8",
    "f 0 0 0",
    "v 1e38 1e38 1e38",
    "v 0 0 0 0",
    "v 1 2 3 4 5 6",
    "vn 0 0 0",
    "vt nan nan",
    "usemtl\n",
    "é",
    "\u{0}",
];

fn check_obj(bytes: &[u8], file: &str) -> Result<(), TestCaseError> {
    let path = scene_dir().join(file);
    let name = path.display().to_string();
    std::fs::write(&path, bytes).expect("write the OBJ");
    match load_obj(&path) {
        Ok(obj) => {
            outcome(
                "obj",
                if obj.mesh.indices.is_empty() {
                    "loaded, empty"
                } else {
                    "loaded"
                },
            );
            check_mesh(&obj.mesh, obj.bounds.as_ref())?
        }
        Err(e) => {
            outcome("obj", "error");
            let message = e.to_string();
            // A broken MTL names the MTL (and the OBJ in parentheses); a missing texture names it.
            prop_assert!(
                message.contains(&name),
                "OBJ error that does not name the OBJ: {}",
                message
            );
        }
    }
    Ok(())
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

fn shipped(path: &str) -> String {
    std::fs::read_to_string(repo(path)).expect("a shipped file")
}

proptest! {
    #![proptest_config(config())]

        fn fuzz_pipeline_arbitrary_bytes(bytes in prop::collection::vec(any::<u8>(), 0..4096)) {
        check_pipeline(&bytes)?;
    }

        fn fuzz_pipeline_mutated(edits in edits(PIPELINE_TOKENS.len())) {
        check_pipeline(&apply(&shipped("pipelines/rsm.ron"), &edits, PIPELINE_TOKENS))?;
    }

        fn fuzz_scene_arbitrary_bytes(bytes in prop::collection::vec(any::<u8>(), 0..1024)) {
        check_scene(&bytes, "arbitrary.ron")?;
    }

        fn fuzz_scene_mutated(edits in edits(SCENE_TOKENS.len())) {
        check_scene(&apply(&shipped("assets/scenes/cornell_box.ron"), &edits, SCENE_TOKENS), "mutated.ron")?;
    }

        fn fuzz_obj_arbitrary_bytes(bytes in prop::collection::vec(any::<u8>(), 0..4096)) {
        check_obj(&bytes, "arbitrary.obj")?;
    }

        fn fuzz_obj_mutated(edits in edits(OBJ_TOKENS.len())) {
        // As text (invalid UTF-8 is replaced): raw bytes mostly stop at the UTF-8 check, which
        // the arbitrary-bytes property covers.
        let bytes = apply(&shipped("assets/cornell_box.obj"), &edits, OBJ_TOKENS);
        check_obj(text(&bytes).as_bytes(), "mutated.obj")?;
    }
}

tests!(Cpu: [
    fuzz_pipeline_arbitrary_bytes,
    fuzz_pipeline_mutated,
    fuzz_scene_arbitrary_bytes,
    fuzz_scene_mutated,
    fuzz_obj_arbitrary_bytes,
    fuzz_obj_mutated,
]);
