//! What the motion-aware history reaches and costs (docs/converging.md#motion), on
//! assets/scenes/cornell_box_moving_block.ron with pipelines/converge.ron:
//!
//! - **Trail**: the block converges where it starts (32 frames), slides 10 mm per frame for 8
//!   frames, then stands still for 32. After each frame, the indirect light on the floor beside
//!   its path and over every geometry pixel is compared with a fresh renderer's 32 frames with
//!   the block at the same place, for several `temporal.motion_frames` (the default 4; 32, the
//!   normal cap, is the history without shortening); with the default's samples, and with a
//!   gather without noise (`rsm.sampler=whole` on a 32² map, no filter, no edges), where all
//!   that differs from the fresh image is the light the history kept from earlier places.
//! - **Jump**: the same with the block moved 80 mm in one frame, then still.
//! - **Cost**: the G-buffer's GPU time (timestamps) with its fourth target (converge.ron) against
//!   rsm.ron's three, and the full frame's wall clock of converge.ron, median of `ROUNDS`.
//!
//! `cargo bench --bench motion` (or `--profile dev`, which times the same GPU work).

mod common;

use bounce::session::{FrameRequest, Session};
use bounce_gpu::{ImageF32, Renderer};
use bounce_reference::{Image4, metrics::relative_rmse};
use bounce_scene::{Scene, Transform};
use common::median;
use std::path::Path;

const SIZE: (u32, u32) = (320, 180);
const START_X: f32 = 385.0;
const STEP: f32 = 10.0;
const STEPS: u32 = 8;
const STILL: u32 = 32;
const ROUNDS: usize = 11;

struct Bench {
    s: Session,
    block: usize,
}

impl Bench {
    fn request(&self, sets: &[String]) -> FrameRequest {
        let decls = &self.s.graph.loaded.pipeline.parameters;
        let mut params = self.s.default_params();
        for set in sets {
            params.set_assignment(decls, set).expect("a valid setting");
        }
        FrameRequest {
            view: None,
            size: SIZE,
            params,
            keep_all: true,
        }
    }

    fn transforms(&self, x: f32) -> Vec<Transform> {
        let mut t = self.s.scene.object_transforms_at(0.0);
        t[self.block].translation.x = x;
        t
    }

    fn frame(&self, renderer: &Renderer, req: &FrameRequest) {
        let inputs = self.s.frame_inputs(req).expect("frame inputs");
        renderer.render(&self.s.gpu, &inputs).expect("renders");
    }

    fn read(&self, renderer: &Renderer, name: &str) -> Image4 {
        let ImageF32 {
            width,
            height,
            data,
        } = renderer.read(&self.s.gpu, name).expect("reads back");
        Image4 {
            width,
            height,
            data,
        }
    }

    /// A fresh renderer's indirect light after 32 frames with the block at `x`.
    fn converged(&self, x: f32, sets: &[String]) -> Image4 {
        let req = self.request(sets);
        let renderer = self.s.renderer(&req).expect("renderer");
        renderer.set_transforms(&self.transforms(x)).expect("moves");
        for _ in 0..32 {
            self.frame(&renderer, &req);
        }
        self.read(&renderer, "indirect.denoised")
    }
}

/// The floor beside the block's path (as tests/engine/motion.rs picks it), and every geometry
/// pixel.
fn masks(position: &Image4, normal: &Image4) -> (Vec<bool>, Vec<bool>) {
    let near = position
        .data
        .iter()
        .zip(&normal.data)
        .map(|(p, n)| {
            p[3] > 0.5
                && p[1].abs() < 1.0
                && n[1] > 0.9
                && (350.0..549.0).contains(&p[0])
                && (40.0..200.0).contains(&p[2])
        })
        .collect();
    let all = position.data.iter().map(|p| p[3] > 0.5).collect();
    (near, all)
}

/// Per frame after the motion starts: (block x, error beside the path, error everywhere).
fn series(
    b: &Bench,
    sets: &[String],
    motion_frames: u32,
    path: &[f32],
    refs: &[(f32, Image4)],
) -> Vec<(f32, f64, f64)> {
    let mut sets = sets.to_vec();
    sets.push(format!("temporal.motion_frames={motion_frames}"));
    let req = b.request(&sets);
    let renderer = b.s.renderer(&req).expect("renderer");
    for _ in 0..32 {
        b.frame(&renderer, &req);
    }
    let mut out = Vec::new();
    for &x in path {
        renderer.set_transforms(&b.transforms(x)).expect("moves");
        b.frame(&renderer, &req);
        let (near, all) = masks(
            &b.read(&renderer, "gbuffer.position"),
            &b.read(&renderer, "gbuffer.normal"),
        );
        let reference = &refs
            .iter()
            .find(|(rx, _)| *rx == x)
            .expect("a reference at every place")
            .1;
        let indirect = b.read(&renderer, "indirect.denoised");
        out.push((
            x,
            relative_rmse(&indirect, reference, &near).expect("same size"),
            relative_rmse(&indirect, reference, &all).expect("same size"),
        ));
    }
    out
}

