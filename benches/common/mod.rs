//! What the benches share: opening the GPU, and the median their timings report. Each bench
//! uses what it needs of it (a bench that opens a `Session` opens its own GPU).
#![allow(dead_code)]

use bounce_gpu::{FrameInputs, FrameReport, Gpu, GpuError, GpuOptions, Renderer};

/// The default adapter, or `None` (said on stderr) where there is none: nothing to measure.
pub fn gpu() -> Option<Gpu> {
    match Gpu::new(&GpuOptions::default()) {
        Ok(gpu) => Some(gpu),
        Err(e) => {
            eprintln!("no GPU, nothing to measure: {e}");
            None
        }
    }
}

pub fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// The measured time of the `k`th executed step of `report`, or NaN where it has none (no
/// timestamp queries, or a kind of pass this device's timestamps do not measure): a median
/// over it is then no number rather than a wrong one.
pub fn step_ms(report: &FrameReport, k: usize) -> f64 {
    report
        .times
        .as_ref()
        .and_then(|t| t.ms.get(k).copied().flatten())
        .unwrap_or(f64::NAN)
}

/// A frame whose steps are timed: by timestamps where this device's measure its passes, else
/// each step submitted alone and timed by the wall clock (bounce_gpu::timer_check). `full` runs
/// every step.
pub fn timed_frame(
    renderer: &Renderer,
    gpu: &Gpu,
    inputs: &FrameInputs,
    full: bool,
) -> Result<FrameReport, GpuError> {
    if full {
        renderer.invalidate();
    }
    renderer.render_measured(gpu, inputs)
}
