//! Change-driven execution on the GPU (lavapipe in CI): one renderer over a sequence of frames on
//! pipelines/rsm.ron and the Cornell box runs exactly the passes whose dependencies changed, and
//! every frame's image equals a from-scratch render of the same state by a new renderer.

use crate::common::{SEED_PASSES, SEED_STEPS, max_difference, read, request, session};
use bounce::session::{FrameRequest, Session};
use bounce_gpu::{FrameReport, Renderer};
use bounce_scene::Light;

const PIPELINE: &str = "pipelines/rsm.ron";
const SCENE: &str = "assets/scenes/cornell_box.ron";
const SIZE: (u32, u32) = (96, 72);

/// Every pass of the frame, and every step of a full one.
const PASSES: &[&str] = SEED_PASSES;
const ALL: &[&str] = SEED_STEPS;

/// A request as the viewer makes it: pooled (persistent textures kept apart), small maps.
fn pooled(s: &Session, sets: &[&str]) -> FrameRequest {
    let mut sets = sets.to_vec();
    sets.push("rsm.size=64");
    let mut r = request(s, SIZE, &sets);
    r.keep_all = false;
    r
}

/// Renders a frame of the current scene with `renderer`, checks what ran, and compares the image
/// with a new renderer's; returns the final image (`output`, the display's encoding of `hdr`).
fn frame(
    s: &Session,
    renderer: &Renderer,
    req: &FrameRequest,
    expected: &[&str],
    what: &str,
) -> Vec<[f32; 4]> {
    let inputs = s.frame_inputs(req).expect("frame inputs");
    let report: FrameReport = renderer.render(&s.gpu, &inputs).expect("frame renders");
    assert_eq!(report.steps, expected, "{what}: executed");
    let skipped: Vec<&str> = ALL
        .iter()
        .copied()
        .filter(|p| !expected.contains(p))
        .collect();
    assert_eq!(report.skipped, skipped, "{what}: skipped");
    if let Some(times) = &report.times {
        assert_eq!(
            times.ms.len(),
            report.steps.len(),
            "{what}: one time per step"
        );
    }

    let (fresh, full) = s.render(req).expect("a from-scratch frame renders");
    assert_eq!(full.steps, ALL, "{what}: a new renderer runs everything");
    for name in ["hdr", "output"] {
        assert_same_image(s, renderer, &fresh, name, what);
    }
    read(s, renderer, "output").data
}

/// `name` as `renderer` left it equals a from-scratch renderer's, and is not black.
fn assert_same_image(s: &Session, renderer: &Renderer, fresh: &Renderer, name: &str, what: &str) {
    let (a, b) = (read(s, renderer, name), read(s, fresh, name));
    assert_eq!((a.width, a.height), (b.width, b.height));
    let peak = b
        .data
        .iter()
        .flat_map(|p| &p[..3])
        .fold(0.0f32, |m, v| m.max(v.abs()));
    // Not black, so the comparison below compares images.
    assert!(peak > 0.05, "{what}: {name} is black (peak {peak})");
    let worst = max_difference(&a, &b);
    assert!(
        worst <= 1e-5 * peak,
        "{what}: {name} differs from a from-scratch render by {worst} (peak {peak})"
    );
}

