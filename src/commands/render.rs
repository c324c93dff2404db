//! `bounce render`: a scene through a pipeline, to PNG or EXR: the last of N successive frames
//! (a pipeline with history accumulates over them), optionally orbiting the camera.

use super::frame_report::{ReportContext, print_timings, write_report};
use anyhow::{Result, bail};
use bounce::output::{OutputKind, output_kind, write_exr, write_png};
use bounce::overrides::SceneOverrides;
use bounce::session::{FrameRequest, Session};
use bounce::supersample::{box_filter, box_filter_display};
use bounce_gpu::{FrameInputs, GpuOptions, ImageF32};
use clap::Args;
use glam::Mat4;
use std::path::PathBuf;
use std::process::ExitCode;

#[path = "render_running.rs"]
mod running;

#[derive(Args)]
pub struct RenderArgs {
    /// A scene file (.ron) or a bare mesh (.obj).
    #[arg(long, default_value = "assets/scenes/cornell_box.ron")]
    scene: PathBuf,
    #[command(flatten)]
    stage: crate::scene_args::StageArgs,
    #[arg(long, default_value = "pipelines/converge.ron")]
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
    /// Render this many successive frames and write the last (default: a pipeline with history
    /// renders its `still_frames`, the frames a still view converges in; others one).
    #[arg(long)]
    frames: Option<u32>,
    /// Turn the camera this many degrees about +y through its target before each frame after
    /// the first (frame i sees the camera turned by i * DEG).
    #[arg(long, value_name = "DEG", allow_hyphen_values = true)]
    orbit_step: Option<f32>,
    /// Run every step of every frame (the cost of whole frames), not only those whose inputs
    /// changed.
    #[arg(long)]
    full: bool,
    /// Run a host pass's kernel (OIDN) with the GPU idle, the steps in plan order, rather than
    /// with the steps its inputs do not come from and that need nothing it writes running
    /// meanwhile: to measure what the overlap gains (docs/denoiser.md).
    #[arg(long)]
    serial_host: bool,
    /// The scene's time at the first frame, in seconds: where its animated objects stand.
    #[arg(long, value_name = "SECONDS", default_value_t = 0.0)]
    pub(super) time: f32,
    /// Advance the scene's animations by this many seconds per frame (frame i shows time
    /// `--time + i * S`). The objects move on the GPU: the history follows them, and a light
    /// map is re-rendered only where what moved covers it (the report's `partial`).
    #[arg(long, value_name = "S")]
    time_step: Option<f32>,
    /// With --time-step: the animations stop after this many steps (frame i shows time
    /// `--time + min(i, K) * S`): a light or object that moves, then stands still, as the
    /// light sweep's "a light that stops" measures it.
    #[arg(long, value_name = "K")]
    steps: Option<u32>,
    /// Write a JSON record of the frames: the device, and per frame its wall clock, the steps
    /// that ran with their GPU times, and the steps skipped.
    #[arg(long, value_name = "FILE.json")]
    report: Option<PathBuf>,
    /// Render at N times the size in each direction and box-filter down (1 to 8): each pixel the
    /// mean over its footprint, an anti-aliased reference. `--report` and the timings are of
    /// the large frames; a large frame wider or taller than `--tile` renders in tiles.
    #[arg(long, value_name = "N", default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=8))]
    pub(super) supersample: u32,
    /// With `--supersample`: the largest side of the frames a large frame is rendered in, as
    /// tiles with a margin each (default 4096, at most the device's largest texture); each tile
    /// renders every frame of its own, and `--report` lists the tiles' frames in turn.
    #[arg(long, value_name = "PIXELS", value_parser = clap::value_parser!(u32).range(128..))]
    pub(super) tile: Option<u32>,
    /// How each pass is timed: `auto` uses the timestamp queries where this device's
    /// timestamps measure that kind of pass and otherwise submits each pass alone and times
    /// its wall clock; `timestamps` marks the passes they do not measure; `wall-clock` always
    /// submits each pass alone.
    #[arg(long, value_enum, default_value_t = Timing::Auto)]
    timing: Timing,
    #[command(flatten)]
    effects: super::effects::EffectsArgs,
    /// Run every compute pass's unspecialised pipeline rather than the variant each frame's
    /// facts select (a still frame, steady lights; docs/backends.md#specialised-frames): the
    /// same image, and the time a frame takes without the variants.
    #[arg(long)]
    unspecialised: bool,
}

