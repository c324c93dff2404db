//! Templates for several light kinds in a composed pipeline: each light rendered from its own
//! kind, and a kind named outside a template's `for_each` an error at its line.

mod common;

use bounce_graph::{LightKind, RasterView, SceneLight, resolve};
use common::{at, compose, pass_at, plan, text, three_lights};

const BASE: &str = "crates/bounce-graph/tests/fixtures/compose/base.ron";

#[test]
fn a_template_for_several_kinds_renders_each_light_from_its_kind() {
    let g = resolve(&common::loaded(BASE), &three_lights()).unwrap_or_else(|e| panic!("{e}"));
    let view =
        |pass: &str| match &g.passes[g.pass_id(pass).unwrap_or_else(|| panic!("{pass}"))].kind {
            bounce_graph::graph::PassKind::Raster { view, .. } => *view,
            other => panic!("{pass} is {other:?}"),
        };
    assert_eq!(
        view("shadow.sun"),
        RasterView::Light(LightKind::Directional)
    );
    assert_eq!(view("shadow.lamp"), RasterView::Light(LightKind::Spot));
    assert!(g.pass_id("shadow.bulb").is_none());
    // A kind of the template with no light in the scene is named in the dump.
    let only_sun = vec![SceneLight::new(
        "sun",
        LightKind::Directional,
        &["indirect"],
    )];
    let g = resolve(&common::loaded(BASE), &only_sun).unwrap_or_else(|e| panic!("{e}"));
    let dump = plan(&g, None, &[]).dump(&g);
    assert!(
        dump.contains("template `lights` has no spot instance: the scene has no spot light"),
        "{dump}"
    );
    assert!(
        dump.contains("template `bulbs` has no instance: the scene has no point light"),
        "{dump}"
    );
}

#[test]
fn an_explicit_light_kind_outside_for_each_is_an_error_at_its_line() {
    let base = text(BASE);
    for (kind, for_each, expected) in [
        (
            "Point",
            "[Directional, Spot]",
            "is instantiated for Directional and Spot",
        ),
        ("Spot", "Directional", "is instantiated for Directional"),
        ("Spot", "[Directional, Spot]", "serves Directional and Spot"),
    ] {
        let text = base
            .replace(
                "for_each: [Directional, Spot]",
                &format!("for_each: {for_each}"),
            )
            .replace(
                "\"shadow.{light}\", view: Light,",
                &format!("\"shadow.{{light}}\", view: Light({kind}),"),
            );
        let loaded =
            compose(&[("p/base.ron", &text)], "p/base.ron").unwrap_or_else(|e| panic!("{e}"));
        let errors = resolve(&loaded, &SceneLight::probe())
            .expect_err("a mismatch")
            .0;
        assert_eq!(errors.len(), 1, "{errors:#?}");
        assert_eq!(
            errors[0].location().to_string(),
            at(
                "p/base.ron",
                &text,
                &["name: \"shadow.{light}\"", &format!("Light({kind})")]
            ),
        );
        let message = errors[0].to_string();
        assert!(
            message.contains(&format!("renders from `Light({kind})`")),
            "{message}"
        );
        assert!(message.contains(expected), "{message}");
    }
    // `view: Light` outside a template has no kind to take.
    let text = base.replace(
        "Raster(name: \"scene\", view: Camera,",
        "Raster(name: \"scene\", view: Light,",
    );
    let loaded = compose(&[("p/base.ron", &text)], "p/base.ron").unwrap_or_else(|e| panic!("{e}"));
    let errors = resolve(&loaded, &SceneLight::probe())
        .expect_err("no kind")
        .0;
    assert!(
        errors
            .iter()
            .any(|e| e.to_string().contains("is not in a template")
                && e.location().to_string() == pass_at("p/base.ron", &text, "scene")),
        "{errors:#?}"
    );
}
