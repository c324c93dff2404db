//! `bounce render` on each backend a machine without a GPU offers: llvmpipe through OpenGL when no
//! Vulkan driver is visible, lavapipe through Vulkan, and the error of a device that cannot use a
//! format the way the plan needs. These spawn the binary, so each run sees exactly the environment
//! it sets (the driver reads it at start).

use crate::common::run::command;
use crate::common::{scratch, stderr};
use std::path::Path;
use std::process::Output;

/// `bounce render --size 320x180 --out DIR/out.png ARGS` with `env` set and `XDG_RUNTIME_DIR` and
/// `WGPU_BACKEND` removed, as in a root shell of a fresh machine.
fn render(dir: &Path, args: &[&str], env: &[(&str, &str)]) -> Output {
    let mut command = command(&["render", "--size", "320x180", "--out"]);
    command
        .arg(dir.join("out.png"))
        .args(args)
        .env_remove("XDG_RUNTIME_DIR")
        .env_remove("WGPU_BACKEND");
    for (k, v) in env {
        command.env(k, v);
    }
    command.output().expect("bounce runs")
}

/// The mean of the PNG's colour channels, 0..255.
fn mean(path: &Path) -> f64 {
    let image = image::open(path).expect("a PNG").into_rgb8();
    let sum: u64 = image.pixels().flat_map(|p| p.0).map(u64::from).sum();
    sum as f64 / (3 * image.width() * image.height()) as f64
}

/// Issue 11's first promise: with no Vulkan driver visible, the README's command renders on
/// llvmpipe through OpenGL, exits 0, prints no `error:` line, and the picture is not black.
fn without_a_vulkan_driver_the_render_runs_on_opengl() {
    let dir = scratch("no_vulkan");
    let o = render(&dir, &[], &[("VK_ICD_FILENAMES", "/nonexistent/icd.json")]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(0), "{err}");
    assert!(err.contains("(Gl, "), "not the OpenGL adapter: {err}");
    assert!(!err.contains("error"), "{err}");
    let m = mean(&dir.join("out.png"));
    assert!(m > 10.0, "mean {m}: the picture is (nearly) black");
    let _ = std::fs::remove_dir_all(&dir);
}

/// With both backends present a Vulkan adapter is chosen, `--backend gl` takes OpenGL, and the two
/// pictures are the same to the 8-bit rounding of a pixel here and there.
fn vulkan_is_preferred_and_gl_renders_the_same_picture() {
    let dir = scratch("both");
    let vk = render(&dir, &[], &[]);
    assert_eq!(vk.status.code(), Some(0), "{}", stderr(&vk));
    assert!(stderr(&vk).contains("(Vulkan, "), "{}", stderr(&vk));
    assert!(!stderr(&vk).contains("error"), "{}", stderr(&vk));
    let vk_image = image::open(dir.join("out.png")).expect("a PNG").into_rgb8();
    let gl = render(&dir, &["--backend", "gl"], &[]);
    assert_eq!(gl.status.code(), Some(0), "{}", stderr(&gl));
    assert!(stderr(&gl).contains("(Gl, "), "{}", stderr(&gl));
    let gl_image = image::open(dir.join("out.png")).expect("a PNG").into_rgb8();
    let differing = vk_image
        .pixels()
        .zip(gl_image.pixels())
        .filter(|(a, b)| a.0.iter().zip(b.0).any(|(x, y)| x.abs_diff(y) > 1))
        .count();
    let total = (vk_image.width() * vk_image.height()) as usize;
    eprintln!("pixels differing by more than 1/255: {differing} of {total}");
    assert!(
        differing * 1000 <= total,
        "{differing} of {total} pixels differ"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// A device that cannot render to rgba32float (llvmpipe's OpenGL core profile, which lists no
/// `GL_*_color_buffer_float`) gets one error before anything is allocated, naming the texture, its
/// format, the usage, the device and the way out; exit 1, nothing written.
fn an_unsupported_format_is_named_before_any_allocation() {
    let dir = scratch("format");
    let o = render(
        &dir,
        &["--backend", "gl"],
        &[("MESA_GL_VERSION_OVERRIDE", "4.5")],
    );
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    let line = err
        .lines()
        .find(|l| l.starts_with("error:"))
        .unwrap_or_else(|| panic!("no error line: {err}"));
    for part in [
        "texture `",
        "is rgba32float",
        "(Gl, ",
        "render target",
        "--backend vulkan",
        "mesa-vulkan-drivers",
    ] {
        assert!(line.contains(part), "`{part}` missing from: {line}");
    }
    assert!(!err.contains("panicked"), "{err}");
    assert!(!dir.join("out.png").exists(), "an output was written");
    let _ = std::fs::remove_dir_all(&dir);
}

tests!(Core: [
    without_a_vulkan_driver_the_render_runs_on_opengl,
    vulkan_is_preferred_and_gl_renders_the_same_picture,
    an_unsupported_format_is_named_before_any_allocation,
]);
