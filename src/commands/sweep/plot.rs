//! The sweep's plot: error against time on log-log axes, one colour per sampler, circles without
//! and triangles with interpolation, the Pareto front as a black line.

use super::report::{Row, TimeBase, largest_size};
use super::stats::front;
use anyhow::{Result, anyhow};
use bounce_reference::Sampler;
use plotters::coord::combinators::{LogCoord, WithKeyPoints};
use plotters::coord::{CoordTranslate, Shift};
use plotters::drawing::DrawingAreaErrorKind;
use plotters::prelude::*;
use plotters::style::{FontStyle, register_font};
use std::path::Path;
use std::sync::OnceLock;

/// DejaVu Sans, shipped with its licence in assets/fonts/: no system font is needed.
static FONT: &[u8] = include_bytes!("../../../assets/fonts/DejaVuSans.ttf");

pub(super) fn register() -> Result<()> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok =
        *REGISTERED.get_or_init(|| register_font("sans-serif", FontStyle::Normal, FONT).is_ok());
    if ok {
        Ok(())
    } else {
        Err(anyhow!(
            "the shipped font assets/fonts/DejaVuSans.ttf does not load"
        ))
    }
}

fn colour(sampler: Sampler) -> RGBColor {
    match sampler {
        Sampler::Paper => RGBColor(214, 39, 40),
        Sampler::Unbiased => RGBColor(255, 127, 14),
        Sampler::Full => RGBColor(148, 103, 189),
        Sampler::Whole => RGBColor(127, 127, 127),
        Sampler::Rotated => RGBColor(31, 119, 180),
        Sampler::Hammersley => RGBColor(44, 160, 44),
        Sampler::Map => RGBColor(23, 190, 207),
    }
}

/// (time, error, on the front) of a row.
type Value<'a> = Box<dyn Fn(&Row) -> (f64, f64, bool) + 'a>;

struct Panel<'a> {
    title: &'a str,
    x_label: &'a str,
    y_label: &'a str,
    value: Value<'a>,
}

/// Writes the plot of the rows at the sweep's largest output size to `path` (PNG).
pub fn plot(path: &Path, device: &str, time: TimeBase, rows: &[Row]) -> Result<()> {
    register()?;
    let Some(size) = largest_size(rows) else {
        return Err(anyhow!("nothing to plot"));
    };
    let rows: Vec<&Row> = rows.iter().filter(|r| r.point.size == size).collect();
    let panels = [
        Panel {
            title: "Indirect image vs full (sampling error)",
            x_label: time.label(),
            y_label: "relative RMSE",
            value: Box::new(move |r| (time.of(r), r.err_indirect_full, r.pareto_indirect)),
        },
        Panel {
            title: "Final image vs whole at the finest RSM (total error)",
            x_label: "frame, wall-clock ms",
            y_label: "relative RMSE",
            value: Box::new(|r| (r.frame_wall_ms.median, r.err_final_whole, r.pareto_final)),
        },
    ];
    let root = BitMapBackend::new(path, (1600, 720)).into_drawing_area();
    let fail = |e: &dyn std::fmt::Display| anyhow!("{}: {e}", path.display());
    let body = titled(
        &root,
        &format!("bounce sweep at {}x{}: error against time", size.0, size.1),
        &format!("device: {device}    circles: full-resolution gather, triangles: interpolated; black line: Pareto front"),
    )
    .map_err(|e| fail(&e))?;
    let areas = body.split_evenly((1, 2));
    for (area, panel) in areas.iter().zip(&panels) {
        draw_panel(path, area, panel, &rows)?;
    }
    root.present().map_err(|e| fail(&e))?;
    Ok(())
}

