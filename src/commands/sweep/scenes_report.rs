//! The scenes axis as CSV and as a Markdown table: a row per scene and size, a column per frame
//! count.

use super::frames::frame_counts;
use super::scenes::{SceneRow, ScenesResults};
use anyhow::{Context as _, Result};
use std::fmt::Write as _;

/// The scenes axis as CSV: one line per scene, size and frame count.
pub fn csv(device: &str, rows: &[SceneRow]) -> String {
    let mut out = String::from(
        "device,scene,denoiser,width,height,rsm,frames,frame_gpu_ms,frame_wall_ms,total_wall_ms,err_indirect,mean_ratio,ref_mean\n",
    );
    for r in rows {
        let _ = writeln!(
            out,
            "\"{}\",{},{},{},{},{},{},{:.3},{:.3},{:.3},{:.5},{:.5},{:.6e}",
            device.replace('"', "'"),
            r.scene,
            r.denoiser,
            r.size.0,
            r.size.1,
            r.rsm,
            r.frames,
            r.frame_gpu_ms,
            r.frame_wall_ms,
            r.total_wall_ms,
            r.err_indirect,
            r.mean_ratio,
            r.ref_mean
        );
    }
    out
}

/// The (scene, denoiser, size) series of the rows, in their order, each once.
pub(super) fn series(rows: &[SceneRow]) -> Vec<(&str, &str, (u32, u32))> {
    let mut out: Vec<(&str, &str, (u32, u32))> = Vec::new();
    for r in rows {
        let key = (r.scene.as_str(), r.denoiser.as_str(), r.size);
        if !out.contains(&key) {
            out.push(key);
        }
    }
    out
}

/// The section of NAME.md: the table, what was skipped and why, and the plot.
pub fn markdown(results: &ScenesResults, reference_pipeline: &str, plot: Option<&str>) -> String {
    let rows = &results.rows;
    let frames = frame_counts(rows.iter().map(|r| r.frames));
    let last = frames.last().copied().unwrap_or(0);
    let rsm = rows.first().map_or(0, |r| r.rsm);
    let mut out = format!(
        "\n## Convergence per scene (the frames axis, `--scenes`)\n\n\
         Still camera, filter on (the default frame): relative RMSE of the indirect light after \
         that many frames against the whole-map gather of `{reference_pipeline}` \
         (`rsm.sampler=whole`, rendered on the GPU) of the same scene at the same size and RSM \
         ({rsm}²), over every geometry pixel, as `bounce compare` measures it; the mean ratio \
         (test / reference) after {last} frames; GPU ms: the median over the frames after the \
         first of the sum of a frame's step times, every step run.\n\n"
    );
    let denoisers = rows.iter().any(|r| !r.denoiser.is_empty());
    if denoisers {
        out.push_str(
            "Per denoiser (`--denoisers`): each cell is the error / the wall clock of all the \
             frames so far (ms, every step run and measured; OIDN runs in each listed frame, \
             as in a still view that settles there).\n\n",
        );
    }
    out.push_str(if denoisers {
        "| scene | denoiser | size |"
    } else {
        "| scene | size |"
    });
    for n in &frames {
        let _ = write!(out, " {n} |");
    }
    let _ = writeln!(out, " mean ratio | GPU ms / frame |");
    out.push_str(if denoisers {
        "|---|---|---|"
    } else {
        "|---|---|"
    });
    out.push_str(&"---:|".repeat(frames.len() + 2));
    out.push('\n');
    for (scene, denoiser, size) in series(rows) {
        let mine: Vec<&SceneRow> = rows
            .iter()
            .filter(|r| r.scene == scene && r.denoiser == denoiser && r.size == size)
            .collect();
        match denoisers {
            true => write!(out, "| {scene} | {denoiser} | {}x{} |", size.0, size.1),
            false => write!(out, "| {scene} | {}x{} |", size.0, size.1),
        }
        .ok();
        for n in &frames {
            let cell = mine
                .iter()
                .find(|r| r.frames == *n)
                .map_or("-".to_owned(), |r| match denoisers {
                    true => format!("{:.1}% / {:.0}", 100.0 * r.err_indirect, r.total_wall_ms),
                    false => format!("{:.1}%", 100.0 * r.err_indirect),
                });
            let _ = write!(out, " {cell} |");
        }
        match mine.iter().max_by_key(|r| r.frames) {
            Some(r) => {
                let _ = writeln!(out, " {:.3} | {:.1} |", r.mean_ratio, r.frame_gpu_ms);
            }
            None => out.push_str(" - | - |\n"),
        }
    }
    if !results.skipped.is_empty() {
        out.push_str("\nNot measured:\n");
        for (scene, why) in &results.skipped {
            let _ = writeln!(out, "- {scene}: {why}");
        }
    }
    let _ = writeln!(
        out,
        "\nThe references took {:.0} s of the run.",
        results.reference_ms / 1e3
    );
    if let Some(plot) = plot {
        let _ = writeln!(out, "\n![indirect error against frames, per scene]({plot})");
    }
    out
}

