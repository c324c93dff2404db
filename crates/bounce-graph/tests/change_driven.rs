//! Change-driven planning: each pass's dependencies and signature, which textures persist, and
//! that pooling shares only transient ones.

mod common;

use bounce_graph::{Dependency, Graph, PassId, Plan, StepDependencies, compile};
use common::{graph, graph_from_text, options, pass, plan, resource};

/// The dependencies of the planned pass `name`.
fn deps<'p>(g: &Graph, p: &'p Plan, name: &str) -> &'p StepDependencies {
    let id = pass(g, name);
    let i = p
        .steps
        .position(
            |s| matches!(s, bounce_graph::plan::PlannedStep::Pass { pass, .. } if *pass == id),
        )
        .unwrap_or_else(|| panic!("`{name}` is not planned"));
    &p.dependencies[i]
}

fn persistent(g: &Graph, p: &Plan, name: &str) -> bool {
    p.texture(resource(g, name))
        .unwrap_or_else(|| panic!("`{name}` is not in the plan"))
        .persistent
}

fn params(names: &[&str]) -> Dependency {
    Dependency::Params(names.iter().map(|s| s.to_string()).collect())
}

#[test]
fn dependencies_and_signatures_of_the_rsm_pipeline() {
    let g = graph("pipelines/rsm.ron");
    let p = plan(&g, None, &[]);
    assert_eq!(p.dependencies.len(), p.steps.len());
    assert!(p.change_driven);
    let ids = |names: &[&str]| -> Vec<PassId> { names.iter().map(|n| pass(&g, n)).collect() };

    let gbuffer = deps(&g, &p, "gbuffer");
    assert_eq!(gbuffer.direct, [Dependency::Camera, Dependency::Geometry]);
    assert_eq!(
        gbuffer.signature.dependencies(),
        [Dependency::Camera, Dependency::Geometry]
    );
    for light_pass in ["shadow.sun", "rsm.sun"] {
        let d = deps(&g, &p, light_pass);
        assert_eq!(d.direct, [Dependency::Light(Some(0)), Dependency::Geometry]);
        // A camera move cannot reach the light's maps.
        assert!(!d.signature.camera, "{light_pass}");
    }
    let direct = deps(&g, &p, "direct.sun");
    assert_eq!(
        direct.direct,
        [
            Dependency::Light(Some(0)),
            params(&["shadow.bias", "shadow.slope_bias", "shadow.pcf_radius"]),
            Dependency::Inputs(ids(&["gbuffer", "shadow.sun"])),
        ]
    );
    assert!(direct.signature.camera && direct.signature.geometry);
    assert!(!direct.signature.params.contains("rsm.vpl_count"));

    let composite = deps(&g, &p, "composite");
    assert_eq!(
        composite.direct,
        [Dependency::Inputs(ids(&["direct.sun", "indirect.sun"]))]
    );
    let display = deps(&g, &p, "display");
    assert_eq!(
        display.direct,
        [
            params(&["display.exposure"]),
            Dependency::ViewSettings,
            Dependency::Inputs(ids(&["composite"])),
        ]
    );
    // The display's signature is everything: any change reaches the image.
    let sig = &display.signature;
    assert!(sig.camera && sig.geometry && sig.view_settings && !sig.always);
    assert_eq!(sig.lights.len(), 1);
    assert!(sig.params.contains("rsm.vpl_count") && sig.params.contains("display.exposure"));
    // Parameters read only by conditions (`rsm.enabled`) are compile-time, not dependencies.
    assert!(!sig.params.contains("rsm.enabled"));

    let dump = p.dump(&g);
    for line in [
        "       depends: camera, geometry\n",
        "       depends: light sun, params(shadow.bias, shadow.slope_bias, shadow.pcf_radius); inputs: gbuffer, shadow.sun\n",
        "       depends: nothing; inputs: direct.sun, indirect.sun\n",
        "       depends: params(display.exposure), view settings; inputs: composite\n",
        "       signature: light sun, geometry\n",
    ] {
        assert!(dump.contains(line), "no {line:?} in\n{dump}");
    }
}

#[test]
fn a_persistent_texture_is_never_shared() {
    let g = graph("pipelines/rsm.ron");
    let p = plan(&g, None, &[]);
    // Read by passes that can run without their producer: kept.
    for name in [
        "gbuffer.albedo",
        "gbuffer.position",
        "rsm.sun.flux",
        "direct",
        "hdr",
    ] {
        assert!(persistent(&g, &p, name), "{name}");
    }
    // Nobody reads the depth buffers: transient.
    for name in ["gbuffer.depth", "rsm.sun.depth"] {
        assert!(!persistent(&g, &p, name), "{name}");
    }
    for t in &p.textures {
        if t.persistent {
            assert_eq!(
                p.physical[t.physical].residents,
                [t.resource],
                "{} shares its texture",
                g.resources[t.resource].name
            );
        }
    }
    // Without change-driven planning the same pipeline pools gbuffer.position into hdr.
    let mut o = options(&g, &[]);
    o.change_driven = false;
    let eager = compile(&g, &o).expect("compiles");
    assert_eq!(
        eager.physical_of(resource(&g, "gbuffer.position")),
        eager.physical_of(resource(&g, "hdr"))
    );
    assert_ne!(
        p.physical_of(resource(&g, "gbuffer.position")),
        p.physical_of(resource(&g, "hdr"))
    );
    assert!(eager.textures.iter().all(|t| !t.persistent));
    assert!(p.bytes_pooled() > eager.bytes_pooled());
    assert!(
        p.dump(&g)
            .contains("  hdr                  Rgba32Float 1280x720  7..end  -> t13  persistent\n")
    );
}