#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum Timing {
    Auto,
    Timestamps,
    WallClock,
}

pub fn run(args: RenderArgs) -> Result<ExitCode> {
    let size = crate::load::parse_size(&args.size)?;
    let kind = output_kind(&args.out)?;
    check_numbers(&args)?;
    let scene = load_scene(&args)?;
    let pipeline = crate::load::existing(&args.pipeline);
    if pipeline.extension().and_then(|e| e.to_str()) != Some("ron") {
        bail!("{}: a pipeline is a .ron file", pipeline.display());
    }
    // The pipeline and the `--set` values are checked before the device is opened, so a typo is
    // reported as itself on any machine, with or without a GPU.
    let graph = bounce_graph::load_graph(&pipeline, &bounce::session::scene_lights(&scene))
        .map_err(|e| anyhow::anyhow!("{e}"))?;
    bounce_session::sets::parse_sets(&graph, &args.sets)?;
    let mut session = Session::new(
        &pipeline,
        scene,
        &GpuOptions {
            backend: args.backend.clone(),
            force_fallback: false,
        },
    )?;
    eprintln!("device: {}", session.gpu.description());
    let setting = session.graph.loaded.pipeline.effects;
    let auto = match args.effects.resolve(session.scene.effects, setting)? {
        Some(budget) => Some(args.effects.choose(&session, size, &args.sets, budget)?),
        None => None,
    };
    let description = session.gpu.description();
    let sets = match &auto {
        Some(a) => {
            eprintln!("{}", super::effects::explain(a, &description).join("\n"));
            super::effects::sets_with(a, &args.sets)
        }
        None => args.sets.clone(),
    };
    let params = bounce_session::sets::parse_sets(&session.graph, &sets)?;
    let request = FrameRequest {
        view: args.view.clone(),
        size: supersampled(size, args.supersample)?,
        params,
        keep_all: false,
    };
    let side = args
        .tile
        .unwrap_or(DEFAULT_TILE)
        .min(session.gpu.max_texture_side());
    let tiled = args.supersample > 1 && (request.size.0 > side || request.size.1 > side);
    let mut running = running::start(&args, auto.as_ref(), &session, tiled)?;
    let rendered = if tiled {
        super::render_tiled::render(&args, &mut session, &request, kind, side)?
    } else if let Some((running, seed, step)) = &mut running {
        running::render(&args, &mut session, &request, kind, (running, seed, *step))?
    } else {
        render_whole(&args, &mut session, &request, kind)?
    };
    if let Some(path) = &args.report {
        let context = ReportContext {
            device: &session.gpu.description(),
            pipeline: &pipeline,
            view: &rendered.view,
            size,
        };
        let effects = match (&running, &auto) {
            (Some((r, ..)), Some(a)) => Some(super::effects::record_running(r, a, &description)),
            (None, Some(a)) => Some(super::effects::record(a, &description)),
            _ => None,
        };
        write_report(path, &context, &rendered.reports, effects)?;
        eprintln!("wrote {}", path.display());
    }
    match kind {
        OutputKind::Png => write_png(&args.out, &rendered.image)?,
        OutputKind::Exr => write_exr(&args.out, &rendered.image)?,
    }
    eprintln!(
        "wrote {} ({}x{}, view `{}`{})",
        args.out.display(),
        size.0,
        size.1,
        rendered.view,
        match args.supersample {
            1 => String::new(),
            n => format!(", {n}x{n} supersampled"),
        }
    );
    Ok(ExitCode::SUCCESS)
}

