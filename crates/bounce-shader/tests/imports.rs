//! `#import`: a module is found relative to its importer, included once, and every error (an
//! import cycle, a missing module, naga's errors inside a module, a binding declared in a module)
//! names the file, line and column where it is, with that file's source line.

mod common;

use bounce_graph::load_graph;
use bounce_shader::{
    Composed, ImportErrorKind, Shader, ShaderError, baseline_capabilities, load_pipeline_shaders,
};
use common::{assert_located, position};
use std::path::{Path, PathBuf};

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures/imports")
        .join(name)
}

fn load(name: &str) -> Result<Shader, ShaderError> {
    Shader::load(&fixture(name), "test", baseline_capabilities())
}

#[test]
fn an_import_resolves_relative_to_the_importer_and_validates() {
    let shader = load("main.wgsl").unwrap_or_else(|e| panic!("{e}"));
    let files: Vec<&Path> = shader.files().collect();
    assert_eq!(files, [fixture("main.wgsl"), fixture("lib/util.wgsl")]);
    assert!(
        shader.source.contains("fn half(x: f32)"),
        "{}",
        shader.source
    );
    assert!(!shader.source.contains("#import"), "{}", shader.source);
    assert!(shader.entry_point("main").is_some());
    // A place in the composed text maps back to the module's own line and column.
    let offset = shader.source.find("return 0.5 * x;").expect("composed") as u32;
    let at = shader.locate(offset);
    assert_eq!(at.file.path, fixture("lib/util.wgsl"));
    assert_eq!((at.line, at.col), (3, 5));
    assert_eq!(at.source_line(), "    return 0.5 * x;");
    // And one of the shader's own lines after the import to its own.
    let offset = shader.source.find("fn main(").expect("composed") as u32;
    let at = shader.locate(offset);
    assert_eq!(at.file.path, fixture("main.wgsl"));
    let (line, col, _) = position(&fixture("main.wgsl"), "fn main(", "fn main(");
    assert_eq!((at.line as usize, at.col as usize), (line, col));
}

#[test]
fn a_diamond_import_includes_the_shared_module_once() {
    let shader = load("diamond.wgsl").unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(shader.source.matches("fn base_value()").count(), 1);
    let files: Vec<&Path> = shader.files().collect();
    assert_eq!(
        files,
        [
            fixture("diamond.wgsl"),
            fixture("lib/left.wgsl"),
            fixture("lib/base.wgsl"),
            fixture("lib/right.wgsl"),
        ],
        "`./base.wgsl` in right.wgsl is the same file as left's `base.wgsl`"
    );
}

#[test]
fn an_import_cycle_is_an_error_naming_the_chain() {
    let e = load("cycle_a.wgsl").expect_err("a cycle");
    let message = e.to_string();
    let ShaderError::Import(import) = &e else {
        panic!("expected an import error: {message}");
    };
    let (a, b) = (fixture("cycle_a.wgsl"), fixture("cycle_b.wgsl"));
    assert_eq!(
        import.kind,
        ImportErrorKind::Cycle(vec![a.clone(), b.clone(), a.clone()])
    );
    // At the directive that closes the cycle, in cycle_b.wgsl.
    assert_located(&message, &b, position(&b, "#import", "\"cycle_a"));
    assert!(
        message.contains(&format!(
            "import cycle: {} -> {} -> {}",
            a.display(),
            b.display(),
            a.display()
        )),
        "{message}"
    );
}

#[test]
fn a_missing_import_is_an_error_at_the_importing_line() {
    let e = load("missing.wgsl").expect_err("a missing module");
    let message = e.to_string();
    assert!(matches!(e, ShaderError::Import(_)), "{message}");
    let importer = fixture("missing.wgsl");
    assert_located(
        &message,
        &importer,
        position(&importer, "no_such_module", "\"lib/no_such"),
    );
    assert!(
        message.contains(&format!(
            "cannot import `lib/no_such_module.wgsl` ({})",
            fixture("lib/no_such_module.wgsl").display()
        )),
        "{message}"
    );
}

#[test]
fn a_directive_without_a_quoted_path_is_an_error() {
    let e = load("malformed.wgsl").expect_err("malformed");
    let message = e.to_string();
    assert!(matches!(e, ShaderError::Import(_)), "{message}");
    let path = fixture("malformed.wgsl");
    assert_located(&message, &path, position(&path, "#import", "#import"));
    assert!(message.contains("expected `#import \"path\"`"), "{message}");
}

