//! End-to-end calibration on the GPU: a receiver above the centre of a lit square gets the
//! irradiance of the closed form (RADIOMETRY.md, "Closed forms for tests") from the whole RSM.
//!
//! This exercises everything between the light and the number: the orthographic fit, the RSM
//! raster, the flux split (the RSM stores `rho`, the gather multiplies by `E_L * A_t` per channel),
//! the 1/pi of the Lambertian emitter and the receiver's rho/pi.

use crate::common::receiver::{FLOOR_ALBEDO, HALF_SIDE, floor_and_receiver, receiver_irradiance};
use bounce_reference::square_irradiance;
use bounce_scene::glam::Vec3;
use bounce_scene::{DirectionalLight, Light, Scene};

fn square_scene(height: f32) -> Scene {
    let light = Light::Directional(DirectionalLight {
        name: None,
        direction: Vec3::new(0.0, -1.0, 0.0),
        irradiance: Vec3::ONE,
        indirect: true,
    });
    floor_and_receiver(height, 1.5, light, "tests/gpu_closed_form.rs")
}

fn receiver_above_a_lit_square_matches_the_closed_form() {
    for height in [0.5f32, 1.0] {
        // "full" with a radius beyond the RSM's diagonal: every texel, the whole-RSM sum.
        let measured = receiver_irradiance(
            square_scene(height),
            &["rsm.sampler=full", "rsm.radius=200", "rsm.size=128"],
        );
        let expected = square_irradiance(
            f64::from(FLOOR_ALBEDO),
            1.0,
            f64::from(HALF_SIDE),
            f64::from(height),
        );
        let error = (measured - expected).abs() / expected;
        eprintln!(
            "h = {height}: E = {measured:.5}, closed form {expected:.5}, error {:.3}%",
            error * 100.0
        );
        assert!(
            error < 0.02,
            "h = {height}: E = {measured} against the closed form {expected}"
        );
    }
}

tests!(Core: [
    receiver_above_a_lit_square_matches_the_closed_form,
]);