/// The side of the tiles a supersampled frame larger than it renders in, unless `--tile` says
/// otherwise (and at most the device's largest texture): a frame of the converging pipeline
/// holds about 170 bytes per pixel, so a 4096x4096 tile needs under 3 GiB.
const DEFAULT_TILE: u32 = 4096;
/// The most pixels a supersampled frame renders, in all its tiles: 16384x16384.
const MOST_PIXELS: u64 = 1 << 28;

/// What a render writes: the image at the asked size, the frames' reports and the view's name.
pub(super) struct Rendered {
    pub image: ImageF32,
    pub reports: Vec<bounce_gpu::FrameReport>,
    pub view: String,
}

/// The frames as one renderer of the whole (supersampled) size.
fn render_whole(
    args: &RenderArgs,
    session: &mut Session,
    request: &FrameRequest,
    kind: OutputKind,
) -> Result<Rendered> {
    let renderer = session.renderer(request)?;
    let reports = render_frames(args, session, &renderer, request, None)?;
    finished(args, session, &renderer, reports, kind)
}

/// What a renderer's last frame shows, with the frames' timings printed.
pub(super) fn finished(
    args: &RenderArgs,
    session: &Session,
    renderer: &bounce_gpu::Renderer,
    reports: Vec<bounce_gpu::FrameReport>,
    kind: OutputKind,
) -> Result<Rendered> {
    print_timings(&reports, renderer.pass_timers());
    let image = read_output(session, renderer, kind)?;
    Ok(Rendered {
        image: filtered(kind, &image, args.supersample),
        reports,
        view: renderer.plan().view.clone(),
    })
}

/// The image a render writes: the display output for a PNG, the view's linear values for an EXR.
pub(super) fn read_output(
    session: &Session,
    renderer: &bounce_gpu::Renderer,
    kind: OutputKind,
) -> Result<ImageF32> {
    let plan = renderer.plan();
    let resource = match kind {
        OutputKind::Png => plan.output,
        OutputKind::Exr => plan.view_resource,
    };
    Ok(renderer.read(&session.gpu, &session.graph.resources[resource].name)?)
}

/// `image` box-filtered by `n`, as light for a display image.
pub(super) fn filtered(kind: OutputKind, image: &ImageF32, n: u32) -> ImageF32 {
    match kind {
        OutputKind::Png => box_filter_display(image, n),
        OutputKind::Exr => box_filter(image, n),
    }
}

/// The size frames render at for `--supersample n` (one that passes the device's textures is
/// rendered in tiles; one asked for as it is is the renderer's to check, and to refuse naming
/// the limit).
fn supersampled(size: (u32, u32), n: u32) -> Result<(u32, u32)> {
    let (w, h) = (size.0.saturating_mul(n), size.1.saturating_mul(n));
    if n > 1 && u64::from(w) * u64::from(h) > MOST_PIXELS {
        bail!(
            "--supersample {n} at {}x{} renders {w}x{h}, more than {MOST_PIXELS} pixels in all \
             its tiles: ask for a smaller size or factor",
            size.0,
            size.1
        );
    }
    Ok((w, h))
}

/// The counts, angles and times of the flags are usable.
fn check_numbers(args: &RenderArgs) -> Result<()> {
    if args.frames == Some(0) {
        bail!("--frames must be at least 1");
    }
    if args.orbit_step.is_some_and(|d| !d.is_finite()) {
        bail!("--orbit-step must be a finite number of degrees");
    }
    if !args.time.is_finite() || args.time_step.is_some_and(|s| !s.is_finite()) {
        bail!("--time and --time-step must be finite numbers of seconds");
    }
    Ok(())
}