fn a_frame_sequence_runs_only_what_changed() {
    let mut s = session(PIPELINE, SCENE);
    let req = pooled(&s, &[]);
    let (renderer, first) = s.render(&req).expect("the first frame renders");
    assert_eq!(first.steps, ALL, "frame 1 runs everything");
    assert!(first.skipped.is_empty());
    let mut last = read(&s, &renderer, "output").data;
    // Each change below changes the image: reusing a stale output would be caught by the
    // comparison with a from-scratch render, not pass by luck.
    let mut changed = |image: Vec<[f32; 4]>, what: &str| {
        assert_ne!(image, last, "{what}: the image should change");
        last = image;
    };
    // The RSM and the shadow map are read by passes that also depend on the camera: persistent.
    let plan = renderer.plan();
    for name in [
        "shadow.sun.depth",
        "rsm.sun.flux",
        "rsm.sun.normal",
        "rsm.sun.position",
    ] {
        let id = s.graph.resource_id(name).expect("declared");
        assert!(plan.texture(id).expect("planned").persistent, "{name}");
    }

    // Frame 2: only the camera moved. No light pass runs; the maps are reused.
    s.scene.camera.position += glam::Vec3::new(0.4, 0.2, -0.3);
    let image = frame(
        &s,
        &renderer,
        &req,
        &[
            "gbuffer",
            "direct.sun",
            "indirect.sun",
            "composite",
            "display",
        ],
        "camera moved",
    );
    changed(image, "camera moved");

    // Frame 3: the light moved: the light's maps and the lighting, not the G-buffer.
    let Some(Light::Directional(light)) = s.scene.lights.first_mut() else {
        panic!("the Cornell box has a directional light first");
    };
    light.direction = (light.direction + glam::Vec3::new(0.15, 0.0, 0.1)).normalize();
    let image = frame(
        &s,
        &renderer,
        &req,
        // Every pass but the G-buffer.
        &PASSES[1..],
        "light moved",
    );
    changed(image, "light moved");

    // Frame 4: nothing changed (rsm.ron declares no `Always` pass): nothing runs.
    frame(&s, &renderer, &req, &[], "nothing changed");

    // A parameter runs the passes whose uniform blocks hold it, and what reads their outputs.
    let vpl = pooled(&s, &["rsm.vpl_count=8"]);
    let image = frame(
        &s,
        &renderer,
        &vpl,
        &["indirect.sun", "composite", "display"],
        "rsm.vpl_count changed",
    );
    changed(image, "rsm.vpl_count changed");
    let bias = pooled(&s, &["rsm.vpl_count=8", "shadow.bias=2.0"]);
    let image = frame(
        &s,
        &renderer,
        &bias,
        &["direct.sun", "composite", "display"],
        "shadow.bias changed",
    );
    changed(image, "shadow.bias changed");
    let exposure = pooled(
        &s,
        &["rsm.vpl_count=8", "shadow.bias=2.0", "display.exposure=1.5"],
    );
    let image = frame(
        &s,
        &renderer,
        &exposure,
        &["display"],
        "display.exposure changed",
    );
    changed(image, "display.exposure changed");

    // Forcing a full frame runs everything again, and then nothing is left to do.
    let inputs = s.frame_inputs(&exposure).expect("inputs");
    let full = renderer.render_full(&s.gpu, &inputs).expect("renders");
    assert_eq!(full.steps, ALL);
    frame(&s, &renderer, &exposure, &[], "after a full frame");

    // New geometry (announced by whoever replaced the buffers) re-rasterises every view; the
    // constant zero of the sums stays.
    renderer.geometry_changed();
    frame(&s, &renderer, &exposure, PASSES, "geometry changed");
}

fn with_rsm_off_the_cleared_indirect_is_cleared_once() {
    let mut s = session(PIPELINE, SCENE);
    let req = pooled(&s, &["rsm.enabled=false"]);
    let (renderer, first) = s.render(&req).expect("the first frame renders");
    assert_eq!(
        first.steps,
        [
            "gbuffer",
            "clear indirect@start",
            "shadow.sun",
            "clear direct@start",
            "direct.sun",
            "composite",
            "display"
        ]
    );
    // The cleared texture is constant and kept apart: a camera move does not clear it again.
    s.scene.camera.position += glam::Vec3::new(-0.3, 0.1, 0.2);
    let inputs = s.frame_inputs(&req).expect("inputs");
    let report = renderer.render(&s.gpu, &inputs).expect("renders");
    assert_eq!(
        report.steps,
        ["gbuffer", "direct.sun", "composite", "display"]
    );
    assert_eq!(
        report.skipped,
        ["clear indirect@start", "shadow.sun", "clear direct@start"]
    );
    let indirect = read(&s, &renderer, "indirect");
    assert!(indirect.data.iter().all(|p| *p == [0.0; 4]));
}

