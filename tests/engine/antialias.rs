//! Anti-aliasing (pipelines/converge.ron's `taa.enabled`, shaders/antialias.wgsl): jittered
//! frames averaged in a colour history. A still view converges to the 4x4-supersampled image of
//! the same pipeline, in the final and the direct light; an orbit leaves no trail behind the
//! blocks' edges; a camera cut starts the colour history again; the seed's pipeline does not
//! jitter; a turning sun leaves no ghost of the shadows it moved. The moving block's ghost is
//! tested with the other motion tests (motion.rs).

use crate::common::{HALF_ROUNDING, image4, read, request, session, share_of, turn_sun};
use bounce::session::{FrameRequest, Session};
use bounce_gpu::{ImageF32, Renderer};
use bounce_reference::metrics;
use bounce_scene::{Camera, Light};

const PIPELINE: &str = "pipelines/converge.ron";
const SCENE: &str = "assets/scenes/cornell_box.ron";
/// The size the figures are at: the grid's edges are the largest share of the pixels.
const SIZE: (u32, u32) = (320, 180);
/// The still view's frames: the default's `temporal.max_history`.
const STILL: u32 = 32;

/// The default's settings (with jitter, which common::params leaves off), then `sets`.
fn with(s: &Session, size: (u32, u32), sets: &[&str]) -> FrameRequest {
    let sets = [&["taa.enabled=true", "rsm.size=128"], sets].concat();
    request(s, size, &sets)
}

/// A renderer of its own after `frames` frames at `camera`.
fn still(s: &Session, req: &FrameRequest, camera: &Camera, frames: u32) -> Renderer {
    let renderer = s.renderer(req).expect("renderer");
    let inputs = s
        .frame_inputs_with_camera(req, camera)
        .expect("frame inputs");
    for _ in 0..frames {
        renderer.render(&s.gpu, &inputs).expect("renders");
    }
    renderer
}

/// `bounce compare`'s measure: the relative RMSE over the reference's geometry pixels.
fn relative_rmse(test: &ImageF32, reference: &ImageF32) -> f64 {
    let mask: Vec<bool> = reference.data.iter().map(|p| p[3] > 0.5).collect();
    assert!(
        mask.iter().filter(|m| **m).count() > 1000,
        "the reference sees the box"
    );
    metrics::relative_rmse(&image4(test.clone()), &image4(reference.clone()), &mask)
        .expect("images of one size")
}

/// Against the 4x4-supersampled image: the same pipeline at four times the size, its still view,
/// each 4x4 block averaged (what `bounce render --supersample 4` writes); docs/antialiasing.md
/// has the figures.
fn a_still_view_converges_to_the_supersampled_image() {
    let s = session(PIPELINE, SCENE);
    let camera = s.scene.camera;
    for (view, name, plain) in [
        ("final", "taa.final", "hdr"),
        ("direct", "taa.direct", "direct"),
    ] {
        let shown = |size, sets: &[&str]| FrameRequest {
            view: Some(view.to_owned()),
            ..with(&s, size, sets)
        };
        let jittered = still(&s, &shown(SIZE, &[]), &camera, STILL);
        let centred = still(&s, &shown(SIZE, &["taa.enabled=false"]), &camera, STILL);
        let large = still(&s, &shown((4 * SIZE.0, 4 * SIZE.1), &[]), &camera, STILL);
        let reference = bounce::supersample::box_filter(&read(&s, &large, name), 4);
        let on = relative_rmse(&read(&s, &jittered, name), &reference);
        let off = relative_rmse(&read(&s, &centred, plain), &reference);
        eprintln!(
            "{name}: {:.2}% from the 4x4-supersampled image, at the pixels' centres {:.2}%",
            100.0 * on,
            100.0 * off
        );
        assert!(
            on < 0.02,
            "{name} is {:.2}% from the supersampled image",
            100.0 * on
        );
        assert!(
            off > 2.0 * on,
            "the pixels' centres are {:.2}% from it, the jittered frames {:.2}%: the \
             supersampled image has no edges to smooth",
            100.0 * off,
            100.0 * on
        );
    }
}

