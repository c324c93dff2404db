//! Culling: what a frame runs depends on the parameters, the scene's features and the view.

mod common;

use bounce_graph::plan::{BoundResource, PlannedStep};
use bounce_graph::{GraphError, PassId, ResourceId, StepId, compile};
use common::{culled_reason, graph, graph_from_text, options, pass, pass_at, plan, resource, text};

const RSM: &str = "pipelines/rsm.ron";

#[test]
fn rsm_enabled_runs_every_pass_but_the_optional_occlusion() {
    let g = graph(RSM);
    let p = plan(&g, None, &[]);
    assert_eq!(
        p.pass_names(&g),
        [
            "gbuffer",
            "shadow.sun",
            "rsm.sun",
            "direct.sun",
            "indirect.sun",
            "composite",
            "display"
        ]
    );
    assert_eq!(
        culled_reason(&g, &p, "occlusion"),
        Some(
            "disabled: (`rsm.enabled` and `rsm.occlusion`) is false; readers of \
             `indirect.visible` read `indirect`"
        )
    );
    assert_eq!(
        culled_reason(&g, &p, "indirect_reservoir.sun"),
        Some(
            "disabled for light `sun`: (`rsm.enabled` and the light's `indirect` and \
             `rsm.occlusion`) is false; readers of `indirect` read `indirect@indirect.sun`; \
             readers of `reservoir` read `reservoir@start`; readers of `reservoir.emitted` read \
             `reservoir.emitted@start`"
        )
    );
    // And the second and third bounces (rsm.bounces is 1).
    assert!(culled_reason(&g, &p, "bounce2.sun").is_some());
    assert!(culled_reason(&g, &p, "bounce3.sun").is_some());
    assert_eq!(p.culled.len(), 4, "{:?}", p.culled);
    // On, the gather that draws the shadow rays' samples runs instead of the seed's, and the
    // rays between it and the composite.
    let on = plan(&g, None, &["rsm.occlusion=true"]);
    assert_eq!(
        on.pass_names(&g),
        [
            "gbuffer",
            "shadow.sun",
            "rsm.sun",
            "direct.sun",
            "indirect_reservoir.sun",
            "occlusion",
            "composite",
            "display"
        ]
    );
    assert_eq!(on.culled.len(), 3, "{:?}", on.culled);
    assert!(culled_reason(&g, &on, "indirect.sun").is_some());
}

#[test]
fn rsm_disabled_culls_the_rsm_and_indirect_work() {
    let g = graph(RSM);
    let p = plan(&g, None, &["rsm.enabled=false"]);
    let names = p.pass_names(&g);
    assert!(!names.contains(&"rsm.sun"), "{names:?}");
    assert!(!names.contains(&"indirect.sun"), "{names:?}");
    // The shadow map is still needed by the direct light.
    assert_eq!(
        names,
        [
            "gbuffer",
            "shadow.sun",
            "direct.sun",
            "composite",
            "display"
        ]
    );

    // The disabled gather passes the sum through, so readers of `indirect` get the sum before
    // the light: a clear, in its place in the order, and of no pass.
    let indirect = resource(&g, "indirect@start");
    let direct = resource(&g, "direct@start");
    let clears: Vec<(ResourceId, Option<PassId>)> = p
        .steps
        .iter()
        .filter_map(|s| match s {
            PlannedStep::Clear {
                resource,
                instead_of,
                ..
            } => Some((*resource, *instead_of)),
            PlannedStep::Pass { .. } => None,
        })
        .collect();
    let mut sorted = clears.clone();
    sorted.sort();
    let mut expected = vec![(direct, None), (indirect, None)];
    expected.sort();
    assert_eq!(sorted, expected);
    assert_eq!(p.alias[resource(&g, "indirect")], indirect);
    let clear_at = p
        .steps
        .iter()
        .rposition(|s| matches!(s, PlannedStep::Clear { .. }))
        .expect("a clear step");
    let composite_at = p
        .steps
        .iter()
        .position(
            |s| matches!(s, PlannedStep::Pass { pass: id, .. } if *id == pass(&g, "composite")),
        )
        .expect("composite runs");
    assert!(clear_at < composite_at, "the clear comes before its reader");

    let rsm = culled_reason(&g, &p, "rsm.sun").expect("rsm is culled");
    assert_eq!(
        rsm,
        "disabled for light `sun`: (`rsm.enabled` and the light's `indirect`) is false"
    );
    let reason = culled_reason(&g, &p, "indirect.sun").expect("indirect is culled");
    assert_eq!(
        reason,
        "disabled for light `sun`: (`rsm.enabled` and the light's `indirect` and not \
         `rsm.occlusion`) is false; readers of `indirect@indirect.sun` read `indirect@start`"
    );
    // No RSM texture is allocated.
    for name in [
        "rsm.sun.flux",
        "rsm.sun.normal",
        "rsm.sun.position",
        "rsm.sun.depth",
    ] {
        assert!(
            p.texture(resource(&g, name)).is_none(),
            "{name} is allocated"
        );
    }
    // rsm.sun, indirect.sun, the occlusion and its gather (off by default), the bounces.
    assert_eq!(p.culled.len(), 6, "{:?}", p.culled);
}

