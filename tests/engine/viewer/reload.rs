//! Hot reload in a running viewer, on a copy of the pipeline and its shaders: a broken shader is
//! reported with its place while the last good pipeline keeps rendering, and a fixed one is in use
//! within seconds.

use super::{Killed, display, viewer};
use crate::common::{copy_dir, repo, scratch};
use std::io::{BufRead, BufReader};
use std::process::Stdio;
use std::sync::mpsc::{Receiver, channel};
use std::time::{Duration, Instant};

/// Waits for a stderr line matching `pred`; returns it and everything read on the way.
fn wait_for(
    lines: &Receiver<String>,
    seen: &mut Vec<String>,
    what: &str,
    pred: impl Fn(&str) -> bool,
) -> String {
    let deadline = Instant::now() + Duration::from_secs(60);
    loop {
        let left = deadline.saturating_duration_since(Instant::now());
        match lines.recv_timeout(left) {
            Ok(line) => {
                seen.push(line.clone());
                if pred(&line) {
                    return line;
                }
            }
            Err(_) => panic!("timed out waiting for {what}; log:\n{}", seen.join("\n")),
        }
    }
}

fn centre_rgb(line: &str) -> Option<[f32; 3]> {
    let rest = line.split("centre rgb ").nth(1)?;
    let v: Vec<f32> = rest
        .split_whitespace()
        .take(3)
        .filter_map(|s| s.parse().ok())
        .collect();
    (v.len() == 3).then(|| [v[0], v[1], v[2]])
}

fn hot_reload_keeps_the_last_good_pipeline_and_swaps_in_a_fixed_one() {
    let (display, _xvfb) = display(173);
    let dir = scratch("reload");
    copy_dir(&repo("pipelines"), &dir.join("pipelines"));
    copy_dir(&repo("shaders"), &dir.join("shaders"));
    let pipeline = dir.join("pipelines/rsm.ron");
    let display_wgsl = dir.join("shaders/display.wgsl");
    let original = std::fs::read_to_string(&display_wgsl).expect("display.wgsl");

    let mut child = viewer(
        &display,
        &[
            "--pipeline",
            pipeline.to_str().expect("utf-8"),
            "--frames",
            "100000",
            "--render-scale",
            "0.25",
        ],
    );
    child.stderr(Stdio::piped()).stdout(Stdio::null());
    let mut child = Killed(child.spawn().expect("spawn bounce view"));
    let stderr = child.0.stderr.take().expect("stderr");
    let (send, lines) = channel();
    std::thread::spawn(move || {
        for line in BufReader::new(stderr).lines().map_while(Result::ok) {
            if send.send(line).is_err() {
                break;
            }
        }
    });
    let mut seen = Vec::new();
    let first = wait_for(&lines, &mut seen, "the first scene frame", |l| {
        l.contains("scene rendered") || l.contains("opening the GPU")
    });
    assert!(
        !first.contains("opening the GPU"),
        "no GPU: {}",
        seen.join("\n")
    );
    let before = centre_rgb(&first).expect("a centre colour");

    // A syntax error: reported with its place, and frames keep coming from the old pipeline.
    let broken = original.replacen("var colour: vec3<f32>;", "var colour: vec3<f32> = ;", 1);
    assert_ne!(
        broken, original,
        "display.wgsl changed shape; update this test"
    );
    std::fs::write(&display_wgsl, broken).expect("write");
    let failed = wait_for(&lines, &mut seen, "the reload error", |l| {
        l.starts_with("reload failed")
    });
    let location = wait_for(&lines, &mut seen, "the error's location", |l| {
        l.contains("display.wgsl:")
    });
    let loc = location.split("display.wgsl:").nth(1).unwrap_or_default();
    let mut numbers = loc.split(':').take(2).map(|s| s.trim().parse::<u32>());
    assert!(
        matches!((numbers.next(), numbers.next()), (Some(Ok(_)), Some(Ok(_)))),
        "no line:col in `{location}` (after `{failed}`)"
    );
    let frame_no = |l: &str| {
        l.strip_prefix("frame ")
            .and_then(|r| r.split(':').next())
            .and_then(|n| n.parse::<u64>().ok())
    };
    let a = wait_for(&lines, &mut seen, "a frame after the error", |l| {
        frame_no(l).is_some()
    });
    let b = wait_for(&lines, &mut seen, "another frame", |l| {
        frame_no(l).is_some()
    });
    assert!(frame_no(&b) > frame_no(&a), "frames stopped: `{a}`, `{b}`");

    // The fix outputs magenta: the new pipeline is in use once the centre turns magenta.
    let fixed = original.replacen(
        "return vec4<f32>(colour, 1.0);",
        "return vec4<f32>(1.0, 0.0, 1.0, 1.0 + 0.0 * colour.r);",
        1,
    );
    assert_ne!(
        fixed, original,
        "display.wgsl changed shape; update this test"
    );
    let written = Instant::now();
    std::fs::write(&display_wgsl, fixed).expect("write");
    let after = wait_for(&lines, &mut seen, "the successful reload", |l| {
        l.starts_with("reload: ok")
    });
    let magenta = centre_rgb(&after).is_some_and(|c| c[0] > 0.99 && c[1] < 0.01 && c[2] > 0.99);
    assert!(
        magenta,
        "the reloaded pipeline does not output magenta: `{after}`"
    );
    let latency = written.elapsed();
    assert!(
        latency < Duration::from_secs(5),
        "the fixed shader took {latency:?} to show"
    );
    eprintln!("before: {before:?}; after: `{after}`; reload latency {latency:?}");
    assert!(
        before[1] > 0.01 || before[0] < 0.99,
        "the scene was magenta already"
    );
    drop(child);
    let _ = std::fs::remove_dir_all(&dir);
}

tests!(Viewer: [
    hot_reload_keeps_the_last_good_pipeline_and_swaps_in_a_fixed_one,
]);
