//! The temporal history: accumulation is the mean of the frames; reprojection keeps what both
//! frames see and restarts what appears; the history resets on a new renderer and a parameter,
//! not on a light move (the temporal gradients weigh it) or a camera move; a still view stops at its cap; nothing turns NaN or Inf.

use super::*;

fn accumulation_with_the_filter_off_is_the_mean_of_the_frames() {
    let (s, req) = converge(&["denoise.enabled=false", "temporal.max_history=64"]);
    let renderer = s.renderer(&req).expect("renderer");
    let camera = s.scene.camera;
    let frames = 8;
    let grid = (SIZE.0.div_ceil(2) * SIZE.1.div_ceil(2)) as usize;
    let mut sum: Vec<[f64; 3]> = vec![[0.0; 3]; grid];
    let mut first: Option<ImageF32> = None;
    let mut differs = 0;
    for i in 0..frames {
        let report = frame(&s, &renderer, &req, &camera);
        assert_eq!(report.clock.index, i, "a still view advances the clock");
        let raw = read(&s, &renderer, "indirect.lowres");
        for (acc, p) in sum.iter_mut().zip(&raw.data) {
            for c in 0..3 {
                acc[c] += f64::from(p[c]);
            }
        }
        match &first {
            None => first = Some(raw),
            Some(f) => {
                differs += f.data.iter().zip(&raw.data).filter(|(a, b)| a != b).count();
            }
        }
    }
    assert!(
        differs > 0,
        "every frame drew the same samples: the frames' patterns are not independent"
    );
    let accumulated = read(&s, &renderer, "temporal.lighting");
    let scale = sum
        .iter()
        .flatten()
        .fold(0.0f64, |m, v| m.max(v.abs() / f64::from(frames)));
    assert!(scale > 0.0, "the box has indirect light");
    let mut worst = 0.0f64;
    for (acc, p) in sum.iter().zip(&accumulated.data) {
        for c in 0..3 {
            let mean = acc[c] / f64::from(frames);
            worst = worst.max((f64::from(p[c]) - mean).abs());
        }
    }
    assert!(
        worst <= 1e-5 * scale,
        "accumulated - mean of the frames: {worst:e} (largest value {scale:e})"
    );
    let geometry = geometry(&s, &renderer);
    for (len, g) in lengths(&s, &renderer).iter().zip(&geometry) {
        if *g {
            assert_eq!(*len, frames as f32, "every pixel's history is the 8 frames");
        }
    }
}

/// What the previous frame saw at the reprojection of a pixel, as the shader tests it: `Some(true)`
/// if all four bilinear taps are on the pixel's surface (by a margin), `Some(false)` if none of
/// the 3x3 texels around it is (or it is off screen by more than a pixel), `None` in between.
fn seen_before(
    x: Vec3,
    n: Vec3,
    prev_vp: Mat4,
    prev_pos: &ImageF32,
    prev_nrm: &ImageF32,
    tolerance: f32,
    full_size: (u32, u32),
) -> Option<bool> {
    let clip = prev_vp * x.extend(1.0);
    if clip.w <= 0.0 {
        return Some(false);
    }
    // The full-resolution pixel, then the grid's coordinate (temporal.wgsl).
    let (w, h) = (prev_pos.width as f32, prev_pos.height as f32);
    let full = glam::Vec2::new(
        (clip.x / clip.w * 0.5 + 0.5) * full_size.0 as f32 - 0.5,
        (0.5 - clip.y / clip.w * 0.5) * full_size.1 as f32 - 0.5,
    );
    let factor = full_size.0.div_ceil(prev_pos.width).max(1) as f32;
    let p = (full - (factor / 2.0).floor()) / factor;
    if p.x < -1.5 || p.y < -1.5 || p.x > w + 0.5 || p.y > h + 0.5 {
        return Some(false);
    }
    let on = |qx: i64, qy: i64, tol: f32| -> Option<bool> {
        if qx < 0 || qy < 0 || qx >= prev_pos.width as i64 || qy >= prev_pos.height as i64 {
            return None;
        }
        let i = (qy as u32 * prev_pos.width + qx as u32) as usize;
        let q = Vec4::from_array(prev_pos.data[i]);
        let nq = Vec4::from_array(prev_nrm.data[i]).truncate();
        Some(q.w > 0.5 && n.dot(q.truncate() - x).abs() <= tol && n.dot(nq) >= 0.95)
    };
    let (bx, by) = (p.x.floor() as i64, p.y.floor() as i64);
    let taps: Vec<Option<bool>> = (0..4)
        .map(|k| on(bx + (k & 1), by + (k >> 1), 0.5 * tolerance))
        .collect();
    if taps.iter().all(|t| *t == Some(true)) {
        return Some(true);
    }
    let any_near = (-1..=2)
        .flat_map(|dy| (-1..=2).map(move |dx| (dx, dy)))
        .any(|(dx, dy)| on(bx + dx, by + dy, 2.0 * tolerance) != Some(false));
    (!any_near).then_some(false)
}

