//! `--effects auto` on `bounce render` and `bounce plan` (docs/effects.md): the options, the
//! choice's `--set` values, its explanation and its JSON record.

use anyhow::{Result, bail};
use bounce::effects::running::Running;
use bounce::effects::{AutoChoice, BudgetSpec, choose_effects};
use bounce::session::Session;
use bounce_effects::Config;
use bounce_scene::EffectsSetting;
use serde_json::{Value, json};
use std::path::Path;

#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum EffectsMode {
    /// As the pipeline's defaults and `--set` say.
    Manual,
    /// `rsm.occlusion` and `rsm.bounces` by their estimated worth on the scene within the budget.
    Auto,
}

#[derive(clap::Args, Clone)]
pub struct EffectsArgs {
    /// `auto`: turn on VPL visibility and further bounces by their estimated share of the
    /// scene's indirect light per millisecond measured on this device, within the budget
    /// (docs/effects.md); an explicit `--set` of either always wins. Default: the scene file's
    /// `effects:` (`Auto(budget_x: F)` or `Auto(budget_ms: N)`), else `manual`.
    #[arg(long, value_enum)]
    pub effects: Option<EffectsMode>,
    /// With `--effects auto`: the budget as a multiple of the seed's frame (pipelines/rsm.ron,
    /// the same scene and size) measured on this device (default: the scene's, else 1.5).
    #[arg(long, value_name = "F", conflicts_with = "budget_ms")]
    pub budget_x: Option<f64>,
    /// With `--effects auto`: the budget in milliseconds per full frame.
    #[arg(long, value_name = "N")]
    pub budget_ms: Option<f64>,
    /// With `--effects auto`: full frames timed per configuration (after one to build it).
    #[arg(long, value_name = "N", default_value_t = 3)]
    pub calibration_frames: u32,
}

impl EffectsArgs {
    /// The budget when the effects are chosen automatically (`--effects auto`, or the scene's
    /// or else the pipeline's `effects: Auto(..)`, unless `--effects manual`), else `None`. The
    /// command line's budget wins over the scene's, the scene's over the pipeline's; budget flags
    /// without automatic effects are refused.
    pub fn resolve(
        &self,
        scene: EffectsSetting,
        pipeline: EffectsSetting,
    ) -> Result<Option<BudgetSpec>> {
        let scene = scene.over(pipeline);
        let (scene_x, scene_ms) = match scene {
            EffectsSetting::Auto {
                budget_x,
                budget_ms,
            } => (budget_x, budget_ms),
            EffectsSetting::Manual => (None, None),
        };
        let auto = match self.effects {
            Some(mode) => mode == EffectsMode::Auto,
            None => scene != EffectsSetting::Manual,
        };
        if !auto {
            if self.budget_x.is_some() || self.budget_ms.is_some() {
                bail!("--budget-x and --budget-ms need --effects auto");
            }
            return Ok(None);
        }
        let spec = match (self.budget_ms, self.budget_x, scene_ms, scene_x) {
            (Some(ms), ..) => BudgetSpec::Ms(ms),
            (None, Some(x), ..) => BudgetSpec::SeedFrames(x),
            (None, None, Some(ms), _) => BudgetSpec::Ms(ms),
            (None, None, None, x) => BudgetSpec::SeedFrames(x.unwrap_or(1.5)),
        };
        let value = match spec {
            BudgetSpec::Ms(v) | BudgetSpec::SeedFrames(v) => v,
        };
        if !(value.is_finite() && value > 0.0) {
            bail!("the budget must be a positive number, not {value}");
        }
        Ok(Some(spec))
    }

    /// The choice for `session`'s pipeline and scene at `size` with the user's `sets`.
    pub fn choose(
        &self,
        session: &Session,
        size: (u32, u32),
        sets: &[String],
        budget: BudgetSpec,
    ) -> Result<AutoChoice> {
        let seed = seed_session(session)?;
        choose_effects(session, &seed, size, sets, budget, self.calibration_frames)
    }
}

/// The `effects:` setting of the pipeline file at `path` (composed with what it extends).
pub fn pipeline_setting(path: &Path) -> Result<EffectsSetting> {
    let loaded = bounce_graph::load(path).map_err(|e| anyhow::anyhow!("{e}"))?;
    Ok(loaded.pipeline.effects)
}

