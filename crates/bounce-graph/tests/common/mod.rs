//! Helpers shared by the integration tests: fixtures by their path from the repository root (so
//! messages and dumps do not depend on where the checkout lives), and expected locations
//! computed from the fixture text rather than hard-coded.

// Each test file uses a different subset of these helpers.
#![allow(dead_code)]

use bounce_graph::{
    CompileOptions, Graph, GraphError, GraphErrors, LightKind, LoadedPipeline, PassId, Plan,
    ResourceId, SceneLight, SourceFile, compile, parse_with, resolve,
};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The repository root.
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The text of a file named relative to the repository root.
pub fn text(rel: &str) -> String {
    std::fs::read_to_string(root().join(rel)).unwrap_or_else(|e| panic!("cannot read {rel}: {e}"))
}

/// A file named relative to the repository root, with that relative path as its name.
pub fn source(rel: &str) -> SourceFile {
    SourceFile::new(rel, text(rel))
}

/// Parses a file named relative to the repository root; the files it extends are read relative to
/// the root too (the tests run in the crate's folder), and keep their relative names.
pub fn parse(source: SourceFile) -> Result<LoadedPipeline, GraphErrors> {
    parse_with(source, &|path| std::fs::read_to_string(root().join(path)))
}

pub fn loaded(rel: &str) -> LoadedPipeline {
    parse(source(rel)).unwrap_or_else(|e| panic!("{rel} should parse: {e}"))
}

/// The default scene's lights: one directional light, `sun` (assets/scenes/cornell_box.ron).
pub fn sun() -> Vec<SceneLight> {
    vec![SceneLight::new(
        "sun",
        LightKind::Directional,
        &["indirect"],
    )]
}

/// Parses and resolves in-memory text named `rel`, for the default scene's lights.
pub fn graph_from_text(rel: &str, text: &str) -> Graph {
    graph_for_lights(rel, text, &sun())
}

/// Parses and resolves in-memory text named `rel` for a scene with `lights`.
pub fn graph_for_lights(rel: &str, text: &str, lights: &[SceneLight]) -> Graph {
    let loaded = parse(SourceFile::new(rel, text)).unwrap_or_else(|e| panic!("{rel}: {e}"));
    resolve(&loaded, lights).unwrap_or_else(|e| panic!("{rel} should resolve: {e}"))
}

pub fn graph(rel: &str) -> Graph {
    graph_from_text(rel, &text(rel))
}

/// Every error of a fixture that must not load: the parse error, or all resolve errors.
pub fn errors(rel: &str) -> Vec<GraphError> {
    match parse(source(rel)) {
        Err(e) => e.0,
        Ok(loaded) => match resolve(&loaded, &SceneLight::probe()) {
            Ok(_) => panic!("{rel} should not resolve"),
            Err(errors) => errors.0,
        },
    }
}

/// The one error of a fixture built to fail for exactly one reason.
pub fn the_error(rel: &str) -> GraphError {
    let mut errors = errors(rel);
    assert_eq!(
        errors.len(),
        1,
        "{rel} should fail for exactly one reason, got: {errors:#?}"
    );
    errors.remove(0)
}

/// `rel:line:col` of the last of `needles`, each searched after the previous one (so
/// `["name: \"blur\"", "fallback:", "\"color\""]` is `"color"` in the fallback of `blur`).
/// Lines and columns are 1-based; the column counts characters.
pub fn at(rel: &str, text: &str, needles: &[&str]) -> String {
    let mut from = 0;
    let mut found = 0;
    for needle in needles {
        found = from
            + text[from..]
                .find(needle)
                .unwrap_or_else(|| panic!("`{needle}` not in {rel} after byte {from}"));
        from = found + needle.len();
    }
    location(rel, text, found)
}

/// `rel:line:col` of the quoted name in the declaration `name: "pass"`.
pub fn pass_at(rel: &str, text: &str, pass: &str) -> String {
    let declaration = format!("name: \"{pass}\"");
    let found = text
        .find(&declaration)
        .unwrap_or_else(|| panic!("no pass `{pass}` in {rel}"));
    location(rel, text, found + "name: ".len())
}

fn location(rel: &str, text: &str, found: usize) -> String {
    let before = &text[..found];
    let line = before.matches('\n').count() + 1;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    let col = before[line_start..].chars().count() + 1;
    format!("{rel}:{line}:{col}")
}

/// Compile options at 1280x720 with defaults, then `name=value` assignments.
pub fn options(graph: &Graph, sets: &[&str]) -> CompileOptions {
    let mut options = CompileOptions::new(graph, (1280, 720));
    for set in sets {
        options
            .params
            .set_assignment(&graph.loaded.pipeline.parameters, set)
            .unwrap_or_else(|e| panic!("--set {set}: {e}"));
    }
    options
}

pub fn plan(graph: &Graph, view: Option<&str>, sets: &[&str]) -> Plan {
    let mut options = options(graph, sets);
    options.view = view.map(str::to_owned);
    compile(graph, &options).unwrap_or_else(|e| panic!("compile should succeed: {e}"))
}

pub fn resource(graph: &Graph, name: &str) -> ResourceId {
    graph
        .resource_id(name)
        .unwrap_or_else(|| panic!("no resource `{name}`"))
}

pub fn pass(graph: &Graph, name: &str) -> PassId {
    graph
        .pass_id(name)
        .unwrap_or_else(|| panic!("no pass `{name}`"))
}

/// The reason pass `name` was culled, if it was.
pub fn culled_reason<'p>(graph: &Graph, plan: &'p Plan, name: &str) -> Option<&'p str> {
    let id = pass(graph, name);
    plan.culled
        .iter()
        .find(|(p, _)| *p == id)
        .map(|(_, r)| r.as_str())
}

/// Composes `top` from in-memory files (name -> text); a name not in `files` cannot be read.
pub fn compose(files: &[(&str, &str)], top: &str) -> Result<LoadedPipeline, GraphErrors> {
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

/// A directional, a spot and a point light, each with its indirect part.
pub fn three_lights() -> Vec<SceneLight> {
    vec![
        SceneLight::new("sun", LightKind::Directional, &["indirect"]),
        SceneLight::new("lamp", LightKind::Spot, &["indirect"]),
        SceneLight::new("bulb", LightKind::Point, &["indirect"]),
    ]
}

/// The one error of a composition that must fail.
pub fn the_compose_error(result: Result<LoadedPipeline, GraphErrors>) -> GraphError {
    let mut errors = result.expect_err("should not compose").0;
    assert_eq!(errors.len(), 1, "{errors:#?}");
    errors.remove(0)
}
