//! `effects:` in a pipeline or a scene file: how a pipeline's optional effects (VPL visibility,
//! further bounces) are chosen (docs/effects.md). `Auto(budget_x: 2.5)` or `Auto(budget_ms: 400)`
//! asks for `--effects auto` with that budget; `Manual` (the default) leaves them to the
//! parameters' defaults and `--set`. The command line's own `--effects` and budget flags win over
//! the scene's setting, and the scene's over the pipeline's.

use serde::{Deserialize, Serialize};

#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum EffectsSetting {
    #[default]
    Manual,
    /// At most one of the budgets: a multiple of the seed's frame, or milliseconds per frame;
    /// neither leaves the command line's default (1.5 seed frames).
    Auto {
        #[serde(default, skip_serializing_if = "Option::is_none")]
        budget_x: Option<f64>,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        budget_ms: Option<f64>,
    },
}

impl EffectsSetting {
    /// This setting where it asks for automatic effects, else `base`'s: a scene's over its
    /// pipeline's.
    pub fn over(self, base: EffectsSetting) -> EffectsSetting {
        match self {
            EffectsSetting::Manual => base,
            auto => auto,
        }
    }

    /// Refuses both budgets at once and a budget that is not a positive number (the reason,
    /// for the caller to place after `effects:`).
    pub fn validate(&self) -> Result<(), String> {
        let EffectsSetting::Auto {
            budget_x,
            budget_ms,
        } = *self
        else {
            return Ok(());
        };
        if budget_x.is_some() && budget_ms.is_some() {
            return Err("give budget_x or budget_ms, not both".to_owned());
        }
        match budget_x.or(budget_ms) {
            Some(v) if !(v.is_finite() && v > 0.0) => {
                Err(format!("the budget must be a positive number, not {v}"))
            }
            _ => Ok(()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_scene_that_asks_wins_over_its_pipeline() {
        let pipeline = EffectsSetting::Auto {
            budget_x: Some(2.0),
            budget_ms: None,
        };
        let scene = EffectsSetting::Auto {
            budget_x: None,
            budget_ms: Some(50.0),
        };
        assert_eq!(scene.over(pipeline), scene);
        assert_eq!(EffectsSetting::Manual.over(pipeline), pipeline);
        assert_eq!(
            EffectsSetting::Manual.over(EffectsSetting::Manual),
            EffectsSetting::Manual
        );
    }
}
