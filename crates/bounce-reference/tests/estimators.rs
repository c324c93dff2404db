//! The samplers against each other on a synthetic lit plane: `full` equals `whole` when it covers
//! the map, `unbiased` converges to `full` at the Monte Carlo rate, `paper` converges elsewhere.

mod support;

use std::f64::consts::PI;

use bounce_reference::pattern::disk_sample;
use bounce_reference::{Footprint, Gatherer, LightSpace, Rsm, Sampler, WeightedSample};
use glam::Vec3;
use support::{RADIUS, lit_square, params, plane, receivers, rel};

/// The unbiased pattern built from samples `seed * n .. seed * n + n` of the production sequence:
/// disjoint stretches of it, i.e. independent patterns, without touching the sequence itself.
/// Test harness only; `seed = 0` is the production pattern.
fn unbiased_pattern(seed: u32, n: u32, r: f32) -> Footprint {
    let area = PI * f64::from(r) * f64::from(r);
    let samples = (seed * n..(seed + 1) * n)
        .map(|i| {
            let (offset, xi1) = disk_sample(i, r);
            WeightedSample {
                offset,
                weight: 2.0 * area * f64::from(xi1) / f64::from(n),
            }
        })
        .collect();
    Footprint::Samples(samples)
}

#[test]
fn full_with_a_covering_radius_equals_whole() {
    let (rsm, light) = lit_square(1.0, 32, 0.7, 2.0);
    // From anywhere on the map, 64 texels reach every texel centre of a 32x32 map.
    let full = Gatherer::new(&rsm, &light, &params(Sampler::Full, 0, 64.0)).unwrap();
    let whole = Gatherer::new(&rsm, &light, &params(Sampler::Whole, 0, 0.0)).unwrap();
    for x in [
        Vec3::new(0.0, 0.0, 0.3),
        Vec3::new(0.9, -0.8, 0.05),
        Vec3::new(-0.4, 0.2, 2.0),
    ] {
        let (f, w) = (
            full.irradiance_at(x, Vec3::NEG_Z),
            whole.irradiance_at(x, Vec3::NEG_Z),
        );
        // Same texels in the same order: the f64 sums are identical.
        assert_eq!(f, w, "at {x}");
        assert!(w[0] > 0.0);
    }
}

#[test]
fn the_harness_pattern_with_seed_zero_is_the_production_pattern() {
    let (rsm, light) = plane();
    let production = Gatherer::new(&rsm, &light, &params(Sampler::Unbiased, 64, RADIUS)).unwrap();
    let p = params(Sampler::Unbiased, 64, RADIUS);
    let harness =
        Gatherer::with_footprint(&rsm, &light, &p, unbiased_pattern(0, 64, RADIUS)).unwrap();
    for x in receivers() {
        assert_eq!(
            production.irradiance_at(x, Vec3::NEG_Z),
            harness.irradiance_at(x, Vec3::NEG_Z)
        );
    }
}

/// The RMS relative error of `unbiased` against `full` over receivers and independent patterns.
fn unbiased_rms_error(rsm: &Rsm, light: &LightSpace, n: u32, seeds: u32) -> f64 {
    let full = Gatherer::new(rsm, light, &params(Sampler::Full, 0, RADIUS)).unwrap();
    let receivers = receivers();
    let reference: Vec<f64> = receivers
        .iter()
        .map(|&x| full.irradiance_at(x, Vec3::NEG_Z)[0])
        .collect();
    let p = params(Sampler::Unbiased, n, RADIUS);
    let (mut sum_sq, mut count) = (0.0, 0.0);
    for seed in 0..seeds {
        let gather =
            Gatherer::with_footprint(rsm, light, &p, unbiased_pattern(seed, n, RADIUS)).unwrap();
        for (&x, &f) in receivers.iter().zip(&reference) {
            let e = gather.irradiance_at(x, Vec3::NEG_Z)[0] / f - 1.0;
            sum_sq += e * e;
            count += 1.0;
        }
    }
    (sum_sq / count).sqrt()
}

