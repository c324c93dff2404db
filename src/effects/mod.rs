//! `--effects auto` (docs/effects.md): bounce-effects' estimates on the scene's own light maps
//! and G-buffer, rendered small by the seed's pipeline; every configuration of `rsm.occlusion`
//! and `rsm.bounces` timed on this device in full frames; and the choice within the budget.

pub mod maps;
pub mod oracle;
pub mod running;
mod timing;

pub use timing::{Timings, frame_times, seed_frame_ms};

use anyhow::{Context, Result, bail};
use bounce_effects::{
    Budget, Choice, Config, Fixed, Hysteresis, Worth, blocked_share, bounce_powers,
};
use bounce_session::session::{FrameRequest, Session};
use std::time::Instant;

/// The most bounces the pipelines offer (`rsm.bounces`).
pub const MAX_BOUNCES: u32 = 3;

/// How the estimates sample the scene.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EstimateOptions {
    /// `rsm.size` of the maps estimated on (a point light's cube: per face).
    pub map_size: u32,
    /// Width of the G-buffer estimated on (its height follows the frame's aspect).
    pub width: u32,
    /// Shadow rays of the blocked share.
    pub rays: usize,
    /// Paths per bounce of the bounces' powers.
    pub paths: usize,
    pub seed: u64,
}

impl Default for EstimateOptions {
    fn default() -> Self {
        Self {
            map_size: 24,
            width: 64,
            rays: 1000,
            paths: 2000,
            seed: 27,
        }
    }
}

/// The pipeline's defaults at `size` with `sets` applied.
pub(crate) fn request_with(
    session: &Session,
    size: (u32, u32),
    sets: &[String],
    keep_all: bool,
) -> Result<FrameRequest> {
    let decls = &session.graph.loaded.pipeline.parameters;
    let mut params = session.default_params();
    for s in sets {
        params
            .set_assignment(decls, s)
            .with_context(|| format!("--set {s}"))?;
    }
    Ok(FrameRequest {
        view: None,
        size,
        params,
        keep_all,
    })
}

/// What the estimates take: the camera's G-buffer and the lights' maps of one small frame of
/// the seed's pipeline, the scene's triangles, and the gather's clamp.
pub struct EstimateInputs {
    pub gbuffer: bounce_reference::GBuffer,
    pub lights: Vec<bounce_effects::LightMaps>,
    pub bvh: bounce_reference::Bvh,
    pub clamp_k: f32,
}

/// Renders `seed`'s scene (a session on pipelines/rsm.ron) at `options`' sizes, for a frame of
/// aspect `aspect`, and reads back what the estimates take.
pub fn estimate_inputs(
    seed: &Session,
    aspect: f64,
    options: &EstimateOptions,
) -> Result<EstimateInputs> {
    let height = ((f64::from(options.width) / aspect).round() as u32).max(1);
    let sets = [format!("rsm.size={}", options.map_size)];
    let req = request_with(seed, (options.width, height), &sets, true)?;
    let (renderer, _) = seed.render(&req)?;
    let inputs = seed.frame_inputs(&req)?;
    Ok(EstimateInputs {
        lights: maps::scene_maps(seed, &renderer, &inputs)?,
        gbuffer: maps::read_gbuffer(seed, &renderer, "gbuffer")?,
        bvh: maps::scene_bvh(&seed.scene)?,
        clamp_k: req.params.float("rsm.clamp_k").unwrap_or(1.0) as f32,
    })
}

/// The blocked share and the bounces' powers (with visibility) on `inputs`.
pub fn estimate_on(inputs: &EstimateInputs, options: &EstimateOptions) -> Result<Worth> {
    let (rays, paths, s) = (options.rays, options.paths, options.seed);
    let i = inputs;
    let blocked = blocked_share(&i.gbuffer, &i.lights, &i.bvh, i.clamp_k, rays, s)?;
    let powers = bounce_powers(&i.lights, Some(&i.bvh), i.clamp_k, MAX_BOUNCES, paths, s)?;
    Ok(Worth {
        blocked,
        powers,
        min_share: MIN_SHARE,
    })
}