/// The scene with the flags' overrides, its animated objects placed at `--time`.
fn load_scene(args: &RenderArgs) -> Result<bounce_scene::Scene> {
    let scene_path = crate::load::existing(&args.scene);
    let mut scene = crate::scene_args::load_scene(&scene_path, &args.stage)?;
    SceneOverrides {
        camera_pos: args.camera_pos.clone(),
        camera_target: args.camera_target.clone(),
        fov: args.fov,
        light_dir: args.light_dir.clone(),
        light_irradiance: args.light_irradiance.clone(),
    }
    .apply(&mut scene)?;
    let animated = scene.is_animated();
    if animated && args.time != 0.0 {
        scene.place_at(args.time)?;
    }
    if !animated && (args.time != 0.0 || args.time_step.is_some()) {
        eprintln!("the scene has no animation: --time and --time-step change nothing");
    }
    Ok(scene)
}

/// Renders `--frames` frames (by default the pipeline's `still_frames` where it has history),
/// orbiting the camera and moving the scene's objects as the flags say.
///
/// `tile`: the whole frame's size and the clip-space transform onto this tile's part of it
/// (crate::tiles), for a renderer of one tile.
pub(super) fn render_frames(
    args: &RenderArgs,
    session: &mut Session,
    renderer: &bounce_gpu::Renderer,
    request: &FrameRequest,
    tile: Option<((u32, u32), Mat4)>,
) -> Result<Vec<bounce_gpu::FrameReport>> {
    renderer.set_specialised(!args.unspecialised);
    let animated = session.scene.is_animated();
    let frames = match args.frames {
        Some(n) => n,
        None if renderer.has_history() => {
            let n = renderer.still_frames(&request.params);
            eprintln!(
                "accumulating {n} frames (the pipeline's `still_frames`: a still view converges in them)"
            );
            n
        }
        None => 1,
    };
    let per_pass = times_each_pass_alone(args.timing, renderer);
    renderer.set_host_overlap(!args.serial_host);
    let mut reports = Vec::with_capacity(frames as usize);
    // A moving scene's objects move on the GPU: one renderer, whose history follows them, and
    // frames that rerun only the passes that see what moved (light maps in part).
    let moving = args.time_step.filter(|s| animated && *s != 0.0);
    for i in 0..frames {
        let stepped = args.steps.map_or(i, |k| i.min(k));
        if let (Some(step), true) = (moving, i > 0 && stepped == i) {
            session.scene.place_at(args.time + stepped as f32 * step)?;
            renderer.set_transforms(&session.scene.object_transforms())?;
        }
        let camera = match args.orbit_step {
            Some(step) => session.scene.camera.orbited(i as f32 * step),
            None => session.scene.camera,
        };
        let inputs = match tile {
            None => session.frame_inputs_with_camera(request, &camera)?,
            Some((whole, shift)) => {
                let whole = FrameRequest {
                    size: whole,
                    ..request.clone()
                };
                let mut inputs = session.frame_inputs_with_camera(&whole, &camera)?;
                inputs.camera.projection = shift * inputs.camera.projection;
                inputs
            }
        };
        // The last frame settles the view: a denoiser waiting for a still view runs in it.
        let inputs = FrameInputs {
            last: i + 1 == frames,
            ..inputs
        };
        if args.full {
            renderer.invalidate();
        }
        reports.push(if per_pass {
            renderer.render_timed(&session.gpu, &inputs)?
        } else {
            renderer.render(&session.gpu, &inputs)?
        });
    }
    Ok(reports)
}

/// Whether `--timing` (or, with `auto`, the device's timestamps) has each pass submitted alone
/// and timed by the wall clock; `auto` says why when it does.
fn times_each_pass_alone(timing: Timing, renderer: &bounce_gpu::Renderer) -> bool {
    match (timing, renderer.pass_timers()) {
        (Timing::WallClock, _) => true,
        (Timing::Timestamps, _) => false,
        (Timing::Auto, timers) => {
            let untrusted = renderer.needs_wall_clock();
            if let Some(t) = timers.filter(|_| untrusted) {
                let found = if t.compute == t.render {
                    t.compute.finding.clone()
                } else {
                    format!(
                        "compute: {}; render: {}",
                        t.compute.finding, t.render.finding
                    )
                };
                eprintln!("timing each pass alone by the wall clock: {found}");
            }
            untrusted
        }
    }
}
