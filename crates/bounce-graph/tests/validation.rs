//! One fixture per error class of the graph (tests/fixtures/*.ron): each fails for exactly one
//! reason, and the message names the culprit at its `path:line:col`.

mod common;

use bounce_graph::GraphError;
use common::{at, graph, pass_at, text, the_error};

/// Asserts the message starts with `location: ` and names every culprit.
fn assert_message(error: &GraphError, location: &str, culprits: &[&str]) {
    let message = error.to_string();
    assert!(
        message.starts_with(&format!("{location}: ")),
        "expected the message to start at {location}, got: {message}"
    );
    assert_eq!(error.location().to_string(), location);
    for culprit in culprits {
        assert!(
            message.contains(culprit),
            "expected `{culprit}` in: {message}"
        );
    }
    assert!(!message.contains('\n'), "one line: {message}");
}

#[test]
fn the_base_fixture_is_valid() {
    let g = graph("tests/fixtures/valid/minimal.ron");
    assert_eq!(g.passes.len(), 2);
}

#[test]
fn unknown_resource() {
    let rel = "tests/fixtures/unknown_resource.ron";
    let e = the_error(rel);
    assert!(
        matches!(&e, GraphError::UnknownResource { pass, resource, .. }
        if pass == "display" && resource == "colour")
    );
    assert_message(
        &e,
        &at(rel, &text(rel), &["\"colour\""]),
        &["`display`", "`colour`", "not a declared resource"],
    );
}

#[test]
fn read_with_no_producer() {
    let rel = "tests/fixtures/no_producer.ron";
    let e = the_error(rel);
    assert!(matches!(&e, GraphError::NoProducer { pass, resource, .. }
        if pass == "blur" && resource == "history"));
    // The read in `blur`'s bindings, not the declaration of `history`.
    let location = at(rel, &text(rel), &["name: \"blur\"", "\"history\""]);
    assert_message(&e, &location, &["`blur`", "`history`", "no pass writes it"]);
}

#[test]
fn two_writers_of_one_resource() {
    let rel = "tests/fixtures/duplicate_writer.ron";
    let e = the_error(rel);
    assert!(
        matches!(&e, GraphError::DuplicateWriter { resource, first, second, .. }
        if resource == "color" && first == "fill" && second == "refill")
    );
    // The second writer's `writes` entry, not its `dispatch: PerTexel("color")` before it.
    let location = at(
        rel,
        &text(rel),
        &["name: \"refill\"", "writes:", "\"color\""],
    );
    assert_message(&e, &location, &["`color`", "`fill`", "`refill`"]);
}

#[test]
fn a_cycle_lists_its_passes() {
    let rel = "tests/fixtures/cycle.ron";
    let e = the_error(rel);
    let GraphError::Cycle { passes, .. } = &e else {
        panic!("expected a cycle, got {e}");
    };
    assert_eq!(passes, &["ping", "pong", "ping"]);
    let location = pass_at(rel, &text(rel), "ping");
    assert_message(&e, &location, &["cycle detected: ping -> pong -> ping"]);
}

#[test]
fn a_cycle_through_three_passes_leaves_out_the_others() {
    // a -> b -> c -> a, with `display` outside the cycle.
    let text = r#"Pipeline(
    resources: {
        "x": Texture(format: Rgba16Float, size: Output(1.0)),
        "y": Texture(format: Rgba16Float, size: Output(1.0)),
        "z": Texture(format: Rgba16Float, size: Output(1.0)),
        "output": Texture(format: Rgba8Unorm, size: Output(1.0)),
    },
    passes: [
        Fullscreen(name: "display", shader: "d.wgsl", writes: ["output"], bind: { "src": "x" }),
        Compute(name: "c", shader: "c.wgsl", dispatch: Workgroups(1, 1, 1), writes: ["z"], reads: ["y"]),
        Compute(name: "a", shader: "c.wgsl", dispatch: Workgroups(1, 1, 1), writes: ["x"], reads: ["z"]),
        Compute(name: "b", shader: "c.wgsl", dispatch: Workgroups(1, 1, 1), writes: ["y"], reads: ["x"]),
    ],
    views: { "final": (resource: "x") },
)"#;
    let loaded =
        bounce_graph::parse(bounce_graph::SourceFile::new("three.ron", text)).expect("parses");
    let errors = bounce_graph::resolve(&loaded, &bounce_graph::SceneLight::probe())
        .expect_err("a cycle")
        .0;
    assert_eq!(errors.len(), 1, "{errors:#?}");
    // Passes in declaration order, starting from the first declared.
    assert_eq!(
        errors[0].to_string(),
        format!(
            "{}: cycle detected: c -> a -> b -> c",
            pass_at("three.ron", text, "c")
        )
    );
}

