//! The screen-space interpolation of pipelines/rsm_interpolated.ron on the GPU (lavapipe in CI):
//! the low-res grid is the G-buffer at the sample positions, thresholds of 0 recompute every pixel
//! and give exactly the full-resolution gather, the recompute fraction is monotonic in the
//! thresholds, and the interpolated image stays close to the full one.

use crate::common::{gbuffer, image4, read, request, session};
use bounce_gpu::FrameReport;
use bounce_reference::{Image4, geometry_mask, mean_rgb, relative_rmse};

const PIPELINE: &str = "pipelines/rsm_interpolated.ron";
const SCENE: &str = "assets/scenes/cornell_box.ron";

fn ran(report: &FrameReport, step: &str) -> bool {
    report.steps.iter().any(|s| s == step)
}

/// The share of geometry pixels the mask marks for a full-resolution gather.
fn recomputed(mask: &Image4, geometry: &[bool]) -> f64 {
    let marked = mask
        .data
        .iter()
        .zip(geometry)
        .filter(|(p, g)| **g && p[3] > 0.5)
        .count();
    marked as f64 / geometry.iter().filter(|g| **g).count() as f64
}

fn each_setting_runs_only_its_passes() {
    let s = session(PIPELINE, SCENE);
    let (_, on) = s
        .render(&request(&s, (64, 48), &["rsm.size=32"]))
        .expect("frame renders");
    // With interpolation the full-resolution `indirect` pass gathers only the rejected pixels.
    for step in [
        "interp_gbuffer",
        "indirect_lowres.sun",
        "interpolate",
        "indirect.sun",
        "interp_merge",
    ] {
        assert!(ran(&on, step), "{step} missing from {:?}", on.steps);
    }
    let (_, off) = s
        .render(&request(
            &s,
            (64, 48),
            &["rsm.size=32", "interp.enabled=false"],
        ))
        .expect("frame renders");
    // Without it, the passes of pipelines/rsm.ron and nothing else.
    assert!(ran(&off, "indirect.sun"), "{:?}", off.steps);
    for step in [
        "interp_gbuffer",
        "indirect_lowres.sun",
        "interpolate",
        "interp_merge",
    ] {
        assert!(!ran(&off, step), "{step} ran: {:?}", off.steps);
    }
    assert_eq!(off.steps, crate::common::SEED_STEPS);
    let (_, dark) = s
        .render(&request(
            &s,
            (64, 48),
            &["rsm.size=32", "rsm.enabled=false"],
        ))
        .expect("frame renders");
    assert!(ran(&dark, "clear indirect@start"), "{:?}", dark.steps);
    assert!(
        !ran(&dark, "interpolate") && !ran(&dark, "rsm.sun"),
        "{:?}",
        dark.steps
    );
}

fn the_low_res_grid_is_the_gbuffer_at_the_sample_positions() {
    let s = session(PIPELINE, SCENE);
    // 100x70 at factor 3: a 34x24 grid whose last column and row are clamped to the image.
    let req = request(&s, (100, 70), &["rsm.size=32", "interp.factor=3"]);
    let (renderer, _) = s.render(&req).expect("frame renders");
    let position = read(&s, &renderer, "gbuffer.position");
    let normal = read(&s, &renderer, "gbuffer.normal");
    let lo_position = read(&s, &renderer, "interp.position");
    let lo_normal = read(&s, &renderer, "interp.normal");
    let lo_albedo = read(&s, &renderer, "interp.albedo");
    assert_eq!((lo_position.width, lo_position.height), (34, 24));
    for j in 0..24u32 {
        for i in 0..34u32 {
            let (x, y) = ((i * 3 + 1).min(99), (j * 3 + 1).min(69));
            assert_eq!(
                lo_position.get(i, j),
                position.get(x, y),
                "position ({i}, {j})"
            );
            assert_eq!(lo_normal.get(i, j), normal.get(x, y), "normal ({i}, {j})");
            assert_eq!(lo_albedo.get(i, j), Some([1.0; 4]), "albedo ({i}, {j})");
        }
    }
}

