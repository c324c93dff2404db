//! The helpers every module of the engine tests shares, each defined once: scratch folders,
//! sessions and frame requests (failing loudly without a GPU), read-backs, and (in [`run`]) the
//! `bounce` binary's runs and what they must show.

#![allow(dead_code)]

pub mod maps;
pub mod receiver;
pub mod run;

pub use run::{stderr, stdout};

use bounce::session::{FrameRequest, Session};
use bounce_gpu::{GpuOptions, ImageF32, Renderer};
use bounce_graph::ParamValues;
use bounce_reference::{GBuffer, Image4};
use bounce_scene::Scene;
use std::path::{Path, PathBuf};

/// The passes of pipelines/rsm.ron on the Cornell box (its one light is `sun`), in the order they
/// run.
pub const SEED_PASSES: &[&str] = &[
    "gbuffer",
    "shadow.sun",
    "rsm.sun",
    "direct.sun",
    "indirect.sun",
    "composite",
    "display",
];

/// The steps of that pipeline's first (or a forced full) frame there: every pass, and the clears
/// of the zero the sums over the lights start from (the gather's one texel of its own: with RSM
/// off its readers read the whole image of zeros `indirect@start` instead).
pub const SEED_STEPS: &[&str] = &[
    "gbuffer",
    "shadow.sun",
    "rsm.sun",
    "clear direct@start",
    "direct.sun",
    "clear indirect@zero",
    "indirect.sun",
    "composite",
    "display",
];

