//! What `bounce render` says of the frames it rendered: the timing summary on stderr and the
//! `--report FILE.json` record, per frame: wall clock, the steps that ran with their times
//! (and, for a pass that re-rendered only part of its targets because objects moved, the
//! rectangle per face), the steps skipped, those that overlapped a host pass's kernel. A step whose kind of pass this device's timestamps
//! do not measure has no time: it is marked `unreliable`, never given a number.

use anyhow::{Context, Result};
use bounce_gpu::{FrameReport, PassTimers, TimeSource};
use serde::Serialize;
use std::path::Path;

#[derive(Serialize)]
struct Report<'a> {
    device: &'a str,
    pipeline: String,
    view: &'a str,
    width: u32,
    height: u32,
    /// With `--effects auto`: the choice, what it was estimated and measured from.
    #[serde(skip_serializing_if = "Option::is_none")]
    effects: Option<serde_json::Value>,
    frames: Vec<FrameRecord<'a>>,
}

#[derive(Serialize)]
struct FrameRecord<'a> {
    frame: usize,
    /// The history's frame index the frame ran with (0: a reset, nothing reused).
    history_index: u32,
    wall_ms: f64,
    /// How the steps were timed: `timestamps` or `wall_clock` (each step submitted alone);
    /// absent without timestamp queries.
    timing: Option<&'static str>,
    /// Sum of the times of the steps that ran; absent unless every one was measured.
    pass_ms: Option<f64>,
    ran: Vec<StepRecord<'a>>,
    skipped: &'a [String],
    /// The steps that ran on the GPU while a host pass's kernel ran on the CPU.
    overlapped: &'a [String],
}

#[derive(Serialize)]
struct StepRecord<'a> {
    step: &'a str,
    /// Milliseconds, where measured.
    ms: Option<f64>,
    /// True where the frame was timed by timestamps and this device's timestamps do not
    /// measure this kind of pass.
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    unreliable: bool,
    /// Objects (instances) drawn, over all faces; absent for a step that draws none.
    #[serde(skip_serializing_if = "Option::is_none")]
    instances: Option<u32>,
    /// Present (true) only for a pass that re-rendered part of its targets.
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    partial: bool,
    /// With `partial`: per face, the rectangles of texels redone, each `[x0, y0, x1, y1]` (rows
    /// from the top, ends exclusive); none for a face left as it was.
    #[serde(skip_serializing_if = "Option::is_none")]
    rects: Option<Vec<Vec<[u32; 4]>>>,
}

/// What the report is about besides its frames.
pub struct ReportContext<'a> {
    pub device: &'a str,
    pub pipeline: &'a Path,
    pub view: &'a str,
    pub size: (u32, u32),
}

/// Writes the frames' report as JSON to `path`.
pub fn write_report(
    path: &Path,
    context: &ReportContext<'_>,
    reports: &[FrameReport],
    effects: Option<serde_json::Value>,
) -> Result<()> {
    let frames = reports
        .iter()
        .enumerate()
        .map(|(i, r)| FrameRecord {
            frame: i,
            history_index: r.clock.index,
            wall_ms: r.wall_ms,
            timing: r.times.as_ref().map(|t| source_name(t.source)),
            pass_ms: r.times.as_ref().and_then(|t| t.total()),
            ran: r
                .steps
                .iter()
                .enumerate()
                .map(|(k, step)| {
                    let faces = r.partial.get(k).and_then(Option::as_ref);
                    let ms = r.times.as_ref().map(|t| t.ms.get(k).copied().flatten());
                    StepRecord {
                        step,
                        ms: ms.flatten(),
                        unreliable: ms.is_some_and(|m| m.is_none()),
                        instances: r.drawn.get(k).filter(|d| d.calls > 0).map(|d| d.instances),
                        partial: faces.is_some(),
                        rects: faces.map(|f| {
                            f.iter()
                                .map(|rects| {
                                    rects.iter().map(|r| [r.x0, r.y0, r.x1, r.y1]).collect()
                                })
                                .collect()
                        }),
                    }
                })
                .collect(),
            skipped: &r.skipped,
            overlapped: &r.overlapped,
        })
        .collect();
    let report = Report {
        device: context.device,
        pipeline: context.pipeline.display().to_string(),
        view: context.view,
        width: context.size.0,
        height: context.size.1,
        effects,
        frames,
    };
    let text = serde_json::to_string_pretty(&report).context("encoding the frame report")?;
    std::fs::write(path, text + "\n").with_context(|| format!("{}: cannot write", path.display()))
}

fn source_name(source: TimeSource) -> &'static str {
    match source {
        TimeSource::Timestamps => "timestamps",
        TimeSource::WallClock => "wall_clock",
    }
}

/// One step's median time over the frames that ran it and measured it; `None` where it ran but
/// none of those frames measured it.
fn median_time(frames: &[FrameReport], name: &str) -> Option<f64> {
    let mut times: Vec<f64> = frames
        .iter()
        .filter_map(|r| {
            let k = r.steps.iter().position(|s| s == name)?;
            r.times.as_ref()?.ms.get(k).copied().flatten()
        })
        .collect();
    times.sort_by(f64::total_cmp);
    times.get(times.len() / 2).copied()
}

/// Median time per step over the frames after the first (lavapipe compiles shaders lazily, so
/// the first frame is slower; all frames when there is only one), over the frames that ran the
/// step. A step this device could not time is printed `unreliable`, with what the timestamp
/// check found (`timers`).
pub fn print_timings(reports: &[FrameReport], timers: Option<&PassTimers>) {
    let warm = if reports.len() > 1 {
        &reports[1..]
    } else {
        reports
    };
    let mut names: Vec<&str> = Vec::new();
    for r in warm {
        for s in &r.steps {
            if !names.contains(&s.as_str()) {
                names.push(s);
            }
        }
    }
    if warm.iter().any(|r| r.times.is_none()) {
        eprintln!(
            "passes: {} (no timestamp queries on this device; --timing wall-clock times them)",
            names.join(", ")
        );
        return;
    }
    let source = warm.iter().find_map(|r| r.times.as_ref()).map(|t| t.source);
    let how = match source {
        Some(TimeSource::WallClock) => "each pass submitted alone, wall clock",
        _ => "timestamp queries",
    };
    eprintln!("pass times ({how}; median over {} frame(s)):", warm.len());
    let mut total = Some(0.0);
    for name in &names {
        let ran = warm
            .iter()
            .filter(|r| r.steps.iter().any(|s| s == name))
            .count();
        match median_time(warm, name) {
            Some(median) => {
                total = total.map(|t| t + median);
                eprintln!("  {name:<20} {median:9.3} ms  (ran in {ran} frame(s))");
            }
            None => {
                total = None;
                eprintln!("  {name:<20} unreliable  (ran in {ran} frame(s))");
            }
        }
    }
    match total {
        Some(total) => eprintln!("  {:<20} {total:9.3} ms (sum of medians)", "total"),
        None => {
            eprintln!(
                "  {:<20} {:>9} (this device's timestamps do not measure every kind of pass; \
                 --timing wall-clock times them)",
                "total", "-"
            );
            if let Some(t) = timers {
                eprintln!(
                    "  timestamp check: compute: {}; render: {}",
                    t.compute.finding, t.render.finding
                );
            }
        }
    }
    let mut wall: Vec<f64> = warm.iter().map(|r| r.wall_ms).collect();
    wall.sort_by(f64::total_cmp);
    if let Some(median) = wall.get(wall.len() / 2) {
        eprintln!(
            "  {:<20} {median:9.3} ms (median wall clock, submit to completion)",
            "frame"
        );
    }
}
