//! The scene's lights in the panel's terms: one set of controls per light, of its kind. Lights
//! are scene state, not pipeline parameters; the panel edits whichever light is selected.

use bounce_scene::glam::Vec3;
use bounce_scene::{DirectionalLight, Light, PointLight, SpotLight};

/// Where a direction points, as the panel shows it: azimuth about +Y (0: towards +Z) and
/// elevation (90: straight up), degrees.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Aim {
    pub yaw_deg: f32,
    pub pitch_deg: f32,
}

impl Aim {
    pub fn from_direction(d: Vec3) -> Aim {
        let d = d.normalize_or(Vec3::Y);
        Aim {
            yaw_deg: d.x.atan2(d.z).to_degrees(),
            pitch_deg: d.y.clamp(-1.0, 1.0).asin().to_degrees(),
        }
    }

    pub fn direction(&self) -> Vec3 {
        let (sy, cy) = self.yaw_deg.to_radians().sin_cos();
        let (sp, cp) = self.pitch_deg.clamp(-90.0, 90.0).to_radians().sin_cos();
        Vec3::new(cp * sy, sp, cp * cy)
    }
}

/// A light's colour and strength: `value = colour * intensity`, so the intensity slider keeps
/// the colour and the colour picker keeps the strength.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Strength {
    pub colour: [f32; 3],
    pub intensity: f32,
}

impl Strength {
    fn from_value(value: Vec3) -> Strength {
        let intensity = value.max_element().max(0.0);
        let colour = if intensity > 0.0 {
            (value / intensity).to_array()
        } else {
            [1.0; 3]
        };
        Strength { colour, intensity }
    }

    /// The value, with the intensity clamped to `0..=max` (a NaN is 0).
    fn value(&self, max: f32) -> Vec3 {
        let colour = Vec3::from(self.colour).clamp(Vec3::ZERO, Vec3::ONE);
        let intensity = if self.intensity.is_finite() {
            self.intensity.clamp(0.0, max)
        } else {
            0.0
        };
        colour * intensity
    }
}

/// The controls of one light, by kind.
#[derive(Debug, Clone, PartialEq)]
pub enum LightEdit {
    /// `towards`: where the light comes from (the opposite of its travel direction).
    Directional {
        towards: Aim,
        strength: Strength,
    },
    /// `aim`: the direction the lamp points (its axis).
    Spot {
        position: Vec3,
        aim: Aim,
        strength: Strength,
        outer_deg: f32,
        inner_deg: f32,
    },
    Point {
        position: Vec3,
        strength: Strength,
    },
}

impl LightEdit {
    /// Irradiance of a directional light, W/m².
    pub const MAX_IRRADIANCE: f32 = 100.0;
    /// Intensity of a spot or point light, W/sr in scene units (1e7 is 40 W/m² at 500 mm).
    pub const MAX_INTENSITY: f32 = 1.0e7;
    /// A spot's cone half-angle stays inside the open interval (0, 90) the scene accepts.
    pub const MIN_CONE_DEG: f32 = 0.5;
    pub const MAX_CONE_DEG: f32 = 89.0;

    pub fn from_light(light: &Light) -> LightEdit {
        match light {
            Light::Directional(d) => LightEdit::Directional {
                towards: Aim::from_direction(-d.direction),
                strength: Strength::from_value(d.irradiance),
            },
            Light::Spot(s) => LightEdit::Spot {
                position: s.position,
                aim: Aim::from_direction(s.direction),
                strength: Strength::from_value(s.intensity),
                outer_deg: s.outer_angle_degrees,
                inner_deg: s.inner_angle_degrees,
            },
            Light::Point(p) => LightEdit::Point {
                position: p.position,
                strength: Strength::from_value(p.intensity),
            },
        }
    }

    /// Sets the aim a scripted step gives (`light=NAME:yaw,pitch`): where a sun comes from, where
    /// a spot points; false for a point light, which has none.
    pub fn set_aim(&mut self, yaw_deg: f32, pitch_deg: f32) -> bool {
        let aim = Aim { yaw_deg, pitch_deg };
        match self {
            LightEdit::Directional { towards, .. } => *towards = aim,
            LightEdit::Spot { aim: a, .. } => *a = aim,
            LightEdit::Point { .. } => return false,
        }
        true
    }

    /// Sets the position a scripted step gives (`light=NAME:x,y,z`); false for a sun, which has
    /// none.
    pub fn set_position(&mut self, to: Vec3) -> bool {
        match self {
            LightEdit::Spot { position, .. } | LightEdit::Point { position, .. } => *position = to,
            LightEdit::Directional { .. } => return false,
        }
        true
    }

