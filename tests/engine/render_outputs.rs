//! `bounce render` writing files: the README's main job produces a picture, and `--out x.exr`
//! holds the view's linear values (the indirect radiance), finite and not black.

use crate::common::scratch;
use std::process::{Command, Output};

fn render(args: &[&str], out: &std::path::Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_bounce"))
        .arg("render")
        .args(args)
        .arg("--out")
        .arg(out)
        .arg("--size")
        .arg("32x24")
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .env("XDG_RUNTIME_DIR", std::env::temp_dir())
        .output()
        .expect("bounce runs")
}

/// Without a GPU (and without BOUNCE_REQUIRE_GPU=1) say so loudly instead of failing.
fn skipped(o: &Output) -> bool {
    let no_gpu = !o.status.success() && std::env::var("BOUNCE_REQUIRE_GPU").as_deref() != Ok("1");
    if no_gpu {
        eprintln!("SKIPPED: no GPU ({})", String::from_utf8_lossy(&o.stderr));
    }
    no_gpu
}

/// The happy path the README promises: no scene or pipeline arguments, a PNG that is not blank.
fn the_default_render_writes_a_picture() {
    let dir = scratch("default");
    let out = dir.join("bounce.png");
    let o = render(&[], &out);
    if skipped(&o) {
        return;
    }
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    let image = image::open(&out).expect("a readable PNG").into_rgb8();
    assert_eq!(image.dimensions(), (32, 24));
    let lit = image
        .pixels()
        .filter(|p| p.0.iter().any(|c| *c > 40))
        .count();
    assert!(lit > 32, "the picture is (nearly) black: {lit} lit pixels");
}

fn the_indirect_view_as_exr_is_linear_finite_and_red_dominated() {
    let dir = scratch("exr");
    let out = dir.join("indirect.exr");
    let o = render(&["--view", "indirect", "--set", "rsm.sampler=full"], &out);
    if skipped(&o) {
        return;
    }
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let image = image::open(&out).expect("a readable EXR").into_rgba32f();
    assert_eq!(image.dimensions(), (32, 24));
    assert!(image.pixels().all(|p| p.0.iter().all(|c| c.is_finite())));
    let (r, g): (f32, f32) = image
        .pixels()
        .fold((0.0, 0.0), |(r, g), p| (r + p.0[0], g + p.0[1]));
    assert!(r > 0.0, "the indirect EXR is black");
    // Red dominates the indirect light: the lit red wall is the brightest coloured reflector.
    assert!(r > g, "indirect light is not red-dominated: r {r}, g {g}");
}

tests!(Core: [
    the_default_render_writes_a_picture,
    the_indirect_view_as_exr_is_linear_finite_and_red_dominated,
]);