/// The scenes axis's CSV and plot; its section of NAME.md.
pub(super) fn write(
    args: &super::SweepArgs,
    device: &str,
    results: &ScenesResults,
) -> Result<String> {
    let csv_path = args.out.join(format!("{}_scenes.csv", args.name));
    std::fs::write(&csv_path, csv(device, &results.rows))
        .with_context(|| format!("{}: cannot write", csv_path.display()))?;
    let png = format!("{}_scenes.png", args.name);
    let plotted = !results.rows.is_empty();
    if plotted {
        let pipeline = args.frames_pipeline.display().to_string();
        super::scenes_plot::plot(&args.out.join(&png), device, &pipeline, &results.rows)?;
    }
    Ok(markdown(
        results,
        &args.reference_pipeline.display().to_string(),
        plotted.then_some(png.as_str()),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(scene: &str, frames: u32, err: f64) -> SceneRow {
        SceneRow {
            scene: scene.to_owned(),
            denoiser: String::new(),
            size: (320, 180),
            rsm: 256,
            frames,
            frame_gpu_ms: 50.0,
            frame_wall_ms: 60.0,
            total_wall_ms: 60.0 * f64::from(frames),
            err_indirect: err,
            mean_ratio: 0.99,
            ref_mean: 0.02,
        }
    }

    #[test]
    fn a_row_per_scene_and_a_column_per_frame_count() {
        let results = ScenesResults {
            rows: vec![
                row("box", 1, 0.12),
                row("box", 4, 0.06),
                row("hall", 4, 0.2),
            ],
            skipped: vec![("closed".to_owned(), "black".to_owned())],
            reference_ms: 2400.0,
        };
        let md = markdown(&results, "pipelines/rsm.ron", Some("x.png"));
        assert!(md.contains("| scene | size | 1 | 4 | mean ratio | GPU ms / frame |"));
        assert!(md.contains("|---|---|---:|---:|---:|---:|\n"), "{md}");
        assert!(
            md.contains("| box | 320x180 | 12.0% | 6.0% | 0.990 | 50.0 |"),
            "{md}"
        );
        assert!(
            md.contains("| hall | 320x180 | - | 20.0% | 0.990 | 50.0 |"),
            "{md}"
        );
        assert!(md.contains("- closed: black"), "{md}");
        assert!(md.contains("took 2 s"), "{md}");
        assert!(md.contains("](x.png)"), "{md}");
        let csv = csv("dev", &results.rows);
        assert_eq!(csv.lines().count(), 4);
        assert!(
            csv.contains(
                "\"dev\",box,,320,180,256,4,50.000,60.000,240.000,0.06000,0.99000,2.000000e-2\n"
            ),
            "{csv}"
        );
    }

    #[test]
    fn with_denoisers_a_row_per_scene_and_denoiser_with_the_wall_clock() {
        let mut a = row("box", 1, 0.113);
        a.denoiser = "atrous".to_owned();
        let mut o = row("box", 1, 0.107);
        o.denoiser = "oidn".to_owned();
        o.total_wall_ms = 323.4;
        let results = ScenesResults {
            rows: vec![a, o],
            skipped: Vec::new(),
            reference_ms: 0.0,
        };
        let md = markdown(&results, "pipelines/rsm.ron", None);
        assert!(md.contains("| scene | denoiser | size | 1 |"), "{md}");
        assert!(md.contains("|---|---|---|---:|---:|---:|\n"), "{md}");
        assert!(
            md.contains("| box | atrous | 320x180 | 11.3% / 60 |"),
            "{md}"
        );
        assert!(
            md.contains("| box | oidn | 320x180 | 10.7% / 323 |"),
            "{md}"
        );
        assert!(csv("dev", &results.rows).contains("\"dev\",box,oidn,320,180,"));
    }
}
