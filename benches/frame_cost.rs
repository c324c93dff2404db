//! What the converging pipeline costs per frame against the seed's: full frames (every step) of
//! the Cornell box at 640x360, timed alternately in one run so that all configurations see the
//! same load, and the cost of each new pass as the difference of two configurations' medians
//! (lavapipe's compute timestamps are not trustworthy; the wall clock is):
//!
//! - seed: pipelines/rsm.ron with its defaults (paper sampler, full resolution);
//! - seed, map sampler: the same with `rsm.sampler=map` (the gather the converging pipeline uses);
//! - converge, full resolution: pipelines/converge.ron with `interp.factor=1` and 32 samples per
//!   frame (what the grid saves);
//! - converge, filter off: its defaults with `denoise.enabled=false` (what the filter costs);
//! - converge: pipelines/converge.ron with its defaults (grid factor 2, 64 samples per frame,
//!   the grid's edges gathered at full resolution on a list);
//! - converge, no edges: the same with `edge.enabled=false` (what the edges cost);
//! - converge, no anti-aliasing: `taa.enabled=false` (what jitter and the colour history cost);
//! - converge, orbiting: the camera turned 0.5 degrees about the box's centre before every
//!   frame, with and without `taa.enabled`: what they cost in a frame where the view moved
//!   (the colour history's motion paths, which a still frame's variant leaves out);
//! - converge, sun turning: the default with the sun turned 1 degree about +y before every
//!   frame, with the temporal gradients (the default) and with `temporal.gradients=false`: what
//!   the gradients' passes cost in a frame where a light changed (in other frames they write
//!   zeros and do nothing else).
//!
//! `cargo bench --bench frame_cost` (release). Prints a Markdown table. `FRAME_COST_SIZE=1920x1080`
//! times another size; `FRAME_COST_HEADLINE=1` only the seed, the default, the default without
//! anti-aliasing and the two turning suns (the ratios the README quotes), which a large size
//! needs to finish in minutes.

mod common;
use common::median;

use bounce::session::{FrameRequest, Session};
use bounce_gpu::{FrameInputs, Renderer};
use std::path::Path;

const DEFAULT_SIZE: (u32, u32) = (640, 360);
const ROUNDS: usize = 21;
/// The seed's, the default's, the default's without anti-aliasing, the turning suns' and the
/// orbits' places in CONFIGS.
const HEADLINE: [usize; 7] = [0, 4, 10, 11, 12, 13, 14];

/// `FRAME_COST_SIZE` (WIDTHxHEIGHT), else 640x360.
fn size() -> (u32, u32) {
    let Ok(text) = std::env::var("FRAME_COST_SIZE") else {
        return DEFAULT_SIZE;
    };
    let parsed = text
        .split_once('x')
        .and_then(|(w, h)| Some((w.parse().ok()?, h.parse().ok()?)));
    match parsed {
        Some((w, h)) if w > 0 && h > 0 => (w, h),
        _ => panic!("FRAME_COST_SIZE={text}: expected WIDTHxHEIGHT, for example 1920x1080"),
    }
}

struct Config {
    name: &'static str,
    pipeline: &'static str,
    sets: &'static [&'static str],
    change: Change,
}

/// What changes before every frame.
#[derive(Clone, Copy, PartialEq)]
enum Change {
    Nothing,
    /// The sun turns 1 degree.
    Sun,
    /// The camera turns 0.5 degrees about its target.
    Camera,
}

const CONFIGS: [Config; 15] = [
    Config {
        name: "seed (rsm.ron)",
        pipeline: "pipelines/rsm.ron",
        sets: &[],
        change: Change::Nothing,
    },
    Config {
        name: "seed, rsm.sampler=map",
        pipeline: "pipelines/rsm.ron",
        sets: &["rsm.sampler=map"],
        change: Change::Nothing,
    },
    Config {
        name: "converge, interp.factor=1 rsm.vpl_count=32",
        pipeline: "pipelines/converge.ron",
        sets: &["interp.factor=1", "rsm.vpl_count=32"],
        change: Change::Nothing,
    },
    Config {
        name: "converge, denoise.enabled=false",
        pipeline: "pipelines/converge.ron",
        sets: &["denoise.enabled=false"],
        change: Change::Nothing,
    },
    Config {
        name: "converge (the default)",
        pipeline: "pipelines/converge.ron",
        sets: &[],
        change: Change::Nothing,
    },
    Config {
        name: "converge, edge.enabled=false",
        pipeline: "pipelines/converge.ron",
        sets: &["edge.enabled=false"],
        change: Change::Nothing,
    },
    Config {
        name: "seed, rsm.occlusion=true",
        pipeline: "pipelines/rsm.ron",
        sets: &["rsm.occlusion=true"],
        change: Change::Nothing,
    },
    Config {
        name: "converge, rsm.occlusion=true",
        pipeline: "pipelines/converge.ron",
        sets: &["rsm.occlusion=true"],
        change: Change::Nothing,
    },
    Config {
        name: "converge, rsm.bounces=2",
        pipeline: "pipelines/converge.ron",
        sets: &["rsm.bounces=2"],
        change: Change::Nothing,
    },
    Config {
        name: "converge, rsm.bounces=3",
        pipeline: "pipelines/converge.ron",
        sets: &["rsm.bounces=3"],
        change: Change::Nothing,
    },
    Config {
        name: "converge, taa.enabled=false",
        pipeline: "pipelines/converge.ron",
        sets: &["taa.enabled=false"],
        change: Change::Nothing,
    },
    Config {
        name: "converge, sun turning 1 degree a frame",
        pipeline: "pipelines/converge.ron",
        sets: &[],
        change: Change::Sun,
    },
    Config {
        name: "converge, sun turning, temporal.gradients=false",
        pipeline: "pipelines/converge.ron",
        sets: &["temporal.gradients=false"],
        change: Change::Sun,
    },
    Config {
        name: "converge, camera orbiting 0.5 degrees a frame",
        pipeline: "pipelines/converge.ron",
        sets: &[],
        change: Change::Camera,
    },
    Config {
        name: "converge, camera orbiting, taa.enabled=false",
        pipeline: "pipelines/converge.ron",
        sets: &["taa.enabled=false"],
        change: Change::Camera,
    },
];

