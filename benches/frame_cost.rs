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
//! - converge, no anti-aliasing: `taa.enabled=false` (what jitter and the colour history cost).
//!
//! `cargo bench --bench frame_cost` (release). Prints a Markdown table. `FRAME_COST_SIZE=1920x1080`
//! times another size; `FRAME_COST_HEADLINE=1` only the seed, the default and the default without
//! anti-aliasing (the ratios the README quotes), which a large size needs to finish in minutes.

mod common;
use common::median;

use bounce::session::{FrameRequest, Session};
use bounce_gpu::{FrameInputs, Renderer};
use std::path::Path;

const DEFAULT_SIZE: (u32, u32) = (640, 360);
const ROUNDS: usize = 21;
/// The seed's, the default's and the default's without anti-aliasing places in CONFIGS.
const HEADLINE: [usize; 3] = [0, 4, 10];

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
}

const CONFIGS: [Config; 11] = [
    Config {
        name: "seed (rsm.ron)",
        pipeline: "pipelines/rsm.ron",
        sets: &[],
    },
    Config {
        name: "seed, rsm.sampler=map",
        pipeline: "pipelines/rsm.ron",
        sets: &["rsm.sampler=map"],
    },
    Config {
        name: "converge, interp.factor=1 rsm.vpl_count=32",
        pipeline: "pipelines/converge.ron",
        sets: &["interp.factor=1", "rsm.vpl_count=32"],
    },
    Config {
        name: "converge, denoise.enabled=false",
        pipeline: "pipelines/converge.ron",
        sets: &["denoise.enabled=false"],
    },
    Config {
        name: "converge (the default)",
        pipeline: "pipelines/converge.ron",
        sets: &[],
    },
    Config {
        name: "converge, edge.enabled=false",
        pipeline: "pipelines/converge.ron",
        sets: &["edge.enabled=false"],
    },
    Config {
        name: "seed, rsm.occlusion=true",
        pipeline: "pipelines/rsm.ron",
        sets: &["rsm.occlusion=true"],
    },
    Config {
        name: "converge, rsm.occlusion=true",
        pipeline: "pipelines/converge.ron",
        sets: &["rsm.occlusion=true"],
    },
    Config {
        name: "converge, rsm.bounces=2",
        pipeline: "pipelines/converge.ron",
        sets: &["rsm.bounces=2"],
    },
    Config {
        name: "converge, rsm.bounces=3",
        pipeline: "pipelines/converge.ron",
        sets: &["rsm.bounces=3"],
    },
    Config {
        name: "converge, taa.enabled=false",
        pipeline: "pipelines/converge.ron",
        sets: &["taa.enabled=false"],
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
    let mut runs: Vec<(Renderer, FrameInputs)> = Vec::new();
    for (c, s) in configs.iter().zip(&sessions) {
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
        // Warm-up: lavapipe compiles shaders lazily on first use.
        renderer.render_full(&s.gpu, &inputs).expect("renders");
        runs.push((renderer, inputs));
    }
    let mut times = vec![Vec::new(); configs.len()];
    for _ in 0..ROUNDS {
        for (i, ((renderer, inputs), s)) in runs.iter().zip(&sessions).enumerate() {
            let report = renderer.render_full(&s.gpu, inputs).expect("renders");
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
