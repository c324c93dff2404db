//! Templates: per-light passes declared once, instantiated for each light of the scene, and the
//! accumulation chains that sum the lights' contributions.

mod common;

use bounce_graph::plan::PlannedStep;
use bounce_graph::{LightKind, PhysicalId, SceneLight, SourceFile, parse, resolve};
use common::{culled_reason, graph_for_lights, pass, plan};

const REL: &str = "templates.ron";

/// A lighting pipeline in miniature: a G-buffer, per-light shadow + RSM + shading, a composite.
/// Shaders are never opened by the graph crate, so the paths need not exist.
const PIPELINE: &str = r#"Pipeline(
    parameters: {},
    resources: {
        "camera": Builtin(Camera),
        "gbuffer": Texture(format: Rgba16Float, size: Output(1.0)),
        "depth": Texture(format: Depth32Float, size: Output(1.0)),
        "lit": Texture(format: Rgba32Float, size: Output(1.0)),
        "output": Texture(format: Rgba8Unorm, size: Output(1.0)),
    },
    passes: [
        Raster(name: "gbuffer", view: Camera, shader: "g.wgsl", writes: ["gbuffer"],
               depth: "depth", bind: { "camera": "camera" }),
        Fullscreen(name: "display", shader: "d.wgsl", writes: ["output"], bind: { "src": "lit" }),
    ],
    views: { "final": (resource: "output") },
    templates: [
        Template(name: "spot", for_each: Spot,
            resources: {
                "light.{light}": Builtin(Light),
                "shadow.{light}": Texture(format: Depth32Float, size: Absolute(64, 64)),
                "rsm.{light}": Texture(format: Rgba16Float, size: Absolute(64, 64)),
            },
            passes: [
                Raster(name: "shadow.{light}", view: Light(Spot), shader: "s.wgsl", writes: [],
                       depth: "shadow.{light}", bind: { "light": "light.{light}" }),
                Raster(name: "rsm.{light}", view: Light(Spot), shader: "r.wgsl",
                       writes: ["rsm.{light}"], enabled_if: LightHas("indirect"),
                       bind: { "light": "light.{light}" }),
                Compute(name: "shade.{light}", shader: "c.wgsl", dispatch: PerTexel("lit"),
                        writes: ["lit"],
                        bind: { "previous": "lit@previous", "out": "lit", "g": "gbuffer",
                                "shadow": "shadow.{light}", "light": "light.{light}" }),
                Compute(name: "bounce.{light}", shader: "b.wgsl", dispatch: PerTexel("lit"),
                        writes: ["lit"], enabled_if: LightHas("indirect"),
                        bind: { "previous": "lit@previous", "out": "lit", "g": "gbuffer",
                                "rsm": "rsm.{light}", "light": "light.{light}" }),
            ]),
        Template(name: "point", for_each: Point,
            resources: {
                "light.{light}": Builtin(Light),
                "cube.{light}": Texture(format: Depth32Float, size: Absolute(32, 32), cube: true),
            },
            passes: [
                Raster(name: "cube.{light}", view: Light(Point), shader: "p.wgsl", writes: [],
                       depth: "cube.{light}", bind: { "light": "light.{light}" }),
                Compute(name: "shade.{light}", shader: "c.wgsl", dispatch: PerTexel("lit"),
                        writes: ["lit"],
                        bind: { "previous": "lit@previous", "out": "lit", "g": "gbuffer",
                                "cube": "cube.{light}", "light": "light.{light}" }),
            ]),
    ],
)"#;

fn spot(name: &str) -> SceneLight {
    SceneLight::new(name, LightKind::Spot, &["indirect"])
}

fn point(name: &str, indirect: bool) -> SceneLight {
    let parts: &[&str] = if indirect { &["indirect"] } else { &[] };
    SceneLight::new(name, LightKind::Point, parts)
}

/// The name of what each step runs, clears shown as `clear NAME`.
fn steps(lights: &[SceneLight]) -> (bounce_graph::Graph, Vec<String>) {
    let g = graph_for_lights(REL, PIPELINE, lights);
    let p = plan(&g, None, &[]);
    let names = p
        .steps
        .iter()
        .map(|s| match s {
            PlannedStep::Pass { pass, .. } => g.passes[*pass].name.clone(),
            PlannedStep::Clear { resource, .. } => format!("clear {}", g.resources[*resource].name),
        })
        .collect();
    (g, names)
}

