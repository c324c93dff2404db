//! What the GPU cache saves on a plan change: the time from a change to its new frame (built,
//! submitted and finished), for four changes of `pipelines/rsm.ron` on the Cornell box at
//! 640x360 (a view switch, an RSM toggle, an RSM size change, a shader edit), along two paths
//! timed alternately in one run:
//!
//! - **fresh**: `Renderer::new`, the path before the cache: every texture, the mesh upload, a
//!   shader module per pass and every pipeline are created, and the first frame runs every step;
//! - **cached**: `Renderer::with_cache` on the session's cache with contents carried (what the
//!   viewer does): the old renderer gives its objects back, the new plan takes what fits, and
//!   steps whose outputs are already in a texture they got back do not rerun.
//!
//! `cargo bench --bench plan_change` prints a Markdown table with the device line.

mod common;
use common::median;

use bounce::session::{FrameRequest, Session, load_pipeline, scene_lights};
use bounce_gpu::{GpuOptions, Renderer};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Instant;

const SIZE: (u32, u32) = (640, 360);
const REPEATS: usize = 5;

/// A copy of the shipped pipelines and shaders, so a shader can be edited.
fn copy_tree(root: &Path) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("bounce-plan-change-{}", std::process::id()));
    for sub in ["pipelines", "shaders"] {
        copy_dir(&root.join(sub), &dir.join(sub));
    }
    dir
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).expect("create the copy");
    for entry in std::fs::read_dir(from).expect("read the folder") {
        let entry = entry.expect("an entry");
        let path = entry.path();
        if path.is_dir() {
            copy_dir(&path, &to.join(entry.file_name()));
        } else {
            std::fs::copy(&path, to.join(entry.file_name())).expect("copy a file");
        }
    }
}

#[derive(Clone, Copy, PartialEq)]
enum Path2 {
    Fresh,
    Cached,
}

struct Bench {
    s: Session,
    pipeline: PathBuf,
    display: PathBuf,
    original: String,
    edits: usize,
}

impl Bench {
    fn request(&self, view: &str, sets: &[&str]) -> FrameRequest {
        let mut params = self.s.default_params();
        for set in sets {
            params
                .set_assignment(&self.s.graph.loaded.pipeline.parameters, set)
                .expect("a valid assignment");
        }
        FrameRequest {
            view: Some(view.to_owned()),
            size: SIZE,
            params,
            keep_all: false,
        }
    }

    fn build(&self, path: Path2, request: &FrameRequest) -> Renderer {
        let plan = self.s.compile(request).expect("compiles");
        let geometry = bounce_gpu::SceneGeometry::of_scene(&self.s.scene);
        match path {
            Path2::Fresh => Renderer::new(
                &self.s.gpu,
                self.s.graph.clone(),
                &self.s.shaders,
                plan,
                &geometry,
            ),
            Path2::Cached => Renderer::with_cache(
                &self.s.gpu,
                &self.s.cache,
                self.s.graph.clone(),
                &self.s.shaders,
                plan,
                &geometry,
            ),
        }
        .expect("the renderer builds")
    }

    /// Renders `request` (untimed), drops that renderer, then times the change to `next`: from
    /// the change to the new frame's completion. Returns milliseconds and the steps that ran.
    fn time(
        &mut self,
        path: Path2,
        request: &FrameRequest,
        next: &FrameRequest,
        edit: bool,
    ) -> (f64, usize) {
        if edit {
            self.set_display_source(None);
        }
        let old = self.build(path, request);
        let inputs = self.s.frame_inputs(request).expect("inputs");
        old.render(&self.s.gpu, &inputs).expect("renders");
        let started = Instant::now();
        drop(old);
        if edit {
            // Each edit is new source text (a real edit is never in a cache).
            self.edits += 1;
            self.set_display_source(Some(self.edits));
        }
        let renderer = self.build(path, next);
        let inputs = self.s.frame_inputs(next).expect("inputs");
        let report = renderer.render(&self.s.gpu, &inputs).expect("renders");
        (started.elapsed().as_secs_f64() * 1e3, report.steps.len())
    }

