//! `--effects auto` in the viewer: bounce-viewer's [`AutoEffects`] made of bounce::effects'
//! estimates, calibration and running choice (docs/effects.md#in-the-viewer).

use anyhow::Result;
use bounce::effects::running::Running;
use bounce::effects::{AutoChoice, BudgetSpec, choose_effects};
use bounce::session::Session;
use bounce_viewer::effects::{AutoEffects, EffectsChoice};

/// The running choice and the seed's session the estimates render on, once chosen.
pub struct ViewerEffects {
    calibration_frames: u32,
    state: Option<(Running, Session)>,
}

impl ViewerEffects {
    pub fn new(calibration_frames: u32) -> Self {
        Self {
            calibration_frames,
            state: None,
        }
    }
}

fn choice_of(auto: &AutoChoice, device: &str) -> EffectsChoice {
    EffectsChoice {
        occlusion: auto.choice.config.occlusion,
        bounces: auto.choice.config.bounces,
        lines: super::effects::explain(auto, device),
    }
}

impl AutoEffects for ViewerEffects {
    fn choose(
        &mut self,
        session: &Session,
        size: (u32, u32),
        sets: &[String],
        budget_x: f64,
    ) -> Result<EffectsChoice> {
        let mut seed = match self.state.take() {
            Some((_, seed)) => seed,
            None => super::effects::seed_session(session)?,
        };
        seed.scene = session.scene.clone();
        let budget = BudgetSpec::SeedFrames(budget_x);
        let auto = choose_effects(session, &seed, size, sets, budget, self.calibration_frames)?;
        let choice = choice_of(&auto, &session.gpu.description());
        self.state = Some((Running::new(auto, &session.scene), seed));
        Ok(choice)
    }

    fn update(&mut self, session: &Session, size: (u32, u32)) -> Result<Option<EffectsChoice>> {
        let Some((running, seed)) = &mut self.state else {
            return Ok(None);
        };
        let before = running.estimates.len();
        let aspect = f64::from(size.0) / f64::from(size.1.max(1));
        running.update(&session.scene, seed, aspect)?;
        Ok((running.estimates.len() > before)
            .then(|| choice_of(&running.auto, &session.gpu.description())))
    }
}
