//! Every shipped shader validates with naga, every shipped pipeline's shaders agree with it, and
//! each broken shader fixture is reported with file:line:col and the source line.

mod common;

use bounce_graph::{Graph, SourceFile, load_graph, parse, resolve};
use bounce_shader::{
    PipelineShaders, Shader, ShaderError, baseline_capabilities, load_pipeline_shaders,
};
use common::{assert_located, position_in};
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .canonicalize()
        .expect("the repository root exists")
}

/// The files of `dir` (under the root) ending in `ext`, sorted.
fn files(dir: &str, ext: &str) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(root().join(dir))
        .unwrap_or_else(|e| panic!("{dir}: {e}"))
        .map(|e| e.expect("a directory entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == ext))
        .collect();
    files.sort();
    assert!(!files.is_empty(), "no .{ext} in {dir}");
    files
}

fn graph(path: &Path) -> Graph {
    load_graph(path, &bounce_graph::SceneLight::probe())
        .unwrap_or_else(|e| panic!("{} should resolve: {e}", path.display()))
}

fn shaders(path: &Path) -> Result<PipelineShaders, Vec<ShaderError>> {
    load_pipeline_shaders(&graph(path), baseline_capabilities())
}

/// The one shader error of a fixture whose graph is valid.
fn the_error(fixture: &str) -> (ShaderError, String) {
    let path = root().join("tests/fixtures").join(fixture);
    let mut errors = match shaders(&path) {
        Ok(_) => panic!("{fixture} should fail its shader checks"),
        Err(errors) => errors,
    };
    assert_eq!(
        errors.len(),
        1,
        "{fixture} should fail for exactly one reason: {errors:#?}"
    );
    let e = errors.remove(0);
    let message = e.to_string();
    assert!(!message.contains("panicked"), "{message}");
    (e, message)
}

fn shader_text(name: &str) -> (PathBuf, String) {
    let path = root().join("tests/fixtures/shaders").join(name);
    let text = std::fs::read_to_string(&path).expect("fixture shader");
    (path, text)
}

#[test]
fn every_shipped_shader_parses_and_validates() {
    for path in files("shaders", "wgsl") {
        let shader =
            Shader::load(&path, "test", baseline_capabilities()).unwrap_or_else(|e| panic!("{e}"));
        assert!(
            !shader.module.entry_points.is_empty(),
            "{} has no entry point",
            path.display()
        );
    }
}

#[test]
fn every_shipped_pipeline_passes_its_shader_checks() {
    for path in files("pipelines", "ron") {
        let g = graph(&path);
        let checked = load_pipeline_shaders(&g, baseline_capabilities()).unwrap_or_else(|errors| {
            let text: Vec<String> = errors.iter().map(|e| e.to_string()).collect();
            panic!("{}:\n{}", path.display(), text.join("\n"))
        });
        assert_eq!(checked.by_pass.len(), g.passes.len());
        // Compute passes have the workgroup size the executor dispatches by.
        for (id, pass) in g.passes.enumerate() {
            if let bounce_graph::graph::PassKind::Compute { entry, .. } = &pass.kind {
                let size = checked.by_pass[id]
                    .as_ref()
                    .expect("a compute pass has a shader")
                    .workgroup_size(entry);
                assert!(
                    size.is_some_and(|s| s.iter().all(|&n| n >= 1)),
                    "{}: {size:?}",
                    pass.name
                );
            }
        }
    }
}

#[test]
fn every_valid_fixture_passes_its_shader_checks() {
    for path in files("tests/fixtures/valid", "ron") {
        if let Err(errors) = shaders(&path) {
            let text: Vec<String> = errors.iter().map(|e| e.to_string()).collect();
            panic!("{}:\n{}", path.display(), text.join("\n"));
        }
    }
}

#[test]
fn a_wgsl_parse_error() {
    let (e, message) = the_error("wgsl_parse_error.ron");
    assert!(matches!(e, ShaderError::Naga { .. }), "{message}");
    let (path, text) = shader_text("parse_error.wgsl");
    // naga reports the token where the `;` was expected: the start of the next statement.
    assert_located(
        &message,
        &path,
        position_in(&text, "textureStore", "textureStore"),
    );
    assert!(
        message
            .lines()
            .next()
            .is_some_and(|l| l.contains("expected `;`")),
        "{message}"
    );
}

#[test]
fn wgsl_that_parses_but_fails_validation() {
    let (e, message) = the_error("wgsl_invalid.ron");
    assert!(matches!(e, ShaderError::Naga { .. }), "{message}");
    let (path, text) = shader_text("invalid.wgsl");
    assert_located(
        &message,
        &path,
        position_in(&text, "var<uniform> flag", "var"),
    );
    let first = message.lines().next().expect("a line");
    assert!(first.contains("'flag' is invalid"), "{message}");
    assert!(
        first.contains("HOST_SHAREABLE"),
        "the cause is on the first line: {message}"
    );
}

#[test]
fn a_raster_stage_that_ignores_the_model_matrix() {
    let (_, message) = the_error("raster_without_model.ron");
    let (path, text) = shader_text("unplaced.wgsl");
    assert_located(
        &message,
        &path,
        position_in(&text, "fn vs_main", "fn vs_main"),
    );
    assert!(
        message.contains("reads the vertex position but not the object's model matrix"),
        "{message}"
    );
}

#[test]
fn a_shader_variable_the_pipeline_does_not_bind() {
    let (e, message) = the_error("unbound_shader_variable.ron");
    assert!(matches!(e, ShaderError::Binding(_)), "{message}");
    let (path, text) = shader_text("unbound.wgsl");
    assert_located(&message, &path, position_in(&text, "var extra", "var"));
    assert!(
        message.contains("pass `fill`: `extra` (group 0, binding 1) is not bound"),
        "{message}"
    );
}

#[test]
fn a_binding_the_shader_lacks() {
    let (e, message) = the_error("binding_not_in_shader.ron");
    assert!(matches!(e, ShaderError::Binding(_)), "{message}");
    // Located in the pipeline file, at the binding.
    let ron = root().join("tests/fixtures/binding_not_in_shader.ron");
    let text = std::fs::read_to_string(&ron).expect("fixture");
    assert_located(&message, &ron, position_in(&text, "\"smp\"", "\"smp\""));
    assert!(message.contains("binds `smp`"), "{message}");
    assert!(
        message.contains("fill.wgsl has no group-0 variable of that name"),
        "{message}"
    );
}

#[test]
fn a_storage_texture_of_another_format() {
    let (e, message) = the_error("storage_format_mismatch.ron");
    assert!(matches!(e, ShaderError::Binding(_)), "{message}");
    let (path, text) = shader_text("fill_rgba8.wgsl");
    assert_located(&message, &path, position_in(&text, "var dst", "var"));
    assert!(
        message
            .contains("storage texture `dst` is declared rgba8unorm, but `color` is Rgba16Float"),
        "{message}"
    );
}

#[test]
fn an_override_that_is_not_a_frame_fact() {
    let (e, message) = the_error("unknown_frame_fact.ron");
    assert!(matches!(e, ShaderError::Binding(_)), "{message}");
    let (path, text) = shader_text("fill_unknown_fact.wgsl");
    assert_located(
        &message,
        &path,
        position_in(&text, "override FRAME_MOVING", "override"),
    );
    assert!(
        message.contains("`override FRAME_MOVING` is not a frame fact the engine sets")
            && message.contains("`FRAME_STILL`"),
        "{message}"
    );
}

#[test]
fn a_storage_texture_written_by_a_pass_that_reads_it() {
    let (e, message) = the_error("storage_write_of_read.ron");
    assert!(matches!(e, ShaderError::Binding(_)), "{message}");
    let (path, text) = shader_text("tint.wgsl");
    assert_located(&message, &path, position_in(&text, "var src", "var"));
    assert!(
        message.contains(
            "pass `tint`: storage texture `src` is written, but the pass declares `color` as read"
        ),
        "{message}"
    );
}

#[test]
fn a_missing_shader_file() {
    let (e, message) = the_error("missing_shader.ron");
    assert!(matches!(e, ShaderError::Io { .. }), "{message}");
    let missing = root().join("tests/fixtures/shaders/no_such_shader.wgsl");
    assert!(
        message.starts_with(&format!(
            "{}: cannot read the shader (named by pass `fill`)",
            missing.display()
        )),
        "{message}"
    );
}

#[test]
fn a_broken_shader_shared_by_two_passes_is_reported_once() {
    let path = root().join("tests/fixtures/wgsl_parse_error.ron");
    let text = std::fs::read_to_string(&path)
        .expect("fixture")
        .replace(
            "views: {",
            "views: { \"again\": (resource: \"again\"),",
        )
        .replace(
            "\"output\": Texture(",
            "\"again\": Texture(format: Rgba16Float, size: Output(1.0)),\n        \"output\": Texture(",
        )
        .replace(
            "        Fullscreen(",
            "        Compute(name: \"refill\", shader: \"shaders/parse_error.wgsl\", dispatch: PerTexel(\"again\"),\n            writes: [\"again\"], bind: { \"dst\": \"again\" }),\n        Fullscreen(",
        );
    let loaded = parse(SourceFile::new(&path, text)).expect("parses");
    let g = resolve(&loaded, &bounce_graph::SceneLight::probe()).expect("resolves");
    assert_eq!(g.passes.len(), 3);
    let errors = load_pipeline_shaders(&g, baseline_capabilities()).expect_err("broken");
    assert_eq!(errors.len(), 1, "{errors:#?}");
}

#[test]
fn a_binding_error_of_a_pass_named_like_a_resource_points_into_that_pass() {
    // In rsm.ron `indirect` is declared as a resource before the pass `indirect.{light}`, and
    // the `direct.{light}` pass before it binds `shadow_map`: an error about indirect's
    // `shadow_map` must point at indirect's own binding, in its template.
    let path = root().join("pipelines/rsm.ron");
    let original = std::fs::read_to_string(&path).expect("rsm.ron");
    let edited_line = "\"previous\": \"indirect@previous\", \"out_indirect\": \"indirect\",";
    assert!(original.contains(edited_line));
    let text = original.replacen(
        edited_line,
        "\"previous\": \"indirect@previous\", \"out_indirect\": \"indirect\", \"shadow_map\": \"shadow.{light}.depth\",",
        1,
    );
    let loaded = parse(SourceFile::new(&path, text.clone())).expect("parses");
    let sun =
        bounce_graph::SceneLight::new("sun", bounce_graph::LightKind::Directional, &["indirect"]);
    let g = resolve(&loaded, &[sun]).expect("resolves");
    let errors = load_pipeline_shaders(&g, baseline_capabilities()).expect_err("no such variable");
    // The gather that draws the reservoir (`indirect_reservoir.sun`, rsm.occlusion) is a pass of
    // its own, without the binding.
    assert_eq!(errors.len(), 1, "{errors:#?}");
    let (line, col, source) = position_in(
        &text,
        "\"out_indirect\": \"indirect\", \"shadow_map\"",
        "\"shadow_map\"",
    );
    for (e, pass) in errors.iter().zip(["indirect.sun"]) {
        let message = e.to_string();
        assert_located(&message, &path, (line, col, source.clone()));
        assert!(
            message.contains(&format!("pass `{pass}`: binds `shadow_map`")),
            "{message}"
        );
    }
}

#[test]
fn every_shared_module_is_imported_by_a_shipped_shader() {
    let mut imported = std::collections::BTreeSet::new();
    for path in files("shaders", "wgsl") {
        let shader =
            Shader::load(&path, "test", baseline_capabilities()).unwrap_or_else(|e| panic!("{e}"));
        imported.extend(shader.files().map(|f| f.canonicalize().expect("a file")));
    }
    for module in files("shaders/lib", "wgsl") {
        assert!(
            imported.contains(&module.canonicalize().expect("a file")),
            "{} is imported by no shader in shaders/",
            module.display()
        );
    }
}
