//! What `bounce render` says of the frames it rendered: the timing summary on stderr and the
//! `--report FILE.json` record, per frame: wall clock, the steps that ran with their GPU times
//! (and, for a pass that re-rendered only part of its targets because objects moved, the
//! rectangle per face), the steps skipped.

use anyhow::{Context, Result};
use bounce_gpu::FrameReport;
use serde::Serialize;
use std::path::Path;

#[derive(Serialize)]
struct Report<'a> {
    device: &'a str,
    pipeline: String,
    view: &'a str,
    width: u32,
    height: u32,
    frames: Vec<FrameRecord<'a>>,
}

#[derive(Serialize)]
struct FrameRecord<'a> {
    frame: usize,
    /// The history's frame index the frame ran with (0: a reset, nothing reused).
    history_index: u32,
    wall_ms: f64,
    /// Sum of the GPU times of the steps that ran; absent without timestamp queries.
    gpu_ms: Option<f64>,
    ran: Vec<StepRecord<'a>>,
    skipped: &'a [String],
}

#[derive(Serialize)]
struct StepRecord<'a> {
    step: &'a str,
    gpu_ms: Option<f64>,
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
) -> Result<()> {
    let frames = reports
        .iter()
        .enumerate()
        .map(|(i, r)| FrameRecord {
            frame: i,
            history_index: r.clock.index,
            wall_ms: r.wall_ms,
            gpu_ms: r.gpu_ms.as_ref().map(|t| t.iter().sum()),
            ran: r
                .steps
                .iter()
                .enumerate()
                .map(|(k, step)| {
                    let faces = r.partial.get(k).and_then(Option::as_ref);
                    StepRecord {
                        step,
                        gpu_ms: r.gpu_ms.as_ref().and_then(|t| t.get(k)).copied(),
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
        })
        .collect();
    let report = Report {
        device: context.device,
        pipeline: context.pipeline.display().to_string(),
        view: context.view,
        width: context.size.0,
        height: context.size.1,
        frames,
    };
    let text = serde_json::to_string_pretty(&report).context("encoding the frame report")?;
    std::fs::write(path, text + "\n").with_context(|| format!("{}: cannot write", path.display()))
}

/// Median GPU time per step over the frames after the first (lavapipe compiles shaders lazily,
/// so the first frame is slower; all frames when there is only one), over the frames that ran
/// the step.
pub fn print_timings(reports: &[FrameReport]) {
    let warm = if reports.len() > 1 {
        &reports[1..]
    } else {
        reports
    };
    if warm.iter().any(|r| r.gpu_ms.is_none()) {
        let names = warm.first().map(|r| r.steps.join(", ")).unwrap_or_default();
        eprintln!("passes: {names} (no timestamp queries on this device)");
    }
    let mut names: Vec<&str> = Vec::new();
    for r in warm {
        for s in &r.steps {
            if !names.contains(&s.as_str()) {
                names.push(s);
            }
        }
    }
    let timed = warm.iter().all(|r| r.gpu_ms.is_some());
    let mut total = 0.0;
    for name in names.iter().filter(|_| timed) {
        let mut times: Vec<f64> = warm
            .iter()
            .filter_map(|r| {
                let k = r.steps.iter().position(|s| s == name)?;
                r.gpu_ms.as_ref().and_then(|t| t.get(k)).copied()
            })
            .collect();
        times.sort_by(f64::total_cmp);
        let median = times.get(times.len() / 2).copied().unwrap_or(0.0);
        total += median;
        eprintln!(
            "  {name:<20} {median:9.3} ms  (ran in {} frame(s))",
            times.len()
        );
    }
    eprintln!(
        "  {:<20} {total:9.3} ms (sum of medians over {} frame(s))",
        "total",
        warm.len()
    );
    let mut wall: Vec<f64> = warm.iter().map(|r| r.wall_ms).collect();
    wall.sort_by(f64::total_cmp);
    if let Some(median) = wall.get(wall.len() / 2) {
        eprintln!(
            "  {:<20} {median:9.3} ms (median wall clock, submit to completion)",
            "frame"
        );
    }
}
