//! The viewing camera: a look-at camera with a vertical field of view, whose depth range is fitted
//! to the scene so that depth precision does not depend on the scene's units.

use glam::camera::rh::{proj::directx, view::look_to_mat4};
use glam::{Mat4, Vec3};
use serde::{Deserialize, Serialize};

use crate::basis::robust_up;
use crate::bounds::Bounds;
use crate::error::SceneError;

/// Depth-range padding, as a fraction of the scene's size, so that geometry exactly on the
/// bounds is not clipped by rounding.
const DEPTH_PAD: f32 = 0.01;

/// The near plane never comes closer than this fraction of the far plane: a 24-bit or f32 depth
/// buffer keeps usable precision up to a ratio of about 1e4.
const NEAR_OVER_FAR: f32 = 1e-4;

/// Framing leaves this margin around the scene's bounding sphere.
const FRAMING_MARGIN: f32 = 1.05;

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Camera {
    pub position: Vec3,
    pub target: Vec3,
    /// Need not be perpendicular to the view direction, nor unit length; when it is parallel to
    /// it (or zero), another up is chosen instead of producing NaN.
    #[serde(default = "world_up")]
    pub up: Vec3,
    pub fov_y_degrees: f32,
}

fn world_up() -> Vec3 {
    Vec3::Y
}

impl Camera {
    /// Rejects what cannot give an image. Call it on cameras from files; the matrix functions stay
    /// finite on invalid cameras, but their image is meaningless.
    pub fn validate(&self) -> Result<(), SceneError> {
        if !(self.position.is_finite() && self.target.is_finite() && self.up.is_finite()) {
            return Err(SceneError::InvalidCamera(
                "position, target and up must be finite",
            ));
        }
        if !(self.fov_y_degrees > 0.0 && self.fov_y_degrees < 180.0) {
            return Err(SceneError::InvalidCamera(
                "fov_y_degrees must be between 0 and 180",
            ));
        }
        // "Equal" relative to the magnitude of the coordinates: closer than a few ulps, the
        // direction between them is rounding noise.
        let scale = self
            .position
            .abs()
            .max_element()
            .max(self.target.abs().max_element());
        let distance = (self.target - self.position).length();
        if distance <= 4.0 * f32::EPSILON * scale {
            return Err(SceneError::InvalidCamera("position and target coincide"));
        }
        Ok(())
    }

    /// Unit view direction (+Z for a degenerate camera, so that nothing downstream sees NaN).
    pub fn forward(&self) -> Vec3 {
        (self.target - self.position)
            .try_normalize()
            .unwrap_or(Vec3::Z)
    }

    /// The camera turned `degrees` about the vertical (+y) axis through its target:
    /// `position = target + R(a) (position - target)` with `x' = x cos a + z sin a`,
    /// `z' = -x sin a + z cos a` (what `bounce render --orbit-step` does per frame).
    pub fn orbited(&self, degrees: f32) -> Camera {
        let (sin, cos) = degrees.to_radians().sin_cos();
        let d = self.position - self.target;
        Camera {
            position: self.target + Vec3::new(d.x * cos + d.z * sin, d.y, -d.x * sin + d.z * cos),
            ..*self
        }
    }

    pub fn view(&self) -> Mat4 {
        let forward = self.forward();
        look_to_mat4(self.position, forward, robust_up(forward, self.up))
    }