#[test]
fn attachments_of_different_sizes() {
    let rel = "tests/fixtures/size_mismatch.ron";
    let e = the_error(rel);
    assert!(matches!(&e, GraphError::Mismatch { a, b, .. } if a == "full" && b == "half"));
    let location = at(rel, &text(rel), &["name: \"split\"", "writes:", "\"half\""]);
    assert_message(
        &e,
        &location,
        &[
            "`split`",
            "differ in size",
            "`full` is Output(1.0)",
            "`half` is Output(0.5)",
        ],
    );
}

#[test]
fn a_forward_fallback_between_formats() {
    let rel = "tests/fixtures/forward_format_mismatch.ron";
    let e = the_error(rel);
    assert!(matches!(&e, GraphError::Mismatch { a, b, .. } if a == "color" && b == "blurred"));
    let location = at(
        rel,
        &text(rel),
        &["name: \"blur\"", "fallback:", "\"color\""],
    );
    assert_message(
        &e,
        &location,
        &[
            "`blur`",
            "`color` is Rgba16Float",
            "`blurred` is Rgba32Float",
        ],
    );
}

#[test]
fn a_condition_on_an_unknown_parameter() {
    let rel = "tests/fixtures/unknown_parameter.ron";
    let e = the_error(rel);
    assert!(matches!(&e, GraphError::UnknownParameter { name, .. } if name == "blur.on"));
    let location = at(rel, &text(rel), &["\"blur.on\""]);
    assert_message(
        &e,
        &location,
        &[
            "`blur.on` is not a declared parameter",
            "condition of `blur`",
        ],
    );
}

#[test]
fn an_unknown_scene_feature() {
    let rel = "tests/fixtures/unknown_feature.ron";
    let e = the_error(rel);
    assert!(matches!(&e, GraphError::UnknownFeature { feature, .. } if feature == "area_light"));
    let location = at(rel, &text(rel), &["\"area_light\""]);
    assert_message(
        &e,
        &location,
        &["`area_light` is not a scene feature", "spot_light"],
    );
}

#[test]
fn a_parameter_default_out_of_range() {
    let rel = "tests/fixtures/param_out_of_range.ron";
    let e = the_error(rel);
    assert!(matches!(&e, GraphError::BadParameter { name, .. } if name == "blur.radius"));
    let location = at(rel, &text(rel), &["parameters:", "\"blur.radius\""]);
    assert_message(
        &e,
        &location,
        &["`blur.radius`", "default 64 is outside its range 0..=16"],
    );
}

#[test]
fn malformed_ron() {
    let rel = "tests/fixtures/malformed_ron.ron";
    let text = text(rel);
    let e = the_error(rel);
    assert!(matches!(&e, GraphError::Parse { .. }), "{e}");
    // ron stops at the token where the comma was expected: `writes` on the next line.
    let location = at(rel, &text, &["PerTexel(\"color\")\n", "writes"]);
    assert_message(&e, &location, &["malformed pipeline", "comma"]);
}

#[test]
fn an_unknown_texture_format() {
    let rel = "tests/fixtures/unknown_format.ron";
    let e = the_error(rel);
    assert!(matches!(&e, GraphError::Parse { .. }), "{e}");
    let location = at(rel, &text(rel), &["resources:", "Rgba8Snorm"]);
    assert_message(
        &e,
        &location,
        &["`Rgba8Snorm`", "`Format`", "`Rgba16Float`"],
    );
}

#[test]
fn a_missing_pipeline_file_is_an_io_error() {
    let missing = common::root().join("tests/fixtures/no_such_pipeline.ron");
    let e = bounce_graph::load_graph(&missing, &[])
        .expect_err("no such file")
        .0;
    assert_eq!(e.len(), 1);
    assert!(matches!(e[0], GraphError::Io { .. }));
    let message = e[0].to_string();
    assert!(message.contains("no_such_pipeline.ron"), "{message}");
    assert!(
        message.contains("cannot read the pipeline file"),
        "{message}"
    );
}

