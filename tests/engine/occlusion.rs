//! The visibility of the pixel lights (`rsm.occlusion`: shaders/occlusion.wgsl, one shadow ray per
//! pixel to a VPL its lights' reservoir drew) against the CPU reference with exact visibility
//! (bounce-reference's `with_visibility`: every VPL-receiver segment tested against the scene's
//! triangles). The GPU's traversal decides each ray as bounce-bvh's does; off, the seed's gather
//! passes through untouched; on the converging pipeline's grid the accumulated frames reach the
//! exact whole-map reference, for the sun-lit box and the point-lit closed box, where the gather
//! without visibility does not.

use crate::common::maps::{light_space, read_maps, scene_bvh};
use crate::common::{gbuffer, image4, read, request, session};
use crate::hard_common::{self, Frame, cornell, scaled, with_camera, with_light};
use bounce::session::Session;
use bounce_gpu::Renderer;
use bounce_reference::{
    GatherParams, Gatherer, Image4, LightSpace, Rsm, geometry_mask, mean_rgb, relative_rmse,
};
use bounce_scene::Camera;
use glam::Vec3;

const SUN: &str = "assets/scenes/cornell_box.ron";
const POINT_CLOSED: &str = "assets/scenes/cornell_box_point_closed.ron";
const MIXED: &str = "assets/scenes/cornell_box_mixed.ron";

/// The maps of every light with indirect light, as the CPU reference takes them
/// (common::maps::light_space).
fn all_light_maps(
    s: &Session,
    renderer: &Renderer,
    req: &bounce::session::FrameRequest,
) -> Vec<(Rsm, LightSpace)> {
    let inputs = s.frame_inputs(req).expect("inputs");
    s.scene
        .lights
        .iter()
        .zip(&inputs.lights)
        .filter(|(l, _)| l.indirect())
        .map(|(l, input)| light_maps(s, renderer, l.name(), input))
        .collect()
}

fn light_maps(
    s: &Session,
    renderer: &Renderer,
    name: &str,
    light: &bounce_gpu::LightInput,
) -> (Rsm, LightSpace) {
    let mut maps = read_maps(s, renderer, name, "flux");
    let space = light_space(light, &mut maps);
    (maps, space)
}

/// The seed's pipeline, one frame: where the ray to the reservoir's VPL is blocked (bounce-bvh's
/// f32 test, the algorithm shaders/lib/bvh.wgsl runs), the pass takes the sample's share away;
/// elsewhere it leaves the gather as it is, bit for bit. Every pixel agrees but for rays within
/// rounding of an edge.
fn each_shadow_ray_is_decided_as_the_cpu_decides_it() {
    let s = session("pipelines/rsm.ron", SUN);
    let bvh = scene_bvh(&s);
    let req = request(&s, (160, 120), &["rsm.occlusion=true", "rsm.size=64"]);
    let (renderer, _) = s.render(&req).expect("frame renders");
    let position = read(&s, &renderer, "gbuffer.position");
    let indirect = read(&s, &renderer, "indirect");
    let visible = read(&s, &renderer, "indirect.visible");
    let reservoir = read(&s, &renderer, "reservoir");
    let emitted = read(&s, &renderer, "reservoir.emitted");
    let (mut rays, mut blocked, mut disagree) = (0, 0, 0);
    for i in 0..position.data.len() {
        let (x, r) = (position.data[i], reservoir.data[i]);
        if !(x[3] > 0.5 && r[3] > 0.0) {
            assert_eq!(
                visible.data[i], indirect.data[i],
                "pixel {i}: no ray, no change"
            );
            continue;
        }
        rays += 1;
        let occluded = bvh.occluded(Vec3::new(r[0], r[1], r[2]), Vec3::new(x[0], x[1], x[2]));
        // The sample's colour: its VPL's light per unit of luminance (lib/reservoir.wgsl).
        let e = emitted.data[i];
        let luminance = 0.2126 * e[0] + 0.7152 * e[1] + 0.0722 * e[2];
        let expected: [f32; 3] = std::array::from_fn(|c| {
            if occluded {
                indirect.data[i][c] - e[c] / luminance * r[3]
            } else {
                indirect.data[i][c]
            }
        });
        blocked += usize::from(occluded);
        let off = (0..3).any(|c| {
            let tolerance = 1e-4 * indirect.data[i][c].abs().max(1e-6);
            (visible.data[i][c] - expected[c]).abs() > tolerance
        });
        disagree += usize::from(off);
    }
    eprintln!("{rays} shadow rays, {blocked} blocked on the CPU, {disagree} decided otherwise");
    assert!(rays > 10_000, "only {rays} pixels traced a ray");
    // About 4% of the rays in the open box (most VPLs see most receivers).
    assert!(
        blocked >= 100,
        "only {blocked} of {rays} rays are blocked in the box"
    );
    assert!(
        disagree * 1000 <= rays,
        "{disagree} of {rays} rays decided otherwise"
    );
}