/// 48 frames orbiting 0.5 degrees a frame, then the last frame against a still view converged at
/// that camera. The colour history reprojects and clips, so what separates the two is what the
/// orbit's indirect history has not yet converged (the same orbit's distance without jitter) and
/// what jitter smooths (a still view's distance with and without it); a trail behind the blocks'
/// edges adds to both.
fn an_orbit_leaves_no_trail_behind_the_edges() {
    let s = session(PIPELINE, SCENE);
    let base = s.scene.camera;
    let orbit = |sets: &[&str], name: &str| {
        let req = with(&s, SIZE, sets);
        let renderer = s.renderer(&req).expect("renderer");
        for i in 0..48u32 {
            let inputs = s
                .frame_inputs_with_camera(&req, &base.orbited(0.5 * i as f32))
                .expect("frame inputs");
            renderer.render(&s.gpu, &inputs).expect("renders");
        }
        read(&s, &renderer, name)
    };
    let end = base.orbited(0.5 * 47.0);
    let still_on = still(&s, &with(&s, SIZE, &[]), &end, STILL);
    let still_off = still(&s, &with(&s, SIZE, &["taa.enabled=false"]), &end, STILL);
    let (on, off) = (
        read(&s, &still_on, "taa.final"),
        read(&s, &still_off, "hdr"),
    );
    let moving = relative_rmse(&orbit(&[], "taa.final"), &on);
    let moving_off = relative_rmse(&orbit(&["taa.enabled=false"], "hdr"), &off);
    let edges = relative_rmse(&off, &on);
    eprintln!(
        "after the orbit: {:.2}% from the still view (without jitter {:.2}%; the edges' share \
         {:.2}%)",
        100.0 * moving,
        100.0 * moving_off,
        100.0 * edges
    );
    assert!(
        moving <= moving_off + edges,
        "the orbit's last frame is {:.2}% from a still view at its camera, more than its indirect \
         light's {:.2}% and the edges' {:.2}%: the history trails",
        100.0 * moving,
        100.0 * moving_off,
        100.0 * edges
    );
}

/// A still view, then a cut to the box's far side (every surface now faces away from where the
/// previous frame saw it): the frame after the cut is that frame alone.
fn a_camera_cut_starts_the_colour_history_again() {
    let s = session(PIPELINE, SCENE);
    let req = with(&s, SIZE, &[]);
    let renderer = still(&s, &req, &s.scene.camera, 8);
    let cut = s
        .frame_inputs_with_camera(&req, &s.scene.camera.orbited(180.0))
        .expect("frame inputs");
    let report = renderer.render(&s.gpu, &cut).expect("renders");
    assert!(
        report.clock.moved && report.clock.index > 0,
        "a camera move, not a reset"
    );
    // The frame's own radiance: the direct and the indirect light, which the colour history
    // adds itself (no pass writes their sum while it runs), then stores as half floats.
    let resolved = read(&s, &renderer, "taa.final");
    let (direct, indirect) = (
        read(&s, &renderer, "direct"),
        read(&s, &renderer, "indirect.denoised"),
    );
    let geometry: Vec<usize> = (0..direct.data.len())
        .filter(|&i| direct.data[i][3] > 0.5)
        .collect();
    assert!(geometry.len() > 1000, "the box seen from behind");
    let kept = geometry
        .iter()
        .filter(|&&i| {
            (0..3).any(|c| {
                let frame = direct.data[i][c] + indirect.data[i][c];
                (resolved.data[i][c] - frame).abs() > HALF_ROUNDING * frame.abs()
            })
        })
        .count();
    assert_eq!(
        kept,
        0,
        "{kept} of {} pixels kept a history across the cut",
        geometry.len()
    );
}

