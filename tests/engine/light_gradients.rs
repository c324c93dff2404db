//! History that survives a light change (pipelines/converge.ron, shaders/gradient.wgsl): in a
//! frame where a light changed, the temporal gradients re-evaluate last frame's samples under the
//! new light, and each pixel's history is shortened by the relative change it sees. A light
//! change that changes nothing a pixel sees keeps every history; doubling one of two lights drops
//! the history where that light dominates and keeps it where the other does; with the gradients
//! off a light change drops every history (the reset before them); 200 frames of a moving light
//! and a moving block stay finite, with VPL visibility and further bounces too.

use crate::common::{assert_finite_resources, read, request, scene, session_of};
use bounce::session::{FrameRequest, Session};
use bounce_gpu::{FrameReport, Renderer};
use bounce_scene::{Light, SpotLight};
use glam::Vec3;

const PIPELINE: &str = "pipelines/converge.ron";

fn frame(s: &Session, renderer: &Renderer, req: &FrameRequest) -> FrameReport {
    let inputs = s.frame_inputs(req).expect("frame inputs");
    renderer.render(&s.gpu, &inputs).expect("the frame renders")
}

/// (history length, sees geometry) of every grid texel.
fn lengths(s: &Session, renderer: &Renderer) -> Vec<(f32, bool)> {
    let lighting = read(s, renderer, "temporal.lighting");
    let position = read(s, renderer, "lo.position");
    lighting
        .data
        .iter()
        .zip(&position.data)
        .map(|(l, p)| (l[3], p[3] > 0.5))
        .collect()
}

fn spot(name: &str, position: Vec3, target: Vec3, intensity: f32, outer: f32) -> Light {
    Light::Spot(SpotLight {
        name: Some(name.to_owned()),
        position,
        direction: (target - position).normalize(),
        intensity: Vec3::splat(intensity),
        outer_angle_degrees: outer,
        inner_angle_degrees: outer * 0.6,
        indirect: true,
    })
}

fn spot_mut<'a>(s: &'a mut Session, name: &str) -> &'a mut SpotLight {
    s.scene
        .lights
        .iter_mut()
        .find_map(|l| match l {
            Light::Spot(sp) if sp.name.as_deref() == Some(name) => Some(sp),
            _ => None,
        })
        .unwrap_or_else(|| panic!("the scene has the spot {name}"))
}

/// The Cornell box's sun and a spot outside the box turned away from it: the spot's map sees
/// nothing, so moving it changes no pixel's light, but it is a light of the plan with its maps and
/// its gradient pass, and its Light block changes.
fn box_with_a_spot_turned_away() -> Session {
    let mut sc = scene("assets/scenes/cornell_box.ron");
    sc.lights.push(spot(
        "away",
        Vec3::new(278.0, 273.0, -2000.0),
        Vec3::new(278.0, 273.0, -4000.0),
        1.0e5,
        30.0,
    ));
    session_of(PIPELINE, sc)
}

fn unchanged_light_keeps_history(sets: &[&str]) {
    let mut s = box_with_a_spot_turned_away();
    let req = request(&s, (64, 48), sets);
    let renderer = s.renderer(&req).expect("renderer");
    for _ in 0..5 {
        frame(&s, &renderer, &req);
    }
    let before = lengths(&s, &renderer);
    spot_mut(&mut s, "away").position.x += 40.0;
    let report = frame(&s, &renderer, &req);
    assert!(
        report.clock.lights_changed,
        "the clock saw the light change"
    );
    assert_eq!(report.clock.index, 5, "a light change is no reset");
    for pass in ["gradient.sun", "gradient.away", "gradient"] {
        assert!(
            report.steps.iter().any(|n| n == pass),
            "a light change runs {pass}: {:?}",
            report.steps
        );
    }
    let gradient = read(&s, &renderer, "gradient.lambda");
    let after = lengths(&s, &renderer);
    let mut seen = 0;
    for (((was, geometry), (now, still_geometry)), g) in
        before.iter().zip(&after).zip(&gradient.data)
    {
        // With jittered frames a grid sample at a silhouette sees the background in some frames.
        if !geometry || !still_geometry {
            continue;
        }
        seen += 1;
        assert!(
            g[2] > 0.0,
            "every geometry texel had gradient samples: {g:?}"
        );
        assert_eq!(
            g[0], 0.0,
            "the sun's re-evaluated samples repeat last frame's: {g:?}"
        );
        assert_eq!(*now, was + 1.0, "the history grows on through the change");
    }
    assert!(seen > 100, "the box fills the grid ({seen} texels)");
}

fn a_light_change_that_changes_nothing_a_pixel_sees_keeps_its_history() {
    unchanged_light_keeps_history(&["rsm.size=64"]);
}