/// Off, `occlusion` and the gather that draws its samples are culled: the composite reads the
/// seed's gather itself, and no reservoir texture is allocated.
fn off_the_gather_passes_through_and_no_sample_is_drawn() {
    let s = session("pipelines/rsm.ron", SUN);
    let req = request(&s, (96, 64), &["rsm.size=64"]);
    let (renderer, report) = s.render(&req).expect("frame renders");
    assert!(
        !report.steps.iter().any(|t| t == "occlusion"),
        "occlusion ran while off"
    );
    assert_eq!(
        read(&s, &renderer, "indirect.visible").data,
        read(&s, &renderer, "indirect").data
    );
    // The seed's gather runs, and no reservoir exists.
    assert!(
        report.steps.iter().any(|t| t == "indirect.sun"),
        "{:?}",
        report.steps
    );
    for name in ["reservoir", "reservoir.emitted"] {
        assert!(
            renderer.read(&s.gpu, name).is_err(),
            "`{name}` is allocated with occlusion off"
        );
    }
}

/// A still view does not flicker: the seed's pipeline draws the same samples and rays every frame
/// (its random numbers depend on the pixel and the light), and the converging pipeline's image
/// stands still once its history is full (its frames run nothing).
fn a_still_view_does_not_flicker() {
    let s = session("pipelines/rsm.ron", SUN);
    let req = request(&s, (64, 48), &["rsm.occlusion=true", "rsm.size=48"]);
    let renderer = s.renderer(&req).expect("renderer");
    let inputs = s.frame_inputs(&req).expect("inputs");
    let mut images = Vec::new();
    for _ in 0..2 {
        renderer
            .render_full(&s.gpu, &inputs)
            .expect("frame renders");
        images.push(read(&s, &renderer, "indirect.visible").data);
    }
    assert_eq!(
        images[0], images[1],
        "the seed's pipeline changed at a standstill"
    );
    let s = session("pipelines/converge.ron", SUN);
    let req = request(
        &s,
        (64, 48),
        &[
            "rsm.occlusion=true",
            "rsm.size=48",
            "temporal.max_history=4",
        ],
    );
    let renderer = s.renderer(&req).expect("renderer");
    let inputs = s.frame_inputs(&req).expect("inputs");
    let mut outputs = Vec::new();
    for _ in 0..6 {
        let report = renderer.render(&s.gpu, &inputs).expect("frame renders");
        outputs.push((report.steps.len(), read(&s, &renderer, "output").data));
    }
    // Frames 5 and 6: the history is full, nothing runs, the image is the same.
    assert_eq!(outputs[4].0, 0, "a frame after the cap ran steps");
    assert_eq!(outputs[4].1, outputs[3].1);
    assert_eq!(outputs[5].1, outputs[3].1);
}

