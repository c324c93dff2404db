//! `bounce view`: the interactive viewer (and its scripted mode for tests and screenshots).

use anyhow::Result;
use bounce::overrides::SceneOverrides;
use bounce_viewer::ViewerOptions;
use clap::Args;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Args)]
pub struct ViewArgs {
    /// A scene file (.ron) or a bare mesh (.obj).
    #[arg(long, default_value = "assets/scenes/cornell_box.ron")]
    scene: PathBuf,
    #[command(flatten)]
    stage: crate::scene_args::StageArgs,
    /// The pipeline; it and the shaders it names are watched and hot-reloaded.
    #[arg(long, default_value = "pipelines/converge.ron")]
    pipeline: PathBuf,
    /// The window's inner size in pixels.
    #[arg(long, default_value = "1280x720")]
    size: String,
    /// The debug view to start with (final, albedo, normal, ..., as the pipeline names them).
    #[arg(long)]
    view: Option<String>,
    #[arg(long = "set", value_name = "NAME=VALUE")]
    sets: Vec<String>,
    /// The scene renders at this fraction of its area in the window (0.1 to 1).
    #[arg(long, default_value_t = 0.5)]
    render_scale: f32,
    /// Scripted mode: run this many frames, logging each to stderr, then exit.
    #[arg(long)]
    frames: Option<u64>,
    /// Scripted mode: write the last frame (panel and scene) to this PNG.
    #[arg(long, requires = "frames")]
    screenshot: Option<PathBuf>,
    /// Scripted mode: window steps at the start of given frames, FRAME:ACTION separated by
    /// commas; ACTION is resize=WxH (winit's request_inner_size), minimize or restore
    /// (set_minimized, then the viewer's resize path with 0x0 or the window's size, since only
    /// Windows reports a minimised window as 0x0). E.g. "3:resize=320x240,5:minimize,7:restore".
    #[arg(long, requires = "frames", value_name = "STEPS")]
    script: Option<String>,
    /// Do not watch the pipeline's files.
    #[arg(long)]
    no_watch: bool,
    /// Camera position x,y,z.
    #[arg(long, allow_hyphen_values = true)]
    camera_pos: Option<String>,
    #[arg(long, allow_hyphen_values = true)]
    camera_target: Option<String>,
    /// The direction in which the light travels, x,y,z.
    #[arg(long, allow_hyphen_values = true)]
    light_dir: Option<String>,
    /// wgpu backend: vulkan, gl, ... (default: WGPU_BACKEND, else any).
    #[arg(long)]
    backend: Option<String>,
    /// `--effects auto` starts the panel's Effects section on (its budget in seed frames:
    /// `--budget-x`; the viewer has no `--budget-ms`).
    #[command(flatten)]
    effects: super::effects::EffectsArgs,
}

pub fn run(args: ViewArgs) -> Result<ExitCode> {
    let window_size = crate::load::parse_size(&args.size)?;
    if !(args.render_scale > 0.0 && args.render_scale <= 1.0) {
        anyhow::bail!("--render-scale {}: must be in (0, 1]", args.render_scale);
    }
    let mut scene =
        crate::scene_args::load_scene(&crate::load::existing(&args.scene), &args.stage)?;
    SceneOverrides {
        camera_pos: args.camera_pos,
        camera_target: args.camera_target,
        fov: None,
        light_dir: args.light_dir,
        light_irradiance: None,
    }
    .apply(&mut scene)?;
    let pipeline = crate::load::existing(&args.pipeline);
    if pipeline.extension().and_then(|e| e.to_str()) != Some("ron") {
        anyhow::bail!("{}: a pipeline is a .ron file", pipeline.display());
    }
    let setting = super::effects::pipeline_setting(&pipeline)?;
    let effects_budget = match args.effects.resolve(scene.effects, setting)? {
        None => None,
        Some(bounce::effects::BudgetSpec::SeedFrames(x)) => Some(x),
        Some(bounce::effects::BudgetSpec::Ms(_)) => {
            anyhow::bail!("the viewer's budget is in seed frames: give --budget-x, not --budget-ms")
        }
    };
    let hook = super::view_effects::ViewerEffects::new(args.effects.calibration_frames);
    bounce_viewer::run_with(
        ViewerOptions {
            pipeline,
            window_size,
            view: args.view,
            sets: args.sets,
            frames: args.frames,
            screenshot: args.screenshot,
            script: args.script,
            render_scale: args.render_scale,
            backend: args.backend,
            hot_reload: !args.no_watch,
            effects_budget,
        },
        scene,
        Some(Box::new(hook)),
    )?;
    Ok(ExitCode::SUCCESS)
}