fn main() {
    // SAFETY: the first statement of `main`, before this process starts any thread.
    unsafe { bounce_gpu::driver_env::prepare() };
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let Some(gpu) = common::gpu() else { return };
    let scene = bounce_scene::Scene::load(&root.join("assets/scenes/cornell_box.ron"))
        .expect("the shipped scene loads");
    let size = size();
    let headline = std::env::var_os("FRAME_COST_HEADLINE").is_some();
    let configs: Vec<&Config> = CONFIGS
        .iter()
        .enumerate()
        .filter(|(i, _)| !headline || HEADLINE.contains(i))
        .map(|(_, c)| c)
        .collect();
    let mut sessions = Vec::new();
    for c in &configs {
        let s = Session::with_gpu(gpu.clone(), &root.join(c.pipeline), scene.clone())
            .expect("the shipped pipeline loads");
        sessions.push(s);
    }
    let mut runs: Vec<(Renderer, [FrameInputs; 2])> = Vec::new();
    for (c, s) in configs.iter().zip(sessions.iter_mut()) {
        let decls = &s.graph.loaded.pipeline.parameters;
        let mut params = s.default_params();
        for set in c.sets {
            params.set_assignment(decls, set).expect("a valid setting");
        }
        let request = FrameRequest {
            view: None,
            size,
            params,
            keep_all: false,
        };
        let renderer = s.renderer(&request).expect("the renderer builds");
        let inputs = s.frame_inputs(&request).expect("frame inputs");
        // A turning sun alternates between two directions 1 degree apart, an orbiting camera
        // between two places 0.5 degrees apart: every frame is a light change or a move.
        let turned = match c.change {
            Change::Nothing => inputs.clone(),
            Change::Sun => {
                if let Some(bounce_scene::Light::Directional(sun)) = s.scene.lights.first_mut() {
                    sun.direction = glam::Quat::from_rotation_y(1f32.to_radians()) * sun.direction;
                }
                s.frame_inputs(&request).expect("frame inputs")
            }
            Change::Camera => {
                let camera = s.scene.camera.orbited(0.5);
                s.frame_inputs_with_camera(&request, &camera)
                    .expect("frame inputs")
            }
        };
        // Warm-up: lavapipe compiles shaders lazily on first use.
        renderer.render_full(&s.gpu, &inputs).expect("renders");
        runs.push((renderer, [inputs, turned]));
    }
    let mut times = vec![Vec::new(); configs.len()];
    for round in 0..ROUNDS {
        for (i, ((renderer, inputs), s)) in runs.iter().zip(&sessions).enumerate() {
            let report = renderer
                .render_full(&s.gpu, &inputs[(round + 1) % 2])
                .expect("renders");
            times[i].push(report.wall_ms);
        }
    }
    let medians: Vec<f64> = times.into_iter().map(median).collect();
    println!("device: {}", gpu.description());
    let (w, h) = size;
    println!(
        "\n| configuration ({w}x{h}, full frames) | frame, median of {ROUNDS} (ms) | / seed |"
    );
    println!("|---|---:|---:|");
    for (c, m) in configs.iter().zip(&medians) {
        println!("| {} | {m:.1} | {:.2} |", c.name, m / medians[0]);
    }
    if headline {
        return;
    }
    println!("\n| difference of medians | ms |");
    println!("|---|---:|");
    // (what the difference is, the configuration with it, the one without), indices of CONFIGS.
    let differences = [
        ("gather with `map` instead of `paper`", 1, 0),
        ("three a-trous passes (on the grid)", 4, 3),
        (
            "the grid (default against interp.factor=1, 32 samples)",
            4,
            2,
        ),
        ("the edges at full resolution (edge.enabled)", 4, 5),
        (
            "VPL visibility, seed (reservoir gather + one ray per pixel)",
            6,
            0,
        ),
        ("VPL visibility, converge (one ray per grid pixel)", 7, 4),
        ("the second bounce (the sun's 256² map, every frame)", 8, 4),
        ("the third bounce", 9, 8),
    ];
    for (what, with, without) in differences {
        println!("| {what} | {:+.1} |", medians[with] - medians[without]);
    }
}