#[test]
fn the_albedo_view_runs_only_the_gbuffer_and_display() {
    let g = graph(RSM);
    let p = plan(&g, Some("albedo"), &[]);
    assert_eq!(p.pass_names(&g), ["gbuffer", "display"]);
    assert_eq!(p.steps.len(), 2, "no clears either");
    assert_eq!(p.view_resource, resource(&g, "gbuffer.albedo"));
    for name in [
        "shadow.sun",
        "rsm.sun",
        "direct.sun",
        "indirect.sun",
        "composite",
    ] {
        let reason = culled_reason(&g, &p, name).unwrap_or_else(|| panic!("{name} runs"));
        assert!(
            reason.starts_with("not needed for view `albedo`"),
            "{name}: {reason}"
        );
    }
    // display's `@view` binding takes the albedo.
    let PlannedStep::Pass { bindings, .. } = &p.steps[StepId::new(1)] else {
        panic!("display is a pass");
    };
    let src = bindings
        .iter()
        .find(|b| b.variable == "src")
        .expect("src bound");
    assert!(matches!(src.resource,
        BoundResource::Texture { resource: r, written: false, .. } if r == resource(&g, "gbuffer.albedo")));
}

#[test]
fn a_view_of_a_disabled_pass_without_fallback_is_an_error() {
    let g = graph(RSM);
    let mut o = options(&g, &["rsm.enabled=false"]);
    o.view = Some("rsm-flux".to_owned());
    let e = compile(&g, &o).expect_err("rsm is off, so there is no flux to show");
    assert!(matches!(&e, GraphError::BadPass { pass, .. } if pass == "rsm.sun"));
    // The location is the template's declaration of the pass, in the file rsm.ron includes.
    let lights = "pipelines/parts/lights.ron";
    assert_eq!(
        e.to_string(),
        format!(
            "{}: pass `rsm.sun`: is disabled ((`rsm.enabled` and the light's `indirect`) is false) and has no fallback for `rsm.sun.flux`, which pass `display` needs",
            pass_at(lights, &text(lights), "rsm.{light}")
        )
    );
}

#[test]
fn an_unknown_view_is_an_error() {
    let g = graph(RSM);
    let mut o = options(&g, &[]);
    o.view = Some("nope".to_owned());
    let message = compile(&g, &o).expect_err("no such view").to_string();
    assert!(
        message.starts_with("pipelines/rsm.ron: view `nope` is not declared (views: final, albedo"),
        "{message}"
    );
}

#[test]
fn a_disabled_optional_pass_forwards_its_input() {
    let rel = "tests/fixtures/valid/forward_fallback.ron";
    let g = graph(rel);
    let (color, blurred) = (resource(&g, "color"), resource(&g, "blurred"));

    let on = plan(&g, None, &[]);
    assert_eq!(on.pass_names(&g), ["fill", "blur", "grade", "display"]);
    assert_eq!(on.alias[blurred], blurred);

    let off = plan(&g, None, &["blur.enabled=false"]);
    assert_eq!(off.pass_names(&g), ["fill", "grade", "display"]);
    assert_eq!(off.alias[blurred], color);
    assert_eq!(
        culled_reason(&g, &off, "blur"),
        Some("disabled: `blur.enabled` is false; readers of `blurred` read `color`")
    );
    // `grade` binds `blurred`, and gets `color`'s texture.
    let grade = off
        .steps
        .iter()
        .find_map(|s| match s {
            PlannedStep::Pass {
                pass: id, bindings, ..
            } if *id == pass(&g, "grade") => Some(bindings),
            _ => None,
        })
        .expect("grade runs");
    let src = grade.iter().find(|b| b.variable == "src").expect("src");
    let color_physical = off.physical_of(color).expect("color is allocated");
    assert_eq!(
        src.resource,
        BoundResource::Texture {
            resource: color,
            physical: color_physical,
            written: false
        }
    );
    assert!(off.texture(blurred).is_some_and(|t| t.resource == color));
    // `color` lives until its forwarded reader.
    assert_eq!(
        off.texture(color).map(|t| t.lifetime.last),
        Some(StepId::new(1))
    );

    // Viewing the forwarded texture shows its source.
    let view = plan(&g, Some("blurred"), &["blur.enabled=false"]);
    assert_eq!(view.pass_names(&g), ["fill", "display"]);
    assert_eq!(view.view_resource, color);
}

