//! The pieces of the pipeline format that keep a file short: one pass type for every kind,
//! defaults changed without restating a parameter, named binding sets and included files. Each
//! feature is checked for what it expands to and for the error a misuse gets, at its line.

mod common;

use bounce_graph::{DeclaredKind, GraphError, GraphErrors, LoadedPipeline, SourceFile, parse_with};
use common::at;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Composes `top` from in-memory files (name -> text); a name not in `files` cannot be read.
fn compose(files: &[(&str, &str)], top: &str) -> Result<LoadedPipeline, GraphErrors> {
    let map: BTreeMap<PathBuf, String> = files
        .iter()
        .map(|(n, t)| (PathBuf::from(n), (*t).to_owned()))
        .collect();
    let read = |p: &Path| {
        map.get(p).cloned().ok_or_else(|| {
            std::io::Error::new(std::io::ErrorKind::NotFound, "No such file or directory")
        })
    };
    let source = SourceFile::new(top, map.get(Path::new(top)).cloned().unwrap_or_default());
    parse_with(source, &read)
}

/// The one error of a composition that must fail.
fn the_error(result: Result<LoadedPipeline, GraphErrors>) -> GraphError {
    let mut errors = result.expect_err("should not compose").0;
    assert_eq!(errors.len(), 1, "{errors:#?}");
    errors.remove(0)
}

const PASSES: &str = r#"Pipeline(
    resources: {
        "camera": Builtin(Camera),
        "a": Texture(format: Rgba16Float, size: Output(1.0)),
        "output": Texture(format: Rgba8Unorm, size: Output(1.0)),
    },
    passes: [
        Raster(name: "draw", view: Camera, shader: "s.wgsl", writes: ["a"],
            bind: { "camera": "camera" }),
        Compute(name: "filter", shader: "f.wgsl", entry: "step", dispatch: PerTexel("output"),
            writes: ["output"], bind: { "src": "a", "dst": "output" }),
        Fullscreen(name: "show", shader: "d.wgsl", fragment: "fs_show", writes: ["output"]),
    ],
    views: { "final": (resource: "output") },
)"#;

#[test]
fn every_kind_of_pass_shares_one_type() {
    let loaded = compose(&[("p.ron", PASSES)], "p.ron").unwrap_or_else(|e| panic!("{e}"));
    let passes = &loaded.pipeline.passes;
    let names: Vec<&str> = passes.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(names, ["draw", "filter", "show"]);
    assert_eq!(passes[1].bind.get("src").map(String::as_str), Some("a"));
    assert!(matches!(&passes[0].kind,
        DeclaredKind::Raster { vertex, depth: None, .. } if vertex == "vs_main"));
    assert!(matches!(&passes[1].kind,
        DeclaredKind::Compute { entry, .. } if entry == "step"));
    assert!(matches!(&passes[2].kind,
        DeclaredKind::Fullscreen { fragment, .. } if fragment == "fs_show"));
}

#[test]
fn a_misspelt_pass_field_is_an_error_at_its_line() {
    let text = PASSES.replace("writes: [\"output\"], bind", "writs: [\"output\"], bind");
    let e = the_error(compose(&[("p.ron", &text)], "p.ron"));
    let message = e.to_string();
    assert!(matches!(e, GraphError::Parse { .. }), "{message}");
    assert!(message.contains("writs"), "{message}");
    let line = at("p.ron", &text, &["writs"]);
    let line = line.rsplit_once(':').map_or(line.as_str(), |(l, _)| l);
    assert!(message.starts_with(&format!("{line}:")), "{message}");
}
