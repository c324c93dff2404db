//! How a frame's cost grows with the scene (issue 15's scale question): pipelines/converge.ron
//! with its defaults at 640x360 on the open Cornell box with
//! - N small cubes: one 12-triangle mesh file placed N times (the object count grows, the
//!   triangles with it, 12 each);
//! - K Stanford bunnies: one 69 451-triangle file placed K times (the triangles grow).
//!
//! Per configuration: the CPU time to bake the world (`Scene::place_at`: the CPU reference's
//! mesh and the scene's bounds, which a move updates), the full frame (every step) as the median
//! of alternated rounds, with the GPU time of the raster passes that draw the scene (G-buffer,
//! shadow map, RSM) from timestamp queries where the device has them, and the frame after moving
//! one object (the last; change-driven: the passes that see it rerun, the raster ones in part).
//! Each object is one instance on the GPU (docs/scenes.md): instances of one mesh in a row are
//! one draw call per material, and every pass culls the objects outside its view.
//!
//! `cargo bench --bench scene_scale` (release). Prints a Markdown table.

mod common;
use common::median;

use bounce::session::{FrameRequest, Session};
use bounce_gpu::{FrameInputs, Renderer};
use bounce_scene::glam::{Quat, Vec3};
use bounce_scene::{Object, Scene, Transform};
use std::path::Path;
use std::time::Instant;

const SIZE: (u32, u32) = (640, 360);
const ROUNDS: usize = 7;
const CUBES: [usize; 3] = [10, 100, 1000];
const BUNNIES: [usize; 3] = [1, 2, 4];

/// `n` copies of `object` in place of it, on a grid over the box's floor plan, `height` above
/// the floor, each turned a little and scaled by `scale`.
fn replicate(scene: &mut Scene, object: &str, n: usize, height: f32, scale: f32) {
    let template = scene
        .object(object)
        .expect("the shipped scene has the object")
        .clone();
    scene.objects.retain(|o| o.mesh != template.mesh);
    let side = (n as f32).sqrt().ceil() as usize;
    for i in 0..n {
        let (col, row) = ((i % side) as f32, (i / side) as f32);
        let step = 480.0 / side as f32;
        scene.objects.push(Object {
            name: format!("{object}{i}"),
            transform: Transform {
                translation: Vec3::new(
                    40.0 + step * (col + 0.5),
                    height,
                    40.0 + step * (row + 0.5),
                ),
                rotation: Quat::from_rotation_y(0.3 * i as f32),
                scale: Vec3::splat(scale),
            },
            animation: None,
            ..template.clone()
        });
    }
}

struct Config {
    name: String,
    triangles: usize,
    objects: usize,
    bake_ms: f64,
    session: Session,
}

fn main() {
    // SAFETY: the first statement of `main`, before this process starts any thread.
    unsafe { bounce_gpu::driver_env::prepare() };
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let Some(gpu) = common::gpu() else { return };
    let load = |name: &str| {
        Scene::load(&root.join("assets/scenes").join(name)).expect("the shipped scene loads")
    };
    // The default scene, for the frame the others are compared with.
    let mut scenes = vec![(
        "box (the default scene)".to_owned(),
        load("cornell_box.ron"),
    )];
    for n in CUBES {
        let mut scene = load("cornell_box_cubes.ron");
        // Cubes of the unit mesh filling 60% of their cell of the grid.
        let side = (n as f32).sqrt().ceil();
        replicate(&mut scene, "cube00", n, 380.0, 0.6 * 480.0 / side);
        scenes.push((format!("box + {n} cubes"), scene));
    }
    for k in BUNNIES {
        let mut scene = load("cornell_box_bunny.ron");
        replicate(&mut scene, "bunny", k, -33.0, 1000.0);
        scenes.push((format!("box + {k} bunnies"), scene));
    }
    let pipeline = root.join("pipelines/converge.ron");
    let mut configs = Vec::new();
    for (name, mut scene) in scenes {
        let start = Instant::now();
        scene.place_at(0.0).expect("the world bakes");
        let bake_ms = start.elapsed().as_secs_f64() * 1e3;
        let triangles = scene.mesh.indices.len() / 3;
        let objects = scene.objects.len();
        let session =
            Session::with_gpu(gpu.clone(), &pipeline, scene).expect("the shipped pipeline loads");
        configs.push(Config {
            name,
            triangles,
            objects,
            bake_ms,
            session,
        });
    }
    let mut runs: Vec<(Renderer, FrameInputs)> = Vec::new();
    for c in &configs {
        let request = FrameRequest {
            view: None,
            size: SIZE,
            params: c.session.default_params(),
            keep_all: false,
        };
        let renderer = c.session.renderer(&request).expect("the renderer builds");
        let inputs = c.session.frame_inputs(&request).expect("frame inputs");
        // Warm-up: lavapipe compiles shaders lazily on first use.
        renderer
            .render_full(&c.session.gpu, &inputs)
            .expect("renders");
        runs.push((renderer, inputs));
    }
    let raster = ["gbuffer", "shadow.sun", "rsm.sun"];
    let mut frames = vec![Vec::new(); configs.len()];
    let mut moves = vec![Vec::new(); configs.len()];
    let mut passes = vec![vec![Vec::new(); raster.len()]; configs.len()];
    for _ in 0..ROUNDS {
        for (i, ((renderer, inputs), c)) in runs.iter().zip(&configs).enumerate() {
            let report = renderer
                .render_full(&c.session.gpu, inputs)
                .expect("renders");
            frames[i].push(report.wall_ms);
            let mut transforms = c.session.scene.object_transforms();
            if let Some(last) = transforms.last_mut() {
                // Back and forth by a centimetre: the next full frame starts from either.
                last.translation.x += if frames[i].len() % 2 == 1 { 10.0 } else { 0.0 };
            }
            renderer.set_transforms(&transforms).expect("moves");
            moves[i].push(
                renderer
                    .render(&c.session.gpu, inputs)
                    .expect("renders")
                    .wall_ms,
            );
            for (k, pass) in raster.iter().enumerate() {
                if let Some(j) = report.steps.iter().position(|s| s == pass) {
                    passes[i][k].push(common::step_ms(&report, j));
                }
            }
        }
    }
    println!("device: {}", gpu.description());
    println!(
        "\n| scene (640x360, full frames) | objects | triangles | bake (ms) | frame, median of {ROUNDS} (ms) | G-buffer (ms) | shadow map (ms) | RSM (ms) | frame after moving one object (ms) |"
    );
    println!("|---|---:|---:|---:|---:|---:|---:|---:|---:|");
    for (i, c) in configs.iter().enumerate() {
        let pass = |k: usize| {
            let v = passes[i][k].clone();
            if v.is_empty() {
                "-".to_owned()
            } else {
                format!("{:.1}", median(v))
            }
        };
        println!(
            "| {} | {} | {} | {:.1} | {:.1} | {} | {} | {} | {:.1} |",
            c.name,
            c.objects,
            c.triangles,
            c.bake_ms,
            median(frames[i].clone()),
            pass(0),
            pass(1),
            pass(2),
            median(moves[i].clone())
        );
    }
}
