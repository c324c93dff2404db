//! The viewer under a virtual X server (Xvfb): scripted frames, screenshots of the panel and the
//! scene, RSM on and off, and a hot-reload round trip on a copy of the pipeline and its shaders.
//!
//! Each test starts its own Xvfb when `DISPLAY` is unset. Without Xvfb or a GPU the tests say so
//! and pass, unless `BOUNCE_REQUIRE_GPU=1` (CI), where they fail.

use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::mpsc::{Receiver, channel};
use std::time::{Duration, Instant};

const BIN: &str = env!("CARGO_BIN_EXE_bounce");
const ROOT: &str = env!("CARGO_MANIFEST_DIR");
/// Small and quick: a 640x400 window with the panel leaves the scene about 320x400 pixels,
/// rendered at half of that.
const SIZE: &str = "640x400";

fn required() -> bool {
    std::env::var("BOUNCE_REQUIRE_GPU").is_ok_and(|v| v == "1")
}

/// A child process killed when dropped (a failed assertion never leaves a viewer running).
struct Killed(Child);

impl Drop for Killed {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

/// The display to use: `DISPLAY`, or a fresh Xvfb (kept alive by the returned guard).
fn display(number: u32) -> Option<(String, Option<Killed>)> {
    if let Ok(d) = std::env::var("DISPLAY")
        && !d.is_empty()
    {
        return Some((d, None));
    }
    let socket = PathBuf::from(format!("/tmp/.X11-unix/X{number}"));
    let _ = std::fs::remove_file(&socket);
    let child = Command::new("Xvfb")
        .args([
            &format!(":{number}"),
            "-screen",
            "0",
            "1280x720x24",
            "-nolisten",
            "tcp",
        ])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn();
    let child = match child {
        Ok(c) => Killed(c),
        Err(e) => {
            assert!(
                !required(),
                "BOUNCE_REQUIRE_GPU=1 but Xvfb cannot start: {e}"
            );
            eprintln!("SKIPPED VIEWER TEST: no Xvfb ({e}); apt-get install xvfb");
            return None;
        }
    };
    let start = Instant::now();
    while !socket.exists() {
        assert!(
            start.elapsed() < Duration::from_secs(10),
            "Xvfb :{number} did not start"
        );
        std::thread::sleep(Duration::from_millis(50));
    }
    Some((format!(":{number}"), Some(child)))
}

fn viewer(display: &str, args: &[&str]) -> Command {
    let mut c = Command::new(BIN);
    c.current_dir(ROOT)
        .arg("view")
        .args(["--size", SIZE])
        .args(args)
        .env("DISPLAY", display)
        .env_remove("WAYLAND_DISPLAY");
    if std::env::var_os("XDG_RUNTIME_DIR").is_none() {
        c.env("XDG_RUNTIME_DIR", std::env::temp_dir());
    }
    c
}

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("bounce-viewer-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

/// Runs a scripted viewer to completion; `None` when there is no GPU and that is allowed.
fn scripted(display: &str, args: &[&str]) -> Option<String> {
    let out = viewer(display, args).output().expect("run bounce view");
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    if !out.status.success() {
        let no_gpu = stderr.contains("opening the GPU");
        assert!(
            no_gpu && !required(),
            "bounce view {args:?} failed:\n{stderr}"
        );
        eprintln!("SKIPPED VIEWER TEST: no GPU:\n{stderr}");
        return None;
    }
    Some(stderr)
}

/// [`scripted`]: the bunny scene for six frames with `script`, its last frame written to `shot`.
fn bunny_run(display: &str, script: Option<&str>, shot: &Path) -> Option<String> {
    let mut args = vec![
        "--scene",
        "assets/scenes/cornell_box_bunny.ron",
        "--frames",
        "6",
        "--screenshot",
        shot.to_str().expect("utf-8"),
    ];
    if let Some(script) = script {
        args.extend(["--script", script]);
    }
    scripted(display, &args)
}

/// `scene rect: x y w h (pixels)` from the log.
fn scene_rect(log: &str) -> (u32, u32, u32, u32) {
    let line = log
        .lines()
        .find_map(|l| l.strip_prefix("scene rect: "))
        .unwrap_or_else(|| panic!("no scene rect in the log:\n{log}"));
    let v: Vec<u32> = line
        .split_whitespace()
        .take(4)
        .map(|s| s.parse::<f32>().expect("a number") as u32)
        .collect();
    (v[0], v[1], v[2], v[3])
}

fn luminance(p: &image::Rgba<u8>) -> f32 {
    0.2126 * f32::from(p[0]) + 0.7152 * f32::from(p[1]) + 0.0722 * f32::from(p[2])
}

fn screenshot_shows_the_scene_and_the_panel() {
    let Some((display, _xvfb)) = display(171) else {
        return;
    };
    let dir = temp_dir("shot");
    let shot = dir.join("view.png");
    let Some(log) = scripted(
        &display,
        &[
            "--frames",
            "4",
            "--set",
            "temporal.max_history=2",
            "--screenshot",
            shot.to_str().expect("utf-8"),
        ],
    ) else {
        return;
    };
    // Nothing changed after the first frame: the default pipeline accumulated its history of
    // two frames, asked a third that ran no pass (the history was full), then the scene was not
    // rendered again; the panel was, every frame.
    let rendered = log.lines().filter(|l| l.contains("scene rendered")).count();
    let unchanged = log
        .lines()
        .filter(|l| l.contains("scene unchanged"))
        .count();
    assert_eq!((rendered, unchanged), (3, 1), "log:\n{log}");
    let third = log
        .lines()
        .find(|l| l.starts_with("frame 3:"))
        .unwrap_or_default();
    assert!(third.contains("passes run 0 /"), "log:\n{log}");
    let image = image::open(&shot).expect("the screenshot").to_rgba8();
    assert_eq!(image.dimensions(), (640, 400));
    let (x0, y0, w, h) = scene_rect(&log);
    assert!(
        x0 > 100 && w > 100 && h > 100,
        "scene rect {x0} {y0} {w} {h}"
    );
    // The scene: many distinct colours, among them the red wall's.
    let mut colours = std::collections::BTreeSet::new();
    let mut red = 0;
    for y in y0..(y0 + h).min(400) {
        for x in x0..(x0 + w).min(640) {
            let p = image.get_pixel(x, y);
            colours.insert((p[0] / 8, p[1] / 8, p[2] / 8));
            if u16::from(p[0]) > 2 * u16::from(p[1].max(p[2])) && p[0] > 60 {
                red += 1;
            }
        }
    }
    assert!(
        colours.len() > 50,
        "the scene area has {} colours",
        colours.len()
    );
    assert!(red > 200, "only {red} red pixels: the red wall is missing");
    // The panel: egui's grey background with lighter text on it.
    let mut panel_bg = 0;
    let mut text = 0;
    for y in 0..400 {
        for x in 0..x0.saturating_sub(4) {
            let l = luminance(image.get_pixel(x, y));
            if (15.0..45.0).contains(&l) {
                panel_bg += 1;
            }
            if l > 120.0 {
                text += 1;
            }
        }
    }
    let panel_px = (x0.saturating_sub(4) * 400).max(1);
    assert!(panel_bg * 2 > panel_px, "the panel background is missing");
    assert!(text > 500, "only {text} text pixels in the panel");
    let _ = std::fs::remove_dir_all(&dir);
}

fn toggling_rsm_changes_the_shadowed_floor() {
    let Some((display, _xvfb)) = display(172) else {
        return;
    };
    let dir = temp_dir("rsm");
    let mut images = Vec::new();
    let mut rect = None;
    for enabled in ["false", "true"] {
        let shot = dir.join(format!("rsm_{enabled}.png"));
        let Some(log) = scripted(
            &display,
            &[
                "--frames",
                "3",
                "--set",
                &format!("rsm.enabled={enabled}"),
                "--screenshot",
                shot.to_str().expect("utf-8"),
            ],
        ) else {
            return;
        };
        rect = Some(scene_rect(&log));
        images.push(image::open(&shot).expect("screenshot").to_rgba8());
    }
    let (x0, y0, w, h) = rect.expect("a rect");
    // The shadowed floor: the lower half of the scene, dark with direct light only.
    let (mut off, mut on, mut n) = (0.0, 0.0, 0);
    for y in y0 + h / 2..(y0 + h).min(400) {
        for x in x0..(x0 + w).min(640) {
            let a = luminance(images[0].get_pixel(x, y));
            if a < 20.0 {
                off += a;
                on += luminance(images[1].get_pixel(x, y));
                n += 1;
            }
        }
    }
    assert!(n > 100, "only {n} shadowed floor pixels");
    let (off, on) = (off / n as f32, on / n as f32);
    eprintln!("shadowed floor ({n} pixels): mean luminance {off:.1} with RSM off, {on:.1} on");
    assert!(
        on > off + 5.0,
        "shadowed floor: mean {off:.1} with RSM off, {on:.1} with RSM on"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// A scripted move (what the Objects panel's position fields, or a drag, do): the bunny lifted
/// off the floor at frame 2 is somewhere else in the last frame than in a run without the move,
/// and a script that names no object of the scene is refused before a window opens.
fn moving_an_object_moves_it_in_the_picture() {
    let Some((display, _xvfb)) = display(176) else {
        return;
    };
    let dir = temp_dir("objects");
    let mut images = Vec::new();
    let mut rect = None;
    for script in [None, Some("2:move=bunny:437,150,131")] {
        let shot = dir.join(format!("objects_{}.png", images.len()));
        let Some(log) = bunny_run(&display, script, &shot) else {
            return;
        };
        if script.is_some() {
            assert!(
                log.contains("script: frame 2: move=bunny:437,150,131"),
                "the move ran:\n{log}"
            );
        }
        rect = Some(scene_rect(&log));
        images.push(image::open(&shot).expect("screenshot").to_rgba8());
    }
    let (x0, y0, w, h) = rect.expect("a rect");
    let mut moved = 0;
    for y in y0..(y0 + h).min(400) {
        for x in x0..(x0 + w).min(640) {
            let (a, b) = (images[0].get_pixel(x, y), images[1].get_pixel(x, y));
            moved += usize::from((luminance(a) - luminance(b)).abs() > 30.0);
        }
    }
    eprintln!("{moved} scene pixels changed by the move");
    assert!(
        moved > 200,
        "only {moved} pixels changed: the bunny did not move"
    );

    let out = viewer(
        &display,
        &[
            "--scene",
            "assets/scenes/cornell_box_bunny.ron",
            "--frames",
            "2",
            "--script",
            "1:move=nobody:1,2,3",
        ],
    )
    .output()
    .expect("run bounce view");
    assert!(!out.status.success(), "an unknown object is refused");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("the scene has no object `nobody` (it has: box, bunny)"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// Where the default camera of the Cornell box scenes (at (278, 273, -800) looking along +z,
/// 39.3 degrees vertically, +x to the image's left) shows the world point `p`, in window pixels
/// of the scene rect `(x0, y0, w, h)`.
fn box_camera_pixel(rect: (u32, u32, u32, u32), p: [f32; 3]) -> (u32, u32) {
    let (x0, y0, w, h) = rect;
    let tan = (39.3f32.to_radians() * 0.5).tan();
    let d = [p[0] - 278.0, p[1] - 273.0, p[2] + 800.0];
    let aspect = w as f32 / h as f32;
    let u = 0.5 * (1.0 - d[0] / (d[2] * tan * aspect));
    let v = 0.5 * (1.0 - d[1] / (d[2] * tan));
    (x0 + (u * w as f32) as u32, y0 + (v * h as f32) as u32)
}

/// `drag: OBJECT moved to (x, y, z)` from the log.
fn dragged_to(log: &str, object: &str) -> Option<[f32; 3]> {
    let prefix = format!("drag: {object} moved to (");
    let line = log.lines().find_map(|l| l.strip_prefix(prefix.as_str()))?;
    let v: Vec<f32> = line
        .trim_end_matches(')')
        .split(',')
        .map(|c| c.trim().parse().ok())
        .collect::<Option<_>>()?;
    v.try_into().ok()
}

/// A scripted drag, the mouse's Ctrl-drag code: one that starts above the open box, where the
/// camera sees nothing, picks nothing; one from the bunny's middle 80 pixels up picks the bunny
/// and lifts it (straight up: the drag's plane faces the camera, which looks along +z), and the
/// last frame differs from a run without the drags where the bunny stood and where it went.
fn dragging_an_object_moves_it_in_the_picture() {
    let Some((display, _xvfb)) = display(181) else {
        return;
    };
    let dir = temp_dir("drag");
    let run = |script: Option<&str>, shot: &Path| bunny_run(&display, script, shot);
    let still = dir.join("still.png");
    let Some(log) = run(None, &still) else {
        return;
    };
    let rect = scene_rect(&log);
    let (x0, y0, w, _) = rect;
    let (bx, by) = box_camera_pixel(rect, [420.0, 77.0, 135.0]);
    let (sky_x, sky_y) = (x0 + w / 2, y0 + 4);
    let script = format!(
        "2:drag={sky_x},{sky_y}:{sky_x},{},3:drag={bx},{by}:{bx},{}",
        sky_y + 40,
        by - 80
    );
    let shot = dir.join("dragged.png");
    let Some(log) = run(Some(&script), &shot) else {
        return;
    };
    assert!(
        log.contains(&format!("script: frame 3: drag={bx},{by}:{bx},{}", by - 80)),
        "the drag ran:\n{log}"
    );
    assert!(
        log.contains("drag: picked nothing (no object under the point)"),
        "the drag above the box picked nothing:\n{log}"
    );
    assert!(log.contains("drag: picked bunny at ("), "{log}");
    let to = dragged_to(&log, "bunny").unwrap_or_else(|| panic!("no move in the log:\n{log}"));
    eprintln!("the bunny was dragged to {to:?}");
    assert!(
        (to[0] - 437.0).abs() < 1.0 && (to[2] - 131.0).abs() < 1.0 && to[1] > 40.0,
        "lifted straight up from (437, -33, 131): {to:?}"
    );
    let (a, b) = (
        image::open(&still).expect("screenshot").to_rgba8(),
        image::open(&shot).expect("screenshot").to_rgba8(),
    );
    let (_, _, _, h) = rect;
    let mut moved = 0;
    let mut lit = 0;
    for y in y0..(y0 + h).min(400) {
        for x in x0..(x0 + w).min(640) {
            let (p, q) = (a.get_pixel(x, y), b.get_pixel(x, y));
            moved += usize::from((luminance(p) - luminance(q)).abs() > 30.0);
            lit += usize::from(luminance(q) > 40.0);
        }
    }
    eprintln!("{moved} scene pixels changed by the drag, {lit} lit");
    assert!(
        moved > 200,
        "only {moved} pixels changed: the bunny did not move"
    );
    assert!(
        lit as u32 > w * h / 4,
        "the dragged picture is dark: {lit} lit pixels"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// Copies `from` into `to` with its subfolders (`shaders/lib/` holds the imported modules).
fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).expect("mkdir");
    for entry in std::fs::read_dir(from).expect("read dir") {
        let path = entry.expect("entry").path();
        let target = to.join(path.file_name().expect("name"));
        if path.is_file() {
            std::fs::copy(&path, target).expect("copy");
        } else if path.is_dir() {
            copy_dir(&path, &target);
        }
    }
}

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
    let Some((display, _xvfb)) = display(173) else {
        return;
    };
    let dir = temp_dir("reload");
    copy_dir(&Path::new(ROOT).join("pipelines"), &dir.join("pipelines"));
    copy_dir(&Path::new(ROOT).join("shaders"), &dir.join("shaders"));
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
    if first.contains("opening the GPU") {
        assert!(!required(), "no GPU: {}", seen.join("\n"));
        eprintln!("SKIPPED VIEWER TEST: no GPU");
        return;
    }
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

/// `frame N: surface WxH, ...` from the log.
fn frame_line(line: &str) -> Option<(u64, Option<(u32, u32)>)> {
    let (n, rest) = line.strip_prefix("frame ")?.split_once(": ")?;
    let n = n.parse().ok()?;
    let size = rest
        .strip_prefix("surface ")
        .and_then(|r| r.split(',').next())
        .and_then(|s| s.split_once('x'))
        .and_then(|(w, h)| Some((w.parse().ok()?, h.parse().ok()?)));
    Some((n, size))
}

/// `--script`: resize, minimise (the 0x0 path) and restore, then resize again. Xvfb has no
/// window manager, so `set_minimized` changes nothing there: what runs is the viewer's 0x0
/// resize path (simulated by the script, as Windows reports it) and its way back.
fn scripted_resize_minimize_and_restore_keep_rendering() {
    let Some((display, _xvfb)) = display(174) else {
        return;
    };
    let dir = temp_dir("script");
    let shot = dir.join("resized.png");
    let Some(log) = scripted(
        &display,
        &[
            "--frames",
            "16",
            "--script",
            "3:resize=320x240,6:minimize,9:restore,11:resize=480x300",
            "--screenshot",
            shot.to_str().expect("utf-8"),
        ],
    ) else {
        return;
    };
    assert!(!log.contains("panicked"), "log:\n{log}");
    assert!(
        !log.to_lowercase().contains("validation error"),
        "log:\n{log}"
    );
    let lines: Vec<&str> = log.lines().collect();
    let at = |what: &str| {
        lines
            .iter()
            .position(|l| l.contains(what))
            .unwrap_or_else(|| panic!("no `{what}` in the log:\n{log}"))
    };
    // Every frame is logged, 1 to 16 without a gap, through all the steps.
    // (line index, frame number, surface size: `None` while minimised)
    let frames = lines
        .iter()
        .enumerate()
        .filter_map(|(i, l)| frame_line(l).map(|(n, s)| (i, n, s)))
        .collect::<Vec<_>>();
    let numbers: Vec<u64> = frames.iter().map(|f| f.1).collect();
    assert_eq!(numbers, (1..=16).collect::<Vec<_>>(), "log:\n{log}");
    // A drawn frame after line `from` reports this surface size.
    let drawn_after = |from: usize, size: (u32, u32)| {
        frames
            .iter()
            .find(|(i, _, s)| *i > from && s.is_some())
            .is_some_and(|(_, _, s)| *s == Some(size))
    };
    let resize = at("script: frame 3: resize=320x240");
    let resized = at("resized: 320x240");
    assert!(resized > resize, "log:\n{log}");
    assert!(drawn_after(resized, (320, 240)), "log:\n{log}");
    // Minimised: the 0x0 size reaches the viewer, frames go on without drawing.
    let minimize = at("script: frame 6: minimize");
    assert_eq!(lines[minimize + 1], "resized: 0x0", "log:\n{log}");
    for n in 6..9 {
        let line = format!("frame {n}: minimized, nothing drawn");
        assert!(lines.contains(&line.as_str()), "no `{line}`; log:\n{log}");
    }
    let restore = at("script: frame 9: restore");
    assert_eq!(lines[restore + 1], "resized: 320x240", "log:\n{log}");
    assert!(drawn_after(restore, (320, 240)), "log:\n{log}");
    let last = at("script: frame 11: resize=480x300");
    let resized = at("resized: 480x300");
    assert!(resized > last, "log:\n{log}");
    assert!(drawn_after(resized, (480, 300)), "log:\n{log}");
    assert_eq!(frames.last().and_then(|f| f.2), Some((480, 300)));
    // Whether a stale swapchain was met (suboptimal or outdated) depends on the driver and timing.
    let stale: Vec<&&str> = lines
        .iter()
        .filter(|l| l.starts_with("surface texture: "))
        .collect();
    eprintln!("acquire results other than success: {stale:?}");

    // The screenshot: the new size, the panel and the scene in it.
    let image = image::open(&shot).expect("the screenshot").to_rgba8();
    assert_eq!(image.dimensions(), (480, 300));
    let rect_line = lines
        .iter()
        .rev()
        .find_map(|l| l.strip_prefix("scene rect: "))
        .expect("a scene rect");
    let v: Vec<u32> = rect_line
        .split_whitespace()
        .take(4)
        .map(|s| s.parse::<f32>().expect("a number") as u32)
        .collect();
    let (x0, y0, w, h) = (v[0], v[1], v[2], v[3]);
    assert!(x0 > 50 && w > 50 && h > 50, "scene rect {x0} {y0} {w} {h}");
    let mut colours = std::collections::BTreeSet::new();
    for y in y0..(y0 + h).min(300) {
        for x in x0..(x0 + w).min(480) {
            let p = image.get_pixel(x, y);
            colours.insert((p[0] / 8, p[1] / 8, p[2] / 8));
        }
    }
    assert!(
        colours.len() > 50,
        "the scene area has {} colours: blank",
        colours.len()
    );
    let text = (0..300)
        .flat_map(|y| (0..x0.saturating_sub(4)).map(move |x| (x, y)))
        .filter(|&(x, y)| luminance(image.get_pixel(x, y)) > 120.0)
        .count();
    assert!(text > 200, "only {text} text pixels in the panel");
    let _ = std::fs::remove_dir_all(&dir);
}

tests!(Gpu: [
    screenshot_shows_the_scene_and_the_panel,
    toggling_rsm_changes_the_shadowed_floor,
    hot_reload_keeps_the_last_good_pipeline_and_swaps_in_a_fixed_one,
    scripted_resize_minimize_and_restore_keep_rendering,
    moving_an_object_moves_it_in_the_picture,
    dragging_an_object_moves_it_in_the_picture,
]);
