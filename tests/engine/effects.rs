//! `--effects auto`'s estimates (bounce-effects, on the maps and G-buffer of a small frame of
//! pipelines/rsm.ron read back) against the exact CPU references on the same read-backs, on the
//! shipped scenes: the blocked share against bounce-reference's whole-map gather with and
//! without exact visibility, the bounces' powers against its `next_bounce` iteration with exact
//! visibility. Each estimate lies within three of its own standard errors of the exact value.
//! And `bounce plan --effects auto --explain` says what it chose and why.

use crate::common::{repo, session};
use bounce::effects::{EstimateInputs, EstimateOptions, estimate_inputs, estimate_on};
use bounce_effects::{LightMaps, luminance};
use bounce_reference::{Bvh, GatherParams, Gatherer, Rsm, next_bounce};
use glam::DVec3;

/// Small enough that the exact references (a ray per pixel-texel pair, and per texel pair of
/// each bounce) take seconds.
const OPTIONS: EstimateOptions = EstimateOptions {
    map_size: 16,
    width: 48,
    rays: 1000,
    paths: 4000,
    seed: 27,
};

fn rgb_luminance(p: &[f32; 4]) -> f64 {
    luminance(DVec3::new(p[0].into(), p[1].into(), p[2].into()))
}

/// `1 - sum L(visible) / sum L(unoccluded)` of the whole-map gathers of every light.
fn exact_blocked(i: &EstimateInputs) -> f64 {
    let sum = |occluders: Option<&Bvh>| -> f64 {
        i.lights
            .iter()
            .map(|m| {
                let mut g = Gatherer::new(&m.rsm, &m.space, &GatherParams::whole(i.clamp_k))
                    .expect("gatherer");
                if let Some(b) = occluders {
                    g = g.with_visibility(b);
                }
                let image = g.image(&i.gbuffer).expect("gather");
                image.data.iter().map(rgb_luminance).sum::<f64>()
            })
            .sum()
    };
    1.0 - sum(Some(&i.bvh)) / sum(None)
}

/// The luminance of a map's reflected flux.
fn power(rsm: &Rsm, m: &LightMaps) -> f64 {
    let flux = m.space.texel_flux.as_dvec3();
    rsm.flux
        .data
        .iter()
        .zip(&rsm.position.data)
        .filter(|(_, p)| p[3] > 0.5)
        .map(|(f, _)| luminance(DVec3::new(f[0].into(), f[1].into(), f[2].into()) * flux))
        .sum()
}

/// `[P_2 / P_1, P_3 / P_1]` of next_bounce's iteration with exact visibility, every light's
/// bounces from its own map.
fn exact_powers(i: &EstimateInputs) -> [f64; 2] {
    let mut p = [0.0f64; 3];
    for m in &i.lights {
        let direct = |x, n| m.direct.at(x, n);
        let mut vpls = m.rsm.clone();
        p[0] += power(&vpls, m);
        for total in &mut p[1..] {
            let next = next_bounce(
                &m.rsm,
                &vpls,
                &m.space,
                &GatherParams::whole(i.clamp_k),
                Some(&i.bvh),
                direct,
            )
            .expect("bounce");
            vpls = Rsm {
                flux: next,
                ..m.rsm.clone()
            };
            *total += power(&vpls, m);
        }
    }
    [p[1] / p[0], p[2] / p[0]]
}

fn estimates_match_the_exact_references(scene: &str) {
    let s = session("pipelines/rsm.ron", scene);
    let inputs = estimate_inputs(&s, 4.0 / 3.0, &OPTIONS).expect("inputs");
    let worth = estimate_on(&inputs, &OPTIONS).expect("estimates");
    let exact = exact_blocked(&inputs);
    let b = worth.blocked;
    eprintln!(
        "{scene}: blocked share exact {exact:.4}, estimate {:.4} +/- {:.4}",
        b.value, b.std_error
    );
    assert!(
        b.z_score(exact).abs() < 3.0,
        "{scene}: blocked share {b:?}, exact {exact}"
    );
    assert!(
        b.std_error < 0.02,
        "{scene}: {b:?} is too uncertain to decide with"
    );
    for (k, exact) in [2u32, 3].into_iter().zip(exact_powers(&inputs)) {
        let e = worth.powers.relative_to_first(k).expect("estimated");
        eprintln!(
            "{scene}: bounce {k} / bounce 1 exact {exact:.4}, estimate {:.4} +/- {:.4}",
            e.value, e.std_error
        );
        if exact == 0.0 {
            // No texel of the map lights another (a sun's patch on a flat floor): no path can
            // carry light either, and the estimate says 0 with certainty.
            assert_eq!(e.value, 0.0, "{scene}: bounce {k}");
            continue;
        }
        assert!(
            e.z_score(exact).abs() < 3.0,
            "{scene}: bounce {k} {e:?}, exact {exact}"
        );
        assert!(
            e.std_error < 0.1 * exact.max(0.05),
            "{scene}: bounce {k} {e:?}"
        );
    }
}

