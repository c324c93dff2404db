//! The pieces of the pipeline format that keep a file short: one pass type for every kind,
//! defaults changed without restating a parameter, named binding sets and included files. Each
//! feature is checked for what it expands to and for the error a misuse gets, at its line.

mod common;

use bounce_graph::{DeclaredKind, GraphError, GraphErrors, LoadedPipeline};
use common::{at, compose, the_compose_error};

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
    let e = the_compose_error(compose(&[("p.ron", &text)], "p.ron"));
    let message = e.to_string();
    assert!(matches!(e, GraphError::Parse { .. }), "{message}");
    assert!(message.contains("writs"), "{message}");
    let line = at("p.ron", &text, &["writs"]);
    let line = line.rsplit_once(':').map_or(line.as_str(), |(l, _)| l);
    assert!(message.starts_with(&format!("{line}:")), "{message}");
}

const BASE: &str = r#"Pipeline(
    parameters: {
        "n": Int(default: 32, range: (1, 1024), label: "N"),
        "x": Float(default: 1.0, range: (0.0, 20.0), label: "X"),
        "on": Bool(default: false, label: "On"),
        "mode": Enum(default: "a", options: ["a", "b"], label: "Mode"),
    },
    resources: {
        "g.albedo": Texture(format: Rgba16Float, size: Output(1.0)),
        "g.normal": Texture(format: Rgba16Float, size: Output(1.0)),
        "lo.albedo": Texture(format: Rgba16Float, size: Output(0.5)),
        "output": Texture(format: Rgba8Unorm, size: Output(1.0)),
    },
    bind_sets: {
        "g": { "g_albedo": "g.albedo", "g_normal": "g.normal" },
        "lo": { "g_albedo": "lo.albedo" },
    },
    passes: [
        Compute(name: "shade", shader: "s.wgsl", dispatch: PerTexel("output"), writes: ["output"],
            use: ["g"], bind: { "out": "output" }),
    ],
    views: { "final": (resource: "output") },
)"#;

fn with_child(child: &str) -> Result<LoadedPipeline, GraphErrors> {
    compose(&[("base.ron", BASE), ("child.ron", child)], "child.ron")
}

fn default_of(loaded: &LoadedPipeline, name: &str) -> String {
    match loaded.pipeline.parameters.get(name) {
        Some(bounce_graph::Parameter::Int { default, .. }) => default.to_string(),
        Some(bounce_graph::Parameter::Float { default, .. }) => default.to_string(),
        Some(bounce_graph::Parameter::Bool { default, .. }) => default.to_string(),
        Some(bounce_graph::Parameter::Enum { default, .. }) => default.clone(),
        other => panic!("{name}: {other:?}"),
    }
}

#[test]
fn defaults_change_a_declared_parameter_without_restating_it() {
    let child = r#"Pipeline(extends: "base.ron",
        defaults: {"n": 64, "x": 2, "on": true, "mode": "b"})"#;
    let loaded = with_child(child).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(default_of(&loaded, "n"), "64");
    assert_eq!(default_of(&loaded, "x"), "2");
    assert_eq!(default_of(&loaded, "on"), "true");
    assert_eq!(default_of(&loaded, "mode"), "b");
    // The declaration keeps everything else, and its place.
    let names: Vec<&str> = loaded.pipeline.parameters.keys().collect();
    assert_eq!(names, ["n", "x", "on", "mode"]);
    assert!(matches!(loaded.pipeline.parameters.get("n"),
        Some(bounce_graph::Parameter::Int { range: (1, 1024), label, .. }) if label == "N"));
}