fn main() {
    // SAFETY: the first statement of `main`, before this process starts any thread.
    unsafe { bounce_gpu::driver_env::prepare() };
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let Some(gpu) = common::gpu() else { return };
    let scene = Scene::load(&root.join("assets/scenes/cornell_box_moving_block.ron"))
        .expect("the shipped scene loads");
    let block = scene.object_index("block").expect("the scene has a block");
    let s = Session::with_gpu(gpu.clone(), &root.join("pipelines/converge.ron"), scene)
        .expect("the shipped pipeline loads");
    let b = Bench { s, block };
    println!("device: {}, {}x{}", gpu.description(), SIZE.0, SIZE.1);

    // The slide and the jump, and a fresh renderer's converged image at every place.
    let end = START_X + STEPS as f32 * STEP;
    let mut slide: Vec<f32> = (1..=STEPS).map(|k| START_X + k as f32 * STEP).collect();
    slide.extend(std::iter::repeat_n(end, STILL as usize));
    let jump: Vec<f32> = std::iter::repeat_n(end, (STEPS + STILL) as usize).collect();
    // A fresh renderer's own level: its 32 frames against 256 (a history of 256).
    {
        let req = b.request(&["temporal.max_history=256".to_owned()]);
        let renderer = b.s.renderer(&req).expect("renderer");
        renderer.set_transforms(&b.transforms(end)).expect("moves");
        for _ in 0..256 {
            b.frame(&renderer, &req);
        }
        let (near, all) = masks(
            &b.read(&renderer, "gbuffer.position"),
            &b.read(&renderer, "gbuffer.normal"),
        );
        let long = b.read(&renderer, "indirect.denoised");
        let fresh = b.converged(end, &[]);
        println!(
            "fresh 32 frames against 256: {:.2}% beside the path, {:.2}% everywhere",
            100.0 * relative_rmse(&fresh, &long, &near).expect("same size"),
            100.0 * relative_rmse(&fresh, &long, &all).expect("same size"),
        );
    }
    // The default's samples, and a gather without noise (every texel of a 32² map, no filter,
    // no edges: every frame the same at a place), where what differs from a fresh renderer is
    // the stale light alone.
    let exact: Vec<String> = [
        "rsm.sampler=whole",
        "rsm.size=32",
        "denoise.enabled=false",
        "edge.enabled=false",
    ]
    .map(str::to_owned)
    .to_vec();
    for (title, sets) in [("default", Vec::new()), ("noise-free gather", exact)] {
        let refs: Vec<(f32, Image4)> = (1..=STEPS)
            .map(|k| {
                let x = START_X + k as f32 * STEP;
                (x, b.converged(x, &sets))
            })
            .collect();
        let settings = [1u32, 2, 4, 8, 32];
        let runs: Vec<Vec<(f32, f64, f64)>> = settings
            .iter()
            .map(|&m| series(&b, &sets, m, &slide, &refs))
            .collect();
        let jumped = series(&b, &sets, 4, &jump, &refs);
        println!("\n{title}: beside the path (everywhere) against a fresh renderer's 32 frames");
        print!("\n| frame | block x |");
        for m in settings {
            print!(" motion_frames={m} |");
        }
        println!(" jump, motion_frames=4 |");
        println!("|---:|---:|{}---:|", "---:|".repeat(settings.len()));
        for k in 0..slide.len() {
            print!("| {} | {:.0} |", k + 1, slide[k]);
            for r in &runs {
                print!(" {:.1}% ({:.1}%) |", 100.0 * r[k].1, 100.0 * r[k].2);
            }
            println!(
                " {:.1}% ({:.1}%) |",
                100.0 * jumped[k].1,
                100.0 * jumped[k].2
            );
        }
    }

    // Cost: the G-buffer with and without its fourth target, and converge.ron's full frame.
    let seed = Session::with_gpu(
        gpu.clone(),
        &root.join("pipelines/rsm.ron"),
        b.s.scene.clone(),
    )
    .expect("the seed's pipeline loads");
    let sessions = [("converge.ron", &b.s), ("rsm.ron", &seed)];
    let runs: Vec<(Renderer, bounce_gpu::FrameInputs)> = sessions
        .iter()
        .map(|(_, s)| {
            let req = FrameRequest {
                view: None,
                size: (640, 360),
                params: s.default_params(),
                keep_all: false,
            };
            let renderer = s.renderer(&req).expect("renderer");
            let inputs = s.frame_inputs(&req).expect("inputs");
            renderer.render_full(&s.gpu, &inputs).expect("warm-up");
            (renderer, inputs)
        })
        .collect();
    let mut gbuffer = vec![Vec::new(); runs.len()];
    let mut frame = vec![Vec::new(); runs.len()];
    for _ in 0..ROUNDS {
        for (i, ((renderer, inputs), (_, s))) in runs.iter().zip(&sessions).enumerate() {
            let report = common::timed_frame(renderer, &s.gpu, inputs, true).expect("renders");
            frame[i].push(report.wall_ms);
            if let Some(j) = report.steps.iter().position(|n| n == "gbuffer") {
                gbuffer[i].push(common::step_ms(&report, j));
            }
        }
    }
    println!("\n| 640x360, full frames, median of {ROUNDS} | G-buffer (ms) | frame (ms) |");
    println!("|---|---:|---:|");
    for (i, (name, _)) in sessions.iter().enumerate() {
        let g = gbuffer[i].clone();
        let g = if g.is_empty() {
            "-".to_owned()
        } else {
            format!("{:.2}", median(g))
        };
        println!("| {name} | {g} | {:.1} |", median(frame[i].clone()));
    }
}
