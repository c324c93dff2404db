//! The samplers added after the seed's (whole, rotated, hammersley) on the GPU: equal to the CPU
//! reference on the very textures the GPU read, also on the interpolation's low-res grid, and
//! converging towards `full` as the count grows (paper does not: its bias).

use crate::common::{gbuffer, image4, read, request, session};
use bounce::session::Session;
use bounce_gpu::Renderer;
use bounce_reference::{
    GBuffer, GatherParams, Image4, LightSpace, Rsm, Sampler, gather, geometry_mask,
    max_relative_error, relative_rmse,
};

const SCENE: &str = "assets/scenes/cornell_box.ron";

/// The RSM a frame rendered at `res` as stored (reflectance), and its light space.
fn maps(
    s: &Session,
    renderer: &Renderer,
    req: &bounce::session::FrameRequest,
    res: u32,
) -> (Rsm, LightSpace) {
    let inputs = s.frame_inputs(req).expect("inputs");
    let light = inputs
        .lights
        .first()
        .cloned()
        .expect("the scene has a light");
    let rsm = Rsm {
        flux: image4(read(s, renderer, "rsm.sun.flux")),
        normal: image4(read(s, renderer, "rsm.sun.normal")),
        position: image4(read(s, renderer, "rsm.sun.position")),
    };
    (
        rsm,
        LightSpace {
            view_projection: light.view_proj,
            texel_area: light.texel_area((res, res)),
            texel_flux: light.texel_scale((res, res)),
        },
    )
}

fn params(sampler: Sampler, vpl_count: u32, radius: f32) -> GatherParams {
    GatherParams {
        sampler,
        vpl_count,
        radius_texels: radius,
        strength: 1.0,
        clamp_k: 1.0,
    }
}

/// `gpu` against `cpu` on the geometry: relative RMSE below 1e-3, and almost every pixel within
/// 1e-3. A sample within an ulp of a texel edge can land in the neighbouring texel on one side
/// only (the GPU's sin and cos are not correctly rounded, see bounce-reference's precision
/// notes); with a pattern per pixel such rare samples are spread over many pixels, each one off by
/// one sample's share, so the outliers are counted instead of bounding the worst one.
fn compare(gpu: &Image4, cpu: &Image4, gbuffer: &GBuffer, what: &str) {
    let mask = geometry_mask(gbuffer);
    let rmse = relative_rmse(gpu, cpu, &mask).expect("same sizes");
    let peak = cpu
        .data
        .iter()
        .flat_map(|p| p[..3].iter().copied())
        .fold(0.0f32, f32::max);
    assert!(peak > 0.0, "{what}: the reference is black");
    let floor = 1e-3 * f64::from(peak);
    let max = max_relative_error(gpu, cpu, &mask, floor).expect("sizes");
    let geometry = mask.iter().filter(|m| **m).count();
    let outliers = (0..mask.len())
        .filter(|&i| {
            mask[i]
                && (0..3).any(|c| {
                    let (a, b) = (f64::from(gpu.data[i][c]), f64::from(cpu.data[i][c]));
                    (a - b).abs() > 1e-3 * b.abs().max(floor)
                })
        })
        .count();
    eprintln!(
        "{what}: relative RMSE {rmse:.2e}, max {max:.2e}, {outliers} of {geometry} pixels off by > 1e-3"
    );
    assert!(
        rmse < 1e-3,
        "{what}: relative RMSE {rmse:e} against the CPU reference"
    );
    assert!(
        outliers * 200 < geometry,
        "{what}: {outliers} of {geometry} pixels off by more than 1e-3 (max {max:e})"
    );
    assert!(max < 0.25, "{what}: max relative error {max:e}");
}

fn gpu_matches_cpu_for_the_new_samplers() {
    let s = session("pipelines/rsm.ron", SCENE);
    // "whole" on a 24x24 map: every texel for every pixel, still cheap at this size. "map": the
    // whole map by its four strategies, the texels the CPU picks bit for bit.
    for (sampler, rsm) in [
        ("rotated", 128u32),
        ("hammersley", 128),
        ("whole", 24),
        ("map", 128),
    ] {
        let sets = [
            format!("rsm.sampler={sampler}"),
            format!("rsm.size={rsm}"),
            "rsm.vpl_count=48".to_owned(),
        ];
        let sets: Vec<&str> = sets.iter().map(String::as_str).collect();
        let req = request(&s, (160, 120), &sets);
        let (renderer, _) = s.render(&req).expect("frame renders");
        let (rsm_maps, light) = maps(&s, &renderer, &req, rsm);
        let g = gbuffer(&s, &renderer, "gbuffer");
        let p = params(Sampler::from_name(sampler).expect("known"), 48, 25.0);
        let cpu = gather(&g, &rsm_maps, &light, &p).expect("reference gather");
        let gpu = image4(read(&s, &renderer, "indirect"));
        compare(&gpu, &cpu, &g, sampler);
    }
}

