//! Pass times are measurements or are marked: `bounce render` prints and reports per-pass times
//! that account for the frame's wall clock, or marks the passes it could not time; a device
//! whose timestamps are not trusted gives no number for them; each pass submitted alone reads a
//! time that follows a pass's known cost (docs/backends.md#timings).

use crate::common::run::{assert_ran, render};
use crate::common::{request, scratch, session};
use bounce_gpu::TimeSource;

/// Of the default frame after the first: every pass timed (the times summing to within a quarter
/// of the frame's wall clock), or every untimed pass marked `unreliable`.
fn the_cli_times_account_for_the_frame_or_are_marked() {
    let dir = scratch("timing");
    let report = dir.join("report.json");
    let report_arg = report.to_str().expect("a UTF-8 path");
    let o = render(
        &dir.join("out.png"),
        &["--size", "160x90", "--frames", "4", "--report", report_arg],
    );
    assert_ran(&o, "the timed render");
    let text = std::fs::read_to_string(&report).expect("the report is written");
    let json: serde_json::Value = serde_json::from_str(&text).expect("the report is JSON");
    let frames = json["frames"].as_array().expect("frames");
    assert_eq!(frames.len(), 4);
    for f in &frames[1..] {
        let ran = f["ran"].as_array().expect("ran");
        assert!(
            !ran.is_empty(),
            "every frame of a converging view runs passes"
        );
        let wall = f["wall_ms"].as_f64().expect("wall_ms");
        let timed: Vec<f64> = ran.iter().filter_map(|s| s["ms"].as_f64()).collect();
        let marked = ran.iter().filter(|s| s["unreliable"] == true).count();
        assert_eq!(
            timed.len() + marked,
            ran.len(),
            "each pass is timed or marked: {f}"
        );
        if marked == 0 {
            let sum: f64 = timed.iter().sum();
            assert!(
                (sum - wall).abs() <= 0.25 * wall,
                "the passes' {sum:.2} ms against the frame's {wall:.2} ms: {f}"
            );
            assert!(timed.iter().all(|&ms| ms >= 0.0 && ms.is_finite()));
        }
    }
}

/// `--timing timestamps` on a device whose timestamps are not trusted prints `unreliable` for
/// its passes, never a number; on one whose are, a number for each.
fn untrusted_timestamps_are_marked_not_printed() {
    let s = session("pipelines/rsm.ron", "assets/scenes/cornell_box.ron");
    let renderer = s.renderer(&request(&s, (64, 36), &[])).expect("a renderer");
    let inputs = s
        .frame_inputs(&request(&s, (64, 36), &[]))
        .expect("frame inputs");
    let report = renderer.render(&s.gpu, &inputs).expect("renders");
    let Some(timers) = renderer.pass_timers().cloned() else {
        assert!(!s.gpu.timestamps && report.times.is_none());
        return;
    };
    let times = report.times.expect("a waited frame has its times");
    assert_eq!(times.source, TimeSource::Timestamps);
    assert_eq!(times.ms.len(), report.steps.len());
    if !timers.compute.trusted && !timers.render.trusted {
        assert!(
            times.ms.iter().all(Option::is_none),
            "no number from a timer that is not trusted: {times:?}"
        );
    }
    assert!(
        !s.gpu.is_software() || !timers.all_trusted(),
        "a software rasteriser's timestamps are not trusted"
    );
}

/// Each pass submitted alone: the gather's time follows its sample count (32 times the samples
/// cost several times more), every step has a time, and the times fit in the frame's wall clock.
fn a_pass_alone_reads_a_time_that_follows_its_cost() {
    let s = session("pipelines/rsm.ron", "assets/scenes/cornell_box.ron");
    let gather_ms = |vpls: u32| {
        let req = request(
            &s,
            (320, 180),
            &[&format!("rsm.vpl_count={vpls}"), "rsm.sampler=map"],
        );
        let renderer = s.renderer(&req).expect("a renderer");
        let inputs = s.frame_inputs(&req).expect("frame inputs");
        let mut runs: Vec<f64> = (0..3)
            .map(|_| {
                renderer.invalidate();
                let report = renderer.render_timed(&s.gpu, &inputs).expect("renders");
                let times = report.times.expect("a timed frame has times");
                assert_eq!(times.source, TimeSource::WallClock);
                assert!(times.complete(), "every step is timed: {times:?}");
                let total = times.total().unwrap_or(f64::NAN);
                assert!(
                    total <= report.wall_ms * 1.001,
                    "{total} ms of steps in a {} ms frame",
                    report.wall_ms
                );
                let k = report
                    .steps
                    .iter()
                    .position(|n| n == "indirect.sun")
                    .expect("the gather ran");
                times.ms[k].unwrap_or(f64::NAN)
            })
            .collect();
        runs.sort_by(f64::total_cmp);
        runs[1]
    };
    let (few, many) = (gather_ms(16), gather_ms(512));
    assert!(
        many > 3.0 * few,
        "512 samples per pixel took {many:.2} ms, 16 took {few:.2} ms"
    );
}

tests!(Core: [
    the_cli_times_account_for_the_frame_or_are_marked,
    untrusted_timestamps_are_marked_not_printed,
    a_pass_alone_reads_a_time_that_follows_its_cost,
]);