fn the_sun_lit_box_estimates_match_the_exact_references() {
    estimates_match_the_exact_references("assets/scenes/cornell_box.ron");
}

fn the_point_lit_closed_box_estimates_match_the_exact_references() {
    estimates_match_the_exact_references("assets/scenes/cornell_box_point_closed.ron");
}

fn the_spot_lit_box_estimates_match_the_exact_references() {
    estimates_match_the_exact_references("assets/scenes/cornell_box_spot.ron");
}

fn the_two_light_box_estimates_match_the_exact_references() {
    estimates_match_the_exact_references("assets/scenes/cornell_box_mixed.ron");
}

fn the_occluder_room_estimates_match_the_exact_references() {
    estimates_match_the_exact_references("assets/scenes/occluder_room.ron");
}

fn the_skylight_interior_estimates_match_the_exact_references() {
    estimates_match_the_exact_references("assets/scenes/skylight_interior.ron");
}

fn the_long_spot_lit_room_estimates_match_the_exact_references() {
    estimates_match_the_exact_references("assets/scenes/long_room_spot.ron");
}

/// `bounce plan --effects auto --explain` on the point-lit closed box with a budget that fits
/// everything (so the choice does not depend on this machine's timings) and the bounces fixed
/// by `--set`: visibility is on, with its share and cost; bounce 2 carries its ratio; bounce 3
/// is left off because the user said so.
fn plan_explains_the_choice() {
    let extra = [
        "--effects",
        "auto",
        "--budget-ms",
        "100000",
        "--set",
        "rsm.bounces=2",
    ];
    let out = plan_explained(
        "pipelines/rsm.ron",
        "assets/scenes/cornell_box_point_closed.ron",
        &extra,
    );
    let text = crate::common::stdout(&out);
    assert!(
        out.status.success(),
        "{text}\n{}",
        crate::common::stderr(&out)
    );
    assert!(text.contains("budget 100000 ms"), "{text}");
    assert!(
        text.contains("rsm.occlusion = true: visibility blocks 0."),
        "{text}"
    );
    assert!(
        text.contains("rsm.bounces = 2: bounce 2 carries 0."),
        "{text}"
    );
    assert!(text.contains("bounce 3 left off: 0."), "{text}");
    assert!(text.contains("set by --set"), "{text}");
}

/// A scene file's `effects: Auto(budget_ms: ..)` turns the choice on without the flag (its
/// budget in the explanation); `--effects manual` turns it off again, and then `--explain` has
/// nothing to explain.
fn a_scene_file_asks_for_automatic_effects() {
    let dir = crate::common::scratch("effects_scene");
    let text = std::fs::read_to_string(repo("assets/scenes/cornell_box_point_closed.ron"))
        .expect("the shipped scene");
    let mesh = repo("assets/cornell_box.obj");
    assert!(mesh.exists(), "the closed box's mesh");
    let text = text
        .replace("../cornell_box.obj", mesh.to_str().expect("path"))
        .replacen(
            "Scene(",
            "Scene(\n    effects: Auto(budget_ms: 100000.0),",
            1,
        );
    let scene = dir.join("auto.ron");
    std::fs::write(&scene, text).expect("write the scene");
    let scene = scene.to_str().expect("path");
    let args = |effects: &[&str]| plan_explained("pipelines/rsm.ron", scene, effects);
    chose_visibility(&args(&[]), "budget 100000 ms");
    let manual = args(&["--effects", "manual"]);
    assert!(!manual.status.success());
    assert!(
        crate::common::stderr(&manual).contains("--explain and --report need --effects auto"),
        "{}",
        crate::common::stderr(&manual)
    );
}

/// A pipeline file's `effects: Auto(..)` does the same for every scene it renders, and the
/// command line's budget wins over it (a scene's setting too: bounce-graph's unit test of
/// `EffectsSetting::over`); without a scene the plan is the pipeline's, nothing to estimate.
fn a_pipeline_file_asks_for_automatic_effects() {
    let dir = crate::common::scratch("effects_pipeline");
    let seed = repo("pipelines/rsm.ron");
    let pipeline = dir.join("auto.ron");
    let text = format!(
        "Pipeline(extends: {:?}, effects: Auto(budget_ms: 100000.0))",
        seed.to_str().expect("path")
    );
    std::fs::write(&pipeline, text).expect("write the pipeline");
    let pipeline = pipeline.to_str().expect("path");
    let closed = "assets/scenes/cornell_box_point_closed.ron";
    chose_visibility(&plan_explained(pipeline, closed, &[]), "budget 100000 ms");
    let cut = plan_explained(pipeline, closed, &["--budget-ms", "1"]);
    let text = crate::common::stdout(&cut);
    assert!(
        text.contains("budget 1 ms"),
        "the command line wins: {text}"
    );
    let plain = crate::common::run::bounce(&["plan", pipeline]);
    let text = crate::common::stdout(&plain);
    assert!(plain.status.success(), "{}", crate::common::stderr(&plain));
    assert!(text.contains("order:"), "{text}");
}

