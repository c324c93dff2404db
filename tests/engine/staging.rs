//! A bare OBJ is staged so its bounce light shows (`bounce_scene::stage`): on the floor put under
//! the model, the model's bounce is visible, and red; `bounce render --scene x.obj --view
//! indirect --out x.exr` writes it; bad `--stage` / `--up` values and an empty OBJ are handled.
//! The CPU half of staging (where the floor, camera and light go) is unit-tested in
//! `crates/bounce-scene/src/stage_tests.rs`.

use crate::common::run::{assert_ran, assert_refused, bounce, render};
use crate::common::{scratch, session_of};
use bounce::session::Session;
use bounce_scene::{Scene, Stage, Staging, UpAxis};

const BLOCK: &str = "tests/fixtures/staging/red_block.obj";
const SIZE: (u32, u32) = (160, 90);
/// "Lit by the bounce": indirect radiance above this fraction of the floor's median direct.
const THRESHOLD: f32 = 1e-3;
/// The share of the floor near the block that must be lit so. Measured on lavapipe: 63% with
/// the floor, 63% with the box (the rest is beside the block's unlit faces or beyond the RSM's
/// sample radius, where the gather gives exactly 0); a black or unlit floor gives 0.
const SHARE_BOUND: f32 = 0.45;

fn staged_session(obj: &str, staging: Staging) -> Session {
    let scene = Scene::load_staged(&crate::common::repo(obj), staging).expect("the fixture loads");
    session_of("pipelines/rsm.ron", scene)
}

/// What the floor's pixels receive: their count, those near the model (within half the model's
/// width of its footprint: where its bounce lands), how many of those get indirect light above
/// `threshold_of_direct` times the floor's median direct radiance, and their mean indirect.
struct FloorLight {
    pixels: usize,
    near: usize,
    lit: usize,
    mean: [f32; 3],
    direct_median: f32,
}

fn floor_light(staging: Staging, threshold_of_direct: f32) -> FloorLight {
    let model = bounce_scene::load_obj(&crate::common::repo(BLOCK))
        .expect("the fixture loads")
        .bounds
        .expect("the block has bounds");
    let s = staged_session(BLOCK, staging);
    let floor_y = s.scene.bounds.expect("bounds").min.y;
    let (renderer, _) = s
        .render(&crate::common::request(&s, SIZE, &[]))
        .expect("the staged scene renders");
    let position = crate::common::read(&s, &renderer, "gbuffer.position");
    let normal = crate::common::read(&s, &renderer, "gbuffer.normal");
    let direct = crate::common::read(&s, &renderer, "direct");
    let indirect = crate::common::read(&s, &renderer, "indirect");
    // The floor: geometry at the floor's height facing up (the block's top is 1.5 higher).
    let floor: Vec<usize> = (0..position.data.len())
        .filter(|&i| {
            position.data[i][3] > 0.5
                && (position.data[i][1] - floor_y).abs() < 1e-3
                && normal.data[i][1] > 0.99
        })
        .collect();
    let band = 0.5 * (model.max.x - model.min.x).min(model.max.z - model.min.z);
    let near: Vec<usize> = floor
        .iter()
        .copied()
        .filter(|&i| {
            let (x, z) = (position.data[i][0], position.data[i][2]);
            let dx = (model.min.x - x).max(x - model.max.x).max(0.0);
            let dz = (model.min.z - z).max(z - model.max.z).max(0.0);
            dx.hypot(dz) < band
        })
        .collect();
    let luminance = |p: [f32; 4]| 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2];
    let mut direct_lum: Vec<f32> = floor.iter().map(|&i| luminance(direct.data[i])).collect();
    direct_lum.sort_by(f32::total_cmp);
    let direct_median = direct_lum.get(direct_lum.len() / 2).copied().unwrap_or(0.0);
    let threshold = threshold_of_direct * direct_median;
    let lit: Vec<usize> = near
        .iter()
        .copied()
        .filter(|&i| luminance(indirect.data[i]) > threshold)
        .collect();
    let mut mean = [0.0f32; 3];
    for &i in &lit {
        for (c, m) in mean.iter_mut().enumerate() {
            *m += indirect.data[i][c] / lit.len() as f32;
        }
    }
    FloorLight {
        pixels: floor.len(),
        near: near.len(),
        lit: lit.len(),
        mean,
        direct_median,
    }
}