#[test]
fn a_parse_error_inside_a_module_is_reported_at_the_modules_line() {
    let e = load("module_parse_error.wgsl").expect_err("does not parse");
    let message = e.to_string();
    assert!(matches!(e, ShaderError::Naga { .. }), "{message}");
    let module = fixture("lib/broken_parse.wgsl");
    // naga reports the token where the `;` was expected: the start of the next statement.
    assert_located(&message, &module, position(&module, "return y;", "return"));
    assert!(
        message
            .lines()
            .next()
            .is_some_and(|l| l.contains("expected `;`")),
        "{message}"
    );
    // codespan's excerpt names the module too, not the composed text.
    assert!(
        message.contains(&format!("┌─ {}:", module.display())),
        "{message}"
    );
}

#[test]
fn a_validation_error_inside_a_module_is_reported_at_the_modules_line() {
    let e = load("module_invalid.wgsl").expect_err("does not validate");
    let message = e.to_string();
    assert!(matches!(e, ShaderError::Naga { .. }), "{message}");
    let module = fixture("lib/broken_type.wgsl");
    assert_located(
        &message,
        &module,
        position(&module, "var<uniform> flag", "var"),
    );
    assert!(message.contains("HOST_SHAREABLE"), "{message}");
}

#[test]
fn a_binding_declared_in_a_module_is_checked_against_the_pipeline_there() {
    let ok = load_graph(
        &fixture("imports_ok.ron"),
        &bounce_graph::SceneLight::probe(),
    )
    .expect("resolves");
    load_pipeline_shaders(&ok, baseline_capabilities()).unwrap_or_else(|e| panic!("{e:?}"));

    let g = load_graph(
        &fixture("module_binding.ron"),
        &bounce_graph::SceneLight::probe(),
    )
    .expect("resolves");
    let errors = load_pipeline_shaders(&g, baseline_capabilities()).expect_err("unbound");
    assert_eq!(errors.len(), 1, "{errors:#?}");
    let message = errors[0].to_string();
    let module = fixture("lib/extra_binding.wgsl");
    assert_located(&message, &module, position(&module, "var extra", "var"));
    assert!(
        message.contains("pass `fill`: `extra` (group 0, binding 1) is not bound"),
        "{message}"
    );
}

#[test]
fn the_pipeline_lists_every_file_its_shaders_import() {
    let g = load_graph(
        &fixture("imports_ok.ron"),
        &bounce_graph::SceneLight::probe(),
    )
    .expect("resolves");
    let shaders = load_pipeline_shaders(&g, baseline_capabilities()).expect("valid");
    let files: Vec<PathBuf> = shaders.files().into_iter().collect();
    let mut expected = vec![
        fixture("display.wgsl"),
        fixture("main.wgsl"),
        fixture("lib/util.wgsl"),
    ];
    expected.sort();
    assert_eq!(files, expected);
}

#[test]
fn composing_from_memory_maps_every_line_back() {
    // The reader is a closure: modules need not be files (and this one is not).
    let root = Path::new("/virtual/shader.wgsl");
    let mut read = |p: &Path| match p.to_str() {
        Some("/virtual/lib/a.wgsl") => Ok("fn a() -> f32 {\n    return 1.0;\n}".to_owned()),
        _ => Err(std::io::Error::from(std::io::ErrorKind::NotFound)),
    };
    let text = "// top\n#import \"lib/a.wgsl\"\nfn b() -> f32 { return a(); }\n".to_owned();
    let composed = Composed::compose(root, text, &mut read).expect("composes");
    assert_eq!(
        composed.text,
        "// top\n\nfn a() -> f32 {\n    return 1.0;\n}\nfn b() -> f32 { return a(); }\n"
    );
    let at = composed.locate(composed.text.find("fn b").expect("b"));
    assert_eq!(
        (at.file.path.as_path(), at.line, at.col),
        (root, 3, 1),
        "after the module, lines are the importer's again"
    );
    let at = composed.locate(composed.text.find("1.0").expect("a"));
    assert_eq!(
        (at.file.path.to_str(), at.line, at.col),
        (Some("/virtual/lib/a.wgsl"), 2, 12)
    );
}
