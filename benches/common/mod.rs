//! What the benches share: opening the GPU, and the median their timings report. Each bench
//! uses what it needs of it (a bench that opens a `Session` opens its own GPU).
#![allow(dead_code)]

use bounce_gpu::{Gpu, GpuOptions};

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
