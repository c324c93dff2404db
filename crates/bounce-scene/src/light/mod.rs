//! Lights, and the light-space views their shadow maps / RSMs are rendered from.
//!
//! - [`directional`]: [`DirectionalLight`] and its orthographic [`LightView`];
//! - [`spot`]: [`SpotLight`], its falloff and its [`PerspectiveLightView`];
//! - [`point`]: [`PointLight`] and its six-face [`CubeLightView`] ([`cube`]);
//! - [`perspective`]: what the perspective views share (depth fitting, texel solid angle);
//! - [`names`]: the names lights get in a scene, which become parts of pass and texture names;
//! - [`motion`]: how an animation moves a light ([`AnimatedLight`]).

mod cube;
mod directional;
mod motion;
mod names;
mod perspective;
mod point;
mod spot;

use glam::Vec3;
use serde::{Deserialize, Serialize};

use crate::bounds::Bounds;
use crate::error::SceneError;
use crate::object::file::AnimationFile;

pub use cube::{CubeLightView, cube_face_uv};
pub use directional::{DirectionalLight, LightView};
pub use motion::AnimatedLight;
pub use names::{assign_light_names, default_light_names, is_valid_light_name};
pub use perspective::{PerspectiveLightView, perspective_texel_solid_angle};
pub use point::PointLight;
pub use spot::{SpotLight, spot_falloff};

/// An enum from the start: the pipeline culls by kind and compiles its passes per light.
///
/// In RON a light is written as a struct variant, `Directional(direction: .., irradiance: ..)`,
/// which plain RON reads without extensions (a newtype variant would need
/// `Directional((direction: ..))` or the `unwrap_variant_newtypes` extension, which in turn breaks
/// `Some((..))`). Hence the serde representation below instead of deriving on `Light`.
///
/// Not `Copy`: every light carries its name.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "LightRepr", into = "LightRepr")]
pub enum Light {
    Directional(DirectionalLight),
    Spot(SpotLight),
    Point(PointLight),
}

/// The kinds of light: the graph's type (its templates instantiate per kind), so scene, graph
/// and GPU name a kind with one type.
pub use bounce_graph::LightKind;

/// The RON shape of a light: struct variants, `name` and `indirect` optional in each.
#[derive(Serialize, Deserialize)]
#[serde(rename = "Light", deny_unknown_fields)]
enum LightRepr {
    Directional {
        #[serde(default, skip_serializing_if = "Option::is_none")]
        name: Option<String>,
        direction: Vec3,
        irradiance: Vec3,
        #[serde(default = "yes")]
        indirect: bool,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        animation: Option<AnimationFile>,
    },
    Spot {
        #[serde(default, skip_serializing_if = "Option::is_none")]
        name: Option<String>,
        position: Vec3,
        direction: Vec3,
        intensity: Vec3,
        outer_angle_degrees: f32,
        inner_angle_degrees: f32,
        #[serde(default = "yes")]
        indirect: bool,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        animation: Option<AnimationFile>,
    },
    Point {
        #[serde(default, skip_serializing_if = "Option::is_none")]
        name: Option<String>,
        position: Vec3,
        intensity: Vec3,
        #[serde(default = "yes")]
        indirect: bool,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        animation: Option<AnimationFile>,
    },
}

/// A light of a scene file with its animation, if it has one: the same RON struct variant as a
/// [`Light`], with an `animation:` field (the animations objects take; [`motion`] says how each
/// moves a light).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(from = "LightRepr", into = "LightRepr")]
pub struct LightFile {
    pub light: Light,
    pub animation: Option<AnimationFile>,
}

impl From<LightRepr> for LightFile {
    fn from(repr: LightRepr) -> Self {
        let (light, animation) = split(repr);
        LightFile { light, animation }
    }
}

impl From<LightFile> for LightRepr {
    fn from(file: LightFile) -> Self {
        join(file.light, file.animation)
    }
}

/// A bare light has no animation: one belongs to a light of a scene file ([`LightFile`]).
impl TryFrom<LightRepr> for Light {
    type Error = &'static str;

