//! The `whole` gather, the converged reference the sweep and the docs compare with, does not
//! depend on the map's size: every light kind's mean indirect light at RSM 128² and 256² agree.
//! On llvmpipe a loop over every texel stopped after 65535 iterations, so the point light's
//! cube (6 x 256² texels) kept an eighth of its light (lib/gather.wgsl's WHOLE_SPAN).

use crate::common::{read, request, session};

/// The mean of the indirect light over the pixels that see geometry, with the whole gather at
/// `rsm.size=size`.
fn whole_mean(scene: &str, size: u32) -> f64 {
    let s = session("pipelines/rsm.ron", scene);
    let sets = ["rsm.sampler=whole".to_owned(), format!("rsm.size={size}")];
    let sets: Vec<&str> = sets.iter().map(String::as_str).collect();
    let (renderer, _) = s
        .render(&request(&s, (32, 18), &sets))
        .expect("the whole gather renders");
    let indirect = read(&s, &renderer, "indirect");
    let position = read(&s, &renderer, "gbuffer.position");
    let (mut sum, mut pixels) = (0.0, 0usize);
    for (p, x) in indirect.data.iter().zip(&position.data) {
        if x[3] > 0.5 {
            sum += f64::from(p[0] + p[1] + p[2]);
            pixels += 1;
        }
    }
    assert!(pixels > 100, "{scene}: the view sees the scene");
    sum / pixels as f64
}

fn the_whole_gather_does_not_depend_on_the_map_size() {
    for scene in [
        "assets/scenes/cornell_box.ron",
        "assets/scenes/cornell_box_spot.ron",
        "assets/scenes/cornell_box_point.ron",
    ] {
        let (coarse, fine) = (whole_mean(scene, 128), whole_mean(scene, 256));
        assert!(coarse > 0.0, "{scene}: the bounce is not black");
        let ratio = fine / coarse;
        assert!(
            (0.97..=1.03).contains(&ratio),
            "{scene}: the whole gather at 256² has {ratio:.4} of its light at 128²"
        );
    }
}

tests!(Core: [the_whole_gather_does_not_depend_on_the_map_size]);
