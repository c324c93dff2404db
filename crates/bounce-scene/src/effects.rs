//! A scene file's `effects:`: how the pipelines' optional effects (VPL visibility, further
//! bounces) are chosen for it (docs/effects.md). `Auto(budget_x: 2.5)` or `Auto(budget_ms: 400)`
//! asks for `--effects auto` with that budget; `Manual` (the default) leaves them to the
//! pipeline and `--set`. The command line's own `--effects` and budget flags win.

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
    /// Refuses both budgets at once and a budget that is not a positive number.
    pub fn validate(&self) -> Result<(), String> {
        let EffectsSetting::Auto {
            budget_x,
            budget_ms,
        } = *self
        else {
            return Ok(());
        };
        if budget_x.is_some() && budget_ms.is_some() {
            return Err("effects: give budget_x or budget_ms, not both".to_owned());
        }
        match budget_x.or(budget_ms) {
            Some(v) if !(v.is_finite() && v > 0.0) => Err(format!(
                "effects: the budget must be a positive number, not {v}"
            )),
            _ => Ok(()),
        }
    }
}