#[test]
fn every_problem_of_a_phase_is_reported_at_once() {
    // Two mistakes in passes come back together, in file order; a third, in the views, is
    // checked once every pass resolved.
    let rel = "tests/fixtures/valid/minimal.ron";
    let text = text(rel)
        .replace("\"dst\": \"color\"", "\"dst\": \"colour\"")
        .replace(
            "bind: { \"src\": \"@view\" }",
            "bind: { \"src\": \"@view\" }, enabled_if: Param(\"nope\")",
        )
        .replace("resource: \"color\"", "resource: \"nothing\"");
    let loaded =
        bounce_graph::parse(bounce_graph::SourceFile::new(rel, text.as_str())).expect("parses");
    let errors = bounce_graph::resolve(&loaded, &bounce_graph::SceneLight::probe())
        .expect_err("mistakes")
        .0;
    let messages: Vec<String> = errors.iter().map(|e| e.to_string()).collect();
    assert_eq!(errors.len(), 2, "{messages:#?}");
    assert!(messages[0].contains("`colour`"), "{messages:#?}");
    assert!(messages[1].contains("`nope`"), "{messages:#?}");
    let fixed = text
        .replace("\"colour\"", "\"color\"")
        .replace(", enabled_if: Param(\"nope\")", "");
    let loaded =
        bounce_graph::parse(bounce_graph::SourceFile::new(rel, fixed.as_str())).expect("parses");
    let errors = bounce_graph::resolve(&loaded, &bounce_graph::SceneLight::probe())
        .expect_err("the view")
        .0;
    assert_eq!(errors.len(), 1, "{errors:#?}");
    assert_eq!(
        errors[0].to_string(),
        format!(
            "{}: resource `nothing`: view `final` shows it, but it is not a declared texture",
            at(rel, &fixed, &["views:", "\"nothing\""])
        )
    );
}

#[test]
fn a_pass_declared_twice_is_located_at_the_second() {
    let rel = "tests/fixtures/valid/minimal.ron";
    let text = text(rel).replace("name: \"display\"", "name: \"fill\"");
    let loaded =
        bounce_graph::parse(bounce_graph::SourceFile::new(rel, text.as_str())).expect("parses");
    let errors = bounce_graph::resolve(&loaded, &bounce_graph::SceneLight::probe())
        .expect_err("two passes named fill")
        .0;
    assert_eq!(errors.len(), 1, "{errors:#?}");
    assert_eq!(
        errors[0].to_string(),
        format!(
            "{}: pass `fill`: is declared twice",
            at(rel, &text, &["name: \"fill\"", "name: ", "\"fill\""])
        )
    );
}

#[test]
fn errors_about_a_pass_named_like_a_resource_point_at_the_pass() {
    // In parts/lights.ron (which rsm.ron includes) `direct` is a resource (declared first), and
    // `direct.{light}` a template's pass. A fallback without `enabled_if` on the pass must point
    // at the pass in its template, not at the resource.
    let rel = "pipelines/parts/lights.ron";
    let text = text(rel).replacen(
        "dispatch: PerTexel(\"direct\"), writes: [\"direct\"],",
        "dispatch: PerTexel(\"direct\"), writes: [\"direct\"], fallback: Clear(\"direct\"),",
        1,
    );
    assert_ne!(text, common::text(rel), "the edit applies");
    let read = |path: &std::path::Path| match path == std::path::Path::new(rel) {
        true => Ok(text.clone()),
        false => std::fs::read_to_string(common::root().join(path)),
    };
    let loaded =
        bounce_graph::parse_with(common::source("pipelines/rsm.ron"), &read).expect("parses");
    let errors = bounce_graph::resolve(&loaded, &common::sun())
        .expect_err("fallback without condition")
        .0;
    assert_eq!(errors.len(), 1, "{errors:#?}");
    let location = pass_at(rel, &text, "direct.{light}");
    assert!(
        location != at(rel, &text, &["\"direct\""]),
        "the resource comes first"
    );
    assert_eq!(
        errors[0].to_string(),
        format!(
            "{location}: pass `direct.sun`: has a fallback but no `enabled_if`, so the fallback can never apply"
        )
    );
}

#[test]
fn shipped_pipelines_resolve() {
    for rel in ["pipelines/rsm.ron", "pipelines/direct_only.ron"] {
        let g = graph(rel);
        assert!(!g.passes.is_empty(), "{rel}");
    }
}

#[test]
fn a_forward_fallback_of_a_texture_nobody_writes() {
    let rel = "tests/fixtures/forward_unwritten.ron";
    let e = the_error(rel);
    assert_message(
        &e,
        &pass_at(rel, &text(rel), "fancy"),
        &[
            "`fancy`",
            "forwards `unwritten`, which it does not read and no pass writes",
        ],
    );
}