/// The explanation of a plan that succeeded with `budget` and turned visibility on.
fn chose_visibility(out: &std::process::Output, budget: &str) {
    let text = crate::common::stdout(out);
    assert!(
        out.status.success(),
        "{text}\n{}",
        crate::common::stderr(out)
    );
    assert!(text.contains(budget), "{text}");
    assert!(text.contains("rsm.occlusion = true"), "{text}");
}

/// `bounce plan PIPELINE --scene SCENE --explain` at 160x90 with one bounce and one calibration
/// frame, plus `extra`.
fn plan_explained(pipeline: &str, scene: &str, extra: &[&str]) -> std::process::Output {
    let mut a = vec![
        "plan",
        pipeline,
        "--scene",
        scene,
        "--size",
        "160x90",
        "--set",
        "rsm.bounces=1",
        "--calibration-frames",
        "1",
        "--explain",
    ];
    a.extend_from_slice(extra);
    crate::common::run::bounce(&a)
}

/// `bounce render --effects auto` renders with the choice: visibility on (the budget fits
/// everything), so the frame runs the `occlusion` pass, and `--report` records the choice.
fn render_applies_and_records_the_choice() {
    let dir = crate::common::scratch("effects_render");
    let (out_png, report) = (dir.join("auto.png"), dir.join("auto.json"));
    let out = crate::common::run::bounce(&[
        "render",
        "--pipeline",
        "pipelines/rsm.ron",
        "--scene",
        "assets/scenes/cornell_box_point_closed.ron",
        "--size",
        "64x48",
        "--effects",
        "auto",
        "--budget-ms",
        "100000",
        "--set",
        "rsm.bounces=1",
        "--calibration-frames",
        "1",
        "--out",
        out_png.to_str().expect("path"),
        "--report",
        report.to_str().expect("path"),
    ]);
    let err = crate::common::stderr(&out);
    assert!(out.status.success(), "{err}");
    assert!(err.contains("rsm.occlusion = true"), "{err}");
    let text = std::fs::read_to_string(&report).expect("the report");
    let json: serde_json::Value = serde_json::from_str(&text).expect("JSON");
    let chosen = &json["effects"]["chosen"];
    assert_eq!(chosen["rsm.occlusion"], true, "{text}");
    assert_eq!(chosen["rsm.bounces"], 1, "{text}");
    let ran: Vec<&str> = json["frames"][0]["ran"]
        .as_array()
        .expect("steps")
        .iter()
        .filter_map(|s| s["step"].as_str())
        .collect();
    assert!(ran.contains(&"occlusion"), "{ran:?}");
}

/// The options that would do nothing are refused with the reason, before any device is opened.
fn flags_that_would_do_nothing_are_refused() {
    let cases: [(&[&str], &str); 4] = [
        (
            &["plan", "pipelines/rsm.ron", "--budget-x", "2"],
            "need --effects auto",
        ),
        (
            &["plan", "pipelines/rsm.ron", "--explain"],
            "--explain and --report need --effects auto",
        ),
        (
            &["plan", "pipelines/rsm.ron", "--effects", "auto"],
            "give --scene",
        ),
        (
            &["graph", "pipelines/rsm.ron", "--dot", "--effects", "auto"],
            "are for bounce plan",
        ),
    ];
    for (args, reason) in cases {
        let out = crate::common::run::bounce(args);
        let err = crate::common::stderr(&out);
        assert_eq!(out.status.code(), Some(1), "{args:?}: {err}");
        assert!(err.contains(reason), "{args:?}: {err}");
    }
}

tests!(Cpu: [flags_that_would_do_nothing_are_refused], Gpu: [
    render_applies_and_records_the_choice,
    a_scene_file_asks_for_automatic_effects,
    a_pipeline_file_asks_for_automatic_effects,
    the_sun_lit_box_estimates_match_the_exact_references,
    the_point_lit_closed_box_estimates_match_the_exact_references,
    the_spot_lit_box_estimates_match_the_exact_references,
    the_two_light_box_estimates_match_the_exact_references,
    the_occluder_room_estimates_match_the_exact_references,
    the_skylight_interior_estimates_match_the_exact_references,
    the_long_spot_lit_room_estimates_match_the_exact_references,
    plan_explains_the_choice,
]);
