//! The gather against the closed forms of RADIOMETRY.md, on RSMs synthesised on the CPU: a lit
//! Lambertian shape facing up, lit straight from above, seen by an orthographic light, and a receiver
//! above its centre facing down.

mod support;

use bounce_reference::{
    GatherParams, Gatherer, Sampler, closed_form::disk_form_factor, disk_irradiance,
    gather_irradiance_at, square_irradiance,
};
use glam::Vec3;
use support::{lit_disk, lit_plane, lit_square, params, rel};

const RHO: f64 = 0.7;
const E_L: f64 = 2.0;

fn whole_at_height(
    rsm: &bounce_reference::Rsm,
    light: &bounce_reference::LightSpace,
    h: f32,
) -> [f64; 3] {
    gather_irradiance_at(
        rsm,
        light,
        &params(Sampler::Whole, 0, 0.0),
        Vec3::new(0.0, 0.0, h),
        Vec3::NEG_Z,
    )
    .unwrap()
}

/// Resolution: the whole-RSM sum is the midpoint rule for the form-factor integral, whose relative
/// error is O((texel / h)^2) once the receiver is a texel or two up (and so also beyond the clamp
/// distance `k * sqrt(A_t)`, one texel here). With 64 texels across the side 2 a texel is 1/32:
/// the lowest receiver (h = 0.1) is 3.2 texels up and the error is below 1e-4, far inside 2%.
#[test]
fn whole_rsm_matches_the_square_closed_form() {
    let (rsm, light) = lit_square(1.0, 64, RHO, E_L);
    for h in [0.1f32, 0.25, 0.5, 1.0, 2.0, 5.0] {
        let s = whole_at_height(&rsm, &light, h);
        let expected = square_irradiance(RHO, E_L, 1.0, f64::from(h));
        for channel in s {
            assert!(
                rel(channel, expected) < 0.02,
                "h {h}: {channel} vs {expected}"
            );
        }
    }
}

#[test]
fn whole_rsm_error_falls_at_second_order_in_the_texel_size() {
    // Midpoint rule: halving the texel should quarter the error.
    let h = 1.0f32;
    let expected = square_irradiance(RHO, E_L, 1.0, f64::from(h));
    let errors: Vec<f64> = [16u32, 32, 64, 128]
        .into_iter()
        .map(|res| {
            let (rsm, light) = lit_square(1.0, res, RHO, E_L);
            rel(whole_at_height(&rsm, &light, h)[0], expected)
        })
        .collect();
    for pair in errors.windows(2) {
        let ratio = pair[0] / pair[1];
        assert!((3.5..4.5).contains(&ratio), "errors {errors:?}");
    }
}

#[test]
fn the_sum_needs_receivers_more_than_a_texel_away() {
    // Measured: at 1.6 texels up the error is below 0.1%, at 0.8 texels about -7% (the nearest
    // texel centres carry too much of the integral for a midpoint rule), and below that the clamp
    // removes more still. Here: 64 texels across 2, receivers at 0.64 and 1.6 texels.
    let (rsm, light) = lit_square(1.0, 64, RHO, E_L);
    let at = |h: f32, clamp_k: f32| {
        let p = GatherParams {
            clamp_k,
            ..params(Sampler::Whole, 0, 0.0)
        };
        gather_irradiance_at(&rsm, &light, &p, Vec3::new(0.0, 0.0, h), Vec3::NEG_Z).unwrap()[0]
    };
    let expected = square_irradiance(RHO, E_L, 1.0, 0.05);
    assert!(rel(at(0.05, 1.0), expected) < 1e-3);
    let expected = square_irradiance(RHO, E_L, 1.0, 0.02);
    let (clamped, unclamped) = (at(0.02, 1.0), at(0.02, 0.0));
    assert!(clamped < unclamped, "{clamped} vs {unclamped}");
    assert!(unclamped < 0.95 * expected, "{unclamped} vs {expected}");
}

/// The disk's staircase edge makes the error first order in the texel size (and not monotone);
/// at 64 texels across the diameter it is below 0.3% for these heights.
#[test]
fn whole_rsm_matches_the_disk_closed_form() {
    let (rsm, light) = lit_disk(1.0, 64, RHO, E_L);
    for h in [0.25f32, 0.5, 1.0, 2.0] {
        let s = whole_at_height(&rsm, &light, h);
        let expected = disk_irradiance(RHO, E_L, 1.0, f64::from(h));
        assert!(rel(s[1], expected) < 0.02, "h {h}: {} vs {expected}", s[1]);
    }
}

#[test]
fn full_disk_on_a_large_lit_plane_matches_the_disk_closed_form() {
    // Full over r = 32 texels (1.0 world units) around a receiver above the middle of a lit plane
    // much larger than the disk: the disk closed form, i.e. exactly the radius bias of `full`.
    let (rsm, light) = lit_square(4.0, 256, RHO, E_L);
    let gather = Gatherer::new(&rsm, &light, &params(Sampler::Full, 0, 32.0)).unwrap();
    for h in [0.25f32, 0.5, 1.0] {
        let s = gather.irradiance_at(Vec3::new(0.0, 0.0, h), Vec3::NEG_Z)[0];
        let expected = RHO * E_L * disk_form_factor(1.0, f64::from(h));
        assert!(rel(s, expected) < 0.02, "h {h}: {s} vs {expected}");
    }
}

#[test]
fn irradiance_is_linear_in_albedo_and_light() {
    let (rsm_a, light) = lit_plane(1.0, 32, 0.5, 1.0, |_| true);
    let (rsm_b, _) = lit_plane(1.0, 32, 0.25, 8.0, |_| true);
    let a = whole_at_height(&rsm_a, &light, 0.5)[0];
    let b = whole_at_height(&rsm_b, &light, 0.5)[0];
    assert!(rel(b, 4.0 * a) < 1e-6, "{a} {b}");
}