#[test]
fn a_scene_without_lights_instantiates_nothing_and_clears_the_sum() {
    let (g, names) = steps(&[]);
    // Nothing shades, so nothing reads the G-buffer either.
    assert_eq!(names, ["clear lit", "display"]);
    let p = plan(&g, None, &[]);
    assert!(culled_reason(&g, &p, "gbuffer").is_some_and(|r| r.starts_with("not needed")));
    let dump = p.dump(&g);
    assert!(dump.contains("lights: (none)"), "{dump}");
    assert!(
        dump.contains("template `spot` has no instance: the scene has no spot light"),
        "{dump}"
    );
    assert!(
        dump.contains("template `point` has no instance: the scene has no point light"),
        "{dump}"
    );
    assert!(
        dump.contains("clear lit -> t") && dump.contains("no light of the scene contributes"),
        "{dump}"
    );
}

#[test]
fn each_light_gets_its_own_passes_and_textures() {
    let (g, names) = steps(&[spot("lamp")]);
    assert_eq!(
        names,
        [
            "gbuffer",
            "shadow.lamp",
            "rsm.lamp",
            "clear lit@zero",
            "shade.lamp",
            "bounce.lamp",
            "display"
        ]
    );
    // The instance's light block and maps are its own, and know their light.
    let lamp = g.lights.iter().position(|l| l.name == "lamp");
    for name in ["light.lamp", "shadow.lamp", "rsm.lamp"] {
        let id = g.resource_id(name).unwrap_or_else(|| panic!("no `{name}`"));
        assert_eq!(g.resources[id].light, lamp, "{name}");
    }
    assert_eq!(g.passes[pass(&g, "rsm.lamp")].light, lamp);
    assert_eq!(g.passes[pass(&g, "gbuffer")].light, None);
}

#[test]
fn the_accumulation_chains_through_every_instance_in_order() {
    let lights = [spot("a"), point("p", true), spot("b")];
    let (g, names) = steps(&lights);
    // Template order first (spot: a, b), then point; within a light, the template's order.
    let shading: Vec<&str> = names
        .iter()
        .map(String::as_str)
        .filter(|n| n.starts_with("shade.") || n.starts_with("bounce."))
        .collect();
    assert_eq!(
        shading,
        ["shade.a", "bounce.a", "shade.b", "bounce.b", "shade.p"]
    );
    // Each reads the partial sum the one before wrote; the last writes `lit` itself.
    let reads = |p: &str| -> Vec<String> {
        g.passes[pass(&g, p)]
            .reads
            .iter()
            .map(|&r| g.resources[r].name.clone())
            .filter(|n| n.starts_with("lit"))
            .collect()
    };
    let writes = |p: &str| -> Vec<String> {
        g.passes[pass(&g, p)]
            .writes
            .iter()
            .map(|&r| g.resources[r].name.clone())
            .collect()
    };
    assert_eq!(reads("shade.a"), ["lit@zero"]);
    assert_eq!(writes("shade.a"), ["lit@shade.a"]);
    assert_eq!(reads("bounce.a"), ["lit@shade.a"]);
    assert_eq!(reads("shade.p"), ["lit@bounce.b"]);
    assert_eq!(writes("shade.p"), ["lit"]);
    // The point light's cube is six layers.
    let p = plan(&g, None, &[]);
    let cube = g.resource_id("cube.p").expect("the cube");
    assert_eq!(p.texture(cube).map(|t| t.desc.layers), Some(6));
}

