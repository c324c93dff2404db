//! What a sweep writes: one row per point, as CSV and as a Markdown report with the Pareto
//! fronts and the two targets of issue 5 read off the measurements.

use super::grid::Point;
use super::stats::{Spread, error_at, front, pareto_front};
use bounce_reference::Sampler;
use std::fmt::Write;

/// The measurements of one point.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    pub point: Point,
    pub radius_texels: f32,
    pub factor: u32,
    pub warmup: u32,
    pub reps: u32,
    /// GPU time of the indirect passes (timestamp queries), per frame.
    pub indirect_ms: Spread,
    /// GPU time of all passes, per frame (median).
    pub frame_gpu_ms: f64,
    /// The wall-clock cost of the indirect light: the median over the repetitions of this
    /// point's frame time minus that of the same frame with `rsm.enabled = false` (no RSM pass, no
    /// gather: a clear), rendered in turn with it.
    pub indirect_wall_ms: f64,
    /// The median frame time of that frame without indirect light.
    pub baseline_wall_ms: f64,
    /// Wall clock from submission to completion, per frame.
    pub frame_wall_ms: Spread,
    /// The share of geometry pixels gathered at full resolution (interpolation only).
    pub recomputed: Option<f64>,
    pub err_indirect_full: f64,
    pub err_final_full: f64,
    pub err_indirect_whole: f64,
    pub err_final_whole: f64,
    pub ref_pixels: usize,
    pub pareto_indirect: bool,
    pub pareto_final: bool,
    /// Median GPU ms of each indirect pass that ran, in plan order.
    pub steps: Vec<(String, f64)>,
}

/// The CSV header: the columns every sweep writes, in this order.
pub const COLUMNS: [&str; 32] = [
    "device",
    "width",
    "height",
    "rsm",
    "radius",
    "radius_texels",
    "sampler",
    "vpl",
    "interp",
    "factor",
    "warmup",
    "reps",
    "indirect_ms",
    "indirect_ms_min",
    "indirect_ms_max",
    "frame_gpu_ms",
    "indirect_wall_ms",
    "baseline_wall_ms",
    "time_base",
    "frame_wall_ms",
    "frame_wall_ms_min",
    "frame_wall_ms_max",
    "recomputed",
    "err_indirect_full",
    "err_final_full",
    "err_indirect_whole",
    "err_final_whole",
    "ref_pixels",
    "ref_rsm",
    "pareto_indirect",
    "pareto_final",
    "steps",
];

/// Which measure of the indirect passes' time the fronts, the targets and the plot use.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TimeBase {
    /// The sum of the indirect passes' GPU timestamps.
    Gpu,
    /// The frame's wall-clock time minus the frame without indirect light (`indirect_wall_ms`).
    Wall,
}

impl TimeBase {
    pub fn parse(text: &str) -> Option<TimeBase> {
        match text {
            "gpu" => Some(TimeBase::Gpu),
            "wall" => Some(TimeBase::Wall),
            _ => None,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            TimeBase::Gpu => "gpu",
            TimeBase::Wall => "wall",
        }
    }

    /// The indirect time of a row in this measure.
    pub fn of(self, row: &Row) -> f64 {
        match self {
            TimeBase::Gpu => row.indirect_ms.median,
            TimeBase::Wall => row.indirect_wall_ms,
        }
    }

    pub fn label(self) -> &'static str {
        match self {
            TimeBase::Gpu => "indirect passes, ms (timestamps, or each pass alone)",
            TimeBase::Wall => "indirect light, wall-clock ms (frame minus frame without it)",
        }
    }
}

/// Marks the Pareto fronts, per output size (times at different sizes do not compare):
/// indirect error against `full` over indirect time, final error against `whole` over frame
/// time.
pub fn mark_fronts(rows: &mut [Row], time: TimeBase) {
    let sizes: Vec<(u32, u32)> = rows.iter().fold(Vec::new(), |mut v, r| {
        if !v.contains(&r.point.size) {
            v.push(r.point.size);
        }
        v
    });
    for size in sizes {
        let idx: Vec<usize> = (0..rows.len())
            .filter(|&i| rows[i].point.size == size)
            .collect();
        let ind: Vec<(f64, f64)> = idx
            .iter()
            .map(|&i| (time.of(&rows[i]), rows[i].err_indirect_full))
            .collect();
        let fin: Vec<(f64, f64)> = idx
            .iter()
            .map(|&i| (rows[i].frame_wall_ms.median, rows[i].err_final_whole))
            .collect();
        for ((&i, a), b) in idx.iter().zip(pareto_front(&ind)).zip(pareto_front(&fin)) {
            rows[i].pareto_indirect = a;
            rows[i].pareto_final = b;
        }
    }
}

