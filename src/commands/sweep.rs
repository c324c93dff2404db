//! `bounce sweep`: what accuracy costs in time. Renders a grid of settings (VPL count, RSM
//! resolution, sampler, interpolation, output size) on the current device with warm-up and
//! repetitions, measures the indirect passes' GPU time and the frame time, computes each point's
//! error against CPU references, and writes a CSV, a Markdown report and a PNG plot with the
//! Pareto front. `--frames` adds the converging pipeline's frames axis (sweep/frames.rs), and
//! `--scenes` runs that axis per scene against the GPU's whole-map gather (sweep/scenes.rs).

mod config;
mod csv;
mod frames;
mod frames_bounces;
mod frames_plot;
mod grid;
mod light_sweep;
mod measure;
mod plot;
mod reference;
mod report;
mod scenes;
mod scenes_plot;
mod scenes_reference;
mod scenes_report;
mod stats;

use anyhow::{Context as _, Result, bail};
use bounce::session::Session;
use bounce_gpu::GpuOptions;
use clap::Args;
use grid::{
    Axes, Point, parse_fraction, parse_interp, parse_list, parse_sampler, parse_size, parse_u32,
};
use indicatif::{ProgressBar, ProgressStyle};
use measure::{Memo, Sweep};
use report::{Row, TimeBase};
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

