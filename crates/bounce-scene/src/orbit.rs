//! Orbit controls for the viewer: a camera on a sphere around a target, described by angles the
//! mouse can change directly.

use glam::Vec3;

use crate::camera::Camera;

/// The frame the angles are measured in: `up`, the yaw-0 view direction (+Z projected off `up`,
/// so that yaw 0 looks along +Z like the Cornell camera) and the yaw-90 one.
struct Frame {
    up: Vec3,
    front: Vec3,
    side: Vec3,
}

impl Frame {
    fn new(up: Vec3) -> Self {
        let up = up.try_normalize().unwrap_or(Vec3::Y);
        let front = [Vec3::Z, Vec3::X]
            .into_iter()
            .find_map(|axis| {
                (axis - up * up.dot(axis))
                    .try_normalize()
                    .filter(|f| f.is_finite())
            })
            .unwrap_or(Vec3::Z);
        let side = up.cross(front);
        Self { up, front, side }
    }
}

/// Yaw turns about the up vector (yaw 0 looks along +Z, 90 along +X for up = +Y); positive pitch
/// puts the camera above the target, looking down.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Orbit {
    pub yaw_deg: f32,
    pub pitch_deg: f32,
    pub distance: f32,
    pub target: Vec3,
}

impl Orbit {
    /// Just inside +-90 degrees: at the poles the view direction is parallel to up.
    pub const MAX_PITCH_DEG: f32 = 89.5;
    pub const MIN_DISTANCE: f32 = 0.1;

    /// The same orbit with pitch and distance in range and yaw wrapped to [-180, 180); NaN angles
    /// become 0 and a NaN distance the minimum, so a bad mouse delta cannot poison the view.
    pub fn clamped(self) -> Self {
        let finite_or = |v: f32, fallback: f32| if v.is_finite() { v } else { fallback };
        let yaw = finite_or(self.yaw_deg, 0.0);
        Self {
            yaw_deg: (yaw + 180.0).rem_euclid(360.0) - 180.0,
            pitch_deg: finite_or(self.pitch_deg, 0.0)
                .clamp(-Self::MAX_PITCH_DEG, Self::MAX_PITCH_DEG),
            distance: finite_or(self.distance, Self::MIN_DISTANCE).max(Self::MIN_DISTANCE),
            target: if self.target.is_finite() {
                self.target
            } else {
                Vec3::ZERO
            },
        }
    }

    pub fn rotate(&mut self, delta_yaw_deg: f32, delta_pitch_deg: f32) {
        self.yaw_deg += delta_yaw_deg;
        self.pitch_deg += delta_pitch_deg;
        *self = self.clamped();
    }

    /// Multiplies the distance (a wheel step is a factor, so zoom feels the same at any scale).
    pub fn zoom(&mut self, factor: f32) {
        self.distance *= factor;
        *self = self.clamped();
    }

    /// Unit direction from the camera to the target.
    pub fn forward(&self, up: Vec3) -> Vec3 {
        let o = self.clamped();
        let frame = Frame::new(up);
        let (sy, cy) = o.yaw_deg.to_radians().sin_cos();
        let (sp, cp) = o.pitch_deg.to_radians().sin_cos();
        (frame.front * cy + frame.side * sy) * cp - frame.up * sp
    }

    pub fn to_camera(&self, fov_y_degrees: f32, up: Vec3) -> Camera {
        let o = self.clamped();
        Camera {
            position: o.target - o.forward(up) * o.distance,
            target: o.target,
            up: Frame::new(up).up,
            fov_y_degrees,
        }
    }

    /// The orbit through `camera` around its target, angles measured about `camera.up`.
    pub fn from_camera(camera: &Camera) -> Orbit {
        let frame = Frame::new(camera.up);
        let forward = camera.forward();
        let pitch = (-forward.dot(frame.up)).clamp(-1.0, 1.0).asin();
        let yaw = forward.dot(frame.side).atan2(forward.dot(frame.front));
        Orbit {
            yaw_deg: yaw.to_degrees(),
            pitch_deg: pitch.to_degrees(),
            distance: (camera.target - camera.position).length(),
            target: camera.target,
        }
        .clamped()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn yaw_zero_looks_along_z_and_positive_pitch_looks_down() {
        let o = Orbit {
            yaw_deg: 0.0,
            pitch_deg: 0.0,
            distance: 2.0,
            target: Vec3::ZERO,
        };
        let c = o.to_camera(45.0, Vec3::Y);
        assert!((c.position - Vec3::new(0.0, 0.0, -2.0)).length() < 1e-6);
        let down = Orbit {
            pitch_deg: 30.0,
            ..o
        }
        .to_camera(45.0, Vec3::Y);
        assert!(down.position.y > 0.0 && down.forward().y < 0.0);
        let side = Orbit { yaw_deg: 90.0, ..o };
        assert!((side.forward(Vec3::Y) - Vec3::X).length() < 1e-6);
    }

    #[test]
    fn round_trips_through_a_camera() {
        for up in [Vec3::Y, Vec3::Z, Vec3::new(0.3, 1.0, -0.2)] {
            let o = Orbit {
                yaw_deg: -123.0,
                pitch_deg: 40.0,
                distance: 7.5,
                target: Vec3::new(1.0, 2.0, 3.0),
            };
            let back = Orbit::from_camera(&o.to_camera(50.0, up));
            assert!((back.yaw_deg - o.yaw_deg).abs() < 1e-3, "{up}: {back:?}");
            assert!(
                (back.pitch_deg - o.pitch_deg).abs() < 1e-3,
                "{up}: {back:?}"
            );
            assert!((back.distance - o.distance).abs() < 1e-4);
        }
    }

    #[test]
    fn the_view_never_degenerates() {
        let mut o = Orbit {
            yaw_deg: 0.0,
            pitch_deg: 0.0,
            distance: 1.0,
            target: Vec3::ZERO,
        };
        o.rotate(720.5, 1000.0);
        assert_eq!(o.pitch_deg, Orbit::MAX_PITCH_DEG);
        assert!((o.yaw_deg - 0.5).abs() < 1e-3);
        o.zoom(0.0);
        assert_eq!(o.distance, Orbit::MIN_DISTANCE);
        o.rotate(f32::NAN, f32::NAN);
        let camera = o.to_camera(45.0, Vec3::Y);
        assert!(camera.validate().is_ok());
        assert!(camera.view().is_finite());
    }
}
