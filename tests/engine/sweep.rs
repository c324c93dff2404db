//! `bounce sweep` on a tiny grid: the CSV has the promised columns and one row per point with
//! sane values, and the Markdown report and the PNG plot are written. The scenes axis on two
//! small scenes: a row per scene and frame count, errors that fall with the frames against a
//! reference that is not black, and a scene without indirect light left out with the reason.

use crate::common::run::{assert_ran, assert_refused, bounce};
use crate::common::{scratch, stdout};

const COLUMNS: &str = "device,width,height,rsm,radius,radius_texels,sampler,vpl,interp,factor,\
warmup,reps,indirect_ms,indirect_ms_min,indirect_ms_max,frame_gpu_ms,indirect_wall_ms,\
baseline_wall_ms,time_base,frame_wall_ms,frame_wall_ms_min,frame_wall_ms_max,recomputed,\
err_indirect_full,err_final_full,err_indirect_whole,err_final_whole,ref_pixels,ref_rsm,\
pareto_indirect,pareto_final,steps";

const SCENE_COLUMNS: &str = "device,scene,denoiser,width,height,rsm,frames,frame_gpu_ms,frame_wall_ms,\
total_wall_ms,err_indirect,mean_ratio,ref_mean";

/// Splits one CSV line, honouring double quotes.
fn fields(line: &str) -> Vec<String> {
    let (mut out, mut cur, mut quoted) = (Vec::new(), String::new(), false);
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match (c, quoted) {
            ('"', true) if chars.peek() == Some(&'"') => {
                cur.push('"');
                chars.next();
            }
            ('"', _) => quoted = !quoted,
            (',', false) => out.push(std::mem::take(&mut cur)),
            _ => cur.push(c),
        }
    }
    out.push(cur);
    out
}

fn a_tiny_sweep_writes_the_promised_csv_report_and_plot() {
    let dir = scratch("tiny");
    let out = dir.to_str().expect("utf-8 path");
    let o = bounce(&[
        "sweep",
        "--size",
        "64x48",
        "--rsm",
        "32",
        "--vpl",
        "4,16",
        "--sampler",
        "paper,hammersley",
        "--interp",
        "off,on",
        "--grid",
        "rsm=16,32;radius=0.1,1.5;sampler=unbiased;vpl=8;interp=off",
        "--grid",
        "sampler=paper,hammersley",
        "--warmup",
        "1",
        "--reps",
        "2",
        "--ref-pixels",
        "300",
        "--out",
        out,
        "--time",
        "wall",
        "--no-progress",
    ]);
    let err = assert_ran(&o, "the sweep");
    assert!(err.starts_with("device: "), "{err}");

    let csv = std::fs::read_to_string(dir.join("sweep.csv")).expect("the CSV");
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some(COLUMNS));
    let header: Vec<&str> = COLUMNS.split(',').collect();
    let rows: Vec<Vec<String>> = lines.map(fields).collect();
    // 2 samplers x 2 interp x 2 counts, plus unbiased at 2 resolutions x 2 radii.
    assert_eq!(rows.len(), 12, "{csv}");
    let col = |row: &[String], name: &str| -> String {
        row[header.iter().position(|h| *h == name).expect("a column")].clone()
    };
    let number = |row: &[String], name: &str| -> f64 {
        col(row, name)
            .parse()
            .unwrap_or_else(|_| panic!("{name} = {:?} is not a number", col(row, name)))
    };
    let mut front = 0;
    for row in &rows {
        assert_eq!(row.len(), header.len(), "{row:?}");
        assert!(!col(row, "device").is_empty());
        assert_eq!((number(row, "width"), number(row, "height")), (64.0, 48.0));
        assert_eq!(number(row, "ref_rsm"), 32.0);
        assert_eq!(number(row, "reps"), 2.0);
        let t = number(row, "indirect_ms");
        assert!(
            t > 0.0 && number(row, "indirect_ms_min") <= t && t <= number(row, "indirect_ms_max")
        );
        assert!(number(row, "frame_wall_ms") > 0.0);
        assert!(number(row, "frame_gpu_ms") >= t);
        for e in [
            "err_indirect_full",
            "err_final_full",
            "err_indirect_whole",
            "err_final_whole",
        ] {
            let v = number(row, e);
            assert!(v.is_finite() && v > 0.0 && v < 10.0, "{e} = {v}: {row:?}");
        }
        // The final image includes the direct light, so its relative error is smaller.
        assert!(number(row, "err_final_full") < number(row, "err_indirect_full"));
        let radius = number(row, "radius");
        assert!(
            radius == 0.1 || radius == 1.5 || (radius - 25.0 / 256.0).abs() < 1e-9,
            "{radius}"
        );
        assert!((number(row, "radius_texels") - number(row, "rsm") * radius).abs() < 1e-3);
        assert_eq!(col(row, "time_base"), "wall");
        // The baseline frame (no indirect light) was measured, and the difference is a time.
        let (wall, base) = (
            number(row, "frame_wall_ms"),
            number(row, "baseline_wall_ms"),
        );
        let cost = number(row, "indirect_wall_ms");
        assert!(
            base > 0.0 && cost.is_finite() && cost < wall,
            "{cost} {wall} {base}"
        );
        let interp = col(row, "interp");
        let steps = col(row, "steps");
        if interp == "on" {
            let r = number(row, "recomputed");
            assert!((0.0..=1.0).contains(&r));
            assert!(
                steps.contains("indirect_lowres.sun=") && steps.contains("interpolate="),
                "{steps}"
            );
        } else {
            assert_eq!(interp, "off");
            assert_eq!(col(row, "recomputed"), "");
            assert!(steps.starts_with("indirect.sun="), "{steps}");
        }
        front += usize::from(col(row, "pareto_indirect") == "true");
    }
    assert!(front >= 1, "no point on the front");

    let md = std::fs::read_to_string(dir.join("sweep.md")).expect("the report");
    assert!(md.contains("- device: `"), "{md}");
    assert!(
        md.contains("## Interpolation against the full-resolution gather"),
        "{md}"
    );
    assert!(md.contains("## Samplers at equal time"), "{md}");
    assert!(md.contains("![error against time](sweep.png)"));
    assert_plotted(&dir.join("sweep.png"), (1600, 720));
    let _ = std::fs::remove_dir_all(&dir);
}

