//! A spot-lit square and a small receiver above it: the GPU's whole-RSM gather against the CPU's
//! adaptive quadrature of the same one-bounce integral (bounce_reference::spot_plane).

use super::*;

const LAMP: Vec3 = Vec3::new(0.6, 1.5, 0.3);
/// Towards (-0.2, 0, -0.1) on the floor: 31 degrees from straight down, so the square is seen
/// off the map's axis (Omega_t / Omega_0 well below 1) and the soft edge between the 25 degree
/// core and the 50 degree cone runs across it.
const AIM: Vec3 = Vec3::new(-0.2, 0.0, -0.1);

fn spot_plane_scene(height: f32) -> Scene {
    let light = Light::Spot(SpotLight {
        name: None,
        position: LAMP,
        direction: (AIM - LAMP).normalize(),
        intensity: Vec3::ONE,
        outer_angle_degrees: 50.0,
        inner_angle_degrees: 25.0,
        indirect: true,
    });
    floor_and_receiver(height, -1.5, light, "tests/lights.rs")
}

/// E_ind at a receiver facing down at heights 0.5 and 1 above the spot-lit square: the GPU's
/// indirect radiance times pi / (strength rho_receiver), rho_receiver = 1, against the CPU
/// integral of the same configuration (no occlusion, no clamp): within 2%.
fn spot_lit_plane_matches_the_cpu_integral() {
    for height in [0.5f32, 1.0] {
        let measured = receiver_irradiance(
            spot_plane_scene(height),
            &["rsm.sampler=whole", "rsm.size=128"],
        );

        let spot = SpotSource {
            position: LAMP.as_dvec3(),
            direction: (AIM - LAMP).as_dvec3(),
            intensity: 1.0,
            inner_angle_degrees: 25.0,
            outer_angle_degrees: 50.0,
        };
        let patch = LambertianPatch {
            centre: DVec3::ZERO,
            normal: DVec3::Y,
            half_u: DVec3::X * f64::from(HALF_SIDE),
            half_v: DVec3::Z * f64::from(HALF_SIDE),
            albedo: f64::from(FLOOR_ALBEDO),
        };
        let at = Receiver {
            position: DVec3::new(0.0, f64::from(height), 0.0),
            normal: DVec3::NEG_Y,
        };
        let expected = spot_plane_irradiance(&spot, &patch, &at, &AdaptiveOptions::default())
            .expect("the reference integrates");
        assert!(expected.value > 0.0, "the reference is 0");
        let error = (measured - expected.value).abs() / expected.value;
        eprintln!(
            "spot plane, h = {height}: GPU E = {measured:.6}, CPU integral {:.6} \
             (estimate ±{:.1e}), error {:.3}%",
            expected.value,
            expected.error_estimate,
            error * 100.0
        );
        assert!(
            error < 0.02,
            "h = {height}: E = {measured} against the CPU integral {}",
            expected.value
        );
    }
}

tests!(Gpu: [
    spot_lit_plane_matches_the_cpu_integral,
]);
