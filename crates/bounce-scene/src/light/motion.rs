//! How an animation moves a light: the motions objects take ([`Animation`]), read as a light
//! can follow them. A motion's rotation turns the light's direction (a directional light's
//! travel, a spot's aim) about the light itself, and its translation moves a spot's or a point
//! light's position; a directional light has no position, so a translation leaves it as it is,
//! and a scale means nothing to a light.

use crate::object::{Animation, Transform};

use super::Light;

impl Light {
    /// The light moved by `motion` from where it stands (a direction stays unit length). No
    /// rotation leaves a direction as it is, bit for bit: a light that only travels keeps its
    /// aim's uniform bytes, so what depends on its aim alone does not rerun.
    pub fn moved_by(&self, motion: &Transform) -> Light {
        let turn = |d: glam::Vec3| {
            if motion.rotation == glam::Quat::IDENTITY {
                d
            } else {
                (motion.rotation * d).normalize()
            }
        };
        let mut light = self.clone();
        match &mut light {
            Light::Directional(l) => l.direction = turn(l.direction),
            Light::Spot(l) => {
                l.position += motion.translation;
                l.direction = turn(l.direction);
            }
            Light::Point(l) => l.position += motion.translation,
        }
        light
    }
}

/// A light of the scene with an animation: where it stands at rest (time 0 of its animation)
/// and how it moves from there.
#[derive(Clone, Debug, PartialEq)]
pub struct AnimatedLight {
    /// The light's place in [`crate::Scene::lights`].
    pub index: usize,
    pub rest: Light,
    pub animation: Animation,
}

impl AnimatedLight {
    /// The light at `t` seconds.
    pub fn at(&self, t: f32) -> Light {
        self.rest.moved_by(&self.animation.motion_at(t))
    }
}

#[cfg(test)]
mod tests {
    use glam::{Quat, Vec3};

    use super::*;
    use crate::light::{DirectionalLight, PointLight, SpotLight};

    fn sun() -> Light {
        Light::Directional(DirectionalLight {
            name: Some("sun".into()),
            direction: Vec3::new(1.0, -1.0, 0.0).normalize(),
            irradiance: Vec3::ONE,
            indirect: true,
        })
    }

    fn spot() -> Light {
        Light::Spot(SpotLight {
            name: None,
            position: Vec3::new(1.0, 5.0, 0.0),
            direction: Vec3::NEG_Y,
            intensity: Vec3::ONE,
            outer_angle_degrees: 40.0,
            inner_angle_degrees: 30.0,
            indirect: true,
        })
    }

    #[test]
    fn a_spin_turns_a_suns_direction_about_its_axis() {
        let spin = Animation::Spin {
            axis: Vec3::Y,
            degrees_per_second: 90.0,
        };
        let turning = AnimatedLight {
            index: 0,
            rest: sun(),
            animation: spin,
        };
        let Light::Directional(l) = turning.at(1.0) else {
            unreachable!()
        };
        let expected = Quat::from_rotation_y(90f32.to_radians()) * Vec3::new(1.0, -1.0, 0.0);
        assert!(
            l.direction.abs_diff_eq(expected.normalize(), 1e-5),
            "{}",
            l.direction
        );
        assert!((l.direction.length() - 1.0).abs() < 1e-6);
        assert_eq!(turning.at(0.0), sun(), "at rest at time 0");
    }

    #[test]
    fn a_translation_moves_a_spot_and_a_point_light_but_not_a_sun() {
        let motion = Transform {
            translation: Vec3::new(2.0, 0.0, -1.0),
            ..Transform::default()
        };
        let Light::Spot(s) = spot().moved_by(&motion) else {
            unreachable!()
        };
        assert_eq!(s.position, Vec3::new(3.0, 5.0, -1.0));
        assert_eq!(s.direction, Vec3::NEG_Y, "no rotation, the same aim");
        let point = Light::Point(PointLight {
            name: None,
            position: Vec3::ZERO,
            intensity: Vec3::ONE,
            indirect: true,
        });
        let Light::Point(p) = point.moved_by(&motion) else {
            unreachable!()
        };
        assert_eq!(p.position, motion.translation);
        assert_eq!(sun().moved_by(&motion), sun(), "a sun has no position");
    }

    #[test]
    fn a_rotation_turns_a_spots_aim_about_its_own_position() {
        let motion = Transform {
            rotation: Quat::from_rotation_z(90f32.to_radians()),
            ..Transform::default()
        };
        let Light::Spot(s) = spot().moved_by(&motion) else {
            unreachable!()
        };
        assert_eq!(
            s.position,
            Vec3::new(1.0, 5.0, 0.0),
            "it turns where it stands"
        );
        assert!(s.direction.abs_diff_eq(Vec3::X, 1e-6), "{}", s.direction);
    }
}