/// One panel: each row's (time, error) by sampler, its Pareto front, and the VPL count beside
/// each point on the front.
fn draw_panel(
    path: &Path,
    area: &DrawingArea<BitMapBackend<'_>, Shift>,
    panel: &Panel,
    rows: &[&Row],
) -> Result<()> {
    let fail = |e: &dyn std::fmt::Display| anyhow!("{}: {e}", path.display());
    let values: Vec<(f64, f64, bool, &Row)> = rows
        .iter()
        .map(|r| {
            let (t, e, f) = (panel.value)(r);
            (t, e, f, *r)
        })
        .filter(|(t, e, _, _)| t.is_finite() && *t > 0.0 && e.is_finite() && *e > 0.0)
        .collect();
    if values.is_empty() {
        return Ok(());
    }
    let ranges = padded_ranges(values.iter().map(|v| (v.0, v.1)));
    let axes = LogAxes {
        caption: Some(panel.title),
        ranges,
        x_desc: panel.x_label,
        y_desc: panel.y_label,
        y_format: &|v| {
            if *v >= 0.01 {
                format!("{:.0}%", v * 100.0)
            } else {
                format!("{:.2}%", v * 100.0)
            }
        },
        x_ticks: None,
        y_ticks: None,
    };
    let mut chart = log_chart(area, &axes).map_err(|e| fail(&e))?;
    let mut samplers: Vec<Sampler> = Vec::new();
    for (_, _, _, r) in &values {
        if !samplers.contains(&r.point.sampler) {
            samplers.push(r.point.sampler);
        }
    }
    for &sampler in &samplers {
        let c = colour(sampler);
        let mine = values.iter().filter(|v| v.3.point.sampler == sampler);
        chart
            .draw_series(
                mine.clone()
                    .filter(|v| !v.3.point.interp)
                    .map(|v| Circle::new((v.0, v.1), 5, c.filled())),
            )
            .map_err(|e| fail(&e))?
            .label(sampler.name())
            .legend(move |(x, y)| Circle::new((x, y), 5, c.filled()));
        chart
            .draw_series(
                mine.filter(|v| v.3.point.interp)
                    .map(|v| TriangleMarker::new((v.0, v.1), 7, c.filled())),
            )
            .map_err(|e| fail(&e))?;
    }
    let pts: Vec<(f64, f64)> = values.iter().map(|v| (v.0, v.1)).collect();
    let line = front(&pts);
    chart
        .draw_series(LineSeries::new(line, BLACK.stroke_width(2)))
        .map_err(|e| fail(&e))?
        .label("Pareto front")
        .legend(|(x, y)| PathElement::new([(x - 10, y), (x + 10, y)], BLACK.stroke_width(2)));
    // The VPL count beside each point on the front.
    chart
        .draw_series(values.iter().filter(|v| v.2).map(|v| {
            let label = if v.3.point.vpl == 0 {
                v.3.point.sampler.name().to_owned()
            } else {
                v.3.point.vpl.to_string()
            };
            Text::new(label, (v.0 * 1.04, v.1 * 1.06), ("sans-serif", 13))
        }))
        .map_err(|e| fail(&e))?;
    legend(&mut chart).map_err(|e| fail(&e))?;
    Ok(())
}

/// The log-log axes of a sweep plot: an optional caption, the padded ranges (x0, x1, y0, y1),
/// the axis descriptions and the error axis's label format (the time axis's is whole ms).
pub(super) struct LogAxes<'a> {
    pub caption: Option<&'a str>,
    pub ranges: (f64, f64, f64, f64),
    pub x_desc: &'a str,
    pub y_desc: &'a str,
    pub y_format: &'a dyn Fn(&f64) -> String,
    /// The axes' labelled ticks where not 1, 2 and 5 of every decade (frame counts; a finer
    /// error axis).
    pub x_ticks: Option<&'a [f64]>,
    pub y_ticks: Option<&'a [f64]>,
}

/// The chart coordinates of [`log_chart`].
pub(super) type LogLog = Cartesian2d<WithKeyPoints<LogCoord<f64>>, WithKeyPoints<LogCoord<f64>>>;

/// A log-log chart on `area`, its mesh drawn in the style every sweep plot shares.
pub(super) fn log_chart<'a, 'b>(
    area: &'a DrawingArea<BitMapBackend<'b>, Shift>,
    axes: &LogAxes,
) -> Result<
    ChartContext<'a, BitMapBackend<'b>, LogLog>,
    DrawingAreaErrorKind<<BitMapBackend<'b> as DrawingBackend>::ErrorType>,
> {
    let (t0, t1, e0, e1) = axes.ranges;
    let mut builder = ChartBuilder::on(area);
    if let Some(caption) = axes.caption {
        builder.caption(caption, ("sans-serif", 19));
    }
    let mut chart = builder
        .margin(14)
        .x_label_area_size(48)
        .y_label_area_size(64)
        .build_cartesian_2d(
            log_axis(t0, t1, axes.x_ticks),
            log_axis(e0, e1, axes.y_ticks),
        )?;
    chart
        .configure_mesh()
        .x_desc(axes.x_desc)
        .y_desc(axes.y_desc)
        .label_style(("sans-serif", 14))
        .axis_desc_style(("sans-serif", 15))
        .light_line_style(BLACK.mix(0.04))
        .bold_line_style(BLACK.mix(0.15))
        .y_label_formatter(axes.y_format)
        .x_label_formatter(&|v| format!("{v:.0}"))
        .draw()?;
    Ok(chart)
}

