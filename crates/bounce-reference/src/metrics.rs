//! Error metrics between a test image (the GPU's) and a reference (this crate's), over a mask.
//!
//! All sums are f64. Only rgb is compared: alpha is a coverage flag, not radiance. A NaN in either
//! image makes the metric NaN, so a comparison `metric < tolerance` fails instead of passing.

use crate::inputs::is_geometry;
use crate::{GBuffer, Image4, ReferenceError};

/// `true` for each G-buffer pixel with geometry (`position.w > 0.5`, the gather's own test).
pub fn geometry_mask(gbuffer: &GBuffer) -> Vec<bool> {
    gbuffer
        .position
        .data
        .iter()
        .map(|p| is_geometry(p[3]))
        .collect()
}

/// `sqrt(sum (a - b)^2 / sum b^2)` over masked pixels and rgb, with `a` from `test` and `b` from
/// `reference`. 0 when both sums are 0 (both images are black there: they agree); infinite when only
/// the reference is black.
pub fn relative_rmse(
    test: &Image4,
    reference: &Image4,
    mask: &[bool],
) -> Result<f64, ReferenceError> {
    let (mut err2, mut ref2) = (0.0f64, 0.0f64);
    for_masked_pairs(test, reference, mask, |a, b| {
        err2 += (a - b) * (a - b);
        ref2 += b * b;
    })?;
    Ok(if err2 == 0.0 && ref2 == 0.0 {
        0.0
    } else {
        (err2 / ref2).sqrt()
    })
}

/// `max |a - b| / max(|b|, floor)` over masked pixels and rgb. `floor > 0` is the caller's scale
/// below which differences count as absolute (e.g. `1e-3 * max |reference|`), so black texels do
/// not divide by zero. 0 for an empty mask.
pub fn max_relative_error(
    test: &Image4,
    reference: &Image4,
    mask: &[bool],
    floor: f64,
) -> Result<f64, ReferenceError> {
    if !(floor.is_finite() && floor > 0.0) {
        return Err(ReferenceError::InvalidParameter {
            name: "floor",
            value: floor,
            reason: "must be finite and > 0",
        });
    }
    let mut worst = 0.0f64;
    for_masked_pairs(test, reference, mask, |a, b| {
        let e = (a - b).abs() / b.abs().max(floor);
        // `f64::max` would drop a NaN; keep it.
        if !worst.is_nan() && (e.is_nan() || e > worst) {
            worst = e;
        }
    })?;
    Ok(worst)
}

/// The mean rgb over the masked pixels; an error when the mask selects none.
pub fn mean_rgb(image: &Image4, mask: &[bool]) -> Result<[f64; 3], ReferenceError> {
    image.validate("image")?;
    check_mask(image, mask)?;
    let mut sum = [0.0f64; 3];
    let mut count = 0u64;
    for (texel, _) in image.data.iter().zip(mask).filter(|(_, keep)| **keep) {
        for (s, &c) in sum.iter_mut().zip(texel) {
            *s += f64::from(c);
        }
        count += 1;
    }
    if count == 0 {
        return Err(ReferenceError::EmptyMask);
    }
    Ok(sum.map(|s| s / count as f64))
}

/// The first texel (row-major) with a NaN or infinite channel, alpha included.
pub fn has_non_finite(image: &Image4) -> Option<(u32, u32)> {
    let width = usize::try_from(image.width).ok().filter(|&w| w > 0)?;
    let index = image
        .data
        .iter()
        .position(|t| t.iter().any(|c| !c.is_finite()))?;
    let x = u32::try_from(index % width).ok()?;
    let y = u32::try_from(index / width).ok()?;
    Some((x, y))
}

fn check_mask(image: &Image4, mask: &[bool]) -> Result<(), ReferenceError> {
    if mask.len() == image.pixel_count() {
        Ok(())
    } else {
        Err(ReferenceError::MaskLength {
            expected: image.pixel_count(),
            actual: mask.len(),
        })
    }
}