fn pct(x: f64) -> String {
    if x.is_finite() {
        format!("{:.1}%", 100.0 * x)
    } else {
        "-".to_owned()
    }
}

fn ms(s: &Spread) -> String {
    if s.median.is_finite() {
        format!("{:.1} ({:.1}–{:.1})", s.median, s.min, s.max)
    } else {
        "-".to_owned()
    }
}

/// What the report says about its inputs, for the Markdown header.
pub struct Context<'a> {
    pub device: &'a str,
    pub command: &'a str,
    pub scene: &'a str,
    pub pipeline: &'a str,
    pub ref_rsm: u32,
    pub ref_pixels: usize,
    pub warmup: u32,
    pub reps: u32,
    pub seconds: f64,
    pub plot: Option<&'a str>,
    pub time: TimeBase,
}

// Whole: the report's header and tables in the order a reader meets them.
pub fn markdown(ctx: &Context, rows: &[Row]) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "# bounce sweep\n");
    let _ = writeln!(out, "- device: `{}`", ctx.device);
    let _ = writeln!(out, "- command: `{}`", ctx.command);
    if rows.is_empty() {
        // A sweep of the frames axis alone: the grid's notes and its empty table say nothing.
        let _ = writeln!(out, "- no single-frame points; {:.0} s in all", ctx.seconds);
        return out;
    }
    let _ = writeln!(
        out,
        "- scene `{}`, pipeline `{}`; {} warm-up frame(s), then the median (and min–max) of {} \
         frame(s) per point; {} points in {:.0} s",
        ctx.scene,
        ctx.pipeline,
        ctx.warmup,
        ctx.reps,
        rows.len(),
        ctx.seconds
    );
    let _ = writeln!(
        out,
        "- gather radius: a fraction of the RSM side (the `r` column), so that a setting has the \
         same world radius at every RSM resolution (0.098 is the seed's 25 texels at 256²)"
    );
    let _ = writeln!(
        out,
        "- errors: relative RMSE over rgb on {} pseudo-random geometry pixels per output size, \
         computed by the CPU reference (bounce-reference) from the read-back maps. **vs full**: \
         against `full` (every texel in the disk) at the point's own RSM resolution and radius: \
         the sampling error, which the VPL count, the sampler and the interpolation control. \
         **vs whole**: against `whole` (every texel of the map) at the finest RSM, {}²: the total \
         error, with the radius bias and the coarser map's own error (its flux quantisation, the \
         clamp distance growing with the texel); read the RSM-resolution axis on this one. \
         *Final* errors are relative to the final image (direct + indirect; for *vs whole* the \
         reference direct light uses the {}² shadow map too).",
        ctx.ref_pixels, ctx.ref_rsm, ctx.ref_rsm
    );
    let _ = writeln!(
        out,
        "- indirect GPU ms: the time of the indirect passes, from timestamp queries where this \
         device's timestamps measure passes, else each pass submitted alone and timed by the \
         wall clock (docs/backends.md#timings): `indirect` \
         (the full-resolution gather) without interpolation; `interp_gbuffer` + \
         `indirect_lowres` + `interpolate` + `indirect` (now gathering only the rejected pixels) \
         + `interp_merge` with it. Indirect wall ms: the median over the repetitions of the \
         frame's wall-clock time minus that of the same frame with `rsm.enabled=false` (no RSM \
         pass, no gather) rendered right after it, i.e. everything the indirect light costs, \
         measured under the same load. Frame ms: wall clock, submission to completion. The fronts, the \
         plot and the targets use the **{}** measure{}. *front*: on the Pareto front of indirect \
         error vs full over indirect time (I) or of final error vs whole over frame time (F), \
         per output size.\n",
        ctx.time.name(),
        if ctx.time == TimeBase::Wall {
            " (the frame as a whole, overlap and all)"
        } else {
            ""
        }
    );
    if let Some(plot) = ctx.plot {
        let _ = writeln!(out, "![error against time]({plot})\n");
    }
    let _ = writeln!(
        out,
        "| size | RSM | r | sampler | VPLs | interp | indirect GPU ms | indirect wall ms | frame ms | recomputed | indirect vs full | final vs full | indirect vs whole | final vs whole | front |"
    );
    let _ = writeln!(
        out,
        "|---|---:|---:|---|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---|"
    );
    for r in rows {
        let p = &r.point;
        let front = match (r.pareto_indirect, r.pareto_final) {
            (true, true) => "I F",
            (true, false) => "I",
            (false, true) => "F",
            (false, false) => "",
        };
        let _ = writeln!(
            out,
            "| {}x{} | {} | {:.3} | {} | {} | {} | {} | {:.1} | {} | {} | {} | {} | {} | {} | {front} |",
            p.size.0,
            p.size.1,
            p.rsm,
            p.radius,
            p.sampler,
            if p.vpl == 0 {
                "-".to_owned()
            } else {
                p.vpl.to_string()
            },
            if p.interp { "on" } else { "off" },
            ms(&r.indirect_ms),
            r.indirect_wall_ms,
            ms(&r.frame_wall_ms),
            r.recomputed.map_or("-".to_owned(), pct),
            pct(r.err_indirect_full),
            pct(r.err_final_full),
            pct(r.err_indirect_whole),
            pct(r.err_final_whole),
        );
    }
    out.push_str(&targets(rows, ctx.time));
    out
}