    fn try_from(repr: LightRepr) -> Result<Self, Self::Error> {
        match split(repr) {
            (light, None) => Ok(light),
            (_, Some(_)) => Err("an animation belongs to a light of a scene file's `lights`"),
        }
    }
}

impl From<Light> for LightRepr {
    fn from(light: Light) -> Self {
        join(light, None)
    }
}

fn split(repr: LightRepr) -> (Light, Option<AnimationFile>) {
    match repr {
        LightRepr::Directional {
            name,
            direction,
            irradiance,
            indirect,
            animation,
        } => (
            Light::Directional(DirectionalLight {
                name,
                direction,
                irradiance,
                indirect,
            }),
            animation,
        ),
        LightRepr::Spot {
            name,
            position,
            direction,
            intensity,
            outer_angle_degrees,
            inner_angle_degrees,
            indirect,
            animation,
        } => (
            Light::Spot(SpotLight {
                name,
                position,
                direction,
                intensity,
                outer_angle_degrees,
                inner_angle_degrees,
                indirect,
            }),
            animation,
        ),
        LightRepr::Point {
            name,
            position,
            intensity,
            indirect,
            animation,
        } => (
            Light::Point(PointLight {
                name,
                position,
                intensity,
                indirect,
            }),
            animation,
        ),
    }
}

fn join(light: Light, animation: Option<AnimationFile>) -> LightRepr {
    match light {
        Light::Directional(d) => LightRepr::Directional {
            name: d.name,
            direction: d.direction,
            irradiance: d.irradiance,
            indirect: d.indirect,
            animation,
        },
        Light::Spot(s) => LightRepr::Spot {
            name: s.name,
            position: s.position,
            direction: s.direction,
            intensity: s.intensity,
            outer_angle_degrees: s.outer_angle_degrees,
            inner_angle_degrees: s.inner_angle_degrees,
            indirect: s.indirect,
            animation,
        },
        Light::Point(p) => LightRepr::Point {
            name: p.name,
            position: p.position,
            intensity: p.intensity,
            indirect: p.indirect,
            animation,
        },
    }
}

impl Light {
    pub fn kind(&self) -> LightKind {
        match self {
            Light::Directional(_) => LightKind::Directional,
            Light::Spot(_) => LightKind::Spot,
            Light::Point(_) => LightKind::Point,
        }
    }

    /// The scene-feature name the pipeline's conditions test for.
    pub fn feature(&self) -> &'static str {
        self.kind().feature()
    }

    /// The light's name. Every light of a loaded [`crate::Scene`] has one (given in the file or
    /// assigned by [`assign_light_names`]); a light built in code without one answers with its
    /// kind (`"spot"`), which is not unique: use [`crate::Scene::light_instances`] for names that
    /// are.
    pub fn name(&self) -> &str {
        self.name_option().unwrap_or(self.kind().as_str())
    }

    /// The name as written (or assigned), `None` when it has none yet.
    pub fn name_option(&self) -> Option<&str> {
        match self {
            Light::Directional(l) => l.name.as_deref(),
            Light::Spot(l) => l.name.as_deref(),
            Light::Point(l) => l.name.as_deref(),
        }
    }

    pub fn set_name(&mut self, name: String) {
        let slot = match self {
            Light::Directional(l) => &mut l.name,
            Light::Spot(l) => &mut l.name,
            Light::Point(l) => &mut l.name,
        };
        *slot = Some(name);
    }

    /// Whether the light takes part in the indirect (RSM) bounce; `false`: shadows and direct
    /// light only.
    pub fn indirect(&self) -> bool {
        match self {
            Light::Directional(l) => l.indirect,
            Light::Spot(l) => l.indirect,
            Light::Point(l) => l.indirect,
        }
    }

    /// Checks the light's values (not its name: names are checked against the other lights of
    /// the scene, by [`assign_light_names`]).
    pub fn validate(&self) -> Result<(), SceneError> {
        match self {
            Light::Directional(light) => light.validate(),
            Light::Spot(light) => light.validate(),
            Light::Point(light) => light.validate(),
        }
    }

    /// The same light with unit directions, so shaders need not normalise. Directions that
    /// cannot be normalised are left as they are (validation rejects them).
    pub fn normalised(mut self) -> Light {
        match &mut self {
            Light::Directional(d) => d.direction = d.direction.normalize_or(d.direction),
            Light::Spot(s) => s.direction = s.direction.normalize_or(s.direction),
            Light::Point(_) => {}
        }
        self
    }
}