fn thresholds_of_zero_recompute_every_pixel_and_equal_the_full_gather() {
    let s = session(PIPELINE, SCENE);
    for sampler in ["paper", "hammersley"] {
        let common = [
            "rsm.size=64",
            "rsm.vpl_count=16",
            &format!("rsm.sampler={sampler}") as &str,
        ];
        let mut strict = common.to_vec();
        strict.extend(["interp.max_distance=0", "interp.max_angle=0"]);
        let (interp, report) = s
            .render(&request(&s, (96, 64), &strict))
            .expect("frame renders");
        assert!(ran(&report, "interpolate"));
        let mut off = common.to_vec();
        off.push("interp.enabled=false");
        let (full, _) = s
            .render(&request(&s, (96, 64), &off))
            .expect("frame renders");

        let position = image4(read(&s, &full, "gbuffer.position"));
        let geometry: Vec<bool> = position.data.iter().map(|p| p[3] > 0.5).collect();
        let mask = image4(read(&s, &interp, "interp.recompute"));
        assert_eq!(recomputed(&mask, &geometry), 1.0, "{sampler}");
        // Nothing is interpolated: the interpolated image is black everywhere.
        let interpolated = read(&s, &interp, "indirect.interpolated");
        assert!(
            interpolated.data.iter().all(|p| *p == [0.0; 4]),
            "{sampler}"
        );

        let a = read(&s, &interp, "indirect.final");
        let b = read(&s, &full, "indirect");
        assert!(
            b.data.iter().any(|p| p[0] > 0.0),
            "{sampler}: the gather is black"
        );
        // The same shader on the same pixels plus zero: equal to the bit.
        assert_eq!(a.data, b.data, "{sampler}");
    }
}

fn the_recompute_fraction_is_monotonic_in_the_thresholds() {
    let s = session(PIPELINE, SCENE);
    let req = request(&s, (128, 96), &["rsm.size=32", "rsm.vpl_count=4"]);
    // The thresholds are uniforms: one renderer, new parameter values per frame.
    let (renderer, _) = s.render(&req).expect("frame renders");
    let geometry = geometry_mask(&gbuffer(&s, &renderer, "gbuffer"));
    let decls = &s.graph.loaded.pipeline.parameters;
    let fraction = |sets: &[String]| {
        let mut inputs = s.frame_inputs(&req).expect("inputs");
        for set in sets {
            inputs
                .params
                .set_assignment(decls, set)
                .expect("valid parameter");
        }
        renderer.render(&s.gpu, &inputs).expect("frame renders");
        recomputed(&image4(read(&s, &renderer, "interp.recompute")), &geometry)
    };
    let series = |name: &str, values: &[f64], fixed: &[&str]| -> Vec<f64> {
        values
            .iter()
            .map(|v| {
                let mut sets: Vec<String> = fixed.iter().map(|f| f.to_string()).collect();
                sets.push(format!("{name}={v}"));
                fraction(&sets)
            })
            .collect()
    };
    let by_distance = series(
        "interp.max_distance",
        &[0.0, 0.0003, 0.001, 0.003, 0.01, 0.03, 0.1, 1.0],
        &["interp.max_angle=25"],
    );
    let by_angle = series(
        "interp.max_angle",
        &[0.0, 1.0, 5.0, 15.0, 25.0, 45.0, 90.0, 180.0],
        &["interp.max_distance=0.01"],
    );
    let by_min = series(
        "interp.min_samples",
        &[1.0, 2.0, 3.0, 4.0],
        &["interp.max_distance=0.01", "interp.max_angle=25"],
    );
    for (name, values) in [("distance", &by_distance), ("angle", &by_angle)] {
        assert!(
            values.windows(2).all(|w| w[1] <= w[0]),
            "{name}: not non-increasing: {values:?}"
        );
        assert_eq!(
            values[0], 1.0,
            "{name}: a zero threshold rejects everything"
        );
        assert!(
            values[values.len() - 1] < 0.5 * values[0],
            "{name}: {values:?}"
        );
    }
    assert!(
        by_min.windows(2).all(|w| w[1] >= w[0]),
        "min_samples: not non-decreasing: {by_min:?}"
    );
    // Edges and corners exist in the Cornell box: the defaults recompute some pixels, not most.
    let default = by_min[2];
    assert!(default > 0.0 && default < 0.4, "default fraction {default}");
}