fn the_low_res_gather_matches_cpu_on_the_low_res_gbuffer() {
    // The interpolation's low-res pass is the same shader on the grid's G-buffer (white albedo):
    // the per-pixel rotation follows the grid's pixel coordinates on both sides.
    let s = session("pipelines/rsm_interpolated.ron", SCENE);
    let req = request(
        &s,
        (320, 240),
        &["rsm.sampler=hammersley", "rsm.size=128", "rsm.vpl_count=32"],
    );
    let (renderer, _) = s.render(&req).expect("frame renders");
    let (rsm_maps, light) = maps(&s, &renderer, &req, 128);
    let g = gbuffer(&s, &renderer, "interp");
    let cpu = gather(
        &g,
        &rsm_maps,
        &light,
        &params(Sampler::Hammersley, 32, 25.0),
    )
    .expect("reference gather");
    let gpu = image4(read(&s, &renderer, "indirect.lowres"));
    assert_eq!((gpu.width, gpu.height), (80, 60));
    compare(&gpu, &cpu, &g, "indirect_lowres");
}

fn gpu_estimates_converge_towards_full_except_paper() {
    let s = session("pipelines/rsm.ron", SCENE);
    let frame = |sampler: &str, n: u32| {
        let sets = [
            format!("rsm.sampler={sampler}"),
            "rsm.size=128".to_owned(),
            format!("rsm.vpl_count={n}"),
        ];
        let sets: Vec<&str> = sets.iter().map(String::as_str).collect();
        let (renderer, _) = s
            .render(&request(&s, (160, 120), &sets))
            .expect("frame renders");
        (
            image4(read(&s, &renderer, "indirect")),
            gbuffer(&s, &renderer, "gbuffer"),
        )
    };
    let (full, g) = frame("full", 1);
    let mask = geometry_mask(&g);
    let mut summary = Vec::new();
    for sampler in ["unbiased", "rotated", "hammersley", "paper"] {
        let errors: Vec<f64> = [16u32, 64, 256, 1024]
            .iter()
            .map(|&n| relative_rmse(&frame(sampler, n).0, &full, &mask).expect("sizes"))
            .collect();
        eprintln!("{sampler}: relative RMSE against full at N = 16, 64, 256, 1024: {errors:?}");
        summary.push((sampler, errors.clone()));
        match sampler {
            // Biased: 64x the samples leave most of its error.
            "paper" => assert!(errors[3] > 0.5 * errors[0], "paper: {errors:?}"),
            // One pattern for all pixels: a single draw of the estimator, whose error need not
            // fall at every step (the CPU tests average independent patterns), but does overall.
            "unbiased" => assert!(errors[3] < 0.35 * errors[0], "unbiased: {errors:?}"),
            // A pattern per pixel: the image error falls at every step.
            _ => {
                assert!(
                    errors.windows(2).all(|w| w[1] < 0.75 * w[0]),
                    "{sampler}: {errors:?}"
                );
                assert!(errors[3] < 0.25 * errors[0], "{sampler}: {errors:?}");
            }
        }
    }
    let at = |name: &str, i: usize| summary.iter().find(|(n, _)| *n == name).expect("ran").1[i];
    // At 256 samples and more the unbiased samplers beat paper's bias, hammersley by far, and
    // hammersley beats the rotated sequence at every count.
    assert!(at("hammersley", 2) < 0.5 * at("paper", 2), "{summary:?}");
    for i in 0..4 {
        assert!(at("hammersley", i) < at("rotated", i), "{summary:?}");
    }
}

tests!(Core: [
    gpu_matches_cpu_for_the_new_samplers,
    the_low_res_gather_matches_cpu_on_the_low_res_gbuffer,
    gpu_estimates_converge_towards_full_except_paper,
]);