/// The plot is not blank: dark text and axes, and coloured lines.
fn assert_plotted(path: &std::path::Path, size: (u32, u32)) {
    let png = image::open(path).expect("a PNG plot").into_rgb8();
    assert_eq!(png.dimensions(), size);
    let dark = png.pixels().filter(|p| p.0.iter().all(|c| *c < 60)).count();
    assert!(dark > 1000, "only {dark} dark pixels");
    let coloured = png
        .pixels()
        .filter(|p| {
            let (lo, hi) = (p.0.iter().min(), p.0.iter().max());
            lo.zip(hi).is_some_and(|(lo, hi)| hi - lo > 80)
        })
        .count();
    assert!(coloured > 200, "only {coloured} coloured pixels");
}

fn the_scenes_axis_converges_per_scene_against_the_gpu_whole_map_gather() {
    let dir = scratch("scenes");
    let out = dir.to_str().expect("utf-8 path");
    let scenes = "assets/scenes/cornell_box.ron,assets/scenes/cornell_box_point.ron,\
                  assets/scenes/cornell_box_closed.ron";
    let o = bounce(&[
        "sweep",
        "--frames",
        "1,4",
        "--frames-only",
        "--scenes",
        scenes,
        "--size",
        "64x36",
        "--ref-rsm",
        "32",
        "--out",
        out,
        "--name",
        "tiny",
        "--no-progress",
    ]);
    let err = assert_ran(&o, "the scenes axis");
    // The closed box's sun cannot enter: its reference is float noise, and it says so.
    assert!(
        err.contains("cornell_box_closed at 64x36: skipped, the whole-map gather is black"),
        "{err}"
    );

    let csv = std::fs::read_to_string(dir.join("tiny_scenes.csv")).expect("the CSV");
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some(SCENE_COLUMNS));
    let header: Vec<&str> = SCENE_COLUMNS.split(',').collect();
    let rows: Vec<Vec<String>> = lines.map(fields).collect();
    let col = |row: &[String], name: &str| -> String {
        row[header.iter().position(|h| *h == name).expect("a column")].clone()
    };
    let number = |row: &[String], name: &str| -> f64 {
        let text = col(row, name);
        let v: f64 = text
            .parse()
            .unwrap_or_else(|_| panic!("{name} = {text:?} is not a number"));
        assert!(v.is_finite(), "{name} = {v}: {row:?}");
        v
    };
    // Two scenes with indirect light times two frame counts; the closed box has no row.
    assert_eq!(rows.len(), 4, "{csv}");
    for scene in ["cornell_box", "cornell_box_point"] {
        let mine: Vec<&Vec<String>> = rows.iter().filter(|r| col(r, "scene") == scene).collect();
        assert_eq!(mine.len(), 2, "{scene}: {csv}");
        for row in &mine {
            assert_eq!(row.len(), header.len(), "{row:?}");
            assert_eq!((number(row, "width"), number(row, "height")), (64.0, 36.0));
            assert_eq!(number(row, "rsm"), 32.0);
            assert!(
                number(row, "ref_mean") > 1e-4,
                "{scene}: a black reference: {row:?}"
            );
            let e = number(row, "err_indirect");
            assert!(e > 0.0 && e < 1.0, "{scene}: error {e}");
            let ratio = number(row, "mean_ratio");
            assert!((0.7..1.3).contains(&ratio), "{scene}: mean ratio {ratio}");
            assert!(number(row, "frame_gpu_ms") > 0.0 && number(row, "frame_wall_ms") > 0.0);
        }
        let at = |n: f64| {
            mine.iter()
                .find(|r| number(r, "frames") == n)
                .unwrap_or_else(|| panic!("{scene}: no row at {n} frames"))
        };
        let (one, four) = (at(1.0), at(4.0));
        assert!(
            number(four, "err_indirect") < number(one, "err_indirect"),
            "{scene}: no closer to the whole map after 4 frames than after 1: {csv}"
        );
        assert!(number(four, "total_wall_ms") > number(one, "total_wall_ms"));
        // One reference per scene, size and RSM: both counts compare with the same image.
        assert_eq!(col(one, "ref_mean"), col(four, "ref_mean"));
    }
    // The point light's cube and the sun's map are different references.
    assert_ne!(col(&rows[0], "ref_mean"), col(&rows[2], "ref_mean"));

    let md = std::fs::read_to_string(dir.join("tiny.md")).expect("the report");
    assert!(
        md.contains("| scene | size | 1 | 4 | mean ratio | GPU ms / frame |"),
        "{md}"
    );
    assert!(md.contains("| cornell_box | 64x36 | "), "{md}");
    assert!(md.contains("| cornell_box_point | 64x36 | "), "{md}");
    assert!(
        md.contains("- cornell_box_closed at 64x36: the whole-map gather is black"),
        "{md}"
    );
    assert!(md.contains("](tiny_scenes.png)"), "{md}");
    assert!(
        !md.contains("## Interpolation against"),
        "no grid ran: {md}"
    );
    assert_plotted(&dir.join("tiny_scenes.png"), (1100, 720));
    let _ = std::fs::remove_dir_all(&dir);
}

