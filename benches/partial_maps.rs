//! What a partial light-map update saves (issue 15): the open Cornell box with a 60 mm block on
//! its floor, lit by the sun, a spot or a point light, pipelines/rsm.ron at 640x360 with its
//! default map sizes. Each round moves the block 4 cm and back:
//! - **partial**: the frame after a move, change-driven: the light's shadow map and RSM are
//!   re-rendered only inside the block's old and new footprint (per cube face for the point
//!   light, the faces it is not in left alone);
//! - **whole**: the same move, then every step of the frame run whole (`Renderer::invalidate`).
//!
//! Per light: the GPU time of the light's map passes (`shadow.L` + `rsm.L`, timestamp queries)
//! in each, as the sum of each pass's median over the rounds, their ratio, and the share of the maps' texels the
//! partial update redid. The two paths alternate within one run on one device.
//!
//! `cargo bench --bench partial_maps` (release). Prints a Markdown table.

mod common;
use common::median;

use bounce::session::{FrameRequest, Session};
use bounce_gpu::{FrameReport, GpuOptions};
use bounce_scene::Scene;
use bounce_scene::glam::Vec3;
use std::path::Path;

const SIZE: (u32, u32) = (640, 360);
const ROUNDS: usize = 21;
const LIGHTS: [&str; 3] = [
    "assets/scenes/cornell_box.ron",
    "assets/scenes/cornell_box_spot.ron",
    "assets/scenes/cornell_box_point.ron",
];

/// `scene` with the open box as an object and the block after it (a temporary scene file).
fn with_block(scene: &str) -> Scene {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(root.join(scene)).expect("the shipped scene");
    let objects = format!(
        "objects: [(name: \"box\", mesh: {:?}), (name: \"block\", mesh: {:?}, \
         transform: (translation: (180, 30, 120), scale: 30))],",
        root.join("assets/cornell_box_open.obj"),
        root.join("assets/models/cube.obj"),
    );
    let path = std::env::temp_dir().join(format!(
        "bounce-partial-{}-{}",
        std::process::id(),
        scene.rsplit('/').next().expect("a file name")
    ));
    let text = text.replace("mesh: \"../cornell_box_open.obj\",", &objects);
    std::fs::write(&path, text).expect("writes the scene");
    Scene::load(&path).expect("the scene loads")
}

/// GPU ms of each of the light's map passes in `report` (shadow map, RSM), and the texels they
/// redid (`None`: whole).
fn maps(report: &FrameReport, light: &str) -> ([f64; 2], Option<u64>) {
    let mut times = [0.0; 2];
    let mut redone: Option<u64> = Some(0);
    for (k, step) in report.steps.iter().enumerate() {
        let Some(m) = ["shadow", "rsm"]
            .iter()
            .position(|m| *step == format!("{m}.{light}"))
        else {
            continue;
        };
        times[m] = common::step_ms(report, k);
        match &report.partial[k] {
            Some(faces) => {
                if let Some(r) = redone.as_mut() {
                    *r += faces.iter().flatten().map(|f| f.area()).sum::<u64>();
                }
            }
            None => redone = None,
        }
    }
    (times, redone)
}

/// The sum over the two passes of each one's median (a pass's time on a CPU device has rare
/// spikes of several milliseconds, which a median per pass leaves out).
fn median_sum(samples: &[[f64; 2]]) -> f64 {
    (0..2)
        .map(|m| median(samples.iter().map(|s| s[m]).collect()))
        .sum()
}

fn main() {
    let mut rows = Vec::new();
    let mut device = String::new();
    for scene in LIGHTS {
        let s = Session::new(
            &Path::new(env!("CARGO_MANIFEST_DIR")).join("pipelines/rsm.ron"),
            with_block(scene),
            &GpuOptions::default(),
        );
        let mut s = match s {
            Ok(s) => s,
            Err(e) => {
                eprintln!("no GPU, nothing to measure: {e:#}");
                return;
            }
        };
        device = s.gpu.description();
        let light = s.scene.lights[0].name().to_owned();
        let request = FrameRequest {
            view: None,
            size: SIZE,
            params: s.default_params(),
            keep_all: false,
        };
        let renderer = s.renderer(&request).expect("builds");
        let inputs = s.frame_inputs(&request).expect("inputs");
        renderer.render(&s.gpu, &inputs).expect("renders");
        let block = s.scene.object_index("block").expect("the block");
        let mut transforms = s.scene.object_transforms();
        let home = transforms[block];
        let (mut partial, mut whole) = (Vec::new(), Vec::new());
        let mut texels = 0;
        // The maps' texels: the RSM's and the shadow map's, every face.
        let faces = if scene.contains("point") { 6 } else { 1 };
        let map_texels: u64 = ["shadow", "rsm"]
            .iter()
            .map(|m| {
                let name = format!("{m}.{light}");
                let pass = s
                    .graph
                    .passes
                    .iter()
                    .find(|p| p.name == name)
                    .expect("the map pass");
                let target = pass
                    .depth
                    .or(pass.writes.first().copied())
                    .expect("a target");
                let plan = renderer.plan();
                let desc = plan.texture(target).expect("in the plan").desc;
                u64::from(desc.width) * u64::from(desc.height) * faces
            })
            .sum();
        for round in 0..=ROUNDS {
            for (k, offset) in [Vec3::new(40.0, 0.0, 0.0), Vec3::ZERO].iter().enumerate() {
                transforms[block].translation = home.translation + *offset;
                renderer.set_transforms(&transforms).expect("moves");
                let full = k == 1;
                if full {
                    renderer.invalidate();
                }
                let report =
                    common::timed_frame(&renderer, &s.gpu, &inputs, false).expect("renders");
                let (ms, redone) = maps(&report, &light);
                // Round 0 warms the pipelines up.
                if round == 0 {
                    continue;
                }
                if full {
                    whole.push(ms);
                } else {
                    texels = redone.expect("the move re-renders the maps in part");
                    partial.push(ms);
                }
            }
        }
        s.scene.place_at(0.0).expect("places");
        let (p, w) = (median_sum(&partial), median_sum(&whole));
        rows.push(format!(
            "| {:?} (`{light}`) | {:.1}% | {p:.2} | {w:.2} | {:.2} |",
            s.scene.lights[0].kind(),
            100.0 * texels as f64 / map_texels as f64,
            p / w
        ));
    }
    println!(
        "Device: {device}; pipelines/rsm.ron at 640x360, default map sizes; {ROUNDS} rounds.\n"
    );
    println!("| light | texels redone | partial ms | whole ms | partial / whole |");
    println!("|---|---|---|---|---|");
    for row in rows {
        println!("{row}");
    }
}