/// Calls `f(a, b)` for each rgb channel of each masked pixel, after checking the sizes.
fn for_masked_pairs(
    test: &Image4,
    reference: &Image4,
    mask: &[bool],
    mut f: impl FnMut(f64, f64),
) -> Result<(), ReferenceError> {
    test.validate("test")?;
    reference.validate("reference")?;
    test.check_same_size("test", reference, "reference")?;
    check_mask(reference, mask)?;
    let pixels = test.data.iter().zip(&reference.data).zip(mask);
    for ((a, b), _) in pixels.filter(|(_, keep)| **keep) {
        for c in 0..3 {
            f(f64::from(a[c]), f64::from(b[c]));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn image(values: &[[f32; 4]]) -> Image4 {
        Image4::new(values.len() as u32, 1, values.to_vec()).unwrap()
    }

    #[test]
    fn identical_images_have_zero_error() {
        let a = image(&[[1.0, 2.0, 3.0, 1.0], [0.5, 0.0, 0.1, 1.0]]);
        let mask = [true; 2];
        assert_eq!(relative_rmse(&a, &a, &mask), Ok(0.0));
        assert_eq!(max_relative_error(&a, &a, &mask, 1e-3), Ok(0.0));
    }

    #[test]
    fn relative_rmse_follows_its_formula() {
        let reference = image(&[[3.0, 0.0, 0.0, 1.0], [0.0, 4.0, 0.0, 1.0]]);
        let test = image(&[[3.0, 0.0, 1.0, 0.0], [0.0, 4.0, 0.0, 1.0]]);
        // sum (a - b)^2 = 1 (alpha ignored), sum b^2 = 25.
        assert_eq!(relative_rmse(&test, &reference, &[true, true]), Ok(0.2));
        // Masking the differing pixel out leaves no error.
        assert_eq!(relative_rmse(&test, &reference, &[false, true]), Ok(0.0));
    }

    #[test]
    fn relative_rmse_of_two_black_images_is_zero_and_of_a_black_reference_is_infinite() {
        let black = image(&[[0.0; 4]]);
        let grey = image(&[[0.5; 4]]);
        assert_eq!(relative_rmse(&black, &black, &[true]), Ok(0.0));
        assert_eq!(relative_rmse(&grey, &black, &[true]), Ok(f64::INFINITY));
        assert_eq!(relative_rmse(&grey, &grey, &[false]), Ok(0.0));
    }

    #[test]
    fn max_relative_error_uses_the_floor_for_small_references() {
        let reference = image(&[[1.0, 0.0, 0.0, 1.0], [2.0, 0.0, 0.0, 1.0]]);
        let test = image(&[[1.1, 0.01, 0.0, 1.0], [2.0, 0.0, 0.0, 1.0]]);
        // Channel r: 0.1 / 1 = 0.1; channel g: 0.01 / max(0, 0.05) = 0.2.
        let e = max_relative_error(&test, &reference, &[true, true], 0.05).unwrap();
        assert!((e - 0.2).abs() < 1e-6, "{e}");
        assert!(max_relative_error(&test, &reference, &[true, true], 0.0).is_err());
    }

    #[test]
    fn a_nan_makes_the_metrics_nan() {
        let reference = image(&[[1.0, 1.0, 1.0, 1.0], [1.0, 1.0, 1.0, 1.0]]);
        let test = image(&[[f32::NAN, 1.0, 1.0, 1.0], [5.0, 1.0, 1.0, 1.0]]);
        let mask = [true, true];
        assert!(relative_rmse(&test, &reference, &mask).unwrap().is_nan());
        assert!(
            max_relative_error(&test, &reference, &mask, 1e-3)
                .unwrap()
                .is_nan()
        );
        let test = image(&[[5.0, 1.0, 1.0, 1.0], [f32::NAN, 1.0, 1.0, 1.0]]);
        assert!(
            max_relative_error(&test, &reference, &mask, 1e-3)
                .unwrap()
                .is_nan()
        );
    }

    #[test]
    fn mean_rgb_averages_the_masked_pixels() {
        let a = image(&[[1.0, 2.0, 3.0, 0.0], [3.0, 4.0, 5.0, 0.0], [100.0; 4]]);
        assert_eq!(mean_rgb(&a, &[true, true, false]), Ok([2.0, 3.0, 4.0]));
        assert_eq!(mean_rgb(&a, &[false; 3]), Err(ReferenceError::EmptyMask));
    }

    #[test]
    fn sizes_and_masks_are_checked() {
        let a = image(&[[0.0; 4]; 2]);
        let b = image(&[[0.0; 4]; 3]);
        assert!(matches!(
            relative_rmse(&a, &b, &[true; 2]),
            Err(ReferenceError::SizeMismatch { .. })
        ));
        assert_eq!(
            relative_rmse(&a, &a, &[true; 3]),
            Err(ReferenceError::MaskLength {
                expected: 2,
                actual: 3
            })
        );
    }

    #[test]
    fn has_non_finite_reports_the_first_bad_texel() {
        let mut a = Image4::filled(4, 3, [0.0; 4]);
        assert_eq!(has_non_finite(&a), None);
        a.data[2 * 4 + 1][3] = f32::INFINITY;
        a.data[2 * 4 + 3][0] = f32::NAN;
        assert_eq!(has_non_finite(&a), Some((1, 2)));
        a.data[4][1] = f32::NEG_INFINITY;
        assert_eq!(has_non_finite(&a), Some((0, 1)));
    }

    #[test]
    fn geometry_mask_reads_position_w() {
        let position = image(&[[0.0, 0.0, 0.0, 1.0], [0.0; 4], [0.0, 0.0, 0.0, 0.6]]);
        let gbuffer = GBuffer {
            albedo: position.clone(),
            normal: position.clone(),
            position,
        };
        assert_eq!(geometry_mask(&gbuffer), [true, false, true]);
    }
}
