//! Shared set-up of the GPU tests: a session on the default scene, failing loudly without a GPU.

#![allow(dead_code)]

pub mod maps;
pub mod receiver;

use bounce::session::{FrameRequest, Session};
use bounce_gpu::{GpuOptions, ImageF32, Renderer};
use bounce_reference::Image4;
use std::path::{Path, PathBuf};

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

/// What a run of the binary wrote to stderr.
pub fn stderr(o: &std::process::Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

pub fn repo(path: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(path)
}

/// A session on `pipeline` and `scene`. The harness runs a GPU test only where an adapter exists
/// (or `BOUNCE_REQUIRE_GPU=1` demands one), so a failure here is a failure of the test.
pub fn session(pipeline: &str, scene: &str) -> Session {
    let scene = bounce_scene::Scene::load(&repo(scene)).expect("the shipped scene loads");
    Session::new(&repo(pipeline), scene, &GpuOptions::default())
        .unwrap_or_else(|e| panic!("no GPU session: {e:#}"))
}

pub fn request(session: &Session, size: (u32, u32), sets: &[&str]) -> FrameRequest {
    let decls = &session.graph.loaded.pipeline.parameters;
    let mut params = session.default_params();
    for s in sets {
        params
            .set_assignment(decls, s)
            .expect("test parameter is valid");
    }
    FrameRequest {
        view: None,
        size,
        params,
        keep_all: true,
    }
}

pub fn read(session: &Session, renderer: &Renderer, name: &str) -> ImageF32 {
    renderer
        .read(&session.gpu, name)
        .unwrap_or_else(|e| panic!("read back {name}: {e}"))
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
