//! `bounce render`: one frame of a scene through a pipeline, to PNG or EXR.

use anyhow::{Result, bail};
use bounce::output::{OutputKind, output_kind, write_exr, write_png};
use bounce::overrides::SceneOverrides;
use bounce::session::{FrameRequest, Session};
use bounce_gpu::GpuOptions;
use clap::Args;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Args)]
pub struct RenderArgs {
    /// A scene file (.ron) or a bare mesh (.obj).
    #[arg(long, default_value = "assets/scenes/cornell_box.ron")]
    scene: PathBuf,
    #[command(flatten)]
    stage: crate::scene_args::StageArgs,
    #[arg(long, default_value = "pipelines/rsm.ron")]
    pipeline: PathBuf,
    #[arg(long, default_value = "1280x720")]
    size: String,
    /// final, albedo, normal, position, rsm-flux, rsm-normal, rsm-position, direct, indirect
    #[arg(long)]
    view: Option<String>,
    /// .png (display-ready, sRGB) or .exr (the view's linear values, f32)
    #[arg(long, default_value = "bounce.png")]
    out: PathBuf,
    #[arg(long = "set", value_name = "NAME=VALUE")]
    sets: Vec<String>,
    /// Camera position x,y,z.
    #[arg(long, allow_hyphen_values = true)]
    camera_pos: Option<String>,
    #[arg(long, allow_hyphen_values = true)]
    camera_target: Option<String>,
    /// Vertical field of view in degrees.
    #[arg(long)]
    fov: Option<f32>,
    /// The direction in which the light travels, x,y,z.
    #[arg(long, allow_hyphen_values = true)]
    light_dir: Option<String>,
    /// Light irradiance r,g,b (W/m^2 perpendicular to the light).
    #[arg(long, allow_hyphen_values = true)]
    light_irradiance: Option<String>,
    /// wgpu backend: vulkan, gl, ... (default: WGPU_BACKEND, else any).
    #[arg(long)]
    backend: Option<String>,
    /// Render this many frames and report the median per-pass GPU time.
    #[arg(long, default_value_t = 1)]
    frames: u32,
}

pub fn run(args: RenderArgs) -> Result<ExitCode> {
    let size = crate::load::parse_size(&args.size)?;
    let kind = output_kind(&args.out)?;
    if args.frames == 0 {
        bail!("--frames must be at least 1");
    }
    let scene_path = crate::load::existing(&args.scene);
    let mut scene = crate::scene_args::load_scene(&scene_path, &args.stage)?;
    SceneOverrides {
        camera_pos: args.camera_pos,
        camera_target: args.camera_target,
        fov: args.fov,
        light_dir: args.light_dir,
        light_irradiance: args.light_irradiance,
    }
    .apply(&mut scene)?;
    let pipeline = crate::load::existing(&args.pipeline);
    if pipeline.extension().and_then(|e| e.to_str()) != Some("ron") {
        bail!("{}: a pipeline is a .ron file", pipeline.display());
    }
    // The pipeline and the `--set` values are checked before the device is opened, so a typo is
    // reported as itself on any machine, with or without a GPU.
    let graph = bounce_graph::load_graph(&pipeline, &bounce::session::scene_lights(&scene))
        .map_err(|e| anyhow::anyhow!("{e}"))?;
    crate::load::params(&graph, &args.sets)?;
    let session = Session::new(
        &pipeline,
        scene,
        &GpuOptions {
            backend: args.backend,
            force_fallback: false,
        },
    )?;
    eprintln!("device: {}", session.gpu.description());
    let params = crate::load::params(&session.graph, &args.sets)?;
    let request = FrameRequest {
        view: args.view,
        size,
        params,
        keep_all: false,
    };
    let (renderer, first) = session.render(&request)?;
    let inputs = session.frame_inputs(&request)?;
    let mut reports = vec![first];
    // Every frame is full: these frames measure the whole frame, and a change-driven frame of an
    // unchanged scene would run nothing.
    for _ in 1..args.frames {
        reports.push(renderer.render_full(&session.gpu, &inputs)?);
    }
    print_timings(&reports);
    let plan = renderer.plan();
    let image = match kind {
        OutputKind::Png => {
            let name = &session.graph.resources[plan.output].name;
            renderer.read(&session.gpu, name)?
        }
        OutputKind::Exr => {
            let name = &session.graph.resources[plan.view_resource].name;
            renderer.read(&session.gpu, name)?
        }
    };
    match kind {
        OutputKind::Png => write_png(&args.out, &image)?,
        OutputKind::Exr => write_exr(&args.out, &image)?,
    }
    eprintln!(
        "wrote {} ({}x{}, view `{}`)",
        args.out.display(),
        image.width,
        image.height,
        plan.view
    );
    Ok(ExitCode::SUCCESS)
}

/// Median GPU time per step over the frames after the first (lavapipe compiles shaders lazily,
/// so the first frame is slower); all frames when there is only one.
fn print_timings(reports: &[bounce_gpu::FrameReport]) {
    let warm = if reports.len() > 1 {
        &reports[1..]
    } else {
        reports
    };
    let Some(first) = warm.first() else { return };
    if warm.iter().any(|r| r.gpu_ms.is_none()) {
        eprintln!(
            "passes: {} (no timestamp queries on this device)",
            first.steps.join(", ")
        );
    }
    let mut total = 0.0;
    let timed = warm.iter().all(|r| r.gpu_ms.is_some());
    for (i, name) in first.steps.iter().enumerate().filter(|_| timed) {
        let mut times: Vec<f64> = warm
            .iter()
            .filter_map(|r| r.gpu_ms.as_ref().and_then(|t| t.get(i)).copied())
            .collect();
        times.sort_by(f64::total_cmp);
        let median = times.get(times.len() / 2).copied().unwrap_or(0.0);
        total += median;
        eprintln!("  {name:<12} {median:9.3} ms");
    }
    eprintln!(
        "  {:<12} {total:9.3} ms (sum of medians over {} frame(s))",
        "total",
        warm.len()
    );
    let mut wall: Vec<f64> = warm.iter().map(|r| r.wall_ms).collect();
    wall.sort_by(f64::total_cmp);
    eprintln!(
        "  {:<12} {:9.3} ms (median wall clock, submit to completion)",
        "frame",
        wall[wall.len() / 2]
    );
}
