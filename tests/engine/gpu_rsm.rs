//! The seed's RSM pipeline on the GPU (lavapipe in CI), checked against the CPU reference.

use crate::common::{image4, read, request, session};
use bounce_graph::plan::PlannedStep;
use bounce_reference::{
    GBuffer, GatherParams, LightSpace, Rsm, Sampler, gather, geometry_mask, max_relative_error,
    mean_rgb, relative_rmse,
};

const SIZE: (u32, u32) = (160, 120);
const PIPELINE: &str = "pipelines/rsm.ron";
const SCENE: &str = "assets/scenes/cornell_box.ron";

/// GPU indirect equals the CPU reference gather on the very textures the GPU read, per sampler.
fn gpu_indirect_matches_cpu_reference_per_sampler() {
    let s = session(PIPELINE, SCENE);
    for sampler in ["paper", "unbiased", "full"] {
        let req = request(
            &s,
            SIZE,
            &[
                &format!("rsm.sampler={sampler}"),
                "rsm.size=128",
                "rsm.vpl_count=64",
            ],
        );
        let (renderer, _) = s.render(&req).expect("frame renders");
        let inputs = s.frame_inputs(&req).expect("inputs");
        let light = inputs.lights.first().expect("the scene has a light");
        let rsm_size = (128u32, 128u32);

        let gbuffer = GBuffer {
            albedo: image4(read(&s, &renderer, "gbuffer.albedo")),
            normal: image4(read(&s, &renderer, "gbuffer.normal")),
            position: image4(read(&s, &renderer, "gbuffer.position")),
        };
        // The RSM stores reflectance; the reference multiplies the texel flux back (rsm.wgsl).
        let rsm = Rsm {
            flux: image4(read(&s, &renderer, "rsm.sun.flux")),
            normal: image4(read(&s, &renderer, "rsm.sun.normal")),
            position: image4(read(&s, &renderer, "rsm.sun.position")),
        };
        let params = GatherParams {
            sampler: Sampler::from_name(sampler).expect("known sampler"),
            vpl_count: 64,
            radius_texels: 25.0,
            strength: 1.0,
            clamp_k: 1.0,
        };
        let space = LightSpace {
            view_projection: light.view_proj,
            texel_area: light.texel_area(rsm_size),
            texel_flux: light.texel_scale(rsm_size),
        };
        let cpu = gather(&gbuffer, &rsm, &space, &params).expect("reference gather");
        let gpu = image4(read(&s, &renderer, "indirect"));
        let mask = geometry_mask(&gbuffer);
        let rmse = relative_rmse(&gpu, &cpu, &mask).expect("same sizes");
        let peak = cpu
            .data
            .iter()
            .flat_map(|p| p[..3].iter().copied())
            .fold(0.0f32, f32::max);
        assert!(
            peak > 0.0,
            "{sampler}: the reference indirect image is black"
        );
        let max = max_relative_error(&gpu, &cpu, &mask, 1e-3 * f64::from(peak)).expect("sizes");
        // f32 targets on both sides: the two agree to rounding except where a sample lands
        // within an ulp of a texel edge (see bounce-reference's precision notes).
        assert!(
            rmse < 1e-3,
            "{sampler}: relative RMSE {rmse:e} against the CPU reference"
        );
        assert!(max < 0.05, "{sampler}: max relative error {max:e}");
    }
}

/// Every resource of a frame is finite, with RSM on and off.
fn no_resource_holds_nan_or_inf() {
    let s = session(PIPELINE, SCENE);
    for enabled in ["true", "false"] {
        let req = request(&s, SIZE, &[&format!("rsm.enabled={enabled}")]);
        let (renderer, _) = s.render(&req).expect("frame renders");
        let plan = renderer.plan();
        assert!(!plan.textures.is_empty());
        for t in &plan.textures {
            let name = &s.graph.resources[t.resource].name;
            let image = read(&s, &renderer, name);
            assert_eq!(
                image.first_non_finite(),
                None,
                "`{name}` (rsm.enabled={enabled})"
            );
        }
    }
}