#[test]
fn side_effect_passes_are_kept_and_their_outputs_survive() {
    let rel = "tests/fixtures/valid/side_effect.ron";
    let g = graph(rel);
    let p = plan(&g, None, &[]);
    assert_eq!(p.pass_names(&g), ["fill", "capture", "grade", "display"]);
    assert_eq!(
        culled_reason(&g, &p, "unused"),
        Some("not needed for view `final`: no pass on the way to `output` reads `scratch`")
    );
    assert_eq!(culled_reason(&g, &p, "capture"), None);
    // Nobody in the frame reads `stats`: it is what the pass is run for, so no later pass may
    // be pooled onto its texture.
    let stats = p.texture(resource(&g, "stats")).expect("stats allocated");
    assert_eq!(stats.lifetime.last, p.steps.end(), "lives to the end");
    let graded = p.texture(resource(&g, "graded")).expect("graded allocated");
    assert_ne!(stats.physical, graded.physical);
    assert!(p.physical[stats.physical].usage.exported);

    // Without the flag, `capture` is culled like `unused`.
    let g = graph_from_text(rel, &text(rel).replace(", side_effect: true", ""));
    let p = plan(&g, None, &[]);
    assert_eq!(p.pass_names(&g), ["fill", "grade", "display"]);
}

#[test]
fn a_disabled_side_effect_pass_does_not_run() {
    let rel = "tests/fixtures/valid/side_effect.ron";
    let text = text(rel)
        .replace(
            "Pipeline(\n",
            "Pipeline(\n    parameters: { \"capture\": Bool(default: false, label: \"Capture\") },\n",
        )
        .replace(
            ", side_effect: true",
            ", side_effect: true, enabled_if: Param(\"capture\")",
        );
    let g = graph_from_text(rel, &text);
    let p = plan(&g, None, &[]);
    assert_eq!(p.pass_names(&g), ["fill", "grade", "display"]);
    assert_eq!(
        culled_reason(&g, &p, "capture"),
        Some("disabled: `capture` is false")
    );
    let p = plan(&g, None, &["capture=true"]);
    assert_eq!(p.pass_names(&g), ["fill", "capture", "grade", "display"]);
}

#[test]
fn a_pass_conditioned_on_a_scene_feature() {
    let rel = "tests/fixtures/valid/forward_fallback.ron";
    let text = text(rel).replace("Param(\"blur.enabled\")", "Feature(\"spot_light\")");
    let g = graph_from_text(rel, &text);
    let without = plan(&g, None, &[]);
    assert_eq!(without.pass_names(&g), ["fill", "grade", "display"]);
    assert_eq!(
        culled_reason(&g, &without, "blur"),
        Some("disabled: the scene has a spot light is false; readers of `blurred` read `color`")
    );
    let mut o = options(&g, &[]);
    o.features.insert("spot_light".to_owned());
    let with = compile(&g, &o).expect("compiles");
    assert_eq!(with.pass_names(&g), ["fill", "blur", "grade", "display"]);
}

#[test]
fn direct_only_runs_without_any_rsm_pass() {
    let g = graph("pipelines/direct_only.ron");
    let p = plan(&g, None, &[]);
    assert_eq!(
        p.pass_names(&g),
        ["gbuffer", "shadow.sun", "direct.sun", "display"]
    );
    let p = plan(&g, Some("albedo"), &[]);
    assert_eq!(p.pass_names(&g), ["gbuffer", "display"]);
}

#[test]
fn a_fallback_may_forward_an_image_its_pass_makes_unneeded() {
    let rel = "tests/fixtures/valid/forward_replaced.ron";
    let g = graph(rel);
    let (plain, shown) = (resource(&g, "plain"), resource(&g, "shown"));

    let on = plan(&g, None, &[]);
    assert_eq!(on.pass_names(&g), ["fill", "fancy", "display"]);
    assert!(on.texture(plain).is_none(), "nothing reads `plain`");
    assert_eq!(
        culled_reason(&g, &on, "plain"),
        Some("not needed for view `final`: no pass on the way to `output` reads `plain`")
    );

    let off = plan(&g, None, &["fancy.enabled=false"]);
    assert_eq!(off.pass_names(&g), ["fill", "plain", "display"]);
    assert_eq!(off.alias[shown], plain);
    assert_eq!(off.view_resource, plain);

    // Its own view runs it whatever the switch.
    assert_eq!(
        plan(&g, Some("plain"), &[]).pass_names(&g),
        ["fill", "plain", "display"]
    );
}

#[test]
fn a_forward_that_closes_a_loop_is_a_cycle() {
    let rel = "tests/fixtures/valid/forward_replaced.ron";
    // `plain` made from `shown`, which `fancy`'s fallback makes from `plain`.
    let text = common::text(rel).replace(
        "bind: { \"src\": \"color\", \"dst\": \"plain\" }",
        "bind: { \"src\": \"shown\", \"dst\": \"plain\" }",
    );
    let loaded = common::parse(bounce_graph::SourceFile::new(rel, text.as_str())).expect("parses");
    let errors = bounce_graph::resolve(&loaded, &common::sun()).expect_err("a cycle");
    assert!(
        errors.0.iter().any(|e| e
            .to_string()
            .contains("cycle detected: fancy -> plain -> fancy")
            || e.to_string()
                .contains("cycle detected: plain -> fancy -> plain")),
        "{errors}"
    );
}
