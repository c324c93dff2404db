//! Objects in the viewer: a scripted move and a scripted drag (the mouse's Ctrl-drag code) move
//! an object in the picture, and a script naming no object of the scene is refused.

use super::{bunny_run, display, luminance, scene_rect, viewer};
use crate::common::run::assert_refused;
use crate::common::scratch;
use std::path::Path;

/// A scripted move (what the Objects panel's position fields, or a drag, do): the bunny lifted
/// off the floor at frame 2 is somewhere else in the last frame than in a run without the move,
/// and a script that names no object of the scene is refused before a window opens.
fn moving_an_object_moves_it_in_the_picture() {
    let (display, _xvfb) = display(176);
    let dir = scratch("objects");
    let mut images = Vec::new();
    let mut rect = None;
    for script in [None, Some("2:move=bunny:437,150,131")] {
        let shot = dir.join(format!("objects_{}.png", images.len()));
        let log = bunny_run(&display, script, &shot);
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
    assert_refused(
        &out,
        "a script moving an unknown object",
        &["the scene has no object `nobody` (it has: box, bunny)"],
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
    let (display, _xvfb) = display(181);
    let dir = scratch("drag");
    let run = |script: Option<&str>, shot: &Path| bunny_run(&display, script, shot);
    let still = dir.join("still.png");
    let log = run(None, &still);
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
    let log = run(Some(&script), &shot);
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

tests!(Viewer: [
    moving_an_object_moves_it_in_the_picture,
    dragging_an_object_moves_it_in_the_picture,
]);