/// The largest output size of the sweep (by pixel count): where the targets are read.
pub fn largest_size(rows: &[Row]) -> Option<(u32, u32)> {
    rows.iter()
        .map(|r| r.point.size)
        .max_by_key(|s| u64::from(s.0) * u64::from(s.1))
}

/// Target 1: interpolation on against off, same setting otherwise. Target 2: at equal indirect
/// time, the best sampler's error against paper's, per interpolation setting and RSM resolution.
pub fn targets(rows: &[Row], time: TimeBase) -> String {
    let mut out = String::new();
    let Some(size) = largest_size(rows) else {
        return out;
    };
    let at_size: Vec<&Row> = rows.iter().filter(|r| r.point.size == size).collect();
    interpolation_target(&mut out, &at_size, size, time);
    sampler_target(&mut out, &at_size, size, time);
    out
}

/// Target 1: each interpolated point against the same point without interpolation.
fn interpolation_target(out: &mut String, at_size: &[&Row], size: (u32, u32), time: TimeBase) {
    let _ = writeln!(
        out,
        "\n## Interpolation against the full-resolution gather ({}x{})\n",
        size.0, size.1
    );
    let _ = writeln!(
        out,
        "Target: at least 4x less indirect time for at most +2 percentage points of indirect error \
         (vs full; vs whole in brackets). Times in the {} measure; the speed-up in the other \
         measure in brackets.\n",
        time.name()
    );
    let other = match time {
        TimeBase::Gpu => TimeBase::Wall,
        TimeBase::Wall => TimeBase::Gpu,
    };
    let _ = writeln!(
        out,
        "| RSM | r | sampler | VPLs | off ms | on ms | speed-up | recomputed | error off | error on | change | met |"
    );
    let _ = writeln!(
        out,
        "|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---|"
    );
    let (mut pairs, mut met) = (0, 0);
    for on in at_size.iter().filter(|r| r.point.interp) {
        let Some(off) = at_size.iter().find(|r| {
            !r.point.interp
                && r.point.rsm == on.point.rsm
                && r.point.radius == on.point.radius
                && r.point.sampler == on.point.sampler
                && r.point.vpl == on.point.vpl
        }) else {
            continue;
        };
        let speedup = time.of(off) / time.of(on);
        let speedup_other = other.of(off) / other.of(on);
        let delta = on.err_indirect_full - off.err_indirect_full;
        let delta_whole = on.err_indirect_whole - off.err_indirect_whole;
        let ok = speedup >= 4.0 && delta <= 0.02;
        pairs += 1;
        met += usize::from(ok);
        let _ = writeln!(
            out,
            "| {} | {:.3} | {} | {} | {:.1} | {:.1} | {:.2}x ({:.2}x) | {} | {} ({}) | {} ({}) | {:+.1} pp ({:+.1} pp) | {} |",
            on.point.rsm,
            on.point.radius,
            on.point.sampler,
            on.point.vpl,
            time.of(off),
            time.of(on),
            speedup,
            speedup_other,
            on.recomputed.map_or("-".to_owned(), pct),
            pct(off.err_indirect_full),
            pct(off.err_indirect_whole),
            pct(on.err_indirect_full),
            pct(on.err_indirect_whole),
            100.0 * delta,
            100.0 * delta_whole,
            if ok { "yes" } else { "no" }
        );
    }
    let _ = writeln!(out, "\n{met} of {pairs} pairs meet the target.");
}