fn the_interpolated_image_is_close_to_the_full_gather() {
    let s = session(PIPELINE, SCENE);
    // The seed's world radius (25 texels at 256) at 128. The full gather of a coarse map has
    // texel-scale ripples where receivers are near the lit surfaces (the walls above the floor);
    // a quarter-resolution grid of this small image cannot follow them, so the bound is loose:
    // the test of the exact rule is `the_interpolation_follows_its_rule_pixel_by_pixel`.
    let sets = ["rsm.size=128", "rsm.sampler=full", "rsm.radius=12.5"];
    let (interp, _) = s
        .render(&request(&s, (256, 192), &sets))
        .expect("frame renders");
    let mut off = sets.to_vec();
    off.push("interp.enabled=false");
    let (full, _) = s
        .render(&request(&s, (256, 192), &off))
        .expect("frame renders");
    let mask = geometry_mask(&gbuffer(&s, &full, "gbuffer"));
    let a = image4(read(&s, &interp, "indirect.final"));
    let b = image4(read(&s, &full, "indirect"));
    let rmse = relative_rmse(&a, &b, &mask).expect("same sizes");
    let (ma, mb) = (
        mean_rgb(&a, &mask).expect("geometry"),
        mean_rgb(&b, &mask).expect("geometry"),
    );
    let fraction = recomputed(&image4(read(&s, &interp, "interp.recompute")), &mask);
    eprintln!(
        "interpolated vs full: relative RMSE {rmse:.4}, means {ma:?} vs {mb:?}, recomputed {fraction:.3}"
    );
    assert!(rmse < 0.12, "relative RMSE {rmse}");
    for c in 0..3 {
        assert!(
            (ma[c] / mb[c] - 1.0).abs() < 0.01,
            "mean {c}: {ma:?} vs {mb:?}"
        );
    }
    assert!(fraction > 0.01 && fraction < 0.3, "recomputed {fraction}");
    // Background stays black, geometry has alpha 1 exactly once (interpolated or recomputed).
    for (p, g) in a.data.iter().zip(&mask) {
        assert_eq!(p[3], if *g { 1.0 } else { 0.0 });
    }
}

/// The rule of interpolate.wgsl on the CPU, from the read-back G-buffer and low-res grid:
/// `Some(rho * sum(w L) / sum(w))` for an interpolated pixel, `None` for a recomputed one.
fn interpolate_cpu(
    full: &bounce_reference::GBuffer,
    lo: &bounce_reference::GBuffer,
    lo_indirect: &Image4,
    x: u32,
    y: u32,
    (f, max_distance, max_angle, min_samples): (i32, f32, f32, i32),
    diagonal: f32,
) -> Option<[f32; 3]> {
    let span = |p: i32, lo_size: i32, full_size: i32| {
        let half = f / 2;
        let u = p - half;
        let i0 = (if u < 0 { 0 } else { u / f }).clamp(0, lo_size - 1);
        let i1 = (i0 + 1).min(lo_size - 1);
        let (s0, s1) = (
            (i0 * f + half).min(full_size - 1),
            (i1 * f + half).min(full_size - 1),
        );
        let t = if s1 > s0 {
            ((p - s0) as f32 / (s1 - s0) as f32).clamp(0.0, 1.0)
        } else {
            0.0
        };
        (i0, i1, t)
    };
    let get = |image: &Image4, x: i32, y: i32| image.get(x as u32, y as u32).expect("in range");
    let position = get(&full.position, x as i32, y as i32);
    let n = glam::Vec4::from(get(&full.normal, x as i32, y as i32)).truncate();
    let rho = glam::Vec4::from(get(&full.albedo, x as i32, y as i32)).truncate();
    let p = glam::Vec4::from(position).truncate();
    let (sx, sy) = (
        span(x as i32, lo.width() as i32, full.width() as i32),
        span(y as i32, lo.height() as i32, full.height() as i32),
    );
    let corners = [(sx.0, sy.0), (sx.1, sy.0), (sx.0, sy.1), (sx.1, sy.1)];
    let weights = [
        (1.0 - sx.2) * (1.0 - sy.2),
        sx.2 * (1.0 - sy.2),
        (1.0 - sx.2) * sy.2,
        sx.2 * sy.2,
    ];
    let min_cos = (max_angle * (std::f32::consts::PI / 180.0)).cos();
    let (mut count, mut weight_sum, mut sum) = (0, 0.0f32, glam::Vec3::ZERO);
    for (&(cx, cy), &w) in corners.iter().zip(&weights) {
        let xk = glam::Vec4::from(get(&lo.position, cx, cy));
        let nk = glam::Vec4::from(get(&lo.normal, cx, cy)).truncate();
        if xk.w > 0.5
            && n.dot(xk.truncate() - p).abs() < max_distance * diagonal
            && n.dot(nk) > min_cos
        {
            count += 1;
            weight_sum += w;
            sum += w * glam::Vec4::from(get(lo_indirect, cx, cy)).truncate();
        }
    }
    (count >= min_samples && weight_sum > 1e-6).then(|| (rho * (sum / weight_sum)).to_array())
}

