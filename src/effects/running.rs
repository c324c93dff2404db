//! `--effects auto` while the scene moves: the estimates made again whenever a light or an
//! object has moved far since the last ones, the configurations' frame times kept from the
//! first calibration, and each new choice made through the hysteresis from the one before
//! (docs/effects.md#while-the-scene-moves).

use super::{AutoChoice, EstimateOptions, estimate};
use anyhow::{Context, Result};
use bounce_effects::{Config, Hysteresis, Tracker, Worth, choose};
use bounce_scene::{Light, Scene, glam::Vec3};
use bounce_session::session::Session;

/// A marker may move this share of the scene's bounds' diagonal before the estimates are made
/// again: the small frame the estimates read has 64 pixels across, so a tenth of the scene is a
/// few of its pixels' worth of change, and the estimates cost 0.3 to 1 s on lavapipe.
pub const MOVED_FAR: f32 = 0.1;

/// A new choice must be better than the previous one by this share of the light to replace it
/// (the estimates' own standard errors are about 0.01; the hysteresis test of bounce-effects
/// flickers at 0 and switches once at 0.05).
pub const MARGIN: f64 = 0.05;

/// Where the lights and objects stand, as points: a light's position, and for a light with a
/// direction the point `reach` away along it (so that turning a sun by an angle `a` moves it by
/// about `a reach`); an object's origin, and the points `reach` along its x and y axes (its
/// turns; a change of scale alone is not a move).
pub fn markers(scene: &Scene, reach: f32) -> Vec<Vec3> {
    let mut points = Vec::new();
    for light in &scene.lights {
        match light {
            Light::Directional(l) => points.push(l.direction.normalize_or_zero() * reach),
            Light::Spot(l) => {
                points.push(l.position);
                points.push(l.position + l.direction.normalize_or_zero() * reach);
            }
            Light::Point(l) => points.push(l.position),
        }
    }
    for t in scene.object_transforms() {
        points.push(t.translation);
        points.push(t.translation + t.rotation * Vec3::X * reach);
        points.push(t.translation + t.rotation * Vec3::Y * reach);
    }
    points
}

/// The diagonal of the scene's bounds as they stand (1 for an empty scene).
fn diagonal(scene: &Scene) -> f32 {
    scene
        .bounds
        .map_or(1.0, |b| (b.max - b.min).length().max(f32::MIN_POSITIVE))
}

/// The estimates made again as the scene moved, and what was chosen from them.
#[derive(Debug, Clone, PartialEq)]
pub struct Estimated {
    /// The scene's time.
    pub time: f32,
    pub worth: Worth,
    pub config: Config,
}

/// One change of the choice while the scene moved.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Switch {
    /// The scene's time when the new estimates were made.
    pub time: f32,
    pub from: Config,
    pub to: Config,
}

/// The running choice: the latest, what it was chosen from, and what changed.
pub struct Running {
    pub auto: AutoChoice,
    tracker: Tracker,
    /// The markers' reach: the scene's diagonal when the choice started (the bounds change as
    /// objects move; the markers must not move with them).
    reach: f32,
    /// The estimates made since the first (each after a far move).
    pub estimates: Vec<Estimated>,
    pub switches: Vec<Switch>,
}

impl Running {
    /// Starts from the first choice, estimated on `scene` as it stands.
    pub fn new(auto: AutoChoice, scene: &Scene) -> Self {
        let reach = diagonal(scene);
        let mut tracker = Tracker::new(MOVED_FAR * reach);
        tracker.mark(markers(scene, reach));
        Self {
            auto,
            tracker,
            reach,
            estimates: Vec::new(),
            switches: Vec::new(),
        }
    }

    pub fn config(&self) -> Config {
        self.auto.choice.config
    }

    /// After `scene` moved: if a light or object is far from where the last estimates were
    /// made, estimates again on `seed` (its scene replaced by `scene`) for a frame of `aspect`
    /// and chooses through the hysteresis from the current choice, within the same budget and
    /// from the same measured frame times. Whether the choice changed.
    pub fn update(&mut self, scene: &Scene, seed: &mut Session, aspect: f64) -> Result<bool> {
        let at = markers(scene, self.reach);
        if !self.tracker.moved_far(&at) {
            return Ok(false);
        }
        seed.scene = scene.clone();
        let (worth, ms) = estimate(seed, aspect, &EstimateOptions::default())?;
        let previous = self.auto.choice.clone();
        let hysteresis = Hysteresis {
            previous: Some(previous.config),
            margin: MARGIN,
            cost_slack: self.auto.timings.noise.unwrap_or(0.0),
        };
        let choice = choose(
            &worth,
            &previous.candidates,
            previous.budget,
            previous.fixed,
            hysteresis,
        )
        .context("--effects auto: no configuration agrees with the --set values")?;
        self.tracker.mark(at);
        self.estimates.push(Estimated {
            time: scene.time,
            worth: worth.clone(),
            config: choice.config,
        });
        self.auto.estimate_ms = ms;
        let changed = choice.config != previous.config;
        if changed {
            self.switches.push(Switch {
                time: scene.time,
                from: previous.config,
                to: choice.config,
            });
        }
        self.auto.choice = choice;
        Ok(changed)
    }
}