/// The same with the default's jittered frames: the grid's samples move within their pixels
/// every frame, and the gradients re-evaluate the previous frame's, so the unchanged light still
/// measures no change to the bit.
fn the_same_with_jittered_frames() {
    unchanged_light_keeps_history(&["rsm.size=64", "taa.enabled=true"]);
}

/// Two open boxes side by side, 1 m apart, each lit by a spot of its own from above onto its
/// own floor: each box's indirect light is its own lamp's (the other's VPLs lie in the plane of
/// this floor, behind its walls, or 1.5 m away: under 1% of it).
fn two_boxes_two_lamps() -> Session {
    let mesh = format!("{}/assets/cornell_box_open.obj", env!("CARGO_MANIFEST_DIR"));
    let text = format!(
        r#"Scene(
    objects: [
        (name: "left", mesh: "{mesh}"),
        (name: "right", mesh: "{mesh}", transform: (translation: (1556.0, 0.0, 0.0))),
    ],
    camera: (position: (1056.0, 273.0, -2200.0), target: (1056.0, 273.0, 0.0),
        up: (0.0, 1.0, 0.0), fov_y_degrees: 39.3),
    lights: [],
)"#
    );
    let dir = std::env::temp_dir().join(format!("bounce-gradients-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a temporary folder");
    let path = dir.join("two_boxes.ron");
    std::fs::write(&path, text).expect("the scene file");
    let mut sc = bounce_scene::Scene::load(&path).expect("the two boxes load");
    let lamp = |name, x: f32| {
        spot(
            name,
            Vec3::new(x, 530.0, 278.0),
            Vec3::new(x, 0.0, 278.0),
            4.0e5,
            25.0,
        )
    };
    sc.lights.push(lamp("near", 278.0));
    sc.lights.push(lamp("far", 1556.0 + 278.0));
    session_of(PIPELINE, sc)
}

fn a_change_that_doubles_a_regions_light_drops_that_regions_history_and_not_the_rest() {
    const FRAMES: u32 = 16;
    let mut s = two_boxes_two_lamps();
    let req = request(
        &s,
        (256, 192),
        &["rsm.size=64", "temporal.gradient_scale=4"],
    );
    let converged = |s: &Session, frames: u32| {
        let r = s.renderer(&req).expect("renderer");
        for _ in 0..frames {
            frame(s, &r, &req);
        }
        r
    };
    // What doubling the near lamp does to each texel's light, measured: the filtered lighting of
    // renderers of their own converged under each lamp (its noise would blur the regions),
    // each dropped before the next starts (they share a cache).
    let truth = |s: &Session| read(s, &converged(s, 2 * FRAMES), "denoise.3");
    let lit = truth(&s);
    spot_mut(&mut s, "near").intensity *= 2.0;
    let doubled = truth(&s);
    spot_mut(&mut s, "near").intensity *= 0.5;
    let renderer = converged(&s, FRAMES);
    spot_mut(&mut s, "near").intensity *= 2.0;
    let report = frame(&s, &renderer, &req);
    assert!(report.clock.lights_changed && report.clock.index == FRAMES);
    let after = lengths(&s, &renderer);
    let lum = |p: &[f32; 4]| 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2];
    let ratio: Vec<Option<f32>> = lit
        .data
        .iter()
        .zip(&doubled.data)
        .zip(&after)
        .map(|((a, b), (_, geometry))| (*geometry && lum(a) > 0.0).then(|| lum(b) / lum(a)))
        .collect();
    // The gradient's blur reaches 4 grid texels (3x3 strata of 3x3): a texel of the rest must
    // have no change within that reach to keep its whole history.
    let (w, h) = (lit.width as i64, lit.height as i64);
    let calm = |i: usize| {
        let (x, y) = (i as i64 % w, i as i64 / w);
        (-5..=5).all(|dy| {
            (-5..=5).all(|dx| {
                let (qx, qy) = (x + dx, y + dy);
                qx < 0
                    || qy < 0
                    || qx >= w
                    || qy >= h
                    || ratio[(qy * w + qx) as usize].is_none_or(|r| r <= 1.03)
            })
        })
    };
    let (mut region, mut region_dropped, mut rest, mut rest_kept) = (0, 0, 0, 0);
    for (i, (r, (len, _))) in ratio.iter().zip(&after).enumerate() {
        let Some(r) = *r else { continue };
        if r >= 1.8 {
            region += 1;
            region_dropped += usize::from(*len <= 1.0);
        } else if calm(i) {
            rest += 1;
            rest_kept += usize::from(*len >= 0.8 * FRAMES as f32);
        }
    }
    eprintln!(
        "doubled region {region} texels, {region_dropped} dropped; rest {rest}, {rest_kept} kept"
    );
    assert!(
        region >= 50 && rest >= 20,
        "both regions are in view: {region}, {rest}"
    );
    assert!(
        region_dropped as f64 >= 0.95 * region as f64,
        "where the light doubled the history is dropped: {region_dropped} of {region}"
    );
    assert!(
        rest_kept as f64 >= 0.9 * rest as f64,
        "where it did not the history is kept: {rest_kept} of {rest}"
    );
}