/// A white picture with a title and a grey subtitle above it; the area below them.
pub(super) fn titled<'a>(
    root: &DrawingArea<BitMapBackend<'a>, Shift>,
    title: &str,
    subtitle: &str,
) -> Result<
    DrawingArea<BitMapBackend<'a>, Shift>,
    DrawingAreaErrorKind<<BitMapBackend<'a> as DrawingBackend>::ErrorType>,
> {
    root.fill(&WHITE)?;
    let (head, body) = root.split_vertically(56);
    head.draw_text(
        title,
        &("sans-serif", 24).into_font().color(&BLACK),
        (20, 8),
    )?;
    let grey = ("sans-serif", 15).into_font().color(&RGBColor(80, 80, 80));
    head.draw_text(subtitle, &grey, (20, 36))?;
    Ok(body)
}

/// The (x, y) ranges of log axes over `points`, a factor 1.3 wider on each side.
pub(super) fn padded_ranges(points: impl Iterator<Item = (f64, f64)>) -> (f64, f64, f64, f64) {
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for (x, y) in points {
        x0 = x0.min(x);
        x1 = x1.max(x);
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    (x0 / 1.3, x1 * 1.3, y0 / 1.3, y1 * 1.3)
}

/// The series' legend in the upper right corner, on a light background.
pub(super) fn legend<'a, DB: DrawingBackend + 'a, CT: CoordTranslate>(
    chart: &mut ChartContext<'a, DB, CT>,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .label_font(("sans-serif", 14))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()
}

const LIGHT_MANTISSAS: [f64; 9] = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0];

/// A log axis over `lo..hi` with ticks at 1, 2 and 5 of every decade (plotters' log axis starts
/// its ticks at the first power of ten inside the range, too few when a panel spans under two
/// decades) and finer unlabelled lines at 1..9.
/// `ticks`, where given, replaces the 1, 2 and 5 of each decade.
pub(super) fn log_axis(lo: f64, hi: f64, ticks: Option<&[f64]>) -> WithKeyPoints<LogCoord<f64>> {
    let key = ticks.map_or_else(
        || log_ticks(lo, hi, &[1.0, 2.0, 5.0]),
        |t| t.iter().copied().filter(|v| *v >= lo && *v <= hi).collect(),
    );
    (lo..hi)
        .log_scale()
        .with_key_points(key)
        .with_light_points(log_ticks(lo, hi, &LIGHT_MANTISSAS))
}

/// `m * 10^k` for every mantissa `m` and decade `k` with the value in `lo..=hi`, ascending.
pub(super) fn log_ticks(lo: f64, hi: f64, mantissas: &[f64]) -> Vec<f64> {
    if !(lo.is_finite() && hi.is_finite() && lo > 0.0 && hi >= lo) {
        return Vec::new();
    }
    let mut ticks = Vec::new();
    for k in (lo.log10().floor() as i32)..=(hi.log10().ceil() as i32) {
        for m in mantissas {
            let v = m * 10f64.powi(k);
            if v >= lo && v <= hi {
                ticks.push(v);
            }
        }
    }
    ticks
}

#[cfg(test)]
mod tests {
    use super::log_ticks;

    #[test]
    fn ticks_are_one_two_five_per_decade_inside_the_range() {
        let t = log_ticks(150.0, 5000.0, &[1.0, 2.0, 5.0]);
        assert_eq!(t, [200.0, 500.0, 1000.0, 2000.0, 5000.0]);
        let t = log_ticks(0.06, 0.35, &[1.0, 2.0, 5.0]);
        assert_eq!(t.len(), 2, "{t:?}");
        assert!((t[0] - 0.1).abs() < 1e-12 && (t[1] - 0.2).abs() < 1e-12);
        assert!(log_ticks(0.0, 1.0, &[1.0]).is_empty());
        assert!(log_ticks(2.0, 1.0, &[1.0]).is_empty());
        assert!(log_ticks(f64::NAN, 1.0, &[1.0]).is_empty());
    }
}