/// pipelines/converge.ron on its grid (white albedo: the lighting), `frames` frames accumulated
/// with the filter off, against the whole map with and without exact visibility on the grid's
/// G-buffer. Returns (on vs exact, off vs exact, on's mean / exact's).
fn accumulated_against_exact(scene: &str, extra: &[&str], frames: u32) -> (f64, f64, f64) {
    let s = session("pipelines/converge.ron", scene);
    let bvh = scene_bvh(&s);
    let history = format!("temporal.max_history={frames}");
    let mut results = Vec::new();
    let mut exact: Option<(Image4, Vec<bool>)> = None;
    let clamped = !extra.contains(&"rsm.clamp_k=0");
    for occlusion in ["rsm.occlusion=true", "rsm.occlusion=false"] {
        let mut sets = vec![
            occlusion,
            "denoise.enabled=false",
            "rsm.size=48",
            history.as_str(),
        ];
        sets.extend_from_slice(extra);
        let req = request(&s, (96, 64), &sets);
        let renderer = s.renderer(&req).expect("renderer");
        let inputs = s.frame_inputs(&req).expect("inputs");
        for _ in 0..frames {
            renderer.render(&s.gpu, &inputs).expect("frame renders");
        }
        let lighting = image4(read(&s, &renderer, "temporal.lighting"));
        let (reference, mask) = exact.get_or_insert_with(|| {
            let g = gbuffer(&s, &renderer, "lo");
            let params = GatherParams::whole(if clamped { 1.0 } else { 0.0 });
            // The lights' references add up.
            let mut sum: Option<Image4> = None;
            for (rsm, light) in all_light_maps(&s, &renderer, &req) {
                let gatherer = Gatherer::new(&rsm, &light, &params)
                    .expect("reference inputs")
                    .with_visibility(&bvh);
                let image = gatherer.image(&g).expect("reference image");
                match &mut sum {
                    None => sum = Some(image),
                    Some(total) => total.add_rgb(&image),
                }
            }
            (sum.expect("a light with indirect light"), geometry_mask(&g))
        });
        let mut rgb = lighting.clone();
        for p in &mut rgb.data {
            p[3] = 1.0;
        }
        let rmse = relative_rmse(&rgb, reference, mask).expect("sizes");
        let total = |image: &Image4| mean_rgb(image, mask).expect("geometry").iter().sum::<f64>();
        let ratio = total(&rgb) / total(reference);
        eprintln!("{scene} {occlusion}: {rmse:.4} from exact visibility, mean ratio {ratio:.4}");
        results.push((rmse, ratio));
    }
    (results[0].0, results[1].0, results[0].1)
}

/// 256 accumulated frames with visibility within 5% of the exact reference and unbiased (mean
/// within 2%), and the gather without it more than twice as far.
fn assert_converges_to_exact_visibility(scene: &str, extra: &[&str]) {
    let (on, off, ratio) = accumulated_against_exact(scene, extra, 256);
    assert!(on < 0.05, "visibility on: {on} from the exact reference");
    assert!(
        off > 2.0 * on,
        "off ({off}) is not measurably worse than on ({on})"
    );
    assert!(
        (ratio - 1.0).abs() < 0.02,
        "visibility on: mean {ratio} of the exact"
    );
}

fn the_sun_lit_box_converges_to_exact_visibility() {
    assert_converges_to_exact_visibility(SUN, &[]);
}

fn the_point_lit_closed_box_converges_to_exact_visibility() {
    // Unclamped on both sides (see all_light_maps).
    assert_converges_to_exact_visibility(POINT_CLOSED, &["rsm.clamp_k=0"]);
}

/// A sun and a spot light: one ray per pixel for both, to a sample of their merged reservoir,
/// converges to the sum of their exact references (the merge draws each light in proportion to
/// its share, without bias).
fn two_lights_share_one_ray_without_bias() {
    assert_converges_to_exact_visibility(MIXED, &["rsm.clamp_k=0"]);
}

/// One frame of the seed's pipeline with rsm.occlusion in a hard case: nothing non-finite in any
/// texture (the reservoirs included), and each pixel's shadow ray either left the gather as it
/// was or took away exactly its luminance (the estimator's two outcomes, lib/reservoir.wgsl).
/// Returns the fraction of the geometry pixels whose ray was blocked.
fn hard_case(frame: &Frame) -> f64 {
    frame.assert_finite();
    let (unoccluded, visible) = (frame.image("indirect"), frame.image("indirect.visible"));
    let lum = |p: [f32; 4]| 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2];
    let (mut blocked, mut lit) = (0usize, 0usize);
    for i in (0..frame.pixels()).filter(|&i| frame.is_geometry(i)) {
        let (u, v) = (lum(unoccluded.data[i]), lum(visible.data[i]));
        if u <= 0.0 {
            continue;
        }
        lit += 1;
        let tolerance = 1e-3 * u;
        if (v - u).abs() <= tolerance {
            continue;
        }
        assert!(
            v.abs() <= tolerance,
            "{}: pixel {i}: luminance {v:e} is neither the gather's {u:e} nor 0",
            frame.case
        );
        blocked += 1;
    }
    assert!(
        lit > 100,
        "{}: only {lit} pixels receive indirect light",
        frame.case
    );
    blocked as f64 / lit as f64
}