fn reprojection_keeps_what_both_frames_see_and_restarts_what_appears() {
    let (s, mut req) = converge(&["denoise.enabled=false"]);
    // Large enough for the parallax of the step below to uncover samples behind the blocks.
    req.size = (256, 192);
    let renderer = s.renderer(&req).expect("renderer");
    let camera = s.scene.camera;
    for _ in 0..4 {
        frame(&s, &renderer, &req, &camera);
    }
    let prev_pos = read(&s, &renderer, "lo.position");
    let prev_nrm = read(&s, &renderer, "lo.normal");
    let prev_vp = view_proj(&s, &req, &camera);
    // A step to the side: the edge of the image and the wall behind the blocks' edges appear.
    let offset = Vec3::new(0.15, 0.0, 0.0) * (camera.target - camera.position).length();
    let moved = Camera {
        position: camera.position + offset,
        target: camera.target + offset,
        ..camera
    };
    let report = frame(&s, &renderer, &req, &moved);
    assert!(report.clock.moved, "the clock saw the move");
    assert_eq!(
        report.clock.index, 4,
        "a camera move keeps the history going"
    );
    let pos = read(&s, &renderer, "lo.position");
    let nrm = read(&s, &renderer, "lo.normal");
    let lengths = lengths(&s, &renderer);
    let diagonal =
        (s.scene.bounds.expect("bounds").max - s.scene.bounds.expect("bounds").min).length();
    let tolerance = 0.01 * diagonal; // temporal.max_distance
    let (mut kept, mut restarted, mut inside_restarts) = (0, 0, 0);
    for (i, (p, nv)) in pos.data.iter().zip(&nrm.data).enumerate() {
        if p[3] < 0.5 {
            continue;
        }
        let x = Vec4::from_array(*p).truncate();
        let n = Vec4::from_array(*nv).truncate();
        match seen_before(x, n, prev_vp, &prev_pos, &prev_nrm, tolerance, req.size) {
            Some(true) => {
                assert_eq!(
                    lengths[i], 5.0,
                    "pixel {i}, seen in both frames, kept its history"
                );
                kept += 1;
            }
            Some(false) => {
                assert_eq!(
                    lengths[i], 1.0,
                    "pixel {i}, new in this frame, starts again"
                );
                restarted += 1;
                let px = i as u32 % pos.width;
                if px > 2 && px + 3 < pos.width {
                    inside_restarts += 1;
                }
            }
            None => {}
        }
    }
    assert!(kept > 1000, "{kept} samples kept their history");
    assert!(restarted > 20, "{restarted} pixels appeared");
    assert!(
        inside_restarts > 0,
        "a disocclusion inside the image (behind a block's edge) restarts too"
    );
}

fn history_resets_on_a_new_renderer_and_a_parameter_but_not_a_light_move_or_the_camera() {
    let (mut s, req) = converge(&[]);
    let camera = s.scene.camera;
    let renderer = s.renderer(&req).expect("renderer");
    for _ in 0..3 {
        frame(&s, &renderer, &req, &camera);
    }
    // A display setting is downstream of the history: no reset.
    let mut exposure = req.clone();
    exposure
        .params
        .set_assignment(&s.graph.loaded.pipeline.parameters, "display.exposure=1.5")
        .expect("valid");
    assert_eq!(frame(&s, &renderer, &exposure, &camera).clock.index, 3);
    // A camera move: no reset.
    let turned = camera.orbited(2.0);
    assert_eq!(frame(&s, &renderer, &req, &turned).clock.index, 4);
    // A parameter the gather reads: reset.
    let mut strength = req.clone();
    strength
        .params
        .set_assignment(&s.graph.loaded.pipeline.parameters, "rsm.strength=2")
        .expect("valid");
    assert_eq!(frame(&s, &renderer, &strength, &turned).clock.index, 0);
    frame(&s, &renderer, &strength, &turned);
    // A light move: no reset (the temporal gradients weigh each pixel's history,
    // light_gradients.rs); with the gradients off every pixel's history is one frame long.
    let Some(Light::Directional(sun)) = s.scene.lights.first_mut() else {
        panic!("the Cornell box is lit by one directional light");
    };
    sun.direction = (sun.direction + Vec3::new(0.1, 0.0, 0.05)).normalize();
    let report = frame(&s, &renderer, &strength, &turned);
    assert_eq!(
        report.clock.index, 2,
        "a light move keeps the history going"
    );
    assert!(report.clock.lights_changed);
    let mut off = strength.clone();
    off.params
        .set_assignment(
            &s.graph.loaded.pipeline.parameters,
            "temporal.gradients=false",
        )
        .expect("valid");
    frame(&s, &renderer, &off, &turned);
    let Some(Light::Directional(sun)) = s.scene.lights.first_mut() else {
        panic!("the Cornell box is lit by one directional light");
    };
    sun.direction = (sun.direction + Vec3::new(0.1, 0.0, 0.05)).normalize();
    let report = frame(&s, &renderer, &off, &turned);
    assert!(report.clock.lights_changed);
    let seen = geometry(&s, &renderer);
    for (len, g) in lengths(&s, &renderer).iter().zip(&seen) {
        if *g {
            assert_eq!(
                *len, 1.0,
                "with the gradients off no pixel keeps its history"
            );
        }
    }
    drop(renderer);
    // A new renderer (a resize, a reload) starts again, though the cache hands it the textures
    // the last one kept its history in.
    for size in [SIZE, (48, 40)] {
        let mut r = req.clone();
        r.size = size;
        let fresh = s.renderer(&r).expect("renderer");
        assert_eq!(frame(&s, &fresh, &r, &camera).clock.index, 0);
        let geometry = geometry(&s, &fresh);
        for (len, g) in lengths(&s, &fresh).iter().zip(&geometry) {
            if *g {
                assert_eq!(
                    *len, 1.0,
                    "a new renderer at {size:?} starts every history again"
                );
            }
        }
    }
}

