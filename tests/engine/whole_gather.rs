//! The `whole` gather, the converged reference the sweep and the docs compare with, does not
//! depend on the map's size: for every light kind the mean indirect light at RSM 64², 128² and
//! 256² are within 1% of one another. On llvmpipe a loop over every texel stopped after 65535
//! iterations, so the point light's cube (6 x 256² texels) kept an eighth of its light
//! (lib/gather.wgsl's WHOLE_SPAN).
//!
//! The 1/d² clamp is held at one world distance (`rsm.clamp_k` = size / 64: a texel of the 64²
//! map). Its radius is `rsm.clamp_k` texels, so at the default k = 1 a coarser map clamps a
//! wider neighbourhood of each VPL and keeps less of the light: that is the clamp's doing, not
//! the gather's (docs/rendering.md#the-whole-gather-and-the-maps-size).

use crate::common::{read, request, session};

const SIZES: [u32; 3] = [64, 128, 256];

/// The mean of the indirect light over the pixels that see geometry, with the whole gather at
/// `rsm.size=size` and the clamp of a 64² map's texel.
fn whole_mean(scene: &str, size: u32) -> f64 {
    let s = session("pipelines/rsm.ron", scene);
    let sets = [
        "rsm.sampler=whole".to_owned(),
        format!("rsm.size={size}"),
        format!("rsm.clamp_k={}", size / SIZES[0]),
    ];
    let sets: Vec<&str> = sets.iter().map(String::as_str).collect();
    let (renderer, _) = s
        .render(&request(&s, (64, 36), &sets))
        .expect("the whole gather renders");
    let indirect = read(&s, &renderer, "indirect");
    let position = read(&s, &renderer, "gbuffer.position");
    let (mean, pixels) = crate::common::mean_over_geometry(&indirect, &position);
    assert!(pixels > 500, "{scene}: the view sees the scene");
    mean
}

fn the_whole_gather_does_not_depend_on_the_map_size() {
    for scene in [
        "assets/scenes/cornell_box.ron",
        "assets/scenes/cornell_box_spot.ron",
        "assets/scenes/cornell_box_point.ron",
    ] {
        let means = SIZES.map(|size| whole_mean(scene, size));
        assert!(means[0] > 0.0, "{scene}: the bounce is not black");
        for (size, mean) in SIZES.iter().zip(&means) {
            eprintln!(
                "{scene}: RSM {size}²: {:.4} of the light at 256²",
                mean / means[2]
            );
        }
        let (low, high) = means
            .iter()
            .fold((f64::MAX, f64::MIN), |(l, h), m| (l.min(*m), h.max(*m)));
        assert!(
            high / low <= 1.01,
            "{scene}: the whole gather's mean at 64², 128², 256² is {means:?}, {:.2}% apart",
            100.0 * (high / low - 1.0)
        );
    }
}

tests!(Core: [the_whole_gather_does_not_depend_on_the_map_size]);