/// The hard-case suite's stability cases with the VPLs' visibility on (tests/engine/hard_*.rs
/// has them without): the 1/d^2 corner unclamped, grazing light, a camera inside a block, and
/// the box at 1e-3 and 1e5 times its size, which block the same share of the rays; a spot light,
/// and a spot, a point and a directional light together; three bounces at the scales and in
/// grazing light.
fn the_hard_cases_stay_stable_with_occlusion_on() {
    const SIZE: (u32, u32) = (64, 48);
    let on = [
        "rsm.occlusion=true",
        "rsm.size=48",
        "rsm.sampler=map",
        "rsm.vpl_count=64",
    ];
    let frame = |scene, case: &str, extra: &[&str]| {
        let s = hard_common::session(scene);
        let mut sets = on.to_vec();
        sets.extend_from_slice(extra);
        hard_common::render(&s, case, SIZE, &sets)
    };
    let base = hard_case(&frame(cornell(), "occlusion_box", &[]));
    eprintln!("occlusion_box: {:.1}% of the rays blocked", 100.0 * base);
    assert!(base > 0.0, "no ray is blocked in the box");
    for factor in [1e-3f32, 1e5] {
        let case = format!("occlusion_scale_{factor:e}");
        let share = hard_case(&frame(scaled(cornell(), factor), &case, &[]));
        eprintln!("{case}: {:.1}% of the rays blocked", 100.0 * share);
        assert!(
            (share - base).abs() < 0.02,
            "{case}: {share} of the rays blocked, {base} at scale 1"
        );
    }
    hard_case(&frame(
        cornell(),
        "occlusion_unclamped_corner",
        &["rsm.clamp_k=0"],
    ));
    let grazing = with_light(cornell(), Vec3::new(1.0, -0.0017, 0.0), Vec3::ONE);
    frame(grazing, "occlusion_grazing_0_1_degree", &[]).assert_finite();
    let inside = Camera {
        position: Vec3::new(368.0, 165.0, 351.0),
        target: Vec3::new(368.0, 165.0, 600.0),
        up: Vec3::Y,
        fov_y_degrees: 90.0,
    };
    frame(
        with_camera(cornell(), inside),
        "occlusion_camera_inside",
        &[],
    )
    .assert_finite();
    // Three bounces with their shadow rays, at the scales and in grazing light.
    for (scene, case) in [
        (cornell(), "bounces_box"),
        (scaled(cornell(), 1e-3), "bounces_scale_1e-3"),
        (scaled(cornell(), 1e5), "bounces_scale_1e5"),
        (
            with_light(cornell(), Vec3::new(1.0, -0.0017, 0.0), Vec3::ONE),
            "bounces_grazing",
        ),
    ] {
        frame(scene, case, &["rsm.bounces=3"]).assert_finite();
    }
    // A spot light, and the three kinds at once (their reservoirs merged into one).
    for (scene, case) in [
        ("assets/scenes/cornell_box_spot.ron", "occlusion_spot"),
        ("assets/scenes/cornell_box_mixed.ron", "occlusion_mixed"),
    ] {
        let scene = bounce_scene::Scene::load(&crate::common::repo(scene)).expect("loads");
        let share = hard_case(&frame(scene, case, &[]));
        eprintln!("{case}: {:.1}% of the rays blocked", 100.0 * share);
        assert!(share > 0.0, "{case}: no ray is blocked");
    }
}

tests!(
    Core: [
        each_shadow_ray_is_decided_as_the_cpu_decides_it,
        off_the_gather_passes_through_and_no_sample_is_drawn,
        a_still_view_does_not_flicker,
        the_sun_lit_box_converges_to_exact_visibility,
        the_point_lit_closed_box_converges_to_exact_visibility,
        two_lights_share_one_ray_without_bias,
    ],
    Gpu: [the_hard_cases_stay_stable_with_occlusion_on]
);