    /// (near, far) in world units along the view direction, fitted to `bounds`.
    ///
    /// The depth of a point is linear in the point, so over a box its extremes are at corners:
    /// the corner depths give the tightest range that contains the scene. Every term scales with
    /// the scene, so the same scene in millimetres or kilometres gives the same depth buffer.
    pub fn depth_range(&self, bounds: Option<&Bounds>) -> (f32, f32) {
        let forward = self.forward();
        let to_target = (self.target - self.position).length();
        let Some(bounds) = bounds.filter(|b| b.is_finite()) else {
            // Nothing to fit (an empty scene): any valid range around the target.
            let scale = if to_target > 0.0 { to_target } else { 1.0 };
            return (scale * 1e-2, scale * 1e2);
        };
        let depths = bounds.corners().map(|c| (c - self.position).dot(forward));
        let nearest = depths.iter().copied().fold(f32::INFINITY, f32::min);
        let farthest = depths.iter().copied().fold(f32::NEG_INFINITY, f32::max);
        // The scene's own size, or its distance for a point-sized scene, or the target distance
        // for a camera sitting on a point-sized scene.
        let scale = [
            bounds.diagonal(),
            (bounds.center() - self.position).length(),
            to_target,
        ]
        .into_iter()
        .find(|s| *s > 0.0)
        .unwrap_or(1.0);
        let pad = DEPTH_PAD * scale;
        // A scene entirely behind the camera is invisible anyway; keep the range valid.
        let far = (farthest + pad).max(pad);
        let near = (nearest - pad).max(far * NEAR_OVER_FAR);
        (near, far)
    }

    /// Right-handed perspective with WebGPU's 0..1 depth, its depth range fitted to `bounds`.
    /// A non-positive or non-finite aspect is treated as 1.
    pub fn projection(&self, aspect: f32, bounds: Option<&Bounds>) -> Mat4 {
        let aspect = if aspect.is_finite() && aspect > 0.0 {
            aspect
        } else {
            1.0
        };
        let fov = self.fov_y_degrees.clamp(1e-3, 179.9).to_radians();
        let fov = if fov.is_finite() {
            fov
        } else {
            45f32.to_radians()
        };
        let (near, far) = self.depth_range(bounds);
        directx::perspective(fov, aspect, near, far)
    }

    pub fn view_projection(&self, aspect: f32, bounds: Option<&Bounds>) -> Mat4 {
        self.projection(aspect, bounds) * self.view()
    }