#[derive(Args)]
pub struct SweepArgs {
    /// A scene file (.ron) or a bare mesh (.obj).
    #[arg(long, default_value = "assets/scenes/cornell_box.ron")]
    scene: PathBuf,
    /// A pipeline with the parameters rsm.size, rsm.vpl_count, rsm.radius, rsm.sampler (and
    /// interp.enabled for interpolated points): the names are those of sweep/config.rs.
    #[arg(long, default_value = "pipelines/rsm_interpolated.ron")]
    pipeline: PathBuf,
    /// VPL counts, comma-separated.
    #[arg(long, default_value = "8,32,128,512")]
    vpl: String,
    /// RSM resolutions, comma-separated.
    #[arg(long, default_value = "256")]
    rsm: String,
    /// Samplers: paper, unbiased, rotated, hammersley (full and whole: references, slow).
    #[arg(long, default_value = "paper,unbiased,rotated,hammersley")]
    sampler: String,
    /// Screen-space interpolation: off, on, or both.
    #[arg(long, default_value = "off,on")]
    interp: String,
    /// Output sizes, comma-separated WxH.
    #[arg(long, default_value = "1280x720")]
    size: String,
    /// A product of axes to run instead of the flags' product, e.g.
    /// "rsm=128,512;sampler=paper,hammersley;vpl=64" (axes it does not name take the flags'
    /// values). Repeat it for a union of grids.
    #[arg(long = "grid", value_name = "SPEC")]
    grids: Vec<String>,
    /// Gather radii as fractions of the RSM side, comma-separated: the same world radius at every
    /// resolution (0.09765625 is 25 texels at 256, the seed's default; 1.5 covers any map).
    #[arg(long, default_value = "0.09765625")]
    radius: String,
    /// The measure of the indirect time the fronts, the plot and the targets use: gpu (the
    /// passes' timestamps) or wall (the frame's wall clock minus the frame without indirect
    /// light; use it where timestamps are not trustworthy, e.g. lavapipe).
    #[arg(long, default_value = "gpu")]
    time: String,
    /// Frames rendered and discarded before timing a point (lavapipe compiles shaders lazily).
    #[arg(long, default_value_t = 1)]
    warmup: u32,
    /// Timed frames per point: the report gives their median, minimum and maximum.
    #[arg(long, default_value_t = 3)]
    reps: u32,
    /// Geometry pixels (pseudo-random, fixed) on which the errors are computed, per output size.
    #[arg(long, default_value_t = 4096)]
    ref_pixels: usize,
    /// The RSM resolution of the converged reference ("whole"); default: the sweep's largest.
    #[arg(long)]
    ref_rsm: Option<u32>,
    /// Folder for NAME.csv, NAME.md and NAME.png.
    #[arg(long, default_value = "docs/sweep")]
    out: PathBuf,
    #[arg(long, default_value = "sweep")]
    name: String,
    /// Other pipeline parameters, fixed for the whole sweep.
    #[arg(long = "set", value_name = "NAME=VALUE")]
    sets: Vec<String>,
    /// The passes whose GPU time is the "indirect" time, comma-separated (those that run; a
    /// per-light pass counts under its name before the light's, `indirect.sun` as `indirect`).
    /// Default: the passes that write the indirect light's textures (sweep/config.rs).
    #[arg(long)]
    indirect_passes: Option<String>,
    /// wgpu backend: vulkan, gl, ... (default: WGPU_BACKEND, else any).
    #[arg(long)]
    backend: Option<String>,
    /// Print the device line (adapter, backend, driver) and exit.
    #[arg(long)]
    device_info: bool,
    /// No progress bar (it is hidden anyway when stderr is not a terminal).
    #[arg(long)]
    no_progress: bool,
    /// The frames axis: frame counts, comma-separated (e.g. 1,2,4,8,16,32,64). The converging
    /// pipeline accumulates that many frames, still and orbiting, filter on and off, at the
    /// first output size and the reference RSM resolution; NAME_frames.csv and a section of
    /// NAME.md hold the results.
    #[arg(long, value_name = "LIST")]
    frames: Option<String>,
    /// The pipeline of the frames axis.
    #[arg(long, default_value = "pipelines/converge.ron")]
    frames_pipeline: PathBuf,
    /// Degrees the camera turns about +y per frame in the orbiting series of the frames axis.
    #[arg(long, default_value_t = 0.5, allow_hyphen_values = true)]
    orbit_step: f32,
    /// Only the frames axis: no single-frame points.
    #[arg(long)]
    frames_only: bool,
    /// The frames axis also runs its still series with `rsm.occlusion` on, and compares every
    /// still series with the whole map with exact visibility (the scene's triangles).
    #[arg(long)]
    frames_visibility: bool,
    /// The frames axis also runs its still series (filter on) with `rsm.bounces` 1, 2 and 3
    /// against the exact references of that many bounces (a directional first light); with
    /// --frames-visibility, with `rsm.occlusion` and references with exact visibility.
    #[arg(long)]
    frames_bounces: bool,
    /// The frames axis per scene instead of --scene's series: `shipped` (every
    /// assets/scenes/*.ron) or scene files, comma-separated. Each renders its still series
    /// (filter on) at every --size and the reference RSM resolution, against the whole-map
    /// gather of --reference-pipeline on the GPU; a scene without indirect light is skipped.
    /// NAME_scenes.csv, NAME_scenes.png and a section of NAME.md hold the results.
    #[arg(long, value_name = "LIST")]
    scenes: Option<String>,
    /// The scenes axis once per denoiser, comma-separated: `atrous` (the à-trous passes, the
    /// default's), `oidn` (Open Image Denoise alone), `both`, `neither`; with
    /// --frames-pipeline pipelines/converge_oidn.ron (a build with `--features oidn` for the
    /// last three). Each row's wall clock is of every frame so far (docs/denoiser.md).
    #[arg(long, value_name = "LIST")]
    denoisers: Option<String>,
    /// The scenes axis's reference: this pipeline with `rsm.sampler=whole`, view `indirect`.
    #[arg(long, default_value = "pipelines/rsm.ron")]
    reference_pipeline: PathBuf,
    /// The light sweep instead of the other axes: scene files with animated lights,
    /// comma-separated, played at --light-time-step for --light-frames frames at every --size,
    /// each frame against the whole-map gather at its time, with the temporal gradients and with
    /// `temporal.gradients=false` (sweep/light_sweep.rs). NAME_lights.csv, NAME_lights.png and
    /// NAME.md hold the results.
    #[arg(long, value_name = "LIST")]
    light_sweep: Option<String>,
    #[arg(long, default_value_t = 32)]
    light_frames: u32,
    /// Seconds a frame: 1/30 turns the shipped turning sun one degree a frame.
    #[arg(long, default_value_t = 1.0 / 30.0)]
    light_time_step: f32,
    /// Compare the first frame and every K-th (each comparison renders a whole-map reference).
    #[arg(long, default_value_t = 1)]
    light_every: u32,
}