    /// Writes display.wgsl (with an edit numbered `edit`: a changed constant and a comment) and
    /// reloads the pipeline, as the viewer's hot reload does.
    fn set_display_source(&mut self, edit: Option<usize>) {
        let source = match edit {
            None => self.original.clone(),
            Some(n) => format!("{}\n// edit {n}\n", self.original),
        };
        std::fs::write(&self.display, source).expect("write display.wgsl");
        let (graph, shaders) =
            load_pipeline(&self.pipeline, &self.s.gpu, &scene_lights(&self.s.scene))
                .expect("the edited pipeline loads");
        self.s.graph = Arc::new(graph);
        self.s.shaders = shaders;
    }
}

fn main() {
    // SAFETY: the first statement of `main`, before this process starts any thread.
    unsafe { bounce_gpu::driver_env::prepare() };
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let dir = copy_tree(root);
    let pipeline = dir.join("pipelines/rsm.ron");
    let display = dir.join("shaders/display.wgsl");
    let scene = bounce_scene::Scene::load(&root.join("assets/scenes/cornell_box.ron"))
        .expect("the shipped scene loads");
    let s = match Session::new(&pipeline, scene, &GpuOptions::default()) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("no GPU session, nothing to measure: {e:#}");
            return;
        }
    };
    s.cache.set_carry_contents(true);
    let original = std::fs::read_to_string(&display).expect("display.wgsl");
    let mut b = Bench {
        s,
        pipeline,
        display,
        original,
        edits: 0,
    };
    let base = b.request("final", &[]);
    let cases: Vec<(&str, FrameRequest, bool)> = vec![
        (
            "view switch (`final` -> `albedo`)",
            b.request("albedo", &[]),
            false,
        ),
        (
            "view switch back (`albedo` -> `final`)",
            base.clone(),
            false,
        ),
        (
            "RSM toggle (`rsm.enabled=false`)",
            b.request("final", &["rsm.enabled=false"]),
            false,
        ),
        (
            "RSM size (`rsm.size` 256 -> 512)",
            b.request("final", &["rsm.size=512"]),
            false,
        ),
        ("shader edit (`display.wgsl`, reloaded)", base.clone(), true),
    ];
    // Warm-up: lavapipe compiles shaders lazily; every path and case once.
    for (_, next, edit) in &cases {
        for path in [Path2::Fresh, Path2::Cached] {
            let from = if next == &base && !edit {
                b.request("albedo", &[])
            } else {
                base.clone()
            };
            b.time(path, &from, next, *edit);
        }
    }
    println!("device: {}", b.s.gpu.description());
    println!(
        "\n| change ({}x{}) | fresh renderer (ms) | cached (ms) | fresh / cached | steps run fresh / cached |",
        SIZE.0, SIZE.1
    );
    println!("|---|---:|---:|---:|---:|");
    for (name, next, edit) in &cases {
        let from = if next == &base && !edit {
            b.request("albedo", &[])
        } else {
            base.clone()
        };
        let (mut fresh, mut cached) = (Vec::new(), Vec::new());
        let (mut fresh_steps, mut cached_steps) = (0, 0);
        for _ in 0..REPEATS {
            // Alternated, so both paths see the same load on a shared machine.
            let (ms, n) = b.time(Path2::Fresh, &from, next, *edit);
            fresh.push(ms);
            fresh_steps = n;
            let (ms, n) = b.time(Path2::Cached, &from, next, *edit);
            cached.push(ms);
            cached_steps = n;
        }
        let (f, c) = (median(fresh), median(cached));
        println!(
            "| {name} | {f:.1} | {c:.1} | {:.1}x | {fresh_steps} / {cached_steps} |",
            f / c
        );
    }
    let stats = b.s.cache.stats();
    println!(
        "\ncache over the run: {} modules, {} pipelines created, {} reused; {} textures created, {} reused; {} scene uploads",
        stats.modules_created,
        stats.pipelines_created,
        stats.pipelines_reused,
        stats.textures_created,
        stats.textures_reused,
        stats.scenes_uploaded
    );
    let _ = std::fs::remove_dir_all(&dir);
}
