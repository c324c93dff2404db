//! Camera robustness through the public API.

use bounce_scene::{Bounds, Camera, Orbit, SceneError};
use glam::Vec3;

fn bounds() -> Bounds {
    Bounds::new(Vec3::splat(-1.0), Vec3::splat(1.0))
}

#[test]
fn up_parallel_to_the_view_direction_gives_finite_matrices() {
    for (position, up) in [
        (Vec3::new(0.0, 5.0, 0.0), Vec3::Y),
        (Vec3::new(0.0, -5.0, 0.0), Vec3::Y),
        (Vec3::new(0.0, 5.0, 0.0), -Vec3::Y),
        (Vec3::new(3.0, 0.0, 0.0), Vec3::new(2.0, 0.0, 0.0)),
    ] {
        let camera = Camera {
            position,
            target: Vec3::ZERO,
            up,
            fov_y_degrees: 50.0,
        };
        assert!(camera.validate().is_ok());
        let vp = camera.view_projection(16.0 / 9.0, Some(&bounds()));
        assert!(vp.is_finite(), "{position} {up}: {vp}");
        // The target still projects to the image centre.
        let centre = vp.project_point3(Vec3::ZERO);
        assert!(centre.x.abs() < 1e-5 && centre.y.abs() < 1e-5, "{centre}");
    }
}

#[test]
fn position_equal_to_target_is_a_validation_error() {
    let camera = Camera {
        position: Vec3::ONE,
        target: Vec3::ONE,
        up: Vec3::Y,
        fov_y_degrees: 50.0,
    };
    assert!(matches!(
        camera.validate(),
        Err(SceneError::InvalidCamera(_))
    ));
    // At a large scale, "equal" means within rounding.
    let far = Vec3::splat(1e7);
    let camera = Camera {
        position: far,
        target: far + Vec3::new(0.1, 0.0, 0.0),
        ..camera
    };
    assert!(camera.validate().is_err());
}

#[test]
fn a_camera_inside_the_scene_keeps_a_positive_near_plane() {
    let camera = Camera {
        position: Vec3::ZERO,
        target: Vec3::Z,
        up: Vec3::Y,
        fov_y_degrees: 60.0,
    };
    let (near, far) = camera.depth_range(Some(&bounds()));
    assert!(
        near > 0.0 && near < far && near >= far * 1e-4,
        "{near} {far}"
    );
    // Everything in front of the camera, up to the far corner, is inside the depth range.
    let ndc = camera
        .view_projection(1.0, Some(&bounds()))
        .project_point3(Vec3::new(0.0, 0.0, 1.0));
    assert!(ndc.z > 0.0 && ndc.z < 1.0, "{ndc}");
}

#[test]
fn orbit_round_trip_and_framing() {
    let camera = Camera::framing(Some(&bounds()), 45.0);
    let orbit = Orbit::from_camera(&camera);
    assert!(
        orbit.yaw_deg.abs() < 1e-4 && orbit.pitch_deg.abs() < 1e-4,
        "{orbit:?}"
    );
    let again = orbit.to_camera(45.0, Vec3::Y);
    assert!((again.position - camera.position).length() < 1e-4 * camera.position.length().max(1.0));
}