#[test]
fn a_light_without_indirect_gets_shadows_but_no_flux_or_gather() {
    let lights = [spot("lamp"), SceneLight::new("dim", LightKind::Spot, &[])];
    let (g, names) = steps(&lights);
    assert!(names.contains(&"shadow.dim".to_owned()), "{names:?}");
    assert!(names.contains(&"shade.dim".to_owned()), "{names:?}");
    assert!(!names.contains(&"rsm.dim".to_owned()), "{names:?}");
    assert!(!names.contains(&"bounce.dim".to_owned()), "{names:?}");
    assert!(names.contains(&"bounce.lamp".to_owned()), "{names:?}");
    let p = plan(&g, None, &[]);
    let reason = culled_reason(&g, &p, "bounce.dim").expect("bounce.dim is culled");
    assert!(
        reason.starts_with("disabled for light `dim`: the light's `indirect` is false"),
        "{reason}"
    );
    // The disabled gather passes the sum through: display still sees shade.dim's result.
    let lit = g.resource_id("lit").expect("lit");
    assert_eq!(
        g.resources[p.alias[lit]].name, "lit@shade.dim",
        "readers of the final sum read the last pass that ran"
    );
    assert!(culled_reason(&g, &p, "rsm.dim").is_some());
}

#[test]
fn partial_sums_share_textures_when_pooled() {
    // Three lights make six partial sums of the same descriptor, each dead once the next pass
    // has read it.
    let lights = [spot("a"), spot("b"), spot("c")];
    let g = graph_for_lights(REL, PIPELINE, &lights);
    let sums = |p: &bounce_graph::Plan| -> std::collections::BTreeSet<PhysicalId> {
        g.resources
            .enumerate()
            .filter(|(_, r)| r.name.starts_with("lit") && r.name != "lit@zero")
            .filter_map(|(i, _)| p.physical_of(i))
            .collect()
    };
    // Run every frame in full, pooling needs no more than two of them at once: a ping-pong.
    let mut o = common::options(&g, &[]);
    o.change_driven = false;
    let eager = bounce_graph::compile(&g, &o).expect("compiles");
    assert!(sums(&eager).len() <= 2, "{}", eager.dump(&g));
    // Change-driven, a sum read by the next light's pass must survive frames where only that
    // light changes; `shade.L`'s sum is read only by `bounce.L`, which depends on exactly what
    // `shade.L` does, so the three of them still share one texture.
    let p = plan(&g, None, &[]);
    let shade: std::collections::BTreeSet<PhysicalId> =
        ["lit@shade.a", "lit@shade.b", "lit@shade.c"]
            .iter()
            .filter_map(|n| p.physical_of(g.resource_id(n).expect("the partial sum")))
            .collect();
    assert_eq!(shade.len(), 1, "{}", p.dump(&g));
    // The others persist, each alone: bounce.a's, bounce.b's and the final sum. (The first
    // light reads its zero from one texel of its own, `lit@zero`.)
    assert_eq!(sums(&p).len(), 4, "{}", p.dump(&g));
    let zero = p.texture(g.resource_id("lit@zero").expect("the zero"));
    assert_eq!(zero.map(|t| (t.desc.width, t.desc.height)), Some((1, 1)));
}

fn errors(text: &str) -> Vec<String> {
    let loaded = parse(SourceFile::new(REL, text)).expect("parses");
    match resolve(&loaded, &SceneLight::probe()) {
        Ok(_) => panic!("should not resolve"),
        Err(e) => e.0.iter().map(|e| e.to_string()).collect(),
    }
}

#[test]
fn a_template_pass_must_carry_the_light_in_its_name() {
    let text = PIPELINE.replace("name: \"rsm.{light}\"", "name: \"rsm\"");
    let errors = errors(&text);
    let line = text[..text.find("name: \"rsm\"").expect("renamed")]
        .matches('\n')
        .count()
        + 1;
    assert!(
        errors
            .iter()
            .any(|e| e.starts_with(&format!("{REL}:{line}:"))
                && e.contains("needs `{light}` in its name")),
        "{errors:?}"
    );
}

#[test]
fn an_accumulating_pass_must_read_the_sum_so_far() {
    let text = PIPELINE.replacen("\"previous\": \"lit@previous\", ", "", 1);
    let errors = errors(&text);
    assert!(
        errors
            .iter()
            .any(|e| e.contains("must read the sum so far as `lit@previous`")
                && e.starts_with(&format!("{REL}:"))),
        "{errors:?}"
    );
}

#[test]
fn light_names_must_be_unique_and_plain() {
    let loaded = parse(SourceFile::new(REL, PIPELINE)).expect("parses");
    for lights in [vec![spot("x"), point("x", true)], vec![spot("a b")]] {
        let e = resolve(&loaded, &lights).expect_err("bad names");
        assert!(e.to_string().contains("light `"), "{e}");
    }
}