/// In a scene with several lights, moving one light re-renders that light's maps only; the
/// others' maps are reused. Every frame still equals a from-scratch render.
fn moving_one_of_several_lights_rerenders_only_its_maps() {
    let mut s = session(PIPELINE, "assets/scenes/cornell_box_mixed.ron");
    let req = pooled(&s, &[]);
    let (renderer, first) = s.render(&req).expect("the first frame renders");
    let light_passes = |steps: &[String]| -> Vec<String> {
        steps
            .iter()
            .filter(|n| n.starts_with("shadow.") || n.starts_with("rsm."))
            .cloned()
            .collect()
    };
    // Every light has a shadow map; the two with `indirect: true` also have an RSM.
    let all_maps = light_passes(&first.steps);
    for name in ["shadow.sun", "rsm.sun", "shadow.lamp", "rsm.lamp"] {
        assert!(
            all_maps.iter().any(|n| n == name),
            "{name}: {:?}",
            first.steps
        );
    }
    assert!(!all_maps.iter().any(|n| n == "rsm.bulb"), "{all_maps:?}");

    let lamp = s
        .scene
        .lights
        .iter_mut()
        .find(|l| l.name() == "lamp")
        .expect("the mixed scene has a lamp");
    let Light::Spot(spot) = lamp else {
        panic!("the lamp is a spot light");
    };
    spot.position += glam::Vec3::new(20.0, -10.0, 15.0);
    let inputs = s.frame_inputs(&req).expect("inputs");
    let report = renderer.render(&s.gpu, &inputs).expect("renders");
    assert_eq!(
        light_passes(&report.steps),
        ["shadow.lamp", "rsm.lamp"],
        "{:?}",
        report.steps
    );
    assert!(
        !report.steps.iter().any(|n| n == "gbuffer"),
        "{:?}",
        report.steps
    );
    // The image is the moved scene's.
    let (fresh, _) = s.render(&req).expect("a from-scratch frame renders");
    assert_same_image(&s, &renderer, &fresh, "hdr", "lamp moved");
}

/// A light's animation moves only that light: with the mixed scene's lamp on a path and the
/// scene played forward, the lamp's maps rerun and the sun's do not, and the frame equals a
/// from-scratch render of the scene at that time.
fn an_animated_light_reruns_only_its_own_maps() {
    let mut s = session(PIPELINE, "assets/scenes/cornell_box_mixed.ron");
    let path = bounce_scene::Animation::Path {
        points: vec![glam::Vec3::ZERO, glam::Vec3::new(0.0, 0.0, 100.0)],
        seconds_per_loop: 4.0,
    };
    let animations = s
        .scene
        .lights
        .iter()
        .map(|l| (l.name() == "lamp").then(|| path.clone()))
        .collect();
    s.scene
        .animate_lights(animations)
        .expect("the lamp takes a path");
    assert!(s.scene.is_animated());
    let req = pooled(&s, &[]);
    let (renderer, _) = s.render(&req).expect("the first frame renders");
    let before = s.scene.lights.clone();
    s.scene.place_at(1.0).expect("the scene plays");
    let moved: Vec<&str> = s
        .scene
        .lights
        .iter()
        .zip(&before)
        .filter(|(now, then)| now != then)
        .map(|(now, _)| now.name())
        .collect();
    assert_eq!(moved, ["lamp"], "only the lamp has an animation");
    let inputs = s.frame_inputs(&req).expect("inputs");
    let report = renderer.render(&s.gpu, &inputs).expect("renders");
    let maps: Vec<&String> = report
        .steps
        .iter()
        .filter(|n| n.starts_with("shadow.") || n.starts_with("rsm."))
        .collect();
    assert_eq!(maps, ["shadow.lamp", "rsm.lamp"], "{:?}", report.steps);
    let (fresh, _) = s.render(&req).expect("a from-scratch frame renders");
    assert_same_image(&s, &renderer, &fresh, "hdr", "lamp on its path");
}

tests!(Core: [
    a_frame_sequence_runs_only_what_changed,
    with_rsm_off_the_cleared_indirect_is_cleared_once,
    moving_one_of_several_lights_rerenders_only_its_maps,
    an_animated_light_reruns_only_its_own_maps,
]);