fn a_still_view_accumulates_to_its_cap_then_runs_nothing() {
    let (s, mut req) = converge(&["temporal.max_history=4"]);
    req.keep_all = false;
    let renderer = s.renderer(&req).expect("renderer");
    let camera = s.scene.camera;
    for i in 0..4 {
        let report = frame(&s, &renderer, &req, &camera);
        assert!(
            report.steps.iter().any(|n| n == "temporal"),
            "frame {i} accumulates"
        );
        assert!(
            report.steps.iter().any(|n| n == "indirect.sun"),
            "frame {i} gathers"
        );
    }
    let report = frame(&s, &renderer, &req, &camera);
    assert!(
        report.steps.is_empty(),
        "a full history runs nothing: {:?}",
        report.steps
    );
    let report = frame(&s, &renderer, &req, &camera.orbited(1.0));
    for pass in [
        "gbuffer",
        "lo_gbuffer",
        "indirect.sun",
        "temporal",
        "atrous.3",
        "upsample",
    ] {
        assert!(
            report.steps.iter().any(|n| n == pass),
            "a camera move runs {pass}"
        );
    }
    for pass in ["shadow.sun", "rsm.sun"] {
        assert!(
            report.skipped.iter().any(|n| n == pass),
            "a camera move leaves {pass}"
        );
    }
}

fn no_history_turns_nan_or_inf_over_200_frames_with_camera_cuts() {
    finite_over_200_frames(&[], &[]);
}

/// The same with the reservoirs reused across pixels and frames and their shadow rays traced:
/// the reused reservoirs (the next frame's history) stay finite too.
fn no_reservoir_turns_nan_or_inf_over_200_frames_with_reuse() {
    let reservoirs = [
        "reused.indirect",
        "reused.reservoir",
        "reused.emitted",
        "reused.vpl",
    ];
    finite_over_200_frames(&["reuse.enabled=true", "rsm.occlusion=true"], &reservoirs);
}

fn finite_over_200_frames(sets: &[&str], more: &[&str]) {
    let s = session(PIPELINE, SCENE);
    // The grid's edges gathered at full resolution too: their history is checked as well.
    let mut all = vec!["rsm.size=32", "rsm.vpl_count=8", "edge.enabled=true"];
    all.extend_from_slice(sets);
    let req = request(&s, (32, 24), &all);
    let renderer = s.renderer(&req).expect("renderer");
    let base = s.scene.camera;
    let inside = Camera {
        // Inside the tall block (millimetres): every pixel sees a back face, near the camera.
        position: Vec3::new(350.0, 150.0, 380.0),
        target: Vec3::new(350.0, 150.0, 600.0),
        ..base
    };
    let mut histories = vec![
        "temporal.lighting",
        "temporal.moments",
        "edge.lighting",
        "indirect.denoised",
    ];
    histories.extend_from_slice(more);
    for i in 0..200u32 {
        let camera = match i / 25 % 4 {
            0 => base.orbited(i as f32 * 0.7),
            1 => base,
            2 => inside,
            _ => base.orbited(180.0 - i as f32),
        };
        frame(&s, &renderer, &req, &camera);
        if i % 10 == 9 {
            assert_finite_resources(&s, &renderer, &histories, i);
        }
    }
}

tests!(Core: [
    accumulation_with_the_filter_off_is_the_mean_of_the_frames,
    a_still_view_accumulates_to_its_cap_then_runs_nothing,
], Gpu: [
    reprojection_keeps_what_both_frames_see_and_restarts_what_appears,
    history_resets_on_a_new_renderer_and_a_parameter_but_not_a_light_move_or_the_camera,
    no_history_turns_nan_or_inf_over_200_frames_with_camera_cuts,
    no_reservoir_turns_nan_or_inf_over_200_frames_with_reuse,
]);