/// Block faces that look at the red wall (normal towards +x, away from the room's walls) receive
/// red indirect light when the gather radius reaches the wall.
fn red_wall_bleeds_onto_the_blocks() {
    let s = session(PIPELINE, SCENE);
    let req = request(&s, SIZE, &["rsm.sampler=full", "rsm.radius=128"]);
    let (renderer, _) = s.render(&req).expect("frame renders");
    let position = read(&s, &renderer, "gbuffer.position");
    let normal = read(&s, &renderer, "gbuffer.normal");
    let indirect = image4(read(&s, &renderer, "indirect"));
    // Blocks span x in 82..472 (assets/cornell_box.obj); the red wall is at x = 553.
    let block_faces_towards_red: Vec<bool> = (0..position.data.len())
        .map(|i| {
            let (p, n) = (position.data[i], normal.data[i]);
            p[3] > 0.5 && n[0] > 0.5 && p[0] > 80.0 && p[0] < 475.0 && p[1] > 5.0
        })
        .collect();
    let count = block_faces_towards_red.iter().filter(|b| **b).count();
    assert!(count > 20, "only {count} block pixels face the red wall");
    let mean = mean_rgb(&indirect, &block_faces_towards_red).expect("block pixels");
    eprintln!("indirect on {count} block pixels facing the red wall: {mean:?}");
    assert!(mean[0] > 0.0, "no indirect light on the blocks");
    assert!(
        mean[0] > 1.5 * mean[1],
        "block faces towards the red wall are not reddish: {mean:?}"
    );
}

/// Red bleeds onto the floor next to the red wall, and RSM lifts shadowed regions off black.
fn red_wall_bleeds_and_shadows_are_not_black() {
    let s = session(PIPELINE, SCENE);
    let req = request(&s, SIZE, &["rsm.sampler=full"]);
    let (renderer, _) = s.render(&req).expect("frame renders");
    let position = read(&s, &renderer, "gbuffer.position");
    let normal = read(&s, &renderer, "gbuffer.normal");
    let indirect = image4(read(&s, &renderer, "indirect"));
    let direct = read(&s, &renderer, "direct");

    // Floor pixels (normal up) within 60 mm of the red wall (x > 490): their indirect light is red.
    let floor_near_red: Vec<bool> = (0..position.data.len())
        .map(|i| {
            let (p, n) = (position.data[i], normal.data[i]);
            p[3] > 0.5 && n[1] > 0.9 && p[1] < 1.0 && p[0] > 490.0
        })
        .collect();
    let mean =
        mean_rgb(&indirect, &floor_near_red).expect("there are floor pixels near the red wall");
    assert!(
        mean[0] > 0.0,
        "no indirect light on the floor near the red wall"
    );
    assert!(
        mean[0] > 3.0 * mean[1],
        "floor near the red wall is not red: {mean:?}"
    );

    // Pixels in shadow (no direct light) that face upward: indirect light reaches some of them.
    let shadowed: Vec<bool> = (0..position.data.len())
        .map(|i| position.data[i][3] > 0.5 && direct.data[i][..3].iter().all(|c| *c == 0.0))
        .collect();
    assert!(shadowed.iter().any(|s| *s), "the scene has shadowed pixels");
    let lifted = shadowed
        .iter()
        .zip(&indirect.data)
        .filter(|(s, p)| **s && p[..3].iter().any(|c| *c > 0.0))
        .count();
    let total = shadowed.iter().filter(|s| **s).count();
    assert!(
        lifted * 4 > total,
        "only {lifted} of {total} shadowed pixels receive indirect light"
    );
}

/// Disabling RSM runs no RSM pass and no gather; the indirect texture is cleared to zero.
fn rsm_disabled_runs_a_clear_instead_of_the_gather() {
    let s = session(PIPELINE, SCENE);
    let req = request(&s, SIZE, &["rsm.enabled=false"]);
    let (renderer, report) = s.render(&req).expect("frame renders");
    assert!(
        !report
            .steps
            .iter()
            .any(|n| n == "rsm.sun" || n == "indirect.sun"),
        "{:?}",
        report.steps
    );
    assert!(
        report.steps.iter().any(|n| n == "clear indirect@start"),
        "{:?}",
        report.steps
    );
    assert!(
        renderer
            .plan()
            .steps
            .iter()
            .any(|s| matches!(s, PlannedStep::Clear { .. }))
    );
    let indirect = read(&s, &renderer, "indirect");
    assert!(indirect.data.iter().all(|p| p[..3] == [0.0; 3]));
    let hdr = read(&s, &renderer, "hdr");
    let direct = read(&s, &renderer, "direct");
    assert_eq!(
        hdr.data.iter().map(|p| p[0]).sum::<f32>(),
        direct.data.iter().map(|p| p[0]).sum::<f32>()
    );
}

tests!(Core: [
    gpu_indirect_matches_cpu_reference_per_sampler,
    no_resource_holds_nan_or_inf,
    red_wall_bleeds_onto_the_blocks,
    red_wall_bleeds_and_shadows_are_not_black,
    rsm_disabled_runs_a_clear_instead_of_the_gather,
]);