fn yes() -> bool {
    true
}

/// The unit vector along `direction`, or an error naming it when it has none.
fn unit_direction(direction: Vec3) -> Result<Vec3, SceneError> {
    direction
        .try_normalize()
        .filter(|d| d.is_finite())
        .ok_or_else(|| {
            SceneError::InvalidLight(format!("direction {direction} must be finite and non-zero"))
        })
}

/// `what` (an intensity or irradiance) must be finite and non-negative in every channel.
fn non_negative(what: &str, value: Vec3) -> Result<(), SceneError> {
    if value.is_finite() && value.min_element() >= 0.0 {
        Ok(())
    } else {
        Err(SceneError::InvalidLight(format!(
            "{what} {value} must be finite and non-negative"
        )))
    }
}

fn finite_position(position: Vec3) -> Result<(), SceneError> {
    if position.is_finite() {
        Ok(())
    } else {
        Err(SceneError::InvalidLight(format!(
            "position {position} must be finite"
        )))
    }
}

/// The scene's diagonal, the length every light-space distance is a multiple of; an error for
/// bounds no view can be fitted to.
fn scene_scale(bounds: &Bounds) -> Result<f32, SceneError> {
    if !bounds.is_finite() {
        return Err(SceneError::LightFit("the scene bounds are not finite"));
    }
    let diagonal = bounds.diagonal();
    if diagonal.is_infinite() {
        // Finite coordinates whose extent squared overflows (beyond about 1e19).
        return Err(SceneError::LightFit(
            "the scene is too large for f32 light-space math",
        ));
    }
    if diagonal.is_nan() || diagonal <= 0.0 {
        return Err(SceneError::LightFit("the scene bounds have no size"));
    }
    Ok(diagonal)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kinds_name_their_features_and_prefixes() {
        let names: Vec<_> = LightKind::ALL.iter().map(|k| k.as_str()).collect();
        assert_eq!(names, ["directional", "spot", "point"]);
        let features: Vec<_> = LightKind::ALL.iter().map(|k| k.feature()).collect();
        assert_eq!(features, ["directional_light", "spot_light", "point_light"]);
        // Every feature a light can have is one the scene advertises.
        for feature in features {
            assert!(crate::FEATURE_VOCABULARY.contains(&feature), "{feature}");
        }
    }

    #[test]
    fn accessors_see_through_the_variant() {
        let mut light = Light::Point(PointLight {
            name: None,
            position: Vec3::ZERO,
            intensity: Vec3::ONE,
            indirect: false,
        });
        assert_eq!(light.kind(), LightKind::Point);
        assert_eq!(light.name(), "point", "unnamed: the kind");
        assert_eq!(light.name_option(), None);
        assert!(!light.indirect());
        light.set_name("bulb".into());
        assert_eq!(light.name(), "bulb");
    }

    #[test]
    fn normalising_keeps_everything_but_the_length() {
        let spot = SpotLight {
            direction: Vec3::new(0.0, -3.0, 4.0),
            ..SpotLight::example()
        };
        let Light::Spot(n) = Light::Spot(spot.clone()).normalised() else {
            panic!("the kind changed");
        };
        assert!((n.direction - Vec3::new(0.0, -0.6, 0.8)).length() < 1e-6);
        assert_eq!(n.position, spot.position);
        assert_eq!(n.outer_angle_degrees, spot.outer_angle_degrees);
    }
}
