//! The panel's Effects section: `--effects auto` in the viewer (docs/effects.md). The
//! estimates and the calibration live in the bounce binary (they read back a small frame of the
//! seed's pipeline and time every configuration); the viewer asks for them through
//! [`AutoEffects`], applies the choice to `rsm.occlusion` and `rsm.bounces`, and shows why.
//!
//! A value of either that the user set (`--set`, or the parameter's own widget after auto
//! applied its value) wins, as `--set` does on the command line: auto chooses again among the
//! configurations that agree with it.

use anyhow::Result;
use bounce_graph::{OrderedMap, ParamValues, Parameter};
use bounce_session::session::Session;

/// The two parameters auto chooses.
pub const CHOSEN: [&str; 2] = ["rsm.occlusion", "rsm.bounces"];

/// What auto chose, and why, line by line.
#[derive(Debug, Clone, PartialEq)]
pub struct EffectsChoice {
    pub occlusion: bool,
    pub bounces: u32,
    /// The explanation: the budget and what was measured, then per effect its share, cost,
    /// on or off and the reason.
    pub lines: Vec<String>,
}

/// The estimates and the choice, as the bounce binary makes them.
pub trait AutoEffects {
    /// Estimates on `session`'s scene, times each configuration that agrees with `sets` (the
    /// viewer's other parameters and the user's explicit values of [`CHOSEN`]) at `size`, and
    /// chooses within `budget_x` seed frames.
    fn choose(
        &mut self,
        session: &Session,
        size: (u32, u32),
        sets: &[String],
        budget_x: f64,
    ) -> Result<EffectsChoice>;

    /// The scene moved: if a light or an object moved far since the last estimates, estimates
    /// again and chooses through the hysteresis (the frame times kept); `None` if it did not.
    fn update(&mut self, session: &Session, size: (u32, u32)) -> Result<Option<EffectsChoice>>;
}

/// The Effects section's state.
pub struct EffectsState {
    hook: Option<Box<dyn AutoEffects>>,
    pub auto: bool,
    /// The budget, in frames of the seed's pipeline (pipelines/rsm.ron) on this device.
    pub budget_x: f64,
    /// Choose (again) at the next frame: auto turned on, the budget or an explicit value changed.
    pending: bool,
    /// The values auto last wrote, to tell a user's change of the widgets from its own.
    applied: Option<(bool, u32)>,
    /// The user's explicit `name=value` of the parameters auto chooses.
    explicit: Vec<String>,
    pub last: Option<EffectsChoice>,
    pub error: Option<String>,
}

impl EffectsState {
    /// `sets`: the viewer's `--set` values (those of [`CHOSEN`] are explicit); `start`: the
    /// budget to start choosing with, if auto starts on.
    pub fn new(hook: Option<Box<dyn AutoEffects>>, sets: &[String], start: Option<f64>) -> Self {
        let explicit = sets
            .iter()
            .filter(|s| CHOSEN.contains(&s.split('=').next().unwrap_or("").trim()))
            .cloned()
            .collect();
        Self {
            auto: start.is_some() && hook.is_some(),
            pending: start.is_some(),
            budget_x: start.unwrap_or(2.5),
            hook,
            applied: None,
            explicit,
            last: None,
            error: None,
        }
    }

    pub fn available(&self) -> bool {
        self.hook.is_some()
    }

    /// Choose again at the next frame.
    pub fn request(&mut self) {
        self.pending = true;
    }