    /// Writes the controls into `light` if the kinds agree; values the scene would reject
    /// (non-finite positions, cones out of range) leave the light's as they are.
    pub fn apply(&self, light: &mut Light) {
        match (self, light) {
            (LightEdit::Directional { towards, strength }, Light::Directional(d)) => {
                apply_directional(towards, strength, d)
            }
            (
                LightEdit::Spot {
                    position,
                    aim,
                    strength,
                    outer_deg,
                    inner_deg,
                },
                Light::Spot(s),
            ) => apply_spot(*position, aim, strength, (*outer_deg, *inner_deg), s),
            (LightEdit::Point { position, strength }, Light::Point(p)) => {
                apply_point(*position, strength, p)
            }
            _ => {}
        }
    }
}

fn apply_directional(towards: &Aim, strength: &Strength, light: &mut DirectionalLight) {
    let direction = -towards.direction();
    if direction.is_finite() {
        light.direction = direction;
    }
    light.irradiance = strength.value(LightEdit::MAX_IRRADIANCE);
}

fn apply_spot(
    position: Vec3,
    aim: &Aim,
    strength: &Strength,
    (outer, inner): (f32, f32),
    light: &mut SpotLight,
) {
    if position.is_finite() {
        light.position = position;
    }
    let direction = aim.direction();
    if direction.is_finite() {
        light.direction = direction;
    }
    light.intensity = strength.value(LightEdit::MAX_INTENSITY);
    if outer.is_finite() && inner.is_finite() {
        let outer = outer.clamp(LightEdit::MIN_CONE_DEG, LightEdit::MAX_CONE_DEG);
        light.outer_angle_degrees = outer;
        light.inner_angle_degrees = inner.clamp(0.0, outer);
    }
}

fn apply_point(position: Vec3, strength: &Strength, light: &mut PointLight) {
    if position.is_finite() {
        light.position = position;
    }
    light.intensity = strength.value(LightEdit::MAX_INTENSITY);
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spot() -> Light {
        Light::Spot(SpotLight {
            name: Some("lamp".to_owned()),
            position: Vec3::new(300.0, 540.0, 60.0),
            direction: Vec3::new(0.3, -1.0, 0.6).normalize(),
            intensity: Vec3::new(250000.0, 200000.0, 100000.0),
            outer_angle_degrees: 55.0,
            inner_angle_degrees: 30.0,
            indirect: true,
        })
    }

    #[test]
    fn every_kind_round_trips() {
        let lights = [
            Light::Directional(DirectionalLight {
                name: None,
                direction: Vec3::new(0.3, -1.0, 0.2).normalize(),
                irradiance: Vec3::new(2.0, 1.0, 0.5),
                indirect: true,
            }),
            spot(),
            Light::Point(PointLight {
                name: Some("bulb".to_owned()),
                position: Vec3::new(278.0, 480.0, 150.0),
                intensity: Vec3::splat(200000.0),
                indirect: false,
            }),
        ];
        for light in lights {
            let mut back = light.clone();
            LightEdit::from_light(&light).apply(&mut back);
            match (&light, &back) {
                (Light::Directional(a), Light::Directional(b)) => {
                    assert!((a.direction - b.direction).length() < 1e-5);
                    assert!((a.irradiance - b.irradiance).length() < 1e-5);
                }
                (Light::Spot(a), Light::Spot(b)) => {
                    assert!((a.direction - b.direction).length() < 1e-5);
                    assert!((a.intensity - b.intensity).length() < 1e-1);
                    assert_eq!(a.position, b.position);
                    assert_eq!(a.outer_angle_degrees, b.outer_angle_degrees);
                    assert_eq!(a.inner_angle_degrees, b.inner_angle_degrees);
                }
                (Light::Point(a), Light::Point(b)) => {
                    assert_eq!(a.position, b.position);
                    assert!((a.intensity - b.intensity).length() < 1e-1);
                    assert!(!b.indirect, "the flag is the scene's, not the panel's");
                }
                _ => panic!("the kind changed"),
            }
        }
    }

    #[test]
    fn values_the_scene_would_reject_are_not_written() {
        let mut light = spot();
        let before = light.clone();
        let LightEdit::Spot { .. } = LightEdit::from_light(&light) else {
            panic!("a spot");
        };
        LightEdit::Spot {
            position: Vec3::new(f32::NAN, 0.0, 0.0),
            aim: Aim {
                yaw_deg: f32::NAN,
                pitch_deg: 0.0,
            },
            strength: Strength {
                colour: [1.0; 3],
                intensity: f32::INFINITY,
            },
            outer_deg: 120.0,
            inner_deg: 200.0,
        }
        .apply(&mut light);
        let (Light::Spot(a), Light::Spot(b)) = (&before, &light) else {
            panic!("a spot");
        };
        assert_eq!(a.position, b.position);
        assert_eq!(a.direction, b.direction);
        assert_eq!(b.intensity, Vec3::ZERO, "an infinite intensity is none");
        assert_eq!(b.outer_angle_degrees, LightEdit::MAX_CONE_DEG);
        assert_eq!(b.inner_angle_degrees, b.outer_angle_degrees);
        assert!(light.validate().is_ok(), "{light:?}");
    }
}