/// A camera pass and a chain of copies behind it; `extra` goes into the first copy's declaration.
fn chain(extra: &str) -> Graph {
    let text = format!(
        r#"Pipeline(
    parameters: {{ "display.exposure": Float(default: 0.0, range: (-4.0, 4.0), label: "EV") }},
    resources: {{
        "camera": Builtin(Camera),
        "display.params": Uniform(params: ["display.exposure"]),
        "a": Texture(format: Rgba16Float, size: Output(1.0)),
        "b": Texture(format: Rgba16Float, size: Output(1.0)),
        "c": Texture(format: Rgba16Float, size: Output(1.0)),
        "d": Texture(format: Rgba16Float, size: Output(1.0)),
        "output": Texture(format: Rgba8Unorm, size: Output(1.0)),
    }},
    passes: [
        Raster(name: "draw", view: Camera, shader: "draw.wgsl", writes: ["a"],
            bind: {{ "camera": "camera" }}),
        Compute(name: "a_to_b", shader: "copy.wgsl", dispatch: PerTexel("b"), writes: ["b"],
            bind: {{ "src": "a", "dst": "b" }}{extra}),
        Compute(name: "b_to_c", shader: "copy.wgsl", dispatch: PerTexel("c"), writes: ["c"],
            bind: {{ "src": "b", "dst": "c" }}),
        Compute(name: "c_to_d", shader: "copy.wgsl", dispatch: PerTexel("d"), writes: ["d"],
            bind: {{ "src": "c", "dst": "d" }}),
        Fullscreen(name: "display", shader: "display.wgsl", writes: ["output"],
            bind: {{ "src": "@view", "params": "display.params" }}),
    ],
    views: {{ "final": (resource: "d") }},
)"#
    );
    graph_from_text("chain.ron", &text)
}

#[test]
fn transient_textures_still_pool() {
    let g = chain("");
    let p = plan(&g, None, &[]);
    // draw, a_to_b, b_to_c, c_to_d all have the signature {camera, geometry}: a, b and c are
    // rewritten whenever they are read, so c (born at step 2) takes a's texture (dead at step 1).
    for name in ["a", "b", "c"] {
        assert!(!persistent(&g, &p, name), "{name}");
    }
    assert_eq!(
        p.physical_of(resource(&g, "a")),
        p.physical_of(resource(&g, "c"))
    );
    // d is the view (read after the frame, and by the display, which also depends on the
    // exposure): persistent, alone in its texture, though a's texture is free when d is born.
    assert!(persistent(&g, &p, "d"));
    let d = p.physical_of(resource(&g, "d")).expect("d");
    assert_eq!(p.physical[d].residents, [resource(&g, "d")]);
    assert_eq!(p.physical.len(), 4); // {a, c}, b, d, output
    assert_eq!(
        deps(&g, &p, "c_to_d").signature,
        deps(&g, &p, "draw").signature
    );
}

#[test]
fn depends_on_always_runs_every_frame_and_reaches_its_readers() {
    let g = chain(", depends_on: [Always]");
    let p = plan(&g, None, &[]);
    let a_to_b = deps(&g, &p, "a_to_b");
    assert!(a_to_b.always());
    assert_eq!(
        a_to_b.direct,
        [
            Dependency::Always,
            Dependency::Inputs(vec![pass(&g, "draw")])
        ]
    );
    assert!(!deps(&g, &p, "draw").signature.always);
    for later in ["b_to_c", "c_to_d", "display"] {
        assert!(deps(&g, &p, later).signature.always, "{later}");
        assert!(!deps(&g, &p, later).always(), "{later} declares nothing");
    }
    // a_to_b runs every frame, draw only on camera moves: a must survive between them.
    assert!(persistent(&g, &p, "a"));
    assert!(!persistent(&g, &p, "b") && !persistent(&g, &p, "c"));
    assert!(
        p.dump(&g)
            .contains("       depends: always; inputs: draw\n")
    );
}

#[test]
fn an_unknown_declared_dependency_is_a_parse_error() {
    let text = common::text("tests/fixtures/valid/minimal.ron").replace(
        "bind: { \"dst\": \"color\" }",
        "bind: { \"dst\": \"color\" }, depends_on: [Sometimes]",
    );
    let error = bounce_graph::parse(bounce_graph::SourceFile::new("x.ron", text))
        .expect_err("`Sometimes` is not a dependency");
    let message = error.to_string();
    assert!(message.starts_with("x.ron:"), "{message}");
    assert!(message.contains("Sometimes"), "{message}");
}
