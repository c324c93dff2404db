//! Frame times of the effects' configurations, measured on the session's device in full frames.

use super::request_with;
use anyhow::Result;
use bounce_effects::{Candidate, Config};
use bounce_session::session::Session;
use std::time::Instant;

/// The median of `values` (not empty).
fn median(mut values: Vec<f64>) -> f64 {
    values.sort_by(f64::total_cmp);
    let n = values.len();
    if n % 2 == 1 {
        values[n / 2]
    } else {
        0.5 * (values[n / 2 - 1] + values[n / 2])
    }
}

/// Frame times measured on the session's device.
#[derive(Debug, Clone, PartialEq)]
pub struct Timings {
    pub candidates: Vec<Candidate>,
    /// The largest half-range of one configuration's rounds against its median: the timing
    /// noise of this measurement (`None` from one round).
    pub noise: Option<f64>,
    pub ms: f64,
}

/// The full-frame time of each of `configs` on `session`, the median of `rounds` frames each
/// after one to build its pipelines; the configurations take turns, round by round, so that a
/// change in the machine's load falls on all of them alike (as benches/frame_cost.rs does).
pub fn frame_times(
    session: &Session,
    size: (u32, u32),
    sets: &[String],
    configs: &[Config],
    rounds: u32,
) -> Result<Timings> {
    let start = Instant::now();
    let mut runs = Vec::new();
    for c in configs {
        let mut all = sets.to_vec();
        all.extend(c.sets());
        let req = request_with(session, size, &all, false)?;
        let renderer = session.renderer(&req)?;
        let inputs = session.frame_inputs(&req)?;
        renderer.render_full(&session.gpu, &inputs)?;
        runs.push((renderer, inputs, Vec::new()));
    }
    for round in 0..rounds.max(1) {
        // Every other round in reverse, so that no configuration always follows the same one.
        let order: Vec<usize> = match round % 2 {
            0 => (0..runs.len()).collect(),
            _ => (0..runs.len()).rev().collect(),
        };
        for i in order {
            let (renderer, inputs, times) = &mut runs[i];
            times.push(renderer.render_full(&session.gpu, inputs)?.wall_ms);
        }
    }
    let mut noise = 0.0f64;
    let candidates = configs
        .iter()
        .zip(runs)
        .map(|(&config, (_, _, times))| {
            let (lo, hi) = times
                .iter()
                .fold((f64::MAX, 0.0f64), |(l, h), &t| (l.min(t), h.max(t)));
            let frame_ms = median(times);
            noise = noise.max(0.5 * (hi - lo) / frame_ms);
            Candidate { config, frame_ms }
        })
        .collect();
    Ok(Timings {
        candidates,
        noise: (rounds > 1).then_some(noise),
        ms: start.elapsed().as_secs_f64() * 1e3,
    })
}

/// The seed pipeline's full frame at `size`, the median of `rounds` after a first.
pub fn seed_frame_ms(seed: &Session, size: (u32, u32), rounds: u32) -> Result<f64> {
    let req = request_with(seed, size, &[], false)?;
    let renderer = seed.renderer(&req)?;
    let inputs = seed.frame_inputs(&req)?;
    renderer.render_full(&seed.gpu, &inputs)?;
    let times = (0..rounds.max(1))
        .map(|_| Ok(renderer.render_full(&seed.gpu, &inputs)?.wall_ms))
        .collect::<Result<Vec<f64>>>()?;
    Ok(median(times))
}