pub(crate) fn describe(p: &Point) -> String {
    format!(
        "{}x{} rsm {} r {} {} {} interp {}",
        p.size.0,
        p.size.1,
        p.rsm,
        p.radius,
        p.sampler,
        if p.vpl == 0 {
            "-".to_owned()
        } else {
            format!("{} vpl", p.vpl)
        },
        if p.interp { "on" } else { "off" }
    )
}

pub fn run(args: SweepArgs) -> Result<ExitCode> {
    let started = Instant::now();
    if args.reps == 0 {
        bail!("--reps must be at least 1");
    }
    let Some(time) = TimeBase::parse(&args.time) else {
        bail!("--time {}: expected gpu or wall", args.time);
    };
    let axes = parse_axes(&args)?;
    let points = if args.frames_only {
        Vec::new()
    } else {
        grid::points(&axes, &args.grids)?
    };
    let frame_counts = parse_frame_counts(&args)?;
    let scene_list = parse_scene_list(&args, &frame_counts)?;
    let scene_path = crate::load::existing(&args.scene);
    let scene = bounce_scene::Scene::load(&scene_path)?;
    let pipeline = crate::load::existing(&args.pipeline);
    let session = Session::new(
        &pipeline,
        scene,
        &GpuOptions {
            backend: args.backend.clone(),
            force_fallback: false,
        },
    )?;
    let device = session.gpu.description();
    if args.device_info {
        println!("{device}");
        return Ok(ExitCode::SUCCESS);
    }
    eprintln!("device: {device}");
    let ref_rsm = args
        .ref_rsm
        .unwrap_or_else(|| points.iter().map(|p| p.rsm).max().unwrap_or(256));
    if let Some(list) = &args.light_sweep {
        return run_light_sweep(&session, &args, list, &axes, ref_rsm, &device, started);
    }
    let mut sweep = new_sweep(&session, &args, &pipeline, &points)?;
    let mut rows = run_points(&mut sweep, &points, ref_rsm)?;
    report::mark_fronts(&mut rows, time);
    let mut scene_results = None;
    let (frames_rows, bounce_rows) = if let Some(scenes) = scene_list {
        scene_results = Some(scenes::run_axis(
            &session,
            &args,
            scenes,
            &axes,
            ref_rsm,
            frame_counts,
        )?);
        (Vec::new(), Vec::new())
    } else if frame_counts.is_empty() {
        (Vec::new(), Vec::new())
    } else {
        let size = axes.size.first().copied().unwrap_or((1280, 720));
        run_frames_axis(&session, &args, &scene_path, size, ref_rsm, frame_counts)?
    };
    let frames = FramesResults {
        rows: &frames_rows,
        bounces: &bounce_rows,
        scenes: scene_results.as_ref(),
    };
    write_outputs(&args, &device, ref_rsm, time, &rows, &frames, started)?;
    Ok(ExitCode::SUCCESS)
}

/// The single-frame axes from the flags.
fn parse_axes(args: &SweepArgs) -> Result<Axes> {
    Ok(Axes {
        vpl: parse_list(&args.vpl, parse_u32).context("--vpl")?,
        rsm: parse_list(&args.rsm, parse_u32).context("--rsm")?,
        radius: parse_list(&args.radius, parse_fraction).context("--radius")?,
        sampler: parse_list(&args.sampler, parse_sampler).context("--sampler")?,
        interp: parse_list(&args.interp, parse_interp).context("--interp")?,
        size: parse_list(&args.size, parse_size).context("--size")?,
    })
}

/// The frames axis's frame counts (none without `--frames`).
fn parse_frame_counts(args: &SweepArgs) -> Result<Vec<u32>> {
    let frame_counts = match &args.frames {
        Some(list) => parse_list(list, parse_u32).context("--frames")?,
        None => Vec::new(),
    };
    if args.frames_only && frame_counts.is_empty() {
        bail!("--frames-only needs --frames LIST");
    }
    if frame_counts.contains(&0) {
        bail!("--frames: a frame count is at least 1");
    }
    Ok(frame_counts)
}

