//! The `bounce` binary: `check` on the shipped pipelines and on every broken fixture, `plan` and
//! `graph` on good and bad arguments. A failure is a non-zero exit with the reason on the first
//! line of stderr, never a panic.

use crate::common::run::{assert_refused, bounce, first_line};
use crate::common::{ron_files, stderr, stdout};
use std::process::Output;

/// Exit status 1 (not clap's 2 for usage, not 101 for a panic) and no panic message.
fn assert_fails(o: &Output, what: &str) {
    assert_refused(o, what, &[]);
}

fn check_accepts_the_shipped_pipelines() {
    let o = bounce(&["check", "pipelines/rsm.ron", "pipelines/direct_only.ron"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(
        stdout(&o),
        "pipelines/rsm.ron: ok\npipelines/direct_only.ron: ok\n"
    );
    assert_eq!(stderr(&o), "");
}

fn check_accepts_every_shipped_pipeline_and_valid_fixture() {
    let mut files = ron_files("pipelines");
    files.extend(ron_files("tests/fixtures/valid"));
    let args: Vec<&str> = std::iter::once("check")
        .chain(files.iter().map(String::as_str))
        .collect();
    let o = bounce(&args);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(stdout(&o).lines().count(), files.len());
}

fn check_with_timings() {
    let o = bounce(&["check", "--timings", "pipelines/rsm.ron"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(
        out.starts_with("pipelines/rsm.ron: ok (load + shaders "),
        "{out}"
    );
    assert!(out.contains(" ms, compile "), "{out}");
}

/// Every broken fixture, the file its first line of stderr names, and what else it must say.
const BROKEN: &[(&str, &str, &[&str])] = &[
    (
        "binding_not_in_shader.ron",
        "binding_not_in_shader.ron:",
        &["`smp`"],
    ),
    (
        "cycle.ron",
        "cycle.ron:",
        &["cycle detected: ping -> pong -> ping"],
    ),
    (
        "duplicate_writer.ron",
        "duplicate_writer.ron:",
        &["`color`", "`fill`", "`refill`"],
    ),
    (
        "forward_format_mismatch.ron",
        "forward_format_mismatch.ron:",
        &["`blur`", "`color`", "`blurred`"],
    ),
    (
        "forward_unwritten.ron",
        "forward_unwritten.ron:",
        &["`fancy`", "`unwritten`", "no pass writes"],
    ),
    (
        "malformed_ron.ron",
        "malformed_ron.ron:9:13:",
        &["malformed pipeline", "comma"],
    ),
    (
        "missing_shader.ron",
        "shaders/no_such_shader.wgsl:",
        &["cannot read the shader", "`fill`"],
    ),
    (
        "no_producer.ron",
        "no_producer.ron:",
        &["`blur`", "`history`"],
    ),
    (
        "param_out_of_range.ron",
        "param_out_of_range.ron:",
        &["`blur.radius`", "64"],
    ),
    (
        "raster_without_model.ron",
        "shaders/unplaced.wgsl:10:",
        &["model matrix", "`vs_main`"],
    ),
    (
        "size_mismatch.ron",
        "size_mismatch.ron:",
        &["`split`", "`full`", "`half`"],
    ),
    (
        "storage_format_mismatch.ron",
        "shaders/fill_rgba8.wgsl:2:",
        &["`dst`", "rgba8unorm", "`color`"],
    ),
    (
        "storage_write_of_read.ron",
        "shaders/tint.wgsl:2:",
        &["`src`", "`color`", "as read"],
    ),
    (
        "unbound_shader_variable.ron",
        "shaders/unbound.wgsl:3:",
        &["`extra`"],
    ),
    (
        "unknown_feature.ron",
        "unknown_feature.ron:",
        &["`area_light`"],
    ),
    (
        "unknown_format.ron",
        "unknown_format.ron:4:",
        &["`Rgba8Snorm`"],
    ),
    (
        "unknown_frame_fact.ron",
        "shaders/fill_unknown_fact.wgsl:2:1:",
        &["`override FRAME_MOVING`", "`FRAME_STILL`"],
    ),
    (
        "unknown_parameter.ron",
        "unknown_parameter.ron:",
        &["`blur.on`"],
    ),
    (
        "unknown_resource.ron",
        "unknown_resource.ron:",
        &["`display`", "`colour`"],
    ),
    ("wgsl_invalid.ron", "shaders/invalid.wgsl:3:", &["'flag'"]),
    (
        "wgsl_parse_error.ron",
        "shaders/parse_error.wgsl:7:5:",
        &["expected `;`"],
    ),
];

fn check_rejects_every_broken_fixture_with_a_one_line_reason() {
    // Every fixture in the folder is listed, so a new one cannot go untested.
    let listed: Vec<String> = BROKEN
        .iter()
        .map(|(f, _, _)| format!("tests/fixtures/{f}"))
        .collect();
    assert_eq!(ron_files("tests/fixtures"), listed);

    for (fixture, file, culprits) in BROKEN {
        let path = format!("tests/fixtures/{fixture}");
        let o = bounce(&["check", &path]);
        assert_fails(&o, fixture);
        let first = first_line(&o);
        assert!(
            first.starts_with(&format!("tests/fixtures/{file}")),
            "{fixture}: the first line should name tests/fixtures/{file}, got:\n{}",
            stderr(&o)
        );
        for culprit in *culprits {
            assert!(
                first.contains(culprit),
                "{fixture}: `{culprit}` not on the first line:\n{}",
                stderr(&o)
            );
        }
        assert_eq!(stdout(&o), "", "{fixture}");
        assert!(
            stderr(&o).trim_end().ends_with("1 of 1 pipeline(s) failed"),
            "{fixture}:\n{}",
            stderr(&o)
        );
    }
}

fn check_goes_on_after_a_broken_pipeline() {
    let o = bounce(&["check", "tests/fixtures/cycle.ron", "pipelines/rsm.ron"]);
    assert_fails(&o, "check");
    assert_eq!(stdout(&o), "pipelines/rsm.ron: ok\n");
    assert!(first_line(&o).starts_with("tests/fixtures/cycle.ron:"));
    assert!(stderr(&o).contains("1 of 2 pipeline(s) failed"));
}

fn check_of_a_missing_file_or_another_extension() {
    let o = bounce(&["check", "tests/fixtures/no_such.ron"]);
    assert_fails(&o, "missing");
    let first = first_line(&o);
    assert!(
        first.starts_with("tests/fixtures/no_such.ron: cannot read the pipeline file"),
        "{first}"
    );
    let o = bounce(&["check", "shaders/display.wgsl"]);
    assert_fails(&o, "extension");
    assert_eq!(
        first_line(&o),
        "shaders/display.wgsl: a pipeline is a .ron file"
    );
}

fn plan_prints_the_dump() {
    let o = bounce(&["plan", "pipelines/rsm.ron"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(
        out.starts_with("plan of pipelines/rsm.ron for view `final` (Radiance) at 1280x720\n"),
        "{out}"
    );
    // One directional light (`sun`, the default): nothing of it is culled; the VPLs' visibility
    // is off by default, and the spot and point templates have no instance: the dump says why.
    assert!(out.contains("lights: sun (directional)\n"), "{out}");
    assert!(
        out.contains("culled:\n  occlusion: disabled: (`rsm.enabled` and `rsm.occlusion`) is false; readers of `indirect.visible` read `indirect`\n"),
        "{out}"
    );
    assert!(
        out.contains("  shadow.{light}, rsm.{light}, bounce2.{light}, bounce3.{light}, direct.{light}, indirect.{light}, indirect_reservoir.{light}: template `directional_spot` has no spot instance: the scene has no spot light\n"),
        "{out}"
    );

    let o = bounce(&[
        "plan",
        "pipelines/rsm.ron",
        "--set",
        "rsm.enabled=false",
        "--size",
        "640x360",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(out.contains("at 640x360"), "{out}");
    assert!(
        out.contains(
            "  rsm.sun: disabled for light `sun`: (`rsm.enabled` and the light's `indirect`) is false\n"
        ),
        "{out}"
    );
    assert!(out.contains("clear indirect@start -> t"), "{out}");

    let o = bounce(&[
        "plan",
        "pipelines/rsm.ron",
        "--view",
        "albedo",
        "--no-pooling",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(
        out.contains("  0. gbuffer ") && out.contains("  1. display "),
        "{out}"
    );
    assert!(!out.contains("  2. "), "{out}");
}

/// `bounce plan` with bad arguments: the message, on the first line of stderr.
const BAD_PLANS: &[(&[&str], &str)] = &[
    (
        &["--set", "rsm.enabled"],
        "error: --set rsm.enabled: `rsm.enabled` is not of the form name=value",
    ),
    (
        &["--set", "nope=1"],
        "error: --set nope=1: `nope` is not a parameter of this pipeline (parameters: rsm.enabled,",
    ),
    (
        &["--set", "rsm.vpl_count=0"],
        "error: --set rsm.vpl_count=0: `rsm.vpl_count`: 0 is outside its range 1..=1024",
    ),
    (
        &["--set", "rsm.radius=2000"],
        "error: --set rsm.radius=2000: `rsm.radius`: 2000 is outside its range 0..=1024",
    ),
    (
        &["--set", "rsm.enabled=maybe"],
        "error: --set rsm.enabled=maybe: `rsm.enabled`: `maybe` is not a valid bool",
    ),
    (
        &["--set", "rsm.sampler=best"],
        "error: --set rsm.sampler=best: `rsm.sampler`: `best` is not a valid choice of paper/unbiased/full",
    ),
    (
        &["--size", "big"],
        "error: --size big: expected WIDTHxHEIGHT, e.g. 1280x720",
    ),
    (
        &["--size", "12x"],
        "error: --size 12x: expected WIDTHxHEIGHT, e.g. 1280x720",
    ),
    (
        &["--size", "0x10"],
        "error: --size 0x10: width and height must be at least 1",
    ),
    (&["--size", "axb"], "error: --size axb: `a` is not a width"),
    (
        &["--view", "nope"],
        "error: pipelines/rsm.ron: view `nope` is not declared (views: final, albedo,",
    ),
    (
        &["--feature", "sun"],
        "error: --feature sun: not a scene feature (known: directional_light,",
    ),
    (
        &["--set", "rsm.enabled=false", "--view", "rsm-flux"],
        "error: pipelines/parts/lights.ron:",
    ),
];

fn plan_rejects_bad_arguments_with_a_clear_message() {
    for (args, expected) in BAD_PLANS {
        let mut all = vec!["plan", "pipelines/rsm.ron"];
        all.extend_from_slice(args);
        let o = bounce(&all);
        assert_fails(&o, &all.join(" "));
        let first = first_line(&o);
        assert!(
            first.starts_with(expected),
            "{}: expected `{expected}`, got:\n{}",
            all.join(" "),
            stderr(&o)
        );
        assert_eq!(stdout(&o), "", "{}", all.join(" "));
    }
}

fn plan_of_a_missing_file_a_wrong_extension_or_a_broken_pipeline() {
    let cases: &[(&str, &str)] = &[
        (
            "tests/fixtures/no_such.ron",
            "error: tests/fixtures/no_such.ron: cannot read the pipeline file",
        ),
        (
            "shaders/display.wgsl",
            "error: shaders/display.wgsl: a pipeline is a .ron file",
        ),
        (
            "tests/fixtures/cycle.ron",
            "error: tests/fixtures/cycle.ron:",
        ),
        (
            "tests/fixtures/malformed_ron.ron",
            "error: tests/fixtures/malformed_ron.ron:9:13: malformed pipeline",
        ),
        (
            "tests/fixtures/wgsl_parse_error.ron",
            "error: tests/fixtures/shaders/parse_error.wgsl:7:5:",
        ),
    ];
    for (file, expected) in cases {
        let o = bounce(&["plan", file]);
        assert_fails(&o, file);
        let first = first_line(&o);
        assert!(first.starts_with(expected), "{file}: got:\n{}", stderr(&o));
    }
}

fn graph_dot_prints_a_digraph() {
    let o = bounce(&[
        "graph",
        "--dot",
        "pipelines/rsm.ron",
        "--set",
        "rsm.enabled=false",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(out.starts_with("digraph pipeline {\n"), "{out}");
    assert!(out.trim_end().ends_with('}'), "{out}");
    for pass in crate::common::SEED_PASSES {
        assert!(
            out.contains(&format!("\"pass:{pass}\" [")),
            "{pass}:\n{out}"
        );
    }
    assert!(
        out.contains("\"pass:rsm.sun\" [shape=box, style=dashed"),
        "{out}"
    );
}

fn graph_needs_a_format_and_good_arguments() {
    let o = bounce(&["graph", "pipelines/rsm.ron"]);
    assert_fails(&o, "graph without --dot");
    assert_eq!(
        first_line(&o),
        "error: bounce graph: choose an output format (--dot)"
    );
    let o = bounce(&["graph", "--dot", "pipelines/rsm.ron", "--view", "nope"]);
    assert_fails(&o, "graph --view nope");
    assert!(first_line(&o).starts_with("error: pipelines/rsm.ron: view `nope` is not declared"));
    let o = bounce(&["graph", "--dot", "tests/fixtures/unknown_resource.ron"]);
    assert_fails(&o, "graph of a broken pipeline");
    assert!(first_line(&o).starts_with("error: tests/fixtures/unknown_resource.ron:"));
}

tests!(Cpu: [
    check_accepts_the_shipped_pipelines,
    check_accepts_every_shipped_pipeline_and_valid_fixture,
    check_with_timings,
    check_rejects_every_broken_fixture_with_a_one_line_reason,
    check_goes_on_after_a_broken_pipeline,
    check_of_a_missing_file_or_another_extension,
    plan_prints_the_dump,
    plan_rejects_bad_arguments_with_a_clear_message,
    plan_of_a_missing_file_a_wrong_extension_or_a_broken_pipeline,
    graph_dot_prints_a_digraph,
    graph_needs_a_format_and_good_arguments,
]);
