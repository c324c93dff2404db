//! Compute passes specialised on frame facts (crates/bounce-gpu/src/frame_facts.rs,
//! shaders/lib/frame.wgsl): a frame encodes the variant its clock selects (FRAME_STILL,
//! FRAME_LIGHTS_STEADY), from which the paths the frame cannot take are compiled out. The
//! variants must render what the unspecialised pipelines render, in every kind of frame: still,
//! the camera orbiting, an object moving, a light turning, and still again after each.

use crate::common::{max_difference, read, request, session, turn_sun};
use bounce_gpu::{FrameFacts, FrameReport};
use bounce_scene::Light;

const PIPELINE: &str = "pipelines/converge.ron";
const SCENE: &str = "assets/scenes/cornell_box_moving_block.ron";

/// The histories the specialised shaders write (antialias, temporal, gradient.L, gradient) and
/// the frame's light before the colour history adds it up (no pass writes their sum then).
const COMPARED: [&str; 7] = [
    "taa.final",
    "temporal.lighting",
    "temporal.moments",
    "gradient.shade",
    "gradient.lambda",
    "direct",
    "indirect.denoised",
];

/// What changes before frame `i` of the sequence: (camera orbit in degrees, block offset in
/// mm, sun yaw in degrees).
fn change(i: u32) -> (f32, f32, f32) {
    match i {
        0..=3 => (0.0, 0.0, 0.0),
        4..=6 => ((i - 3) as f32 * 0.5, 0.0, 0.0),
        7..=8 => (1.5, 0.0, 0.0),
        9..=11 => (1.5, (i - 8) as f32 * 10.0, 0.0),
        12..=13 => (1.5, 30.0, 0.0),
        14..=15 => (1.5, 30.0, (i - 13) as f32),
        _ => (1.5, 30.0, 2.0),
    }
}

/// The largest difference between two images, relative to the larger's largest value.
fn relative_max_difference(a: &bounce_gpu::ImageF32, b: &bounce_gpu::ImageF32) -> f32 {
    let scale = a
        .data
        .iter()
        .chain(&b.data)
        .flat_map(|p| p.iter().map(|v| v.abs()))
        .fold(0.0f32, f32::max);
    let worst = max_difference(a, b);
    if scale > 0.0 { worst / scale } else { worst }
}

fn specialised_frames_render_the_unspecialised_images() {
    let mut s = session(PIPELINE, SCENE);
    // The pipeline's defaults (with jitter and the colour history).
    let req = request(&s, (64, 48), &["rsm.size=64", "taa.enabled=true"]);
    let specialised = s.renderer(&req).expect("renderer");
    let general = s.renderer(&req).expect("renderer");
    general.set_specialised(false);
    let block = s
        .scene
        .object_index("block")
        .expect("the scene has a block");
    let base_camera = s.scene.camera;
    let base_sun = match s.scene.lights.first() {
        Some(Light::Directional(sun)) => sun.direction,
        _ => panic!("the scene's first light is a sun"),
    };
    let mut kinds = [0u32; 3];
    for i in 0..18 {
        let (orbit, offset, yaw) = change(i);
        turn_sun(&mut s, base_sun, yaw);
        let mut transforms = s.scene.object_transforms_at(0.0);
        transforms[block].translation.x += offset;
        let camera = base_camera.orbited(orbit);
        let inputs = s
            .frame_inputs_with_camera(&req, &camera)
            .expect("frame inputs");
        let mut reports: Vec<FrameReport> = Vec::new();
        for renderer in [&specialised, &general] {
            renderer
                .set_transforms(&transforms)
                .expect("the block moves");
            reports.push(renderer.render(&s.gpu, &inputs).expect("the frame renders"));
        }
        assert_eq!(
            reports[0].clock, reports[1].clock,
            "frame {i}: the same clock"
        );
        let facts = FrameFacts::of(&reports[0].clock);
        let kind = if !facts.lights_steady {
            2
        } else {
            usize::from(facts.still)
        };
        kinds[kind] += 1;
        for name in COMPARED {
            let d =
                relative_max_difference(&read(&s, &specialised, name), &read(&s, &general, name));
            assert!(
                d <= 1e-5,
                "frame {i} ({facts:?}): `{name}` differs by {d:e} of its largest value between \
                 the specialised and the unspecialised pipelines"
            );
        }
    }
    // The sequence had frames of every kind the variants serve.
    assert!(
        kinds.iter().all(|&k| k > 0),
        "frames (not still, still, light changed): {kinds:?}"
    );
}

tests!(Core: [specialised_frames_render_the_unspecialised_images]);