    /// One frame: notes a user's change of the chosen parameters' widgets (it becomes explicit
    /// and auto chooses again), chooses when asked or re-estimates when the scene moved far,
    /// and applies the choice to `params`. Whether it chose anything (for the scripted log).
    pub fn step(
        &mut self,
        session: &Session,
        size: (u32, u32),
        params: &mut ParamValues,
        decls: &OrderedMap<Parameter>,
    ) -> bool {
        let Some(hook) = self.hook.as_mut().filter(|_| self.auto) else {
            return false;
        };
        if let Some((occlusion, bounces)) = self.applied {
            let now = (params.bool(CHOSEN[0]), params.int(CHOSEN[1]));
            if now.0.is_some_and(|o| o != occlusion) {
                set_explicit(&mut self.explicit, CHOSEN[0], now.0.unwrap_or(occlusion));
                self.pending = true;
            }
            if now.1.is_some_and(|b| b != i64::from(bounces)) {
                set_explicit(&mut self.explicit, CHOSEN[1], now.1.unwrap_or(0));
                self.pending = true;
            }
        }
        let result = if self.pending {
            self.pending = false;
            let sets = other_sets(params, &self.explicit);
            hook.choose(session, size, &sets, self.budget_x).map(Some)
        } else {
            hook.update(session, size)
        };
        match result {
            Ok(Some(choice)) => {
                for s in [
                    format!("{}={}", CHOSEN[0], choice.occlusion),
                    format!("{}={}", CHOSEN[1], choice.bounces),
                ] {
                    if let Err(e) = params.set_assignment(decls, &s) {
                        self.error = Some(format!("{s}: {e}"));
                    }
                }
                self.applied = Some((choice.occlusion, choice.bounces));
                self.last = Some(choice);
                self.error = None;
                true
            }
            Ok(None) => false,
            Err(e) => {
                self.error = Some(format!("{e:#}"));
                self.auto = false;
                false
            }
        }
    }

    /// The section's widgets.
    pub fn ui(&mut self, ui: &mut egui::Ui) {
        if !self.available() {
            ui.label("auto: not available here");
            return;
        }
        if ui
            .checkbox(&mut self.auto, "Auto: estimate and choose")
            .changed()
            && self.auto
        {
            self.pending = true;
        }
        let slider = ui.add(
            egui::Slider::new(&mut self.budget_x, 1.0..=5.0)
                .step_by(0.1)
                // `--budget-x` may give more: typed or given values stay as they are.
                .clamping(egui::SliderClamping::Never)
                .text("Budget (seed frames)"),
        );
        // Each choice times every configuration (seconds on a software device): only once the
        // slider is let go.
        if self.auto && (slider.drag_stopped() || (slider.changed() && !slider.dragged())) {
            self.pending = true;
        }
        if !self.explicit.is_empty() {
            ui.horizontal(|ui| {
                ui.label(format!("set by you: {}", self.explicit.join(", ")));
                if ui.small_button("auto").clicked() {
                    self.explicit.clear();
                    self.pending = self.auto;
                }
            });
        }
        if let Some(e) = &self.error {
            ui.colored_label(egui::Color32::from_rgb(255, 140, 120), e);
        }
        if let Some(choice) = &self.last {
            for line in &choice.lines {
                ui.label(egui::RichText::new(line.trim()).small());
            }
        }
    }
}

fn set_explicit(explicit: &mut Vec<String>, name: &str, value: impl std::fmt::Display) {
    explicit.retain(|s| s.split('=').next().map(str::trim) != Some(name));
    explicit.push(format!("{name}={value}"));
}

/// The viewer's parameters as `--set` values, but for the chosen ones, which only the user's
/// explicit values fix.
fn other_sets(params: &ParamValues, explicit: &[String]) -> Vec<String> {
    params
        .iter()
        .filter(|(name, _)| !CHOSEN.contains(name))
        .map(|(name, value)| format!("{name}={value}"))
        .chain(explicit.iter().cloned())
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_explicit_value_replaces_the_last_of_its_name() {
        let mut e = vec!["rsm.bounces=2".to_owned()];
        set_explicit(&mut e, "rsm.bounces", 1);
        set_explicit(&mut e, "rsm.occlusion", true);
        assert_eq!(e, ["rsm.bounces=1", "rsm.occlusion=true"]);
        let state = EffectsState::new(None, &["rsm.occlusion=false".into(), "x=1".into()], None);
        assert_eq!(state.explicit, ["rsm.occlusion=false"]);
        assert!(!state.auto, "no estimates without the hook");
    }
}
