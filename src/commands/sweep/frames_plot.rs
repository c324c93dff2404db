//! The frames axis's plot: the indirect error against the wall clock of all the frames so far,
//! log-log, one line per series (still or orbiting, filter on or off), each point labelled with
//! its frame count.

use super::frames::FramesRow;
use super::plot::{LogAxes, legend, log_chart, padded_ranges, register, titled};
use anyhow::{Result, anyhow};
use plotters::prelude::*;
use std::path::Path;

const SERIES: [(bool, bool, &str, RGBColor); 4] = [
    (false, true, "still, filter on", RGBColor(31, 119, 180)),
    (false, false, "still, filter off", RGBColor(174, 199, 232)),
    (true, true, "orbit, filter on", RGBColor(214, 39, 40)),
    (true, false, "orbit, filter off", RGBColor(255, 152, 150)),
];

pub fn plot(path: &Path, device: &str, rows: &[FramesRow]) -> Result<()> {
    register()?;
    let fail = |e: &dyn std::fmt::Display| anyhow!("{}: {e}", path.display());
    let points: Vec<(f64, f64)> = rows
        .iter()
        .map(|r| (r.total_wall_ms, r.err_indirect_whole))
        .filter(|(t, e)| t.is_finite() && *t > 0.0 && e.is_finite() && *e > 0.0)
        .collect();
    if points.is_empty() {
        return Err(anyhow!("{}: nothing to plot", path.display()));
    }
    let ranges = padded_ranges(points.iter().copied());
    let root = BitMapBackend::new(path, (1000, 640)).into_drawing_area();
    let body = titled(
        &root,
        "pipelines/converge.ron: indirect error against accumulated frames",
        &format!("device: {device}    labels: frames accumulated"),
    )
    .map_err(|e| fail(&e))?;
    let axes = LogAxes {
        caption: None,
        ranges,
        x_desc: "wall clock of the frames so far, ms",
        y_desc: "indirect vs whole map, relative RMSE",
        y_format: &|v| format!("{:.0}%", v * 100.0),
        x_ticks: None,
        y_ticks: None,
    };
    let mut chart = log_chart(&body, &axes).map_err(|e| fail(&e))?;
    for (orbit, filter, name, colour) in SERIES {
        let mine: Vec<&FramesRow> = rows
            .iter()
            .filter(|r| r.orbit == orbit && r.filter == filter && !r.occlusion)
            .collect();
        let line: Vec<(f64, f64)> = mine
            .iter()
            .map(|r| (r.total_wall_ms, r.err_indirect_whole))
            .collect();
        chart
            .draw_series(LineSeries::new(line.clone(), colour.stroke_width(2)))
            .map_err(|e| fail(&e))?
            .label(name)
            .legend(move |(x, y)| {
                PathElement::new([(x - 10, y), (x + 10, y)], colour.stroke_width(2))
            });
        chart
            .draw_series(line.iter().map(|&p| Circle::new(p, 4, colour.filled())))
            .map_err(|e| fail(&e))?;
        if filter && !orbit {
            chart
                .draw_series(mine.iter().map(|r| {
                    Text::new(
                        r.frames.to_string(),
                        (r.total_wall_ms * 1.04, r.err_indirect_whole * 1.06),
                        ("sans-serif", 13),
                    )
                }))
                .map_err(|e| fail(&e))?;
        }
    }
    legend(&mut chart).map_err(|e| fail(&e))?;
    root.present().map_err(|e| fail(&e))?;
    Ok(())
}