/// The seed's pipeline keeps its look: its frames are not jittered, and its single frame is the
/// same each time.
fn the_seeds_pipeline_does_not_jitter() {
    let s = session("pipelines/rsm.ron", SCENE);
    let req = request(&s, (64, 48), &["rsm.size=64"]);
    let renderer = s.renderer(&req).expect("renderer");
    let inputs = s.frame_inputs(&req).expect("frame inputs");
    let report = renderer.render(&s.gpu, &inputs).expect("renders");
    assert_eq!(report.clock.jitter, glam::Vec2::ZERO);
}

/// Luminance of every pixel of `image`.
fn luminances(image: &ImageF32) -> Vec<f32> {
    image
        .data
        .iter()
        .map(|p| 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2])
        .collect()
}

/// The sun turns 5 degrees a frame for 8 frames after a converged still view, sliding the
/// blocks' shadows over the floor. Where the sun lit a pixel four frames before the end that lay
/// in shadow at the start, the colour history (clipped while a light changes) holds no trace of
/// the shadow: the least-squares share of the start's image in the last frame, against a fresh
/// still view at the last light, is under 0.02 (the moving block's test in motion.rs likewise).
fn a_turning_sun_leaves_no_ghost_of_its_shadows() {
    const STEP: f32 = 5.0;
    const STEPS: u32 = 8;
    let mut s = session(PIPELINE, SCENE);
    let req = with(&s, SIZE, &["rsm.size=64"]);
    let camera = s.scene.camera;
    let base = match s.scene.lights.first() {
        Some(Light::Directional(sun)) => sun.direction,
        _ => panic!("the box has a sun first"),
    };
    let fresh_at = |s: &mut Session, degrees: f32| {
        turn_sun(s, base, degrees);
        still(s, &req, &camera, STILL)
    };
    let start = fresh_at(&mut s, 0.0);
    let lit_late = fresh_at(&mut s, STEP * (STEPS - 4) as f32);
    let end = fresh_at(&mut s, STEP * STEPS as f32);
    let (shadowed, lit) = (
        luminances(&read(&s, &start, "direct")),
        luminances(&read(&s, &lit_late, "direct")),
    );
    let peak = lit.iter().fold(0.0f32, |m, v| m.max(*v));
    let uncovered: Vec<usize> = (0..lit.len())
        .filter(|&i| shadowed[i] < 0.05 * peak && lit[i] > 0.5 * peak)
        .collect();
    assert!(
        uncovered.len() > 50,
        "the turning sun lit {} shadowed pixels four frames before the end",
        uncovered.len()
    );
    turn_sun(&mut s, base, 0.0);
    let renderer = still(&s, &req, &camera, STILL);
    for k in 1..=STEPS {
        turn_sun(&mut s, base, STEP * k as f32);
        let inputs = s.frame_inputs_with_camera(&req, &camera).expect("inputs");
        let report = renderer.render(&s.gpu, &inputs).expect("renders");
        assert!(report.clock.lights_changed, "frame {k}: the sun turned");
    }
    let moved = read(&s, &renderer, "taa.final");
    let fresh = read(&s, &end, "taa.final");
    let shadow = read(&s, &start, "taa.final");
    let trace = share_of(&moved, &fresh, &shadow, &uncovered);
    eprintln!(
        "uncovered by the turning sun ({} pixels): the shadow's share in the colour history {trace:.4}",
        uncovered.len()
    );
    assert!(
        trace.abs() < 0.02,
        "the colour history holds {trace:.4} of the shadow the sun moved away"
    );
}

tests!(Gpu: [
    a_still_view_converges_to_the_supersampled_image,
    an_orbit_leaves_no_trail_behind_the_edges,
    a_camera_cut_starts_the_colour_history_again,
    the_seeds_pipeline_does_not_jitter,
    a_turning_sun_leaves_no_ghost_of_its_shadows,
]);