fn the_interpolation_follows_its_rule_pixel_by_pixel() {
    let s = session(PIPELINE, SCENE);
    // A size the factor does not divide, a factor other than the default, looser thresholds.
    let sets = [
        "rsm.size=64",
        "rsm.sampler=hammersley",
        "rsm.vpl_count=8",
        "interp.factor=3",
        "interp.max_distance=0.02",
        "interp.max_angle=40",
        "interp.min_samples=2",
    ];
    let req = request(&s, (110, 70), &sets);
    let (renderer, _) = s.render(&req).expect("frame renders");
    let (full, lo) = (
        gbuffer(&s, &renderer, "gbuffer"),
        gbuffer(&s, &renderer, "interp"),
    );
    let lo_indirect = image4(read(&s, &renderer, "indirect.lowres"));
    let interpolated = image4(read(&s, &renderer, "indirect.interpolated"));
    let mask = image4(read(&s, &renderer, "interp.recompute"));
    let bounds = s.scene.bounds.expect("the scene has bounds");
    let diagonal = (bounds.max - bounds.min).length();
    let (mut checked, mut disagree, mut interp_count) = (0, 0, 0);
    for y in 0..70 {
        for x in 0..110 {
            let k = (y * 110 + x) as usize;
            if !bounce_reference::is_geometry(full.position.data[k][3]) {
                assert_eq!(interpolated.data[k], [0.0; 4]);
                assert_eq!(mask.data[k][3], 0.0);
                continue;
            }
            checked += 1;
            let cpu = interpolate_cpu(&full, &lo, &lo_indirect, x, y, (3, 0.02, 40.0, 2), diagonal);
            let gpu_recomputes = mask.data[k][3] > 0.5;
            match cpu {
                _ if cpu.is_some() == gpu_recomputes => disagree += 1,
                Some(value) => {
                    interp_count += 1;
                    for (c, &b) in value.iter().enumerate() {
                        let a = interpolated.data[k][c];
                        assert!(
                            (a - b).abs() <= 1e-5 * b.abs().max(1e-6),
                            "pixel ({x}, {y}) channel {c}: GPU {a}, CPU {b}"
                        );
                    }
                    assert_eq!(interpolated.data[k][3], 1.0);
                }
                None => assert_eq!(interpolated.data[k], [0.0; 4], "pixel ({x}, {y})"),
            }
        }
    }
    // A test sitting exactly on a threshold may round either way; nothing more.
    assert!(
        disagree * 1000 <= checked,
        "{disagree} of {checked} decisions differ"
    );
    assert!(
        interp_count * 2 > checked,
        "only {interp_count} of {checked} interpolated"
    );
}

/// A point light goes through the same interpolation: its direction-space gather runs on the
/// low-res grid and on the rejected pixels, and the result is finite, lit, and close to gathering
/// every pixel.
fn point_lights_are_interpolated_too() {
    let s = session(PIPELINE, "assets/scenes/cornell_box_point.ron");
    // `whole` (every texel of the six faces): no sampling noise, so what differs is the
    // interpolation alone.
    let sets = ["rsm.size=32", "rsm.sampler=whole"];
    let (interp, on) = s
        .render(&request(&s, (128, 96), &sets))
        .expect("frame renders");
    for step in [
        "indirect_lowres.bulb",
        "interpolate",
        "indirect.bulb",
        "interp_merge",
    ] {
        assert!(ran(&on, step), "{step} missing from {:?}", on.steps);
    }
    let mut off_sets = sets.to_vec();
    off_sets.push("interp.enabled=false");
    let (full, off) = s
        .render(&request(&s, (128, 96), &off_sets))
        .expect("frame renders");
    assert!(!ran(&off, "interpolate"), "{:?}", off.steps);
    let mask = geometry_mask(&gbuffer(&s, &full, "gbuffer"));
    let a = image4(read(&s, &interp, "indirect.final"));
    let b = image4(read(&s, &full, "indirect"));
    assert!(
        a.data.iter().all(|p| p.iter().all(|v| v.is_finite())),
        "the interpolated indirect light is finite"
    );
    let mb = mean_rgb(&b, &mask).expect("geometry");
    assert!(mb.iter().all(|m| *m > 0.0), "black: {mb:?}");
    let rmse = relative_rmse(&a, &b, &mask).expect("same sizes");
    eprintln!("point light, interpolated vs every pixel gathered: relative RMSE {rmse:.4}");
    // The directional light's bound (the_interpolated_image_is_close_to_the_full_gather); measured 0.040.
    assert!(rmse < 0.12, "relative RMSE {rmse}");
}

tests!(Gpu: [
    each_setting_runs_only_its_passes,
    the_low_res_grid_is_the_gbuffer_at_the_sample_positions,
    thresholds_of_zero_recompute_every_pixel_and_equal_the_full_gather,
    the_recompute_fraction_is_monotonic_in_the_thresholds,
    the_interpolated_image_is_close_to_the_full_gather,
    the_interpolation_follows_its_rule_pixel_by_pixel,
    point_lights_are_interpolated_too,
]);