/// The scenes of `--scenes`, checked against the other flags before the device opens.
fn parse_scene_list(args: &SweepArgs, frame_counts: &[u32]) -> Result<Option<Vec<PathBuf>>> {
    let Some(list) = &args.scenes else {
        if args.denoisers.is_some() {
            bail!("--denoisers needs --scenes LIST");
        }
        return Ok(None);
    };
    if frame_counts.is_empty() {
        bail!("--scenes needs --frames LIST");
    }
    if let Some(list) = &args.denoisers {
        scenes::parse_denoisers(list)?;
    }
    if args.frames_visibility || args.frames_bounces {
        bail!(
            "--scenes runs the still series alone: not with --frames-visibility or --frames-bounces"
        );
    }
    scenes::parse_scenes(list).map(Some)
}

/// The sweep of the single-frame points, once the pipeline has the names it varies and reads.
fn new_sweep<'a>(
    session: &'a Session,
    args: &'a SweepArgs,
    pipeline: &std::path::Path,
    points: &[Point],
) -> Result<Sweep<'a>> {
    let names = &config::POINTS;
    let interpolated = points.iter().any(|p| p.interp);
    let swept = names.resolve(pipeline, &session.graph, interpolated)?;
    let indirect_passes = match &args.indirect_passes {
        Some(list) => passes_named(&session.graph, list),
        None => swept.timed_passes,
    };
    let base = bounce_session::sets::parse_sets(&session.graph, &args.sets)?;
    let float = |name: &str, default: f64| base.float(name).unwrap_or(default) as f32;
    Ok(Sweep {
        names,
        has_rsm_switch: swept.has_switch,
        session,
        args,
        strength: float(names.reference.strength, 1.0),
        clamp_k: float(names.reference.clamp, 1.0),
        base,
        has_interp: swept.has_interpolation,
        indirect_view: swept.indirect_view,
        recompute_view: swept.recompute_view,
        indirect_passes,
        maps: Default::default(),
    })
}

/// The passes `--indirect-passes` names: each name, or a per-light pass under it (`indirect`
/// names `indirect.sun`).
fn passes_named(graph: &bounce_graph::Graph, list: &str) -> Vec<String> {
    let names: Vec<&str> = list
        .split(',')
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .collect();
    graph
        .passes
        .iter()
        .map(|p| p.name.clone())
        .filter(|n| {
            names
                .iter()
                .any(|p| n == p || n.strip_prefix(p).is_some_and(|r| r.starts_with('.')))
        })
        .collect()
}

/// Measures every single-frame point, printing a line for each, under a progress bar.
fn run_points(sweep: &mut Sweep, points: &[Point], ref_rsm: u32) -> Result<Vec<Row>> {
    let progress = if sweep.args.no_progress {
        ProgressBar::hidden()
    } else {
        ProgressBar::new(points.len() as u64)
    };
    progress.set_style(
        ProgressStyle::with_template("{elapsed_precise} [{bar:32}] {pos}/{len} {msg}")?
            .progress_chars("=> "),
    );
    let mut memo = Memo::default();
    let mut rows = Vec::new();
    for point in points {
        progress.set_message(describe(point));
        let row = sweep.point(point, &mut memo, ref_rsm, &progress)?;
        progress.suspend(|| {
            eprintln!(
                "{:<52} indirect {:>8.2} ms (wall {:>8.2})  frame {:>8.2} ms  error vs full {:>6.2}%  vs whole {:>6.2}%{}",
                describe(point),
                row.indirect_ms.median,
                row.indirect_wall_ms,
                row.frame_wall_ms.median,
                100.0 * row.err_indirect_full,
                100.0 * row.err_indirect_whole,
                row.recomputed
                    .map_or(String::new(), |r| format!("  recomputed {:.1}%", 100.0 * r))
            )
        });
        rows.push(row);
        progress.inc(1);
    }
    progress.finish_and_clear();
    Ok(rows)
}

