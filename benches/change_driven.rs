//! What change-driven execution saves: a static frame (nothing changed since the last one, so
//! the renderer skips every step) against a full frame (every step runs), for pipelines/rsm.ron
//! on the Cornell box at 640x360 with its defaults. Criterion times each; then, in the same run,
//! the two are timed alternately (so both see the same load on a shared machine) and the ratio of
//! their medians is printed:
//!
//! `cargo bench --bench change_driven` (`-- --quick` for fewer samples).

mod common;
use common::median;

use bounce::session::{FrameRequest, Session};
use bounce_gpu::GpuOptions;
use criterion::Criterion;
use std::path::Path;
use std::time::Instant;

const SIZE: (u32, u32) = (640, 360);
const ALTERNATIONS: usize = 15;

fn session() -> Option<Session> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let scene = bounce_scene::Scene::load(&root.join("assets/scenes/cornell_box.ron"))
        .expect("the shipped scene loads");
    match Session::new(
        &root.join("pipelines/rsm.ron"),
        scene,
        &GpuOptions::default(),
    ) {
        Ok(s) => Some(s),
        Err(e) => {
            eprintln!("no GPU session, nothing to measure: {e:#}");
            None
        }
    }
}

fn main() {
    // SAFETY: the first statement of `main`, before this process starts any thread.
    unsafe { bounce_gpu::driver_env::prepare() };
    let Some(mut s) = session() else { return };
    let request = FrameRequest {
        view: None,
        size: SIZE,
        params: s.default_params(),
        keep_all: false,
    };
    let (renderer, _) = s.render(&request).expect("the first frame renders");
    let inputs = s.frame_inputs(&request).expect("frame inputs");
    // The same scene from a slightly moved camera: alternating the two is a camera-only change.
    s.scene.camera.position += glam::Vec3::new(0.05, 0.0, 0.0);
    let moved = s.frame_inputs(&request).expect("frame inputs");
    // A warm-up full frame: lavapipe compiles shaders lazily on first use.
    renderer
        .render_full(&s.gpu, &inputs)
        .expect("a full frame renders");
    let skipped = renderer.render(&s.gpu, &inputs).expect("a static frame");
    assert!(
        skipped.steps.is_empty(),
        "a static frame should run nothing, ran {:?}",
        skipped.steps
    );

    // No plots: criterion's plotting backend needs fonts a headless machine may not have.
    let mut c = Criterion::default()
        .sample_size(10)
        .without_plots()
        .configure_from_args();
    let mut group = c.benchmark_group("rsm.ron 640x360");
    group.bench_function("full frame", |b| {
        b.iter(|| renderer.render_full(&s.gpu, &inputs).expect("renders"))
    });
    group.bench_function("static frame", |b| {
        b.iter(|| renderer.render(&s.gpu, &inputs).expect("renders"))
    });
    group.finish();
    c.final_summary();

    // Wall clock of the whole call (uniform packing, encoding, submission, waiting), alternating.
    let (mut full, mut still, mut camera) = (Vec::new(), Vec::new(), Vec::new());
    for _ in 0..ALTERNATIONS {
        let t = Instant::now();
        renderer.render_full(&s.gpu, &inputs).expect("renders");
        full.push(t.elapsed().as_secs_f64() * 1e3);
        let t = Instant::now();
        renderer.render(&s.gpu, &inputs).expect("renders");
        still.push(t.elapsed().as_secs_f64() * 1e3);
        // Camera moved (and back next time round, after the full frame): no shadow or RSM pass.
        let t = Instant::now();
        let report = renderer.render(&s.gpu, &moved).expect("renders");
        camera.push(t.elapsed().as_secs_f64() * 1e3);
        assert!(!report.steps.iter().any(|p| p == "rsm" || p == "shadow"));
    }
    let (full, still, camera) = (median(full), median(still), median(camera));
    println!("device: {}", s.gpu.description());
    println!(
        "pipelines/rsm.ron, Cornell box, {}x{}, median of {ALTERNATIONS} alternations: \
         full frame {full:.2} ms, static frame {still:.3} ms, static/full = {:.5} ({:.0}x faster)",
        SIZE.0,
        SIZE.1,
        still / full,
        full / still.max(1e-9)
    );
    println!(
        "camera-only frame (no shadow/rsm pass) {camera:.2} ms, camera/full = {:.3}",
        camera / full
    );
}
