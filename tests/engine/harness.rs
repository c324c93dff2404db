//! Runs the tests the modules declare, deciding at run time whether a GPU test can run.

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
}

pub struct Test {
    pub module: &'static str,
    pub name: &'static str,
    pub kind: Kind,
    pub run: fn(),
}

/// `None` when a GPU test may run; otherwise why it is ignored. Probed once, by the first GPU test
/// that runs, with the same adapter choice as the tests' sessions (`WGPU_BACKEND` included).
fn gpu_missing() -> &'static Option<String> {
    static MISSING: OnceLock<Option<String>> = OnceLock::new();
    MISSING.get_or_init(
        || match bounce_gpu::Gpu::new(&bounce_gpu::GpuOptions::default()) {
            Ok(_) => None,
            Err(e) => Some(format!(
                "no GPU adapter ({e}); BOUNCE_REQUIRE_GPU=1 fails instead"
            )),
        },
    )
}

fn gpu_required() -> bool {
    std::env::var("BOUNCE_REQUIRE_GPU").is_ok_and(|v| v == "1")
}

fn trial(test: Test) -> Trial {
    // `module_path!()` is `engine::golden`; the test's name drops the crate, like libtest's.
    let module = test.module.split_once("::").map_or(test.module, |(_, m)| m);
    let name = format!("{module}::{}", test.name);
    let trial = Trial::ignorable_test(name, move || {
        if test.kind != Kind::Cpu
            && !gpu_required()
            && let Some(reason) = gpu_missing()
        {
            return Ok(Completion::ignored_with(reason));
        }
        // A panic is a failure; libtest-mimic catches it and reports its message.
        (test.run)();
        Ok::<_, Failed>(Completion::Completed)
    });
    match test.kind {
        Kind::Cpu => trial,
        Kind::Gpu => trial.with_kind("gpu"),
        Kind::Core => trial.with_kind("core"),
    }
}

pub fn run(tests: Vec<Test>) -> std::process::ExitCode {
    // SAFETY: `main` has started no thread (listing the trials starts none), and the harness
    // starts its test threads only in `libtest_mimic::run` below.
    unsafe { bounce_gpu::driver_env::prepare() };
    let args = Arguments::from_args();
    libtest_mimic::run(&args, tests.into_iter().map(trial).collect()).exit_code()
}
