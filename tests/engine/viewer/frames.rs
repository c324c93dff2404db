//! The viewer's frames: a screenshot shows the scene and the panel, RSM on and off changes the
//! shadowed floor, and a script that resizes, minimises and restores the window keeps rendering.

use super::{display, luminance, scene_rect, scripted};
use crate::common::scratch;

fn screenshot_shows_the_scene_and_the_panel() {
    let (display, _xvfb) = display(171);
    let dir = scratch("shot");
    let shot = dir.join("view.png");
    let log = scripted(&display, 4, &shot, &["--set", "temporal.max_history=2"]);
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
    let (display, _xvfb) = display(172);
    let dir = scratch("rsm");
    let mut images = Vec::new();
    let mut rect = None;
    for enabled in ["false", "true"] {
        let shot = dir.join(format!("rsm_{enabled}.png"));
        let set = format!("rsm.enabled={enabled}");
        let log = scripted(&display, 3, &shot, &["--set", &set]);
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
    let (display, _xvfb) = display(174);
    let dir = scratch("script");
    let shot = dir.join("resized.png");
    let script = "3:resize=320x240,6:minimize,9:restore,11:resize=480x300";
    let log = scripted(&display, 16, &shot, &["--script", script]);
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

tests!(Viewer: [
    screenshot_shows_the_scene_and_the_panel,
    toggling_rsm_changes_the_shadowed_floor,
    scripted_resize_minimize_and_restore_keep_rendering,
]);
