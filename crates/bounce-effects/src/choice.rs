//! The choice of effects within a frame budget: the configuration whose estimated error is least
//! among those whose measured frame fits, with a hysteresis against flicker.

use crate::{BouncePowers, Estimate};

/// One setting of the optional effects: `rsm.occlusion` and `rsm.bounces`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Config {
    pub occlusion: bool,
    pub bounces: u32,
}

impl Config {
    /// Every configuration of visibility on or off and 1 to `max_bounces` bounces.
    pub fn all(max_bounces: u32) -> Vec<Config> {
        [false, true]
            .into_iter()
            .flat_map(|occlusion| {
                (1..=max_bounces).map(move |bounces| Config { occlusion, bounces })
            })
            .collect()
    }

    /// The `--set` assignments that select it.
    pub fn sets(&self) -> [String; 2] {
        [
            format!("rsm.occlusion={}", self.occlusion),
            format!("rsm.bounces={}", self.bounces),
        ]
    }
}

/// What the estimates say the effects are worth on the scene.
#[derive(Debug, Clone, PartialEq)]
pub struct Worth {
    /// The share of the indirect light VPL visibility blocks ([`crate::blocked_share`]).
    pub blocked: Estimate,
    /// The further bounces' power against the first's ([`crate::bounce_powers`]).
    pub powers: BouncePowers,
    /// A share below this is not worth any cost: it changes less of the light than the
    /// converged image's own error (docs/effects.md).
    pub min_share: f64,
}

impl Worth {
    /// The share of the exact indirect light (visibility, every bounce estimated) that bounce
    /// `k` carries: `rho_k / (1 + sum_j rho_j)` with `rho_j = P_j / P_1`.
    pub fn bounce_share(&self, k: u32) -> f64 {
        let total = 1.0 + self.powers.relative.iter().map(|e| e.value).sum::<f64>();
        self.powers
            .relative_to_first(k)
            .map_or(0.0, |e| e.value / total)
    }

    fn counted(&self, share: f64) -> f64 {
        if share < self.min_share { 0.0 } else { share }
    }

    /// The estimated error of `config`: the shares of the light that what it leaves off
    /// changes, summed (visibility's blocked share, the bounces' shares beyond its count), each
    /// counted only from [`Worth::min_share`] on.
    pub fn error(&self, config: Config) -> f64 {
        let visibility = if config.occlusion {
            0.0
        } else {
            self.counted(self.blocked.value)
        };
        let max = self.powers.relative.len() as u32 + 1;
        let bounces: f64 = (config.bounces + 1..=max)
            .map(|k| self.counted(self.bounce_share(k)))
            .sum();
        visibility + bounces
    }

    /// Whether `config` pays for an effect whose share has fallen to under half of
    /// [`Worth::min_share`]: a previous choice that does is not kept (the half keeps a share
    /// that hovers at the threshold from flipping it).
    pub fn pays_for_nothing(&self, config: Config) -> bool {
        let floor = 0.5 * self.min_share;
        (config.occlusion && self.blocked.value < floor)
            || (2..=config.bounces).any(|k| self.bounce_share(k) < floor)
    }
}

/// How many effects `config` turns on: of equal estimated errors the fewest win, whatever
/// the timing noise says they cost.
fn effects_on(config: Config) -> u32 {
    u32::from(config.occlusion) + config.bounces
}

/// A configuration and its frame's measured time on this device.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Candidate {
    pub config: Config,
    pub frame_ms: f64,
}

/// Effects the user set explicitly (`--set`): they always win, and only configurations that
/// agree with them are considered.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Fixed {
    pub occlusion: Option<bool>,
    pub bounces: Option<u32>,
}

impl Fixed {
    pub fn allows(&self, c: Config) -> bool {
        self.occlusion.is_none_or(|o| o == c.occlusion)
            && self.bounces.is_none_or(|b| b == c.bounces)
    }
}

/// Against flicker while a light moves: the previous choice stays unless another is better by
/// more than `margin` (an absolute share of the light), and it stays affordable while its frame
/// is within `cost_slack` (relative) over the budget, the timing noise.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hysteresis {
    pub previous: Option<Config>,
    pub margin: f64,
    pub cost_slack: f64,
}

/// The budget in milliseconds, and how the user gave it (`2.0x`, `150 ms`).
#[derive(Debug, Clone, PartialEq)]
pub struct Budget {
    pub ms: f64,
    pub label: String,
}

/// What [`choose`] decided, with what it decided from.
#[derive(Debug, Clone, PartialEq)]
pub struct Choice {
    pub config: Config,
    pub worth: Worth,
    pub candidates: Vec<Candidate>,
    pub budget: Budget,
    pub fixed: Fixed,
    /// The previous choice was kept although another one scored better (hysteresis).
    pub kept_previous: bool,
    /// No allowed configuration fits the budget: the one with the fewest effects was taken.
    pub over_budget: bool,
}

impl Choice {
    pub fn frame_ms(&self, config: Config) -> Option<f64> {
        self.candidates
            .iter()
            .find(|c| c.config == config)
            .map(|c| c.frame_ms)
    }
}

/// The allowed candidate with the least estimated error among those within the budget (of
/// equal errors the one with the fewest effects, then the cheaper); the allowed one with the
/// fewest effects if none fits. With a previous choice, it is kept unless the best is better by
/// more than the hysteresis' margin, or it pays for an effect that no longer carries anything
/// ([`Worth::pays_for_nothing`]).
pub fn choose(
    worth: &Worth,
    candidates: &[Candidate],
    budget: Budget,
    fixed: Fixed,
    hysteresis: Hysteresis,
) -> Option<Choice> {
    let allowed: Vec<&Candidate> = candidates
        .iter()
        .filter(|c| fixed.allows(c.config))
        .collect();
    let better = |a: &&Candidate, b: &&Candidate| {
        let (ea, eb) = (worth.error(a.config), worth.error(b.config));
        ea.total_cmp(&eb)
            .then(effects_on(a.config).cmp(&effects_on(b.config)))
            .then(a.frame_ms.total_cmp(&b.frame_ms))
    };
    let within = allowed
        .iter()
        .filter(|c| c.frame_ms <= budget.ms)
        .min_by(|a, b| better(a, b));
    let over_budget = within.is_none();
    let best = match within {
        Some(c) => *c,
        // Nothing fits: the fewest effects, not the cheapest measured (timing noise can make an
        // effect look free).
        None => *allowed
            .iter()
            .min_by_key(|c| (c.config.occlusion, c.config.bounces))?,
    };
    let kept = hysteresis.previous.and_then(|p| {
        let prev = allowed.iter().find(|c| c.config == p)?;
        let affordable = prev.frame_ms <= budget.ms * (1.0 + hysteresis.cost_slack);
        let close = worth.error(p) <= worth.error(best.config) + hysteresis.margin;
        let useful = !worth.pays_for_nothing(p);
        (affordable && close && useful && !over_budget).then_some(prev.config)
    });
    Some(Choice {
        config: kept.unwrap_or(best.config),
        worth: worth.clone(),
        candidates: candidates.to_vec(),
        budget,
        fixed,
        kept_previous: kept.is_some_and(|k| k != best.config),
        over_budget,
    })
}