/// Target 2: per (RSM, radius, interpolation), each of paper's points against the best other
/// stochastic sampler's error at the same time.
fn sampler_target(out: &mut String, at_size: &[&Row], size: (u32, u32), time: TimeBase) {
    let _ = writeln!(out, "\n## Samplers at equal time ({}x{})\n", size.0, size.1);
    let _ = writeln!(
        out,
        "Target: at equal indirect time ({} measure), the best sampler's indirect error (vs full) \
         at least 2x below paper's. Each other sampler's error at paper's time is read off its own Pareto \
         front (log-log interpolation between its points); `-` where it has no point that fast.\n",
        time.name()
    );
    let _ = writeln!(
        out,
        "| RSM | r | interp | paper VPLs | paper ms | paper error | best sampler | its error at that time | ratio | met |"
    );
    let _ = writeln!(out, "|---:|---:|---|---:|---:|---:|---|---:|---:|---|");
    let (mut compared, mut reached) = (0, 0);
    let mut groups: Vec<(u32, f64, bool)> = Vec::new();
    for r in at_size {
        let g = (r.point.rsm, r.point.radius, r.point.interp);
        if !groups.contains(&g) {
            groups.push(g);
        }
    }
    for (rsm, radius, interp) in groups {
        let group: Vec<&Row> = at_size
            .iter()
            .copied()
            .filter(|r| r.point.rsm == rsm && r.point.radius == radius && r.point.interp == interp)
            .collect();
        let fronts = sampler_fronts(&group, time);
        for paper in group.iter().filter(|r| r.point.sampler == Sampler::Paper) {
            let t = time.of(paper);
            let best = fronts
                .iter()
                .filter_map(|(s, f)| error_at(f, t).map(|e| (*s, e)))
                .min_by(|a, b| a.1.total_cmp(&b.1));
            let (name, err, ratio) = match best {
                Some((s, e)) => (s.name().to_owned(), pct(e), paper.err_indirect_full / e),
                None => ("-".to_owned(), "-".to_owned(), f64::NAN),
            };
            let ok = ratio >= 2.0;
            if ratio.is_finite() {
                compared += 1;
                reached += usize::from(ok);
            }
            let _ = writeln!(
                out,
                "| {rsm} | {radius:.3} | {} | {} | {:.1} | {} | {name} | {err} | {} | {} |",
                if interp { "on" } else { "off" },
                paper.point.vpl,
                t,
                pct(paper.err_indirect_full),
                if ratio.is_finite() {
                    format!("{ratio:.2}x")
                } else {
                    "-".to_owned()
                },
                if ratio.is_finite() {
                    if ok { "yes" } else { "no" }
                } else {
                    "-"
                }
            );
        }
    }
    let _ = writeln!(
        out,
        "\nAt {reached} of {compared} of paper's points the best sampler's error is at least 2x lower."
    );
}

/// The Pareto front (time, error) of each stochastic sampler other than paper's in `group`.
fn sampler_fronts(group: &[&Row], time: TimeBase) -> Vec<(Sampler, Vec<(f64, f64)>)> {
    let mut samplers: Vec<Sampler> = Vec::new();
    for r in group {
        if r.point.sampler != Sampler::Paper
            && r.point.sampler.is_stochastic()
            && !samplers.contains(&r.point.sampler)
        {
            samplers.push(r.point.sampler);
        }
    }
    samplers
        .iter()
        .map(|&s| {
            let pts: Vec<(f64, f64)> = group
                .iter()
                .filter(|r| r.point.sampler == s)
                .map(|r| (time.of(r), r.err_indirect_full))
                .collect();
            (s, front(&pts))
        })
        .collect()
}