/// The estimates on `seed`'s scene for a frame of aspect `aspect`, and the milliseconds they
/// took (the small frame and its read-back included).
pub fn estimate(seed: &Session, aspect: f64, options: &EstimateOptions) -> Result<(Worth, f64)> {
    let start = Instant::now();
    let worth = estimate_on(&estimate_inputs(seed, aspect, options)?, options)?;
    Ok((worth, start.elapsed().as_secs_f64() * 1e3))
}

/// A share of the light below this is not worth any cost: the converged frames of
/// pipelines/converge.ron stay about 3% from their reference (docs/visibility.md), so a 1%
/// change is below what the image's own error shows.
pub const MIN_SHARE: f64 = 0.01;

/// How the user gave the budget.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum BudgetSpec {
    /// A multiple of the seed's frame (pipelines/rsm.ron, same scene and size) on this device.
    SeedFrames(f64),
    Ms(f64),
}

/// The effects the user's `--set`s fix; an unparsable value is an error.
pub fn fixed_from_sets(sets: &[String]) -> Result<Fixed> {
    let mut fixed = Fixed::default();
    for s in sets {
        let Some((name, value)) = s.split_once('=') else {
            continue;
        };
        match name.trim() {
            "rsm.occlusion" => {
                fixed.occlusion = Some(value.trim().parse().with_context(|| format!("--set {s}"))?)
            }
            "rsm.bounces" => {
                fixed.bounces = Some(value.trim().parse().with_context(|| format!("--set {s}"))?)
            }
            _ => {}
        }
    }
    Ok(fixed)
}

/// What `--effects auto` decided and what it measured to decide.
#[derive(Debug, Clone, PartialEq)]
pub struct AutoChoice {
    pub choice: Choice,
    /// The seed's frame on this device at the frame's size, when measured (`--budget-x`).
    pub seed_ms: Option<f64>,
    pub timings: Timings,
    pub estimate_ms: f64,
}

/// The effects for a frame of `size` with `sets` through `session`'s pipeline: estimated on
/// `seed` (a session on pipelines/rsm.ron with the same scene), every allowed configuration
/// timed, chosen within `budget`.
pub fn choose_effects(
    session: &Session,
    seed: &Session,
    size: (u32, u32),
    sets: &[String],
    budget: BudgetSpec,
    rounds: u32,
) -> Result<AutoChoice> {
    let decls = &session.graph.loaded.pipeline.parameters;
    for name in ["rsm.occlusion", "rsm.bounces"] {
        if !decls.contains_key(name) {
            bail!("--effects auto: the pipeline has no parameter {name}");
        }
    }
    let fixed = fixed_from_sets(sets)?;
    let aspect = f64::from(size.0) / f64::from(size.1.max(1));
    let (worth, estimate_ms) = estimate(seed, aspect, &EstimateOptions::default())?;
    let configs: Vec<Config> = Config::all(MAX_BOUNCES)
        .into_iter()
        .filter(|c| fixed.allows(*c))
        .collect();
    let timings = frame_times(session, size, sets, &configs, rounds)?;
    let (budget, seed_ms) = match budget {
        BudgetSpec::Ms(ms) => (
            Budget {
                ms,
                label: format!("{ms} ms"),
            },
            None,
        ),
        BudgetSpec::SeedFrames(x) => {
            let ms = seed_frame_ms(seed, size, rounds)?;
            (
                Budget {
                    ms: x * ms,
                    label: format!("{x:.1}x"),
                },
                Some(ms),
            )
        }
    };
    let hysteresis = Hysteresis {
        previous: None,
        margin: 0.0,
        cost_slack: 0.0,
    };
    let choice = bounce_effects::choose(&worth, &timings.candidates, budget, fixed, hysteresis)
        .context("--effects auto: no configuration agrees with the --set values")?;
    Ok(AutoChoice {
        choice,
        seed_ms,
        timings,
        estimate_ms,
    })
}