/// The frames axis (and its bounces series with `--frames-bounces`) on the converging pipeline.
fn run_frames_axis(
    session: &Session,
    args: &SweepArgs,
    scene_path: &std::path::Path,
    size: (u32, u32),
    ref_rsm: u32,
    frame_counts: Vec<u32>,
) -> Result<(Vec<frames::FramesRow>, Vec<frames_bounces::BouncesRow>)> {
    let scene = bounce_scene::Scene::load(scene_path)?;
    let frames_session = Session::with_gpu(
        session.gpu.clone(),
        &crate::load::existing(&args.frames_pipeline),
        scene,
    )?;
    config::FRAMES.check(
        &args.frames_pipeline,
        &frames_session.graph,
        args.frames_visibility,
        args.frames_bounces,
    )?;
    let base = bounce_session::sets::parse_sets(&frames_session.graph, &args.sets)?;
    let axis = frames::FramesSweep {
        session: &frames_session,
        base,
        size,
        rsm: ref_rsm,
        frames: frame_counts,
        orbit_step: args.orbit_step,
        ref_pixels: args.ref_pixels,
        visibility: args.frames_visibility,
    };
    let rows = axis.run(|what| eprintln!("{what}"))?;
    for r in &rows {
        eprintln!(
            "{:<6} filter {:<3}{} {:>3} frames  frame {:>8.2} ms  total {:>9.1} ms  error vs whole {:>6.2}%{}",
            if r.orbit { "orbit" } else { "still" },
            if r.filter { "on" } else { "off" },
            if r.occlusion { " occlusion" } else { "" },
            r.frames,
            r.frame_wall_ms,
            r.total_wall_ms,
            100.0 * r.err_indirect_whole,
            r.err_indirect_visible.map_or(String::new(), |e| format!(
                "  vs exact visibility {:>6.2}%",
                100.0 * e
            ))
        );
    }
    if !args.frames_bounces {
        return Ok((rows, Vec::new()));
    }
    let bounces = axis.bounces(|what| eprintln!("{what}"))?;
    for r in &bounces {
        eprintln!(
            "still  filter on  {} bounce(s) {:>3} frames  total {:>9.1} ms  error vs exact {:>6.2}%",
            r.bounces,
            r.frames,
            r.total_wall_ms,
            100.0 * r.err_indirect_exact
        );
    }
    Ok((rows, bounces))
}

/// What the frames axis measured: its series, the bounces series, and the scenes axis.
struct FramesResults<'a> {
    rows: &'a [frames::FramesRow],
    bounces: &'a [frames_bounces::BouncesRow],
    scenes: Option<&'a scenes::ScenesResults>,
}

/// The CSV, the plot and the Markdown report.
fn write_outputs(
    args: &SweepArgs,
    device: &str,
    ref_rsm: u32,
    time: TimeBase,
    rows: &[Row],
    frames: &FramesResults<'_>,
    started: Instant,
) -> Result<()> {
    let frames_rows = frames.rows;
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("{}: cannot create the folder", args.out.display()))?;
    let path = |ext: &str| args.out.join(format!("{}.{ext}", args.name));
    let csv = path("csv");
    if !rows.is_empty() {
        std::fs::write(&csv, csv::csv(device, ref_rsm, time, rows))
            .with_context(|| format!("{}: cannot write", csv.display()))?;
    }
    let png = path("png");
    // A sweep of the frames axis alone has no single-frame points to plot.
    if !rows.is_empty() {
        plot::plot(&png, device, time, rows)?;
    }
    let command: Vec<String> = std::iter::once("bounce".to_owned())
        .chain(std::env::args().skip(1))
        .collect();
    let png_name = format!("{}.png", args.name);
    let md = path("md");
    let ctx = report::Context {
        device,
        command: &command.join(" "),
        scene: &args.scene.display().to_string(),
        pipeline: &args.pipeline.display().to_string(),
        ref_rsm,
        ref_pixels: args.ref_pixels,
        warmup: args.warmup,
        reps: args.reps,
        seconds: started.elapsed().as_secs_f64(),
        plot: (!rows.is_empty()).then_some(png_name.as_str()),
        time,
    };
    let mut text = report::markdown(&ctx, rows);
    if !frames_rows.is_empty() {
        text.push_str(&frames::markdown(frames_rows, args.orbit_step));
        let frames_csv = args.out.join(format!("{}_frames.csv", args.name));
        std::fs::write(&frames_csv, frames::csv(device, frames_rows))
            .with_context(|| format!("{}: cannot write", frames_csv.display()))?;
        let frames_png = format!("{}_frames.png", args.name);
        frames_plot::plot(&args.out.join(&frames_png), device, frames_rows)?;
        text.push_str(&format!(
            "\n![error against accumulated frames]({frames_png})\n"
        ));
    }
    if !frames.bounces.is_empty() {
        text.push_str(&frames_bounces::markdown(
            frames.bounces,
            args.frames_visibility,
        ));
        let bounces_csv = args.out.join(format!("{}_bounces.csv", args.name));
        std::fs::write(&bounces_csv, frames_bounces::csv(device, frames.bounces))
            .with_context(|| format!("{}: cannot write", bounces_csv.display()))?;
    }
    if let Some(results) = frames.scenes {
        text.push_str(&scenes_report::write(args, device, results)?);
    }
    std::fs::write(&md, text).with_context(|| format!("{}: cannot write", md.display()))?;
    eprintln!(
        "wrote {} ({} points, {} frame counts, {} scene rows, {:.0} s)",
        args.out.join(format!("{}.*", args.name)).display(),
        rows.len(),
        frames_rows.len(),
        frames.scenes.map_or(0, |s| s.rows.len()),
        started.elapsed().as_secs_f64()
    );
    Ok(())
}