/// A session on the seed's pipeline (pipelines/rsm.ron), which the estimates render small, on
/// `session`'s device and scene.
pub fn seed_session(session: &Session) -> Result<Session> {
    let seed_path = crate::load::existing(Path::new("pipelines/rsm.ron"));
    Session::with_gpu(session.gpu.clone(), &seed_path, session.scene.clone())
}

/// The running choice as JSON, for `--report`: the latest choice's record, the estimates made
/// again as the scene moved and the switches.
pub fn record_running(running: &Running, first: &AutoChoice, device: &str) -> Value {
    let mut value = record(&running.auto, device);
    let config = |c: Config| json!({"rsm.occlusion": c.occlusion, "rsm.bounces": c.bounces});
    let worth = &first.choice.worth;
    value["first"] = json!({
        "rsm.occlusion": first.choice.config.occlusion,
        "rsm.bounces": first.choice.config.bounces,
        "blocked_share": worth.blocked.value,
        "bounce_relative_to_first": worth.powers.relative.iter().map(|r| r.value).collect::<Vec<_>>(),
    });
    value["estimated_again"] = running
        .estimates
        .iter()
        .map(|e| {
            json!({
                "time": e.time,
                "blocked_share": e.worth.blocked.value,
                "bounce_relative_to_first": e.worth.powers.relative.iter().map(|r| r.value).collect::<Vec<_>>(),
                "chosen": config(e.config),
            })
        })
        .collect();
    value["switches"] = running
        .switches
        .iter()
        .map(|s| json!({"time": s.time, "from": config(s.from), "to": config(s.to)}))
        .collect();
    value
}

/// The chosen `--set` values followed by the user's (which win).
pub fn sets_with(auto: &AutoChoice, sets: &[String]) -> Vec<String> {
    let mut all: Vec<String> = auto.choice.config.sets().to_vec();
    all.extend(sets.iter().cloned());
    all
}

/// The explanation: the budget and what was measured, then one line per effect.
pub fn explain(auto: &AutoChoice, device: &str) -> Vec<String> {
    let c = &auto.choice;
    let frame = c.frame_ms(c.config).unwrap_or(f64::NAN);
    let budget = match auto.seed_ms {
        Some(seed) => format!(
            "{:.0} ms ({} the seed's frame of {seed:.1} ms)",
            c.budget.ms, c.budget.label
        ),
        None => format!("{:.0} ms", c.budget.ms),
    };
    let noise = match auto.timings.noise {
        Some(n) => format!("timing noise +/-{:.0}%", 100.0 * n),
        None => "one frame each: timing noise not measured".to_owned(),
    };
    let mut lines = vec![
        format!("effects: auto on {device}: budget {budget}; chosen frame {frame:.1} ms"),
        format!(
            "  estimated in {:.0} ms, {} configurations timed in {:.0} ms ({noise})",
            auto.estimate_ms,
            c.candidates.len(),
            auto.timings.ms,
        ),
    ];
    if c.over_budget {
        lines.push(
            "  no allowed configuration fits the budget: the fewest effects are on".to_owned(),
        );
    }
    lines.extend(c.explain().into_iter().map(|l| format!("  {l}")));
    lines
}

/// The choice as JSON, for `--report`.
pub fn record(auto: &AutoChoice, device: &str) -> Value {
    let c = &auto.choice;
    let estimate = |e: bounce_effects::Estimate| json!({"value": e.value, "std_error": e.std_error, "samples": e.samples});
    json!({
        "device": device,
        "budget_ms": c.budget.ms,
        "budget": c.budget.label,
        "seed_ms": auto.seed_ms,
        "chosen": {"rsm.occlusion": c.config.occlusion, "rsm.bounces": c.config.bounces},
        "over_budget": c.over_budget,
        "blocked_share": estimate(c.worth.blocked),
        "bounce_relative_to_first": c.worth.powers.relative.iter().map(|e| estimate(*e)).collect::<Vec<_>>(),
        "frame_ms": c.candidates.iter().map(|k| json!({
            "rsm.occlusion": k.config.occlusion, "rsm.bounces": k.config.bounces, "ms": k.frame_ms,
            "error": c.worth.error(k.config),
        })).collect::<Vec<_>>(),
        "timing_noise": auto.timings.noise,
        "explanation": c.explain(),
    })
}