fn with_the_gradients_off_a_light_change_drops_every_history() {
    let mut s = box_with_a_spot_turned_away();
    let req = request(&s, (64, 48), &["rsm.size=64", "temporal.gradients=false"]);
    let renderer = s.renderer(&req).expect("renderer");
    for _ in 0..5 {
        frame(&s, &renderer, &req);
    }
    spot_mut(&mut s, "away").position.x += 40.0;
    let report = frame(&s, &renderer, &req);
    assert!(report.clock.lights_changed);
    let after = lengths(&s, &renderer);
    assert!(after.iter().any(|(_, g)| *g));
    for (len, geometry) in after {
        if geometry {
            assert_eq!(
                len, 1.0,
                "with the gradients off a light change drops the history"
            );
        }
    }
}

fn finite_over_200_frames_of_a_moving_light_and_block(sets: &[&str]) {
    let mut sc = scene("assets/scenes/cornell_box_moving_block.ron");
    sc.lights.push(spot(
        "lamp",
        Vec3::new(278.0, 500.0, 278.0),
        Vec3::new(278.0, 0.0, 278.0),
        4.0e5,
        40.0,
    ));
    let mut s = session_of(PIPELINE, sc);
    let mut all = vec!["rsm.size=32", "rsm.vpl_count=8", "edge.enabled=true"];
    all.extend_from_slice(sets);
    let req = request(&s, (32, 24), &all);
    let renderer = s.renderer(&req).expect("renderer");
    let block = s
        .scene
        .object_index("block")
        .expect("the scene has a block");
    let histories = [
        "temporal.lighting",
        "temporal.moments",
        "edge.lighting",
        "indirect.denoised",
        "gradient.lambda",
        "gradient.shade",
        "taa.final",
    ];
    let mut changed = 0;
    for i in 0..200u32 {
        let t = i as f32;
        // The sun turning, then jumping, then still; the lamp sliding, flaring and going dark;
        // the block sliding, leaving through a wall, shrinking to a sliver.
        if let Some(Light::Directional(sun)) = s.scene.lights.first_mut() {
            let yaw = match i / 40 % 3 {
                0 => t.to_radians(),
                1 => (t * 47.0).to_radians(),
                _ => 0.3,
            };
            sun.direction = Vec3::new(0.3 * yaw.cos(), -1.0, 0.3 * yaw.sin()).normalize();
        }
        let lamp = spot_mut(&mut s, "lamp");
        lamp.position.x = 100.0 + (i % 37) as f32 * 10.0;
        lamp.intensity = Vec3::splat(match i / 25 % 4 {
            0 => 4.0e5,
            1 => 4.0e5 * (1.0 + t),
            2 => 0.0,
            _ => 1e-6,
        });
        let mut transforms = s.scene.object_transforms_at(0.0);
        let (x, scale) = match i / 20 % 3 {
            0 => (385.0 + (i % 20) as f32 * 7.0, 1.0),
            1 => (if i % 2 == 0 { -400.0 } else { 900.0 }, 1.0),
            _ => (385.0, 1e-3 + (i % 20) as f32 * 0.2),
        };
        transforms[block].translation.x = x;
        transforms[block].scale *= scale;
        renderer
            .set_transforms(&transforms)
            .expect("the block moves");
        let report = frame(&s, &renderer, &req);
        changed += usize::from(report.clock.lights_changed);
        if i % 10 == 9 {
            assert_finite_resources(&s, &renderer, &histories, i);
        }
    }
    assert!(changed > 100, "the lights changed in {changed} frames");
}

fn no_history_turns_nan_or_inf_over_200_frames_of_a_moving_light_and_block() {
    // The default frame: jittered, with its colour history.
    finite_over_200_frames_of_a_moving_light_and_block(&["taa.enabled=true"]);
}

fn the_same_with_vpl_visibility_two_bounces_and_reuse() {
    finite_over_200_frames_of_a_moving_light_and_block(&[
        "rsm.occlusion=true",
        "rsm.bounces=2",
        "reuse.enabled=true",
    ]);
}

tests!(Gpu: [
    a_light_change_that_changes_nothing_a_pixel_sees_keeps_its_history,
    the_same_with_jittered_frames,
    a_change_that_doubles_a_regions_light_drops_that_regions_history_and_not_the_rest,
    with_the_gradients_off_a_light_change_drops_every_history,
    no_history_turns_nan_or_inf_over_200_frames_of_a_moving_light_and_block,
    the_same_with_vpl_visibility_two_bounces_and_reuse,
]);