/// `--light-sweep`: the light sweep alone, its CSV, plot and Markdown.
fn run_light_sweep(
    session: &Session,
    args: &SweepArgs,
    list: &str,
    axes: &Axes,
    ref_rsm: u32,
    device: &str,
    started: Instant,
) -> Result<ExitCode> {
    if args.light_frames == 0 || !args.light_time_step.is_finite() {
        bail!("--light-frames must be at least 1 and --light-time-step finite");
    }
    let sweep = light_sweep::LightSweep {
        gpu: &session.gpu,
        pipeline: crate::load::existing(&args.frames_pipeline),
        reference_pipeline: crate::load::existing(&args.reference_pipeline),
        sets: &args.sets,
        scenes: scenes::parse_scenes(list)?,
        sizes: axes.size.clone(),
        rsm: ref_rsm,
        frames: args.light_frames,
        step: args.light_time_step,
        every: args.light_every,
    };
    let rows = sweep.run(|what| eprintln!("{what}"))?;
    for r in &rows {
        eprintln!(
            "{:<28} {:<9} {}x{} frame {:>3}  error vs whole {:>6.2}%  mean ratio {:.3}",
            r.scene,
            r.mode,
            r.size.0,
            r.size.1,
            r.frame,
            100.0 * r.err_indirect,
            r.mean_ratio
        );
    }
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("{}: cannot create the folder", args.out.display()))?;
    let csv = args.out.join(format!("{}_lights.csv", args.name));
    std::fs::write(&csv, light_sweep::csv(device, &rows))
        .with_context(|| format!("{}: cannot write", csv.display()))?;
    let png = format!("{}_lights.png", args.name);
    scenes_plot::plot_titled(
        &args.out.join(&png),
        device,
        &light_sweep::plot_rows(&rows),
        (
            "pipelines/converge.ron, lights moving",
            "still camera, each frame against the whole-map gather at its light",
        ),
        "frame",
    )?;
    let command: Vec<String> = std::iter::once("bounce".to_owned())
        .chain(std::env::args().skip(1))
        .collect();
    let mut text = format!(
        "# Light sweep\n\n`{}`\n\ndevice: {device}; {:.0} s\n",
        command.join(" "),
        started.elapsed().as_secs_f64()
    );
    text.push_str(&light_sweep::markdown(&rows, args.light_time_step, &png));
    let md = args.out.join(format!("{}.md", args.name));
    std::fs::write(&md, text).with_context(|| format!("{}: cannot write", md.display()))?;
    eprintln!("wrote {} ({} rows)", md.display(), rows.len());
    Ok(ExitCode::SUCCESS)
}
