//! Runs the tests the modules declare, deciding at run time whether a test's needs are met.
//!
//! A test that cannot run here (no adapter; no display for a viewer test) is reported as ignored
//! with the reason, never as passed; with `BOUNCE_REQUIRE_GPU=1` (CI) it fails with that reason.

use libtest_mimic::{Arguments, Completion, Failed, Trial};
use std::sync::OnceLock;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// Needs nothing but the CPU.
    Cpu,
    /// Renders on a GPU adapter (lavapipe, llvmpipe or a real one).
    Gpu,
    /// A GPU test of correctness that CI runs on every backend (Vulkan and OpenGL): listed as
    /// `[core] module::name`, so `cargo test --test engine -- '[core]'` runs just these.
    Core,
    /// Opens the viewer's window: needs an adapter and an X display (`DISPLAY`, or an `Xvfb` on
    /// `PATH` that the test starts). Listed as `[viewer] module::name`.
    Viewer,
}

pub struct Test {
    pub module: &'static str,
    pub name: &'static str,
    pub kind: Kind,
    pub run: fn(),
}

/// `None` when a GPU test may run; otherwise why not. Probed once, by the first GPU test that
/// runs, with the same adapter choice as the tests' sessions (`WGPU_BACKEND` included).
fn gpu_missing() -> Option<&'static str> {
    static MISSING: OnceLock<Option<String>> = OnceLock::new();
    MISSING
        .get_or_init(
            || match bounce_gpu::Gpu::new(&bounce_gpu::GpuOptions::default()) {
                Ok(_) => None,
                Err(e) => Some(e.to_string()),
            },
        )
        .as_deref()
}

/// `None` when a viewer test has an X display: `DISPLAY` is set, or `Xvfb` is on `PATH`.
fn display_missing() -> Option<&'static str> {
    let display = std::env::var_os("DISPLAY").is_some_and(|d| !d.is_empty());
    let xvfb = || {
        std::env::var_os("PATH").is_some_and(|path| {
            std::env::split_paths(&path).any(|dir| dir.join(crate::viewer::XVFB).is_file())
        })
    };
    (!display && !xvfb()).then_some("no Xvfb and no DISPLAY")
}

/// Why a test of `kind` cannot run here, if it cannot.
fn missing(kind: Kind) -> Option<&'static str> {
    match kind {
        Kind::Cpu => None,
        Kind::Gpu | Kind::Core => gpu_missing(),
        Kind::Viewer => gpu_missing().or_else(display_missing),
    }
}

pub fn gpu_required() -> bool {
    std::env::var("BOUNCE_REQUIRE_GPU").is_ok_and(|v| v == "1")
}

fn trial(test: Test) -> Trial {
    // `module_path!()` is `engine::golden`; the test's name drops the crate, like libtest's.
    let module = test.module.split_once("::").map_or(test.module, |(_, m)| m);
    let name = format!("{module}::{}", test.name);
    let trial = Trial::ignorable_test(name, move || {
        if let Some(reason) = missing(test.kind) {
            if gpu_required() {
                return Err(Failed::from(format!(
                    "{reason}, and BOUNCE_REQUIRE_GPU=1 demands one"
                )));
            }
            return Ok(Completion::ignored_with(format!(
                "{reason}; BOUNCE_REQUIRE_GPU=1 fails instead"
            )));
        }
        // A panic is a failure; libtest-mimic catches it and reports its message.
        (test.run)();
        Ok(Completion::Completed)
    });
    match test.kind {
        Kind::Cpu => trial,
        Kind::Gpu => trial.with_kind("gpu"),
        Kind::Core => trial.with_kind("core"),
        Kind::Viewer => trial.with_kind("viewer"),
    }
}

pub fn run(tests: Vec<Test>) -> std::process::ExitCode {
    // SAFETY: `main` has started no thread (listing the trials starts none), and the harness
    // starts its test threads only in `libtest_mimic::run` below.
    unsafe { bounce_gpu::driver_env::prepare() };
    let args = Arguments::from_args();
    libtest_mimic::run(&args, tests.into_iter().map(trial).collect()).exit_code()
}
