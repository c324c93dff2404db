//! How long a glTF takes to load as a scene and how much memory it holds: loads the file
//! `ROUNDS` times and prints the median wall clock, the scene's size, and the process's peak
//! resident memory (Linux's VmHWM) over what it held before the first load.
//!
//! Usage: `cargo run --release -p bounce-scene --example gltf_load -- FILE.glb [ROUNDS]`

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

/// A `/proc/self/status` field in kB (0 where there is none: not Linux).
fn status_kb(field: &str) -> u64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with(field))
                .and_then(|l| l.split_whitespace().nth(1))
                .and_then(|n| n.parse().ok())
        })
        .unwrap_or(0)
}

fn main() -> ExitCode {
    let mut args = std::env::args_os().skip(1);
    let Some(path) = args.next().map(PathBuf::from) else {
        eprintln!("usage: gltf_load FILE.glb [ROUNDS]");
        return ExitCode::FAILURE;
    };
    let rounds: usize = args
        .next()
        .and_then(|r| r.to_str().and_then(|r| r.parse().ok()))
        .unwrap_or(11);
    let before = status_kb("VmRSS:");
    let mut times = Vec::new();
    let mut last = None;
    for _ in 0..rounds.max(1) {
        let start = Instant::now();
        match bounce_scene::Scene::load(&path) {
            Ok(scene) => last = Some(scene),
            Err(e) => {
                eprintln!("{e}");
                return ExitCode::FAILURE;
            }
        }
        times.push(start.elapsed().as_secs_f64() * 1e3);
    }
    times.sort_by(f64::total_cmp);
    let Some(scene) = last else {
        return ExitCode::FAILURE;
    };
    println!(
        "{}: {} objects, {} meshes, {} triangles, {} materials; load {:.1} ms (median of {}); \
         peak resident memory +{:.1} MiB over the {:.1} MiB before loading",
        path.display(),
        scene.objects.len(),
        scene.meshes.len(),
        scene.mesh.triangle_count(),
        scene.materials.len(),
        times[times.len() / 2],
        times.len(),
        status_kb("VmHWM:").saturating_sub(before) as f64 / 1024.0,
        before as f64 / 1024.0
    );
    ExitCode::SUCCESS
}