/// The block's red bounce lands on the floor around it: most of the floor's pixels near the
/// block receive indirect light above [`THRESHOLD`] of the floor's direct radiance, and it is
/// red.
/// An unlit or black floor fails, and so does a floor the bounce cannot reach.
fn a_staged_obj_bounces_its_colour_onto_the_floor() {
    for stage in [Stage::Floor, Stage::Box] {
        let staging = Staging {
            stage,
            up: UpAxis::Y,
        };
        let f = floor_light(staging, THRESHOLD);
        let share = f.lit as f32 / f.near.max(1) as f32;
        eprintln!(
            "{stage:?}: {} floor pixels, {} near the block, {} of those ({:.1}%) with indirect \
             > {THRESHOLD} of the floor's median direct ({:.4}); their mean indirect rgb {:.5?}",
            f.pixels,
            f.near,
            f.lit,
            100.0 * share,
            f.direct_median,
            f.mean
        );
        // The floor fills a good part of the frame and is lit.
        assert!(
            f.pixels > (SIZE.0 * SIZE.1 / 5) as usize,
            "{stage:?}: floor too small"
        );
        assert!(
            f.near > 500,
            "{stage:?}: too little floor near the block: {}",
            f.near
        );
        assert!(f.direct_median > 0.01, "{stage:?}: the floor is not lit");
        assert!(
            share > SHARE_BOUND,
            "{stage:?}: only {share} of the floor near the block receives the bounce"
        );
        assert!(
            f.mean[0] > 2.0 * f.mean[1],
            "{stage:?}: the block's red does not bleed: {:?}",
            f.mean
        );
    }
}

/// Without a stage there is no floor to receive anything.
fn no_stage_no_floor() {
    let staging = Staging {
        stage: Stage::None,
        up: UpAxis::Y,
    };
    let f = floor_light(staging, THRESHOLD);
    // Only the block's bottom is at the floor's height, and it faces down.
    assert_eq!(f.pixels, 0);
}

/// The command of issue 11: `bounce render --scene x.obj --view indirect --out x.exr` renders the
/// staged scene (the same indirect light, to f32 rounding, as the Session test above measures on
/// the floor) and the floor in it is lit.
fn render_indirect_of_a_bare_obj_to_exr() {
    let dir = scratch("exr");
    let out = dir.join("x.exr");
    let o = render(
        &out,
        &[
            "--scene",
            BLOCK,
            "--view",
            "indirect",
            "--size",
            "160x90",
            // The session it is compared with renders the seed's pipeline.
            "--pipeline",
            "pipelines/rsm.ron",
        ],
    );
    let err = assert_ran(&o, "the indirect view of a bare OBJ");
    assert!(!err.contains("warning"), "{err}");
    let image = image::open(&out).expect("an EXR").into_rgba32f();
    assert_eq!(image.dimensions(), SIZE);
    let s = staged_session(BLOCK, Staging::default());
    let (renderer, _) = s
        .render(&crate::common::request(&s, SIZE, &[]))
        .expect("the staged scene renders");
    let expected = crate::common::read(&s, &renderer, "indirect");
    let peak = expected.data.iter().map(|p| p[0]).fold(0.0f32, f32::max);
    assert!(peak > 0.0, "the indirect view is black");
    let worst = image
        .pixels()
        .zip(&expected.data)
        .map(|(a, b)| (0..3).map(|c| (a.0[c] - b[c]).abs()).fold(0.0f32, f32::max))
        .fold(0.0f32, f32::max);
    assert!(
        worst <= 1e-5 * peak,
        "the EXR differs from the staged scene by {worst}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// Unknown values are usage errors: exit 1 (like every error of bounce), naming the flag and
/// the values it takes. No device is needed: the arguments are refused first.
fn unknown_stage_or_up_is_refused() {
    for (args, culprit) in [(["--stage", "table"], "table"), (["--up", "x"], "'x'")] {
        let o = bounce(&[
            "render",
            "--scene",
            BLOCK,
            args[0],
            args[1],
            "--out",
            "/nonexistent/x.png",
        ]);
        let what = args.join(" ");
        assert_refused(&o, &what, &[culprit, args[0], "possible values"]);
    }
    // A scene file says what it wants: staging flags are refused with one.
    let o = bounce(&[
        "render",
        "--scene",
        "assets/scenes/cornell_box.ron",
        "--stage",
        "box",
        "--out",
        "/nonexistent/x.png",
    ]);
    assert_refused(
        &o,
        "--stage with a scene file",
        &["cornell_box.ron", "bare .obj"],
    );
}

/// An empty OBJ renders the background, as before, but says so on stderr, naming the file.
fn an_empty_obj_warns_and_renders_the_background() {
    let dir = scratch("empty");
    let out = dir.join("out.png");
    let o = render(&out, &["--scene", "tests/fixtures/staging/empty.obj"]);
    let err = assert_ran(&o, "an empty OBJ");
    assert!(
        err.lines().any(|l| l.starts_with("warning:")
            && l.contains("empty.obj")
            && l.contains("no triangles")),
        "{err}"
    );
    let image = image::open(&out).expect("a PNG").into_rgb8();
    assert!(
        image.pixels().all(|p| p.0 == [0, 0, 0]),
        "not the background"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

tests!(Gpu: [
    a_staged_obj_bounces_its_colour_onto_the_floor,
    no_stage_no_floor,
    render_indirect_of_a_bare_obj_to_exr,
    an_empty_obj_warns_and_renders_the_background,
], Cpu: [
    unknown_stage_or_up_is_refused,
]);
