//! `bounce render` writing files: the README's main job produces a picture, and `--out x.exr`
//! holds the view's linear values (the indirect radiance), finite and not black; the default
//! accumulates its pipeline's `still_frames` and says so; `--report` records each frame, and
//! `--orbit-step` moves the camera between them and `--time-step` the animated objects and
//! lights; `bounce
//! compare` measures two EXRs.

use crate::common::run::{assert_ran, assert_refused, bounce, render};
use crate::common::{scratch, stdout};
use std::ffi::OsStr;

/// The happy path the README promises: no scene or pipeline arguments, a PNG that is not blank.
fn the_default_render_writes_a_picture() {
    let dir = scratch("default");
    let out = dir.join("bounce.png");
    assert_ran(&render(&out, &[]), "the default render");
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
    let o = render(&out, &["--view", "indirect", "--set", "rsm.sampler=full"]);
    assert_ran(&o, "the indirect view");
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

fn report(path: &std::path::Path) -> serde_json::Value {
    let text = std::fs::read_to_string(path).expect("the report is written");
    serde_json::from_str(&text).expect("the report is JSON")
}

fn steps(frame: &serde_json::Value, list: &str) -> Vec<String> {
    frame[list]
        .as_array()
        .expect("a list of steps")
        .iter()
        .map(|s| match s {
            serde_json::Value::String(name) => name.clone(),
            step => step["step"].as_str().expect("a step name").to_owned(),
        })
        .collect()
}

fn the_default_render_accumulates_its_still_frames_and_reports_them() {
    let dir = scratch("frames");
    let json = dir.join("r.json");
    let o = render(
        &dir.join("x.png"),
        &[
            "--set",
            "rsm.size=32",
            "--report",
            json.to_str().expect("utf-8"),
        ],
    );
    let err = assert_ran(&o, "the default render");
    assert!(err.contains("accumulating 32 frames"), "{err}");
    let r = report(&json);
    assert!(r["device"].as_str().is_some_and(|d| !d.is_empty()));
    let frames = r["frames"].as_array().expect("frames");
    assert_eq!(frames.len(), 32);
    for (i, f) in frames.iter().enumerate() {
        assert_eq!(f["history_index"], i, "frame {i}");
        assert!(f["wall_ms"].as_f64().is_some_and(|ms| ms > 0.0));
        let ran = steps(f, "ran");
        assert!(
            ran.iter().any(|s| s == "temporal"),
            "frame {i} accumulates: {ran:?}"
        );
        if i > 0 {
            // A still camera: the light's maps are not rendered again; the G-buffer is, at this
            // frame's jitter (docs/antialiasing.md).
            let skipped = steps(f, "skipped");
            for pass in ["shadow.sun", "rsm.sun"] {
                assert!(skipped.iter().any(|s| s == pass), "frame {i} skips {pass}");
            }
            assert!(
                ran.iter().any(|s| s == "gbuffer"),
                "frame {i} jitters the G-buffer"
            );
        }
    }
}

fn an_orbit_step_moves_the_camera_between_frames() {
    let dir = scratch("orbit");
    let json = dir.join("r.json");
    let args = [
        "--frames",
        "3",
        "--orbit-step",
        "10",
        "--set",
        "rsm.size=32",
        "--report",
    ];
    let mut args: Vec<&str> = args.to_vec();
    args.push(json.to_str().expect("utf-8"));
    assert_ran(&render(&dir.join("x.png"), &args), "--orbit-step");
    let frames = report(&json)["frames"].as_array().expect("frames").clone();
    assert_eq!(frames.len(), 3);
    for (i, f) in frames.iter().enumerate().skip(1) {
        // The camera moved: the G-buffer runs, the light's maps do not, the history goes on.
        let ran = steps(f, "ran");
        assert!(ran.iter().any(|s| s == "gbuffer"), "frame {i}: {ran:?}");
        assert!(!ran.iter().any(|s| s == "rsm.sun"), "frame {i}: {ran:?}");
        assert_eq!(f["history_index"], i);
    }
}

/// What three renders of an animated scene give (rsm.ron: frames that do not accumulate): the
/// report's frames of three frames 0.5 s apart, and the last of them, the scene at 1 s (`--time
/// 1`) and at rest, as the EXRs' bytes.
struct Stepped {
    frames: Vec<serde_json::Value>,
    stepped: Vec<u8>,
    at_one: Vec<u8>,
    at_rest: Vec<u8>,
}

fn stepped_renders(dir: &std::path::Path, scene: &[&str]) -> Stepped {
    let json = dir.join("stepped.json");
    let with = |extra: &[&str], name: &str| {
        let out = dir.join(name);
        let args: Vec<&str> = scene.iter().chain(extra).copied().collect();
        assert_ran(&render(&out, &args), &format!("{name}: {args:?}"));
        std::fs::read(&out).expect("the EXR was written")
    };
    let report_arg = json.to_str().expect("utf-8");
    let stepped = with(
        &[
            "--frames",
            "3",
            "--time-step",
            "0.5",
            "--report",
            report_arg,
        ],
        "stepped.exr",
    );
    let frames = report(&json)["frames"].as_array().expect("frames").clone();
    assert_eq!(frames.len(), 3);
    Stepped {
        frames,
        stepped,
        at_one: with(&["--frames", "1", "--time", "1"], "at_one.exr"),
        at_rest: with(&["--frames", "1"], "at_rest.exr"),
    }
}

/// `--time-step S`: frame i shows the scene at `--time + i S`, so the last of three frames half a
/// second apart is the scene at one second, exactly as `--time 1` renders it (a pipeline without
/// history: its frames do not accumulate), and not the scene at rest; the frames after the first
/// re-render the sun's maps only where the spinning cubes are, which the report says with a
/// rectangle per cube; a scene without animation says the flags change nothing; a non-finite step is
/// refused.
fn a_time_step_moves_the_animated_objects_between_frames() {
    let dir = scratch("time");
    let scene = [
        "--scene",
        "assets/scenes/cornell_box_cubes.ron",
        "--pipeline",
        "pipelines/rsm.ron",
    ];
    let run = stepped_renders(&dir, &scene);
    for (i, f) in run.frames.iter().enumerate().skip(1) {
        let ran = f["ran"].as_array().expect("ran");
        let shadow = ran
            .iter()
            .find(|s| s["step"] == "shadow.sun")
            .unwrap_or_else(|| panic!("frame {i}: the cubes moved, the shadow map reruns"));
        assert_eq!(shadow["partial"], true, "frame {i}: {shadow}");
        // The eight spinning cubes are apart round the ring: a rectangle each.
        let rects = shadow["rects"][0]
            .as_array()
            .expect("the face's rectangles");
        assert_eq!(rects.len(), 8, "frame {i}: {shadow}");
        for rect in rects {
            let [x0, y0, x1, y1] = [0, 1, 2, 3].map(|k| rect[k].as_u64().expect("a rect"));
            assert!(x0 < x1 && y0 < y1, "frame {i}: {rect}");
        }
        assert!(
            shadow["instances"].as_u64() > Some(8),
            "frame {i}: {shadow}"
        );
    }
    assert_eq!(
        run.stepped, run.at_one,
        "frame 2 of steps of 0.5 s is the scene at 1 s"
    );
    assert_ne!(
        run.stepped, run.at_rest,
        "the spinning cubes moved in a second"
    );

    let o = render(
        &dir.join("still.png"),
        &["--frames", "2", "--time-step", "0.5"],
    );
    let err = assert_ran(&o, "--time-step without animation");
    assert!(
        err.contains("the scene has no animation"),
        "the default scene does not move: {err}"
    );
    let o = render(&dir.join("nan.png"), &["--time-step", "NaN"]);
    assert_refused(&o, "a NaN step", &["--time and --time-step must be finite"]);
}

/// A light's animation plays as the objects' do: frame 2 of steps of 0.5 s is the turning sun at
/// 1 s, exactly as `--time 1` renders it, and not the sun at rest; the frames after the first
/// rerun the sun's maps (it turned) and not the G-buffer (nothing the camera sees moved).
fn a_time_step_turns_the_animated_sun_between_frames() {
    let dir = scratch("light_time");
    let scene = [
        "--scene",
        "assets/scenes/cornell_box_turning_sun.ron",
        "--pipeline",
        "pipelines/rsm.ron",
        "--set",
        "rsm.size=32",
    ];
    let run = stepped_renders(&dir, &scene);
    for (i, f) in run.frames.iter().enumerate().skip(1) {
        let ran = steps(f, "ran");
        for map in ["shadow.sun", "rsm.sun"] {
            assert!(
                ran.iter().any(|s| s == map),
                "frame {i}: {map} reruns: {ran:?}"
            );
        }
        assert!(!ran.iter().any(|s| s == "gbuffer"), "frame {i}: {ran:?}");
    }
    assert_eq!(run.stepped, run.at_one, "frame 2 is the sun at 1 s");
    assert_ne!(
        run.stepped, run.at_rest,
        "the sun turned 30 degrees in a second"
    );
}

/// `--supersample 3`: the image has the asked size and is the 3x3 box filter of the same frame
/// rendered at three times the size (the seed's pipeline: one deterministic frame); its
/// silhouettes have pixels partly covered (alpha strictly between 0 and 1), which a frame sampled
/// at pixel centres has not; a factor past the device's textures is refused naming the size.
fn a_supersampled_render_is_the_box_filter_of_a_larger_one() {
    let dir = scratch("supersample");
    let read = |p: &std::path::Path| image::open(p).expect("a readable EXR").into_rgba32f();
    let base = ["--pipeline", "pipelines/rsm.ron", "--set", "rsm.size=32"];
    let with = |extra: &[&str], name: &str| {
        let out = dir.join(name);
        let args: Vec<&str> = base.iter().chain(extra).copied().collect();
        assert_ran(&render(&out, &args), name);
        read(&out)
    };
    let small = with(&["--size", "32x24", "--supersample", "3"], "ss3.exr");
    let large = with(&["--size", "96x72"], "large.exr");
    let plain = with(&["--size", "32x24"], "plain.exr");
    assert_eq!(small.dimensions(), (32, 24));
    let large = bounce_gpu::ImageF32 {
        width: 96,
        height: 72,
        data: large.pixels().map(|p| p.0).collect(),
    };
    let filtered = bounce::supersample::box_filter(&large, 3);
    let got: Vec<[f32; 4]> = small.pixels().map(|p| p.0).collect();
    assert_eq!(got, filtered.data, "the 3x3 means of the large frame");
    let partly = |pixels: &[[f32; 4]]| pixels.iter().filter(|p| p[3] > 0.0 && p[3] < 1.0).count();
    let plain: Vec<[f32; 4]> = plain.pixels().map(|p| p.0).collect();
    assert!(
        partly(&got) > 10,
        "silhouettes partly covered: {}",
        partly(&got)
    );
    assert_eq!(
        partly(&plain),
        0,
        "a centre-sampled frame covers a pixel or not"
    );

    let o = render(
        &dir.join("huge.png"),
        &["--size", "4096x4096", "--supersample", "8"],
    );
    assert_refused(
        &o,
        "a supersampled size past the device",
        &["renders 32768x32768"],
    );
}

/// `--tile`: a supersampled frame larger than the tile side renders in tiles, each with its own
/// renderer and projection, and the seed's whole-map gather (no screen-space pass, nothing drawn
/// at random) gives the image the whole frame gives but for a few silhouette samples.
fn a_supersampled_render_past_the_tile_side_renders_in_tiles() {
    let dir = scratch("tiles");
    let base = [
        "--pipeline",
        "pipelines/rsm.ron",
        "--set",
        "rsm.size=32",
        "--set",
        "rsm.sampler=whole",
        "--size",
        "80x45",
        "--supersample",
        "4",
    ];
    let with = |extra: &[&str], name: &str| {
        let out = dir.join(name);
        let args: Vec<&str> = base.iter().chain(extra).copied().collect();
        let o = render(&out, &args);
        let err = assert_ran(&o, name);
        (
            image::open(&out).expect("a readable EXR").into_rgba32f(),
            err,
        )
    };
    let (whole, err) = with(&[], "whole.exr");
    assert!(!err.contains("tiles of"), "320x180 fits a tile: {err}");
    let (tiled, err) = with(&["--tile", "128"], "tiled.exr");
    // Each tile keeps 128 less its two 32-pixel margins: 64, so 320x180 is 5 x 3 tiles.
    assert!(err.contains("in 15 tiles of at most 128x128"), "{err}");
    let lit = whole.pixels().filter(|p| p[3] > 0.5 && p[0] > 0.0).count();
    assert!(lit > 1000, "the box is lit: {lit} pixels");
    // Each tile's projection is its part of the whole frame's, composed in floating point, so a
    // few silhouette samples may fall the other way; the rest of the image is the same.
    let differs = tiled
        .pixels()
        .zip(whole.pixels())
        .filter(|(t, w)| t.0.iter().zip(w.0).any(|(a, b)| (a - b).abs() > 1e-4))
        .count();
    assert!(
        differs * 100 < whole.pixels().len(),
        "{differs} pixels differ: the tiles give the whole frame's image"
    );
}

fn exr(path: &std::path::Path, scale: f32, size: (u32, u32)) {
    let image = image::Rgba32FImage::from_fn(size.0, size.1, |x, y| {
        let v = scale * (1.0 + x as f32 + 2.0 * y as f32);
        // The left column is background (alpha 0): not compared.
        image::Rgba([v, 0.5 * v, 0.25 * v, if x == 0 { 0.0 } else { 1.0 }])
    });
    image::DynamicImage::ImageRgba32F(image)
        .save(path)
        .expect("writes an EXR");
}

fn compare_measures_the_relative_error_and_refuses_other_sizes() {
    let dir = scratch("compare");
    let (a, b, c) = (dir.join("a.exr"), dir.join("b.exr"), dir.join("c.exr"));
    exr(&a, 1.0, (8, 4));
    exr(&b, 1.1, (8, 4));
    exr(&c, 1.0, (4, 4));
    let run = |x: &std::path::Path, y: &std::path::Path| {
        bounce(&[OsStr::new("compare"), x.as_os_str(), y.as_os_str()])
    };
    let o = run(&b, &a);
    assert_ran(&o, "compare");
    let out = stdout(&o);
    assert!(out.contains("relative RMSE 0.1000"), "{out}");
    assert!(out.contains("mean ratio 1.1000"), "{out}");
    assert!(out.contains("over 28 pixels"), "{out}");
    assert_refused(&run(&a, &c), "compare of two sizes", &["differ in size"]);
}

tests!(Core: [
    the_default_render_writes_a_picture,
    the_indirect_view_as_exr_is_linear_finite_and_red_dominated,
], Gpu: [
    the_default_render_accumulates_its_still_frames_and_reports_them,
    an_orbit_step_moves_the_camera_between_frames,
    a_time_step_moves_the_animated_objects_between_frames,
    a_time_step_turns_the_animated_sun_between_frames,
    a_supersampled_render_is_the_box_filter_of_a_larger_one,
    a_supersampled_render_past_the_tile_side_renders_in_tiles,
], Cpu: [
    compare_measures_the_relative_error_and_refuses_other_sizes,
]);