/// `--denoisers` on converge_oidn.ron: a row per scene, denoiser and frame count. `atrous` and
/// `neither` need no Open Image Denoise (its pass is culled), so every build runs this.
fn the_denoisers_axis_runs_each_denoiser_per_scene() {
    let dir = scratch("denoisers");
    let out = dir.to_str().expect("utf-8 path");
    let o = bounce(&[
        "sweep",
        "--frames",
        "1,2",
        "--frames-only",
        "--scenes",
        "assets/scenes/cornell_box.ron",
        "--frames-pipeline",
        "pipelines/converge_oidn.ron",
        "--denoisers",
        "atrous,neither",
        "--size",
        "64x36",
        "--ref-rsm",
        "32",
        "--out",
        out,
        "--name",
        "tiny",
        "--no-progress",
    ]);
    assert_ran(&o, "the denoisers axis");
    let csv = std::fs::read_to_string(dir.join("tiny_scenes.csv")).expect("the CSV");
    let header: Vec<&str> = SCENE_COLUMNS.split(',').collect();
    let rows: Vec<Vec<String>> = csv.lines().skip(1).map(fields).collect();
    let at = |row: &[String], name: &str| {
        row[header.iter().position(|h| *h == name).expect("a column")].clone()
    };
    let error = |denoiser: &str, frames: &str| -> f64 {
        let row = rows
            .iter()
            .find(|r| at(r, "denoiser") == denoiser && at(r, "frames") == frames)
            .unwrap_or_else(|| panic!("no {denoiser} row at {frames} frames: {csv}"));
        at(row, "err_indirect").parse().expect("a number")
    };
    assert_eq!(rows.len(), 4, "{csv}");
    // The à-trous passes take the one-frame noise down; without them it stays.
    assert!(error("atrous", "1") < error("neither", "1"), "{csv}");
    let md = std::fs::read_to_string(dir.join("tiny.md")).expect("the report");
    assert!(md.contains("| scene | denoiser | size | 1 | 2 |"), "{md}");
    assert!(md.contains("| cornell_box | neither | 64x36 | "), "{md}");
    let _ = std::fs::remove_dir_all(&dir);
}

fn device_info_prints_the_adapter_line() {
    let o = bounce(&["sweep", "--device-info"]);
    assert_ran(&o, "--device-info");
    let line = stdout(&o).trim().to_owned();
    assert!(line.contains("driver"), "{line}");
}

fn bad_grids_fail_with_the_reason() {
    for (args, reason) in [
        (vec!["sweep", "--grid", "bogus=1"], "unknown axis `bogus`"),
        (vec!["sweep", "--sampler", "nope"], "unknown sampler"),
        (vec!["sweep", "--interp", "maybe"], "expected on or off"),
        (vec!["sweep", "--reps", "0"], "--reps must be at least 1"),
        (vec!["sweep", "--time", "cpu"], "expected gpu or wall"),
        (vec!["sweep", "--radius=-1"], "positive fraction"),
        (
            vec!["sweep", "--scenes", "shipped"],
            "--scenes needs --frames",
        ),
        (
            vec![
                "sweep",
                "--scenes",
                "shipped",
                "--frames",
                "1",
                "--frames-bounces",
            ],
            "not with --frames-visibility or --frames-bounces",
        ),
        (
            vec!["sweep", "--scenes", "nowhere.ron", "--frames", "1"],
            "no such scene file",
        ),
    ] {
        assert_refused(&bounce(&args), &args.join(" "), &[reason]);
    }
}

// The bad grids are refused before the device opens: they run without an adapter too.
tests!(Gpu: [
    a_tiny_sweep_writes_the_promised_csv_report_and_plot,
    the_scenes_axis_converges_per_scene_against_the_gpu_whole_map_gather,
    the_denoisers_axis_runs_each_denoiser_per_scene,
    device_info_prints_the_adapter_line,
], Cpu: [
    bad_grids_fail_with_the_reason,
]);
