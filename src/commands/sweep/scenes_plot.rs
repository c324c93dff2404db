//! The scenes axis's plot: the indirect error against the frames accumulated, log-log, one line
//! per scene (and size, where the sweep has several).

use super::frames::frame_counts;
use super::plot::{LogAxes, legend, log_chart, log_ticks, padded_ranges, register, titled};
use super::scenes::SceneRow;
use anyhow::{Result, anyhow};
use plotters::prelude::*;
use std::path::Path;

/// Matplotlib's tab20, dark shades first: distinct lines for the shipped scenes.
const PALETTE: [RGBColor; 14] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
    RGBColor(0, 0, 0),
    RGBColor(174, 199, 232),
    RGBColor(255, 187, 120),
    RGBColor(152, 223, 138),
];

/// `pipeline`: the frames axis's pipeline (`--frames-pipeline`), which the title names.
pub fn plot(path: &Path, device: &str, pipeline: &str, rows: &[SceneRow]) -> Result<()> {
    let (title, subtitle) = match rows.iter().any(|r| !r.denoiser.is_empty()) {
        true => (
            format!("{pipeline} per scene and denoiser"),
            "still camera, against the whole-map gather",
        ),
        false => (
            format!("{pipeline} per scene"),
            "still camera, filter on, against the whole-map gather",
        ),
    };
    plot_titled(path, device, rows, (&title, subtitle), "frames accumulated")
}

/// The same plot with its own title, subtitle and frames axis (the light sweep's).
pub fn plot_titled(
    path: &Path,
    device: &str,
    rows: &[SceneRow],
    (title, subtitle): (&str, &str),
    x_desc: &str,
) -> Result<()> {
    register()?;
    let fail = |e: &dyn std::fmt::Display| anyhow!("{}: {e}", path.display());
    let usable = |r: &&SceneRow| r.err_indirect.is_finite() && r.err_indirect > 0.0;
    let points: Vec<(f64, f64)> = rows
        .iter()
        .filter(usable)
        .map(|r| (f64::from(r.frames), r.err_indirect))
        .collect();
    if points.is_empty() {
        return Err(anyhow!("{}: nothing to plot", path.display()));
    }
    let ticks: Vec<f64> = frame_counts(rows.iter().map(|r| r.frames))
        .into_iter()
        .map(f64::from)
        .collect();
    let series = super::scenes_report::series(rows);
    let several_sizes = series.iter().any(|s| s.2 != series[0].2);
    let root = BitMapBackend::new(path, (1100, 720)).into_drawing_area();
    let (w, h) = series[0].2;
    let body = titled(
        &root,
        &format!(
            "{title}{}: indirect error against frames",
            if several_sizes {
                String::new()
            } else {
                format!(" at {w}x{h}")
            }
        ),
        &format!("device: {device}    {subtitle}"),
    )
    .map_err(|e| fail(&e))?;
    let (x0, x1, y0, y1) = padded_ranges(points.iter().copied());
    // The last frame count at three quarters of the width: the legend's place, clear of lines.
    let x1 = x0 * (x1 / x0).powf(1.0 / 0.75);
    // An error axis of a decade or so needs more labels than 1, 2 and 5.
    let error_ticks = log_ticks(y0, y1, &[1.0, 1.5, 2.0, 3.0, 4.0, 5.0, 6.0, 8.0]);
    let axes = LogAxes {
        caption: None,
        ranges: (x0, x1, y0, y1),
        x_desc,
        y_desc: "indirect vs whole map, relative RMSE",
        y_format: &|v| {
            let percent = v * 100.0;
            if (percent - percent.round()).abs() < 1e-9 {
                format!("{percent:.0}%")
            } else {
                format!("{percent:.1}%")
            }
        },
        x_ticks: Some(&ticks),
        y_ticks: Some(&error_ticks),
    };
    let mut chart = log_chart(&body, &axes).map_err(|e| fail(&e))?;
    for (i, &(scene, denoiser, size)) in series.iter().enumerate() {
        let colour = PALETTE[i % PALETTE.len()];
        let line: Vec<(f64, f64)> = rows
            .iter()
            .filter(|r| r.scene == scene && r.denoiser == denoiser && r.size == size)
            .filter(usable)
            .map(|r| (f64::from(r.frames), r.err_indirect))
            .collect();
        let mut label = format!("{scene} {denoiser}").trim_end().to_owned();
        if several_sizes {
            label = format!("{label} {}x{}", size.0, size.1);
        }
        chart
            .draw_series(LineSeries::new(line.clone(), colour.stroke_width(2)))
            .map_err(|e| fail(&e))?
            .label(label)
            .legend(move |(x, y)| {
                PathElement::new([(x - 10, y), (x + 10, y)], colour.stroke_width(2))
            });
        chart
            .draw_series(line.iter().map(|&p| Circle::new(p, 4, colour.filled())))
            .map_err(|e| fail(&e))?;
    }
    legend(&mut chart).map_err(|e| fail(&e))?;
    root.present().map_err(|e| fail(&e))?;
    Ok(())
}