#[test]
fn a_default_of_the_wrong_type_or_out_of_range_is_an_error_at_its_key() {
    for (defaults, says) in [
        (r#"{"n": 2000}"#, "outside its range 1..=1024"),
        (r#"{"n": 1.5}"#, "is declared int"),
        (r#"{"on": 1}"#, "is declared bool"),
        (r#"{"mode": "c"}"#, "choice of a/b"),
        (r#"{"x": -1.0}"#, "outside its range"),
    ] {
        let child = format!("Pipeline(extends: \"base.ron\",\n    defaults: {defaults})");
        let e = the_compose_error(with_child(&child));
        let key = defaults.split('"').nth(1).unwrap_or_default();
        assert!(
            matches!(&e, GraphError::BadParameter { name, .. } if name == key),
            "{e}"
        );
        let message = e.to_string();
        let location = at("child.ron", &child, &[&format!("\"{key}\"")]);
        assert!(message.starts_with(&format!("{location}: ")), "{message}");
        assert!(message.contains(says), "{says} not in: {message}");
    }
    let child = "Pipeline(extends: \"base.ron\", defaults: {\"m\": 1})";
    let e = the_compose_error(with_child(child));
    assert!(
        matches!(&e, GraphError::UnknownParameter { name, .. } if name == "m"),
        "{e}"
    );
    assert!(e.to_string().starts_with("child.ron:1:"), "{e}");
}

#[test]
fn a_binding_set_expands_to_its_bindings_before_the_pass_own() {
    let loaded = compose(&[("base.ron", BASE)], "base.ron").unwrap_or_else(|e| panic!("{e}"));
    let shade = &loaded.pipeline.passes[0];
    let bind: Vec<(&str, &str)> = shade.bind.iter().map(|(k, v)| (k, v.as_str())).collect();
    assert_eq!(
        bind,
        [
            ("g_albedo", "g.albedo"),
            ("g_normal", "g.normal"),
            ("out", "output")
        ]
    );
    assert!(shade.sets.is_empty());
    // A later file uses the sets of the files before it, and patches what a set bound.
    let child = r#"Pipeline(extends: "base.ron",
        passes: [
            Compute(name: "lo", shader: "s.wgsl", dispatch: PerTexel("lo.albedo"),
                writes: ["lo.albedo"], use: ["g"], bind: { "out": "lo.albedo" }),
        ],
        patch: { "shade": (bind: { "g_albedo": "lo.albedo" }) })"#;
    let loaded = with_child(child).unwrap_or_else(|e| panic!("{e}"));
    let [shade, lo] = &loaded.pipeline.passes[..] else {
        panic!("two passes")
    };
    assert_eq!(
        shade.bind.get("g_albedo").map(String::as_str),
        Some("lo.albedo")
    );
    assert_eq!(
        lo.bind.get("g_normal").map(String::as_str),
        Some("g.normal")
    );
}

#[test]
fn a_binding_set_misused_is_an_error_at_its_name() {
    for (uses, says) in [
        (
            r#"use: ["gg"]"#,
            "binding set `gg`, which is not declared (bind_sets: g, lo)",
        ),
        (
            r#"use: ["g", "lo"]"#,
            "binds `g_albedo` in two of its sets, `g` and `lo`",
        ),
        (
            r#"use: ["lo"], bind: { "g_albedo": "g.albedo" }"#,
            "binds `g_albedo` both in `bind`",
        ),
    ] {
        let child = format!(
            "Pipeline(extends: \"base.ron\", passes: [\n    Compute(name: \"p\", shader: \
             \"s.wgsl\", dispatch: PerTexel(\"lo.albedo\"),\n        writes: [], {uses})])"
        );
        let e = the_compose_error(with_child(&child));
        assert!(
            matches!(&e, GraphError::BadPass { pass, .. } if pass == "p"),
            "{e}"
        );
        let message = e.to_string();
        let set = uses
            .split('"')
            .nth(if says.contains("two") { 3 } else { 1 });
        let location = at(
            "child.ron",
            &child,
            &["use:", &format!("\"{}\"", set.unwrap_or(""))],
        );
        assert!(message.starts_with(&format!("{location}: ")), "{message}");
        assert!(message.contains(says), "{says} not in: {message}");
    }
    let child = r#"Pipeline(extends: "base.ron", bind_sets: { "g": {} })"#;
    let e = the_compose_error(with_child(child));
    assert!(
        e.to_string()
            .contains("binding set `g` is already declared"),
        "{e}"
    );
}

const PIECE: &str = r#"// A piece: what two pipelines share.
Pipeline(
    parameters: { "n": Int(default: 32, range: (1, 1024), label: "N") },
    resources: {
        "g.albedo": Texture(format: Rgba16Float, size: Output(1.0)),
        "output": Texture(format: Rgba8Unorm, size: Output(1.0)),
    },
    bind_sets: { "g": { "g_albedo": "g.albedo" } },
    passes: [
        Compute(name: "fill", shader: "../shaders/fill.wgsl", dispatch: PerTexel("g.albedo"),
            writes: ["g.albedo"], bind: { "out": "g.albedo" }),
    ],
)"#;

const TOP: &str = r#"Pipeline(
    include: ["parts/piece.ron"],
    defaults: { "n": 8 },
    passes: [
        Compute(name: "shade", shader: "shaders/shade.wgsl", dispatch: PerTexel("output"),
            writes: ["output"], use: ["g"], bind: { "out": "output" }),
    ],
    views: { "final": (resource: "output") },
)"#;

#[test]
fn an_included_file_declares_what_the_including_file_uses() {
    let loaded = compose(
        &[("p/top.ron", TOP), ("p/parts/piece.ron", PIECE)],
        "p/top.ron",
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let p = &loaded.pipeline;
    let names: Vec<&str> = p.passes.iter().map(|q| q.name.as_str()).collect();
    assert_eq!(names, ["fill", "shade"]);
    // The piece's shader, spelled from parts/, is seen from the including file's folder.
    assert_eq!(p.passes[0].shader, "shaders/fill.wgsl");
    assert_eq!(
        p.passes[1].bind.get("g_albedo").map(String::as_str),
        Some("g.albedo")
    );
    assert_eq!(default_of(&loaded, "n"), "8");
    let files: Vec<String> = loaded
        .files()
        .iter()
        .map(|f| f.display().to_string())
        .collect();
    assert_eq!(files, ["p/parts/piece.ron", "p/top.ron"]);
}

#[test]
fn an_error_in_an_included_file_is_reported_at_its_line() {
    // A syntax error.
    let broken = PIECE.replace("writes: [\"g.albedo\"]", "writes: [\"g.albedo\"");
    let e = the_compose_error(compose(
        &[("top.ron", TOP), ("parts/piece.ron", &broken)],
        "top.ron",
    ));
    assert!(matches!(e, GraphError::Parse { .. }), "{e}");
    assert!(e.to_string().starts_with("parts/piece.ron:11:"), "{e}");
    // A name declared again by the including file points at both files.
    let twice = TOP.replace(
        "defaults:",
        "parameters: { \"n\": Int(default: 1, range: (1, 2), label: \"N\") },\n    defaults:",
    );
    let e = the_compose_error(compose(
        &[("top.ron", &twice), ("parts/piece.ron", PIECE)],
        "top.ron",
    ));
    let message = e.to_string();
    let here = at("top.ron", &twice, &["parameters:", "\"n\""]);
    let there = at("parts/piece.ron", PIECE, &["\"n\""]);
    assert!(
        message.starts_with(&format!("{here}: parameter `n`")),
        "{message}"
    );
    assert!(
        message.contains(&format!("already declared (at {there})")),
        "{message}"
    );
    // A pass of the piece that binds an unknown resource is resolved at the piece's line.
    let unknown = PIECE.replace(
        "\"out\": \"g.albedo\"",
        "\"out\": \"g.albedo\", \"x\": \"nope\"",
    );
    let loaded = compose(
        &[("top.ron", TOP), ("parts/piece.ron", &unknown)],
        "top.ron",
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let errors = bounce_graph::resolve(&loaded, &[])
        .expect_err("unknown resource")
        .0;
    let location = at("parts/piece.ron", &unknown, &["\"nope\""]);
    assert!(
        errors
            .iter()
            .any(|e| e.to_string().starts_with(&format!("{location}: "))),
        "{errors:#?}"
    );
}

#[test]
fn a_missing_included_file_and_an_include_cycle_are_errors() {
    let e = the_compose_error(compose(&[("top.ron", TOP)], "top.ron"));
    assert!(matches!(&e, GraphError::BadInclude { .. }), "{e}");
    let location = at("top.ron", TOP, &["\"parts/piece.ron\""]);
    assert!(
        e.to_string()
            .starts_with(&format!("{location}: cannot read `parts/piece.ron`")),
        "{e}"
    );

    let looped = PIECE.replace("Pipeline(\n", "Pipeline(\n    include: [\"../top.ron\"],\n");
    let e = the_compose_error(compose(
        &[("top.ron", TOP), ("parts/piece.ron", &looped)],
        "top.ron",
    ));
    assert!(matches!(&e, GraphError::IncludeCycle { .. }), "{e}");
    assert!(
        e.to_string()
            .ends_with("`include` makes a cycle: top.ron -> parts/piece.ron -> top.ron"),
        "{e}"
    );
}

#[test]
fn a_file_two_pieces_include_is_applied_once() {
    let shared = "Pipeline(resources: { \"camera\": Builtin(Camera) })";
    let one = "Pipeline(include: [\"shared.ron\"], resources: { \"a\": Sampler(Linear) })";
    let two = "Pipeline(include: [\"shared.ron\"], resources: { \"b\": Sampler(Linear) })";
    let top = "Pipeline(include: [\"one.ron\", \"two.ron\"], passes: [], views: {})";
    let loaded = compose(
        &[
            ("shared.ron", shared),
            ("one.ron", one),
            ("two.ron", two),
            ("top.ron", top),
        ],
        "top.ron",
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let names: Vec<&str> = loaded.pipeline.resources.keys().collect();
    assert_eq!(names, ["camera", "a", "b"]);
}