#[test]
fn unbiased_converges_to_full_as_one_over_sqrt_n() {
    // One pattern serves all receivers, so receivers alone give correlated errors; independent
    // patterns (seeds) make the RMS a stable estimate of the standard error. Each 4x step in N
    // should halve it; the band [1.4, 3.0] leaves room for the noise of a 128-pattern estimate.
    let (rsm, light) = plane();
    let counts = [16u32, 64, 256, 1024];
    let errors: Vec<f64> = counts
        .iter()
        .map(|&n| unbiased_rms_error(&rsm, &light, n, 128))
        .collect();
    for (pair, ns) in errors.windows(2).zip(counts.windows(2)) {
        let ratio = pair[0] / pair[1];
        assert!(
            (1.4..=3.0).contains(&ratio),
            "N {} -> {}: ratio {ratio}, errors {errors:?}",
            ns[0],
            ns[1]
        );
    }
    // And overall the 64x more samples cut the error by about 8.
    let overall = errors[0] / errors[3];
    assert!((5.0..13.0).contains(&overall), "errors {errors:?}");
}

#[test]
fn the_production_pattern_is_a_typical_one() {
    // The fixed production pattern's error over the receivers is within the spread of the
    // independent patterns: the sequence has no pathology at these counts.
    let (rsm, light) = plane();
    let full = Gatherer::new(&rsm, &light, &params(Sampler::Full, 0, RADIUS)).unwrap();
    for n in [64u32, 1024] {
        let production =
            Gatherer::new(&rsm, &light, &params(Sampler::Unbiased, n, RADIUS)).unwrap();
        let receivers = receivers();
        let sum_sq: f64 = receivers
            .iter()
            .map(|&x| {
                let e = production.irradiance_at(x, Vec3::NEG_Z)[0]
                    / full.irradiance_at(x, Vec3::NEG_Z)[0]
                    - 1.0;
                e * e
            })
            .sum();
        let production_rms = (sum_sq / receivers.len() as f64).sqrt();
        let typical = unbiased_rms_error(&rsm, &light, n, 32);
        assert!(
            production_rms < 3.0 * typical,
            "N {n}: {production_rms} vs {typical}"
        );
    }
}

#[test]
fn paper_is_biased_on_a_peaked_integrand() {
    // E_p peaks under the receiver, where the paper's xi1^2 weight is smallest: it converges to
    // well below `full`, while `unbiased` with as many samples lands close to it.
    let (rsm, light) = plane();
    let n = 4096;
    let full = Gatherer::new(&rsm, &light, &params(Sampler::Full, 0, RADIUS)).unwrap();
    let paper = Gatherer::new(&rsm, &light, &params(Sampler::Paper, n, RADIUS)).unwrap();
    let unbiased = Gatherer::new(&rsm, &light, &params(Sampler::Unbiased, n, RADIUS)).unwrap();
    for x in receivers() {
        let f = full.irradiance_at(x, Vec3::NEG_Z)[0];
        let p = paper.irradiance_at(x, Vec3::NEG_Z)[0];
        let u = unbiased.irradiance_at(x, Vec3::NEG_Z)[0];
        assert!(p < 0.8 * f, "at {x}: paper {p} vs full {f}");
        assert!(rel(u, f) < 0.06, "at {x}: unbiased {u} vs full {f}");
    }
}

#[test]
fn paper_is_exact_where_the_integrand_is_flat() {
    // Far above the plane (h = 100 disk radii) E_p hardly varies over the disk: paper and
    // unbiased both match full to within their (small) weight fluctuation.
    let (rsm, light) = plane();
    let n = 4096;
    let x = Vec3::new(0.0, 0.0, 75.0);
    let full = Gatherer::new(&rsm, &light, &params(Sampler::Full, 0, RADIUS)).unwrap();
    let paper = Gatherer::new(&rsm, &light, &params(Sampler::Paper, n, RADIUS)).unwrap();
    let f = full.irradiance_at(x, Vec3::NEG_Z)[0];
    let p = paper.irradiance_at(x, Vec3::NEG_Z)[0];
    // sd of the paper weight mean at N = 4096: 0.894 / 64 = 1.4%; 4 sd.
    assert!(rel(p, f) < 0.056, "paper {p} vs full {f}");
}

#[test]
fn the_radius_bias_of_full_shrinks_as_the_radius_grows() {
    let (rsm, light) = plane();
    let whole = Gatherer::new(&rsm, &light, &params(Sampler::Whole, 0, 0.0)).unwrap();
    let x = Vec3::new(0.0, 0.0, 0.5);
    let w = whole.irradiance_at(x, Vec3::NEG_Z)[0];
    let mut last = 0.0;
    for r in [8.0f32, 16.0, 32.0, 64.0, 128.0] {
        let f = Gatherer::new(&rsm, &light, &params(Sampler::Full, 0, r))
            .unwrap()
            .irradiance_at(x, Vec3::NEG_Z)[0];
        assert!(f > last && f <= w, "r {r}: {f} (whole {w})");
        last = f;
    }
    assert!(rel(last, w) < 0.05);
}