/// An empty folder of its own for one test: unique in this run (the tests of every module share
/// one process and run in parallel), named after `test` for whoever looks at it.
pub fn scratch(test: &str) -> PathBuf {
    static NEXT: std::sync::atomic::AtomicU32 = std::sync::atomic::AtomicU32::new(0);
    let n = NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let dir = std::env::temp_dir().join(format!("bounce-test-{}-{n}-{test}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("create a scratch folder");
    dir
}

/// Copies `from` into `to` with its subfolders (`shaders/lib/` holds the imported modules).
pub fn copy_dir(from: &Path, to: &Path) {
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

pub fn repo(path: impl AsRef<Path>) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(path)
}

/// The mean of `image`'s rgb channels summed, over the pixels where `position` sees geometry, and
/// how many those are.
pub fn mean_over_geometry(image: &ImageF32, position: &ImageF32) -> (f64, usize) {
    let (mut sum, mut pixels) = (0.0f64, 0usize);
    for (p, x) in image.data.iter().zip(&position.data) {
        if x[3] > 0.5 {
            sum += f64::from(p[0] + p[1] + p[2]);
            pixels += 1;
        }
    }
    (sum / pixels.max(1) as f64, pixels)
}

/// `dir/*.ron` from the repository root (`dir/name.ron`), sorted: the shipped pipelines, scenes
/// or fixtures, so a file added later is covered.
pub fn ron_files(dir: &str) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(repo(dir))
        .unwrap_or_else(|e| panic!("{dir}: {e}"))
        .map(|e| {
            e.expect("an entry")
                .file_name()
                .to_string_lossy()
                .into_owned()
        })
        .filter(|n| n.ends_with(".ron"))
        .map(|n| format!("{dir}/{n}"))
        .collect();
    names.sort();
    names
}

/// A shipped scene (a path in the repository).
pub fn scene(path: &str) -> Scene {
    Scene::load(&repo(path)).unwrap_or_else(|e| panic!("the shipped scene {path} loads: {e}"))
}

/// A session on `pipeline` (in the repository, or an absolute path) and `scene`. The harness runs
/// a GPU test only where an adapter exists (or `BOUNCE_REQUIRE_GPU=1` demands one), so a failure
/// here is a failure of the test.
pub fn session_of(pipeline: impl AsRef<Path>, scene: Scene) -> Session {
    Session::new(&repo(pipeline), scene, &GpuOptions::default())
        .unwrap_or_else(|e| panic!("no GPU session: {e:#}"))
}

/// [`session_of`] a shipped pipeline and a shipped scene.
pub fn session(pipeline: &str, scene_path: &str) -> Session {
    session_of(pipeline, scene(scene_path))
}

/// The parameter that jitters the converging pipeline's frames (docs/antialiasing.md).
pub const JITTER: &str = "taa.enabled";

/// How far storing a value in a half float moves it, relative to itself: half a unit in the last
/// of its 11 significant bits, as the shaders round to nearest before each store
/// (lib/math.wgsl's `half_nearest`). What the default frame's images on their way to the screen
/// (`hdr`, `indirect.denoised`, the colour histories) hold their radiance to.
pub const HALF_ROUNDING: f32 = 1.0 / 2048.0;

/// The pipeline's defaults with each `name=value` of `sets` applied, and without jitter unless
/// `sets` turns it on: the tests compare frames with references and fresh renderers sampled at
/// the pixels' centres (antialias.rs and the motion tests turn it on).
pub fn params(session: &Session, sets: &[&str]) -> ParamValues {
    let decls = &session.graph.loaded.pipeline.parameters;
    let mut params = session.default_params();
    let no_jitter = format!("{JITTER}=false");
    let jitter_off = decls.contains_key(JITTER).then_some(no_jitter.as_str());
    for s in jitter_off.iter().chain(sets) {
        params
            .set_assignment(decls, s)
            .unwrap_or_else(|e| panic!("test parameter {s}: {e}"));
    }
    params
}

/// A frame of the pipeline's default view at `size` with `sets` applied, every texture kept for
/// reading back.
pub fn request(session: &Session, size: (u32, u32), sets: &[&str]) -> FrameRequest {
    FrameRequest {
        view: None,
        size,
        params: params(session, sets),
        keep_all: true,
    }
}

pub fn read(session: &Session, renderer: &Renderer, name: &str) -> ImageF32 {
    renderer
        .read(&session.gpu, name)
        .unwrap_or_else(|e| panic!("read back {name}: {e}"))
}

/// The G-buffer `prefix` (`gbuffer`, or a grid's `lo`, `interp`) of the frame, read back as the
/// CPU reference takes it.
pub fn gbuffer(session: &Session, renderer: &Renderer, prefix: &str) -> GBuffer {
    GBuffer {
        albedo: image4(read(session, renderer, &format!("{prefix}.albedo"))),
        normal: image4(read(session, renderer, &format!("{prefix}.normal"))),
        position: image4(read(session, renderer, &format!("{prefix}.position"))),
    }
}

/// Every value of every resource in `names` is finite (the message names the frame).
pub fn assert_finite_resources(session: &Session, renderer: &Renderer, names: &[&str], frame: u32) {
    for name in names {
        let image = read(session, renderer, name);
        let bad = image.data.iter().flatten().position(|v| !v.is_finite());
        assert!(
            bad.is_none(),
            "frame {frame}: {name} has a non-finite value at {bad:?}"
        );
    }
}

pub fn image4(image: ImageF32) -> Image4 {
    Image4 {
        width: image.width,
        height: image.height,
        data: image.data,
    }
}

/// The largest difference between two images' values, channel by channel.
pub fn max_difference(a: &ImageF32, b: &ImageF32) -> f32 {
    a.data
        .iter()
        .zip(&b.data)
        .flat_map(|(p, q)| p.iter().zip(q).map(|(x, y)| (x - y).abs()))
        .fold(0.0f32, f32::max)
}

/// The share `w` of `other` in `test` where `test = fresh + w (other - fresh) + noise`, over
/// `pixels`: the least-squares weight of the difference `other` made there. The noise of a
/// young history does not correlate with that difference; a trail of it does.
pub fn share_of(test: &ImageF32, fresh: &ImageF32, other: &ImageF32, pixels: &[usize]) -> f64 {
    let (mut along, mut norm) = (0.0f64, 0.0f64);
    for &i in pixels {
        for c in 0..3 {
            let d = f64::from(other.data[i][c]) - f64::from(fresh.data[i][c]);
            along += (f64::from(test.data[i][c]) - f64::from(fresh.data[i][c])) * d;
            norm += d * d;
        }
    }
    assert!(norm > 0.0, "`other` differs from `fresh` at the pixels");
    along / norm
}

/// The session's first light, a sun, turned `degrees` about +y from direction `base`.
pub fn turn_sun(s: &mut Session, base: glam::Vec3, degrees: f32) {
    if let Some(bounce_scene::Light::Directional(sun)) = s.scene.lights.first_mut() {
        sun.direction = glam::Quat::from_rotation_y(degrees.to_radians()) * base;
    }
}
