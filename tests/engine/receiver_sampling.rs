//! The default pipeline's samplers that follow the receiver (docs/converging.md#sampling-that-follows-the-receiver):
//! the `map` sampler with squares around the receiver's own texel for a cube as for a map, and
//! with the light's importance (shaders/rsm_importance*.wgsl) as one more strategy; and the
//! optional spatiotemporal reuse of the grid's reservoirs (shaders/reuse.wgsl). Each must leave
//! the accumulated gather unbiased: its mean over many frames is the whole map's (the `whole`
//! sampler on the same grid), for every light kind; and the importance must put nothing where
//! the map faces away from every receiver.

use crate::common::{assert_finite_resources, read, request, session};
use bounce::session::Session;
use bounce_gpu::{ImageF32, Renderer};

const PIPELINE: &str = "pipelines/converge.ron";
const SIZE: (u32, u32) = (128, 96);
/// The grid's accumulation alone: no filter, no full-resolution edges.
const PLAIN: [&str; 3] = ["denoise.enabled=false", "edge.enabled=false", "rsm.size=64"];

/// `temporal.lighting` (the grid's accumulated lighting: the mean of all its frames) after
/// `frames` frames with `sets`.
fn accumulated(s: &Session, sets: &[&str], frames: u32) -> (Renderer, ImageF32) {
    let history = format!("temporal.max_history={frames}");
    let mut all = PLAIN.to_vec();
    all.push(&history);
    all.extend_from_slice(sets);
    let req = request(s, SIZE, &all);
    let renderer = s.renderer(&req).expect("renderer");
    let inputs = s.frame_inputs(&req).expect("frame inputs");
    for _ in 0..frames {
        renderer.render(&s.gpu, &inputs).expect("the frame renders");
    }
    let lighting = read(s, &renderer, "temporal.lighting");
    (renderer, lighting)
}

/// (mean(test) / mean(reference), relative RMSE) over the reference's lit grid samples.
fn against(test: &ImageF32, reference: &ImageF32) -> (f64, f64) {
    let (mut t, mut r, mut e2, mut r2) = (0.0, 0.0, 0.0, 0.0);
    for (a, b) in test.data.iter().zip(&reference.data) {
        if b[3] <= 0.0 {
            continue;
        }
        for c in 0..3 {
            let (a, b) = (f64::from(a[c]), f64::from(b[c]));
            t += a;
            r += b;
            e2 += (a - b) * (a - b);
            r2 += b * b;
        }
    }
    assert!(r > 0.0, "the reference has indirect light");
    (t / r, (e2 / r2).sqrt())
}

/// The sampler's mean over `frames` frames against the whole map's, per scene, and, with
/// `max_rmse`, how close the accumulation came.
fn unbiased_on(scenes: &[&str], sets: &[&str], frames: u32, max_rmse: Option<f64>) {
    for scene in scenes {
        let s = session(PIPELINE, scene);
        // The exact sum on the same grid (the reference never resamples: one frame of reuse
        // would give it one sample's colour).
        let (_, reference) = accumulated(&s, &["rsm.sampler=whole"], 1);
        let (renderer, test) = accumulated(&s, sets, frames);
        let (ratio, rmse) = against(&test, &reference);
        eprintln!("{scene} {sets:?}: mean {ratio:.4} of the whole map's, relative RMSE {rmse:.4}");
        assert!(
            (ratio - 1.0).abs() < 0.02,
            "{scene} {sets:?}: the mean of {frames} frames is {ratio} of the whole map's"
        );
        if let Some(max) = max_rmse {
            assert!(
                rmse < max,
                "{scene} {sets:?}: {rmse} from the whole map after {frames} frames"
            );
        }
        assert_finite_resources(
            &s,
            &renderer,
            &["temporal.lighting", "indirect.lowres"],
            frames,
        );
    }
}

const EVERY_KIND: [&str; 4] = [
    "assets/scenes/cornell_box.ron",
    "assets/scenes/cornell_box_spot.ron",
    "assets/scenes/cornell_box_point.ron",
    "assets/scenes/cornell_box_mixed.ron",
];

fn the_default_sampler_converges_to_the_whole_map_for_every_light_kind() {
    unbiased_on(&EVERY_KIND, &[], 96, Some(0.15));
}

/// Unbiased, not close: a pixel keeps its chosen sample across frames, so its frames are
/// correlated and their mean converges far slower than the default's (docs/converging.md).
/// Hence the longer run, with a history of one frame's candidates (still resampled every frame,
/// with the neighbours') so that the image's mean settles within the run.
fn reuse_is_unbiased_for_every_light_kind() {
    unbiased_on(
        &EVERY_KIND,
        &["reuse.enabled=true", "reuse.history=1"],
        256,
        None,
    );
}

/// The importance of every light with indirect light (`rsm.L.importance`: inclusive sums of the
/// clusters' probabilities, four to a texel) is a distribution: non-decreasing, ending at exactly 1.
fn the_importance_is_a_distribution_for_every_light_kind() {
    let mut checked = 0;
    for scene in [
        "assets/scenes/cornell_box_mixed.ron",
        "assets/scenes/cornell_box_point.ron",
    ] {
        let s = session(PIPELINE, scene);
        let (renderer, _) = accumulated(&s, &[], 2);
        for light in s.scene.lights.iter().filter(|l| l.indirect()) {
            let name = format!("rsm.{}.importance", light.name());
            let cdf: Vec<f32> = read(&s, &renderer, &name)
                .data
                .iter()
                .flat_map(|p| p.iter().copied())
                .collect();
            assert_eq!(cdf.len(), 64, "{name}: 8 x 8 clusters, four to a texel");
            assert!(
                cdf.windows(2).all(|w| w[1] >= w[0] - 1e-6),
                "{name}: the sums never decrease"
            );
            assert_eq!(cdf[63], 1.0, "{name}: the last sum is 1");
            assert!(cdf[0] >= 0.0, "{name}: no negative probability");
            checked += 1;
        }
    }
    assert_eq!(checked, 3, "a sun, a spot and a point light");
}

tests!(Core: [
    the_default_sampler_converges_to_the_whole_map_for_every_light_kind,
    the_importance_is_a_distribution_for_every_light_kind,
], Gpu: [
    reuse_is_unbiased_for_every_light_kind,
]);