    /// A camera that shows all of `bounds`, for a bare OBJ that comes without one.
    ///
    /// It looks along +Z with +Y up, like the Cornell box's published camera, so a bare Cornell
    /// OBJ is seen through its open front. The bounding sphere fits the vertical field of view
    /// (and so the horizontal one for landscape images).
    pub fn framing(bounds: Option<&Bounds>, fov_y_degrees: f32) -> Camera {
        let fov_y_degrees = if fov_y_degrees.is_finite() {
            fov_y_degrees.clamp(1.0, 179.0)
        } else {
            45.0
        };
        let (center, radius) = match bounds.filter(|b| b.is_finite()) {
            Some(b) => (b.center(), b.diagonal() * 0.5),
            None => (Vec3::ZERO, 0.0),
        };
        // A point-sized scene has no scale of its own; any distance shows it.
        let radius = if radius > 0.0 { radius } else { 1.0 };
        let distance = FRAMING_MARGIN * radius / (fov_y_degrees.to_radians() * 0.5).sin();
        Camera {
            position: center - Vec3::Z * distance,
            target: center,
            up: Vec3::Y,
            fov_y_degrees,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cornell() -> (Camera, Bounds) {
        let camera = Camera {
            position: Vec3::new(278.0, 273.0, -800.0),
            target: Vec3::new(278.0, 273.0, 0.0),
            up: Vec3::Y,
            fov_y_degrees: 39.3,
        };
        let bounds = Bounds::new(Vec3::ZERO, Vec3::new(556.0, 548.8, 559.2));
        (camera, bounds)
    }

    #[test]
    fn depth_range_is_tight_around_the_scene() {
        let (camera, bounds) = cornell();
        let (near, far) = camera.depth_range(Some(&bounds));
        assert!(near > 780.0 && near < 800.0, "{near}");
        assert!(far > 1359.2 && far < 1380.0, "{far}");
    }

    #[test]
    fn scene_points_land_in_clip_space() {
        let (camera, bounds) = cornell();
        let vp = camera.view_projection(1.0, Some(&bounds));
        let centre = vp.project_point3(bounds.center());
        assert!(centre.x.abs() < 1e-3 && centre.y.abs() < 0.01, "{centre}");
        for c in bounds.corners() {
            let ndc = vp.project_point3(c);
            assert!(ndc.z >= 0.0 && ndc.z <= 1.0, "{c} -> {ndc}");
        }
    }

    #[test]
    fn the_image_does_not_depend_on_the_units() {
        let (camera, bounds) = cornell();
        let reference = camera.view_projection(1.5, Some(&bounds));
        let probe = [Vec3::new(100.0, 50.0, 300.0), Vec3::new(500.0, 500.0, 10.0)];
        for scale in [1e-3f32, 1e5] {
            let scaled = Camera {
                position: camera.position * scale,
                target: camera.target * scale,
                ..camera
            };
            let vp = scaled.view_projection(1.5, Some(&bounds.scaled(scale)));
            for p in probe {
                let a = reference.project_point3(p);
                let b = vp.project_point3(p * scale);
                assert!(
                    (a - b).abs().max_element() < 1e-4,
                    "scale {scale}: {a} vs {b}"
                );
            }
        }
    }

    #[test]
    fn up_parallel_to_the_view_stays_finite() {
        for up in [Vec3::Y, -Vec3::Y, Vec3::ZERO, Vec3::NAN] {
            let camera = Camera {
                position: Vec3::new(0.0, 10.0, 0.0),
                target: Vec3::ZERO,
                up,
                fov_y_degrees: 60.0,
            };
            let bounds = Bounds::new(Vec3::splat(-1.0), Vec3::splat(1.0));
            assert!(camera.view().is_finite(), "{up}");
            assert!(
                camera.view_projection(1.0, Some(&bounds)).is_finite(),
                "{up}"
            );
        }
    }

    #[test]
    fn validate_rejects_degenerate_cameras() {
        let (camera, _) = cornell();
        assert!(camera.validate().is_ok());
        let same = Camera {
            target: camera.position,
            ..camera
        };
        assert!(same.validate().is_err());
        assert!(
            same.view().is_finite(),
            "an invalid camera still gives finite matrices"
        );
        let fov = Camera {
            fov_y_degrees: 180.0,
            ..camera
        };
        assert!(fov.validate().is_err());
        let nan = Camera {
            position: Vec3::NAN,
            ..camera
        };
        assert!(nan.validate().is_err());
    }

    #[test]
    fn orbiting_follows_the_rotation_about_y_through_the_target() {
        let camera = Camera {
            position: Vec3::new(1.0, 2.0, 3.0),
            target: Vec3::new(1.0, 0.0, 1.0),
            ..Camera::framing(None, 40.0)
        };
        // d = (0, 2, 2): a quarter turn takes z to x.
        let turned = camera.orbited(90.0);
        assert!((turned.position - Vec3::new(3.0, 2.0, 1.0)).length() < 1e-5);
        assert_eq!(turned.target, camera.target);
        let back = turned.orbited(-90.0);
        assert!((back.position - camera.position).length() < 1e-5);
    }

    #[test]
    fn framing_sees_every_corner() {
        let bounds = Bounds::new(Vec3::new(-3.0, 1.0, 2.0), Vec3::new(5.0, 2.0, 9.0));
        let camera = Camera::framing(Some(&bounds), 40.0);
        assert!(camera.validate().is_ok());
        let vp = camera.view_projection(1.0, Some(&bounds));
        for c in bounds.corners() {
            let ndc = vp.project_point3(c);
            assert!(
                ndc.abs().max_element() <= 1.0 && ndc.z >= 0.0,
                "{c} -> {ndc}"
            );
        }
        assert!(Camera::framing(None, 40.0).validate().is_ok());
    }

    #[test]
    fn empty_scene_still_gives_a_valid_projection() {
        let (camera, _) = cornell();
        assert!(camera.projection(0.0, None).is_finite());
        assert!(camera.projection(f32::NAN, None).is_finite());
    }
}
