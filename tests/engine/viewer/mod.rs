//! The viewer under a virtual X server (Xvfb): scripted frames, screenshots of the panel and the
//! scene ([`frames`]), objects moved and dragged ([`objects`]), a light turned ([`lights`]), the Effects section's choice ([`effects`]), and a hot-reload round trip on a
//! copy of the pipeline and its shaders ([`reload`]).
//!
//! Each test starts its own Xvfb when `DISPLAY` is unset. They are viewer tests to the harness:
//! without an adapter, or without both `DISPLAY` and an `Xvfb` on `PATH`, it reports them ignored
//! with the reason, and fails them under `BOUNCE_REQUIRE_GPU=1` (CI).

pub mod effects;
pub mod frames;
pub mod lights;
pub mod objects;
pub mod reload;

use crate::common::run::{assert_ran, command};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// The X server the tests start where `DISPLAY` is unset (the harness looks for it on `PATH`).
pub const XVFB: &str = "Xvfb";
/// Small and quick: a 640x400 window with the panel leaves the scene about 320x400 pixels,
/// rendered at half of that.
const SIZE: &str = "640x400";

/// A child process killed when dropped (a failed assertion never leaves a viewer running).
struct Killed(Child);

impl Drop for Killed {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

/// The display to use: `DISPLAY`, or a fresh Xvfb on `:number` (kept alive by the returned
/// guard). The harness ran the test because one of the two is there, so a failure here fails it.
fn display(number: u32) -> (String, Option<Killed>) {
    if let Ok(d) = std::env::var("DISPLAY")
        && !d.is_empty()
    {
        return (d, None);
    }
    let socket = PathBuf::from(format!("/tmp/.X11-unix/X{number}"));
    let _ = std::fs::remove_file(&socket);
    let child = Command::new(XVFB)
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
        .spawn()
        .unwrap_or_else(|e| panic!("{XVFB} :{number} cannot start: {e}"));
    let child = Killed(child);
    let start = Instant::now();
    while !socket.exists() {
        assert!(
            start.elapsed() < Duration::from_secs(10),
            "{XVFB} :{number} did not start"
        );
        std::thread::sleep(Duration::from_millis(50));
    }
    (format!(":{number}"), Some(child))
}

/// `bounce view --size SIZE ARGS` on `display`, not yet run.
fn viewer(display: &str, args: &[&str]) -> Command {
    let mut c = command(&["view", "--size", SIZE]);
    c.args(args)
        .env("DISPLAY", display)
        .env_remove("WAYLAND_DISPLAY");
    c
}

/// Runs a viewer for `frames` frames with `args` to completion, its last frame written to `shot`,
/// and returns its log (stderr); a viewer that fails (no GPU included) fails the test.
fn scripted(display: &str, frames: u32, shot: &Path, args: &[&str]) -> String {
    let frames = frames.to_string();
    let shot = shot.to_str().expect("a UTF-8 path");
    let mut all = vec!["--frames", &frames, "--screenshot", shot];
    all.extend_from_slice(args);
    let out = viewer(display, &all).output().expect("run bounce view");
    assert_ran(&out, &format!("bounce view {all:?}"))
}

/// [`scripted`]: the bunny scene for six frames with `script`.
pub fn bunny_run(display: &str, script: Option<&str>, shot: &Path) -> String {
    let mut args = vec!["--scene", "assets/scenes/cornell_box_bunny.ron"];
    if let Some(script) = script {
        args.extend(["--script", script]);
    }
    scripted(display, 6, shot, &args)
}

/// `scene rect: x y w h (pixels)` from the log.
pub fn scene_rect(log: &str) -> (u32, u32, u32, u32) {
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

pub fn luminance(p: &image::Rgba<u8>) -> f32 {
    0.2126 * f32::from(p[0]) + 0.7152 * f32::from(p[1]) + 0.0722 * f32::from(p[2])
}
