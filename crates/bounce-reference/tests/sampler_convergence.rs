//! The per-pixel samplers (rotated, hammersley) against `full`: unbiased over pixels, converging
//! as the count grows, hammersley faster than plain Monte Carlo; and what the rotation buys over
//! the fixed pattern.

mod support;

use bounce_reference::{Gatherer, LightSpace, Rsm, Sampler};
use glam::Vec3;
use support::{RADIUS, params, plane, receivers};

/// Pixels whose rotations serve as independent patterns.
fn pixels(count: u32) -> impl Iterator<Item = [u32; 2]> {
    (0..count).map(|k| [k % 37 * 13 + 5, k / 37 * 7 + 2])
}

fn full_at(rsm: &Rsm, light: &LightSpace) -> Vec<f64> {
    let full = Gatherer::new(rsm, light, &params(Sampler::Full, 0, RADIUS)).unwrap();
    receivers()
        .iter()
        .map(|&x| full.irradiance_at(x, Vec3::NEG_Z)[0])
        .collect()
}

/// RMS relative error against `full` over receivers and pixels, and the mean relative error
/// (the bias estimate).
fn errors(rsm: &Rsm, light: &LightSpace, sampler: Sampler, n: u32, count: u32) -> (f64, f64) {
    let reference = full_at(rsm, light);
    let gather = Gatherer::new(rsm, light, &params(sampler, n, RADIUS)).unwrap();
    let (mut sum, mut sum_sq, mut k) = (0.0, 0.0, 0.0);
    for pixel in pixels(count) {
        for (&x, &f) in receivers().iter().zip(&reference) {
            let e = gather.irradiance_at_pixel(pixel, x, Vec3::NEG_Z)[0] / f - 1.0;
            sum += e;
            sum_sq += e * e;
            k += 1.0;
        }
    }
    ((sum_sq / k).sqrt(), sum / k)
}

const PIXELS: u32 = 128;
const COUNTS: [u32; 4] = [16, 64, 256, 1024];

#[test]
fn rotated_converges_to_full_as_one_over_sqrt_n() {
    // Each pixel's rotation is an independent pattern, so the RMS over pixels and receivers is a
    // stable estimate of the standard error: each 4x step in N should about halve it.
    let (rsm, light) = plane();
    let errors: Vec<f64> = COUNTS
        .iter()
        .map(|&n| errors(&rsm, &light, Sampler::Rotated, n, PIXELS).0)
        .collect();
    for (pair, ns) in errors.windows(2).zip(COUNTS.windows(2)) {
        let ratio = pair[0] / pair[1];
        assert!(
            (1.4..=3.6).contains(&ratio),
            "N {} -> {}: ratio {ratio}, errors {errors:?}",
            ns[0],
            ns[1]
        );
    }
    let overall = errors[0] / errors[3];
    assert!((5.0..16.0).contains(&overall), "errors {errors:?}");
    assert!(errors[3] < 0.03, "errors {errors:?}");
}

#[test]
fn hammersley_converges_to_full_and_beats_plain_monte_carlo() {
    // Stratified radii and radical-inverse angles: at every count several times below the
    // rotated sequence's error, and still converging (rotated per pixel, so no fixed pattern).
    let (rsm, light) = plane();
    let mut last = f64::INFINITY;
    for n in COUNTS {
        let (hammersley, _) = errors(&rsm, &light, Sampler::Hammersley, n, PIXELS);
        let (rotated, _) = errors(&rsm, &light, Sampler::Rotated, n, PIXELS);
        assert!(
            hammersley < 0.4 * rotated,
            "N {n}: hammersley {hammersley} vs rotated {rotated}"
        );
        assert!(hammersley < last / 1.4, "N {n}: {hammersley} after {last}");
        last = hammersley;
    }
    assert!(last < 0.01, "N 1024: {last}");
}

#[test]
fn the_per_pixel_samplers_are_unbiased_over_pixels() {
    // The mean relative error over pixels tends to 0 (paper's stays far below: its bias); the
    // tolerance is 4 standard errors of a mean over independent pixels.
    let (rsm, light) = plane();
    for sampler in [Sampler::Rotated, Sampler::Hammersley] {
        for n in [16u32, 256] {
            let (rms, mean) = errors(&rsm, &light, sampler, n, PIXELS);
            let tolerance = 4.0 * rms / f64::from(PIXELS).sqrt();
            assert!(
                mean.abs() < tolerance,
                "{sampler} N {n}: mean {mean}, rms {rms}"
            );
        }
    }
    let (_, paper) = errors(&rsm, &light, Sampler::Paper, 1024, 8);
    assert!(paper < -0.3, "paper's bias {paper}");
}

#[test]
fn the_rotation_decorrelates_pixels_and_the_fixed_pattern_does_not() {
    // The fixed pattern gives every pixel the same estimate at a receiver (a structured error);
    // rotated gives each pixel its own.
    let (rsm, light) = plane();
    let x = receivers()[3];
    for (sampler, per_pixel) in [
        (Sampler::Unbiased, false),
        (Sampler::Rotated, true),
        (Sampler::Hammersley, true),
    ] {
        let gather = Gatherer::new(&rsm, &light, &params(sampler, 32, RADIUS)).unwrap();
        let values: Vec<f64> = pixels(16)
            .map(|p| gather.irradiance_at_pixel(p, x, Vec3::NEG_Z)[0])
            .collect();
        let distinct = values.iter().any(|v| *v != values[0]);
        assert_eq!(distinct, per_pixel, "{sampler}: {values:?}");
    }
}
