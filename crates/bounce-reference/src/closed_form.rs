//! Closed-form one-bounce irradiance of simple lit shapes, for checking the gather
//! (RADIOMETRY.md, "Closed forms for tests").
//!
//! Setting of both: a Lambertian shape of albedo `rho` faces up and is lit by `e_l` (W/m^2) from
//! straight above; the receiver sits at `height` above its centre and faces down. The shape's
//! radiance is `rho e_l / pi`, so the receiver's irradiance is `pi L F = rho e_l F` with `F` the
//! point-to-shape form factor.

use std::f64::consts::PI;

/// Form factor from a downward-facing point at `height` above the centre of a disk of `radius`:
/// `R^2 / (R^2 + h^2)`.
pub fn disk_form_factor(radius: f64, height: f64) -> f64 {
    let r2 = radius * radius;
    r2 / (r2 + height * height)
}

/// `E = rho e_l R^2 / (R^2 + h^2)` above the centre of a lit disk.
pub fn disk_irradiance(rho: f64, e_l: f64, radius: f64, height: f64) -> f64 {
    rho * e_l * disk_form_factor(radius, height)
}

/// Form factor from a downward-facing point at `height` above the centre of a square of
/// `half_side`: with `A = a / h`, `F = (4/pi) A/sqrt(1+A^2) atan(A/sqrt(1+A^2))` (four copies of the
/// corner-point-to-rectangle form factor). Tends to 1 as `A` grows.
pub fn square_form_factor(half_side: f64, height: f64) -> f64 {
    let a = half_side / height;
    let s = a / (1.0 + a * a).sqrt();
    4.0 / PI * s * s.atan()
}

/// `E = rho e_l F` above the centre of a lit square of `half_side`.
pub fn square_irradiance(rho: f64, e_l: f64, half_side: f64, height: f64) -> f64 {
    rho * e_l * square_form_factor(half_side, height)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn form_factors_tend_to_one_for_a_large_shape_and_zero_for_a_far_one() {
        assert!((disk_form_factor(1e6, 1.0) - 1.0).abs() < 1e-9);
        assert!((square_form_factor(1e6, 1.0) - 1.0).abs() < 1e-5);
        assert!(disk_form_factor(1.0, 1e4) < 1e-7);
        assert!(square_form_factor(1.0, 1e4) < 1e-7);
    }

    #[test]
    fn square_lies_between_its_inscribed_and_circumscribed_disks() {
        for h in [0.1, 0.5, 1.0, 2.0, 10.0] {
            let square = square_form_factor(1.0, h);
            assert!(disk_form_factor(1.0, h) < square, "h = {h}");
            assert!(square < disk_form_factor(2f64.sqrt(), h), "h = {h}");
        }
    }

    #[test]
    fn far_square_behaves_like_a_disk_of_equal_area() {
        // Far away only the area matters: F -> area / (pi h^2) for both.
        let h = 1e3;
        let square = square_form_factor(1.0, h);
        let disk = disk_form_factor((4.0 / PI).sqrt(), h);
        assert!((square / disk - 1.0).abs() < 1e-5);
        assert!((square - 4.0 / (PI * h * h)).abs() / square < 1e-5);
    }

    #[test]
    fn square_form_factor_matches_numerical_integration() {
        // F = integral over the square of h^2 / (pi (r^2 + h^2)^2) dA, midpoint rule on a fine grid.
        let (a, h, n) = (1.0f64, 0.7f64, 2000);
        let step = 2.0 * a / f64::from(n);
        let mut sum = 0.0;
        for j in 0..n {
            let y = -a + (f64::from(j) + 0.5) * step;
            for i in 0..n {
                let x = -a + (f64::from(i) + 0.5) * step;
                let d2 = x * x + y * y + h * h;
                sum += h * h / (PI * d2 * d2);
            }
        }
        let numeric = sum * step * step;
        assert!((numeric / square_form_factor(a, h) - 1.0).abs() < 1e-5);
    }

    #[test]
    fn irradiance_scales_with_albedo_and_light() {
        let f = square_form_factor(1.0, 1.0);
        assert!((square_irradiance(0.5, 3.0, 1.0, 1.0) - 1.5 * f).abs() < 1e-15);
        assert!((disk_irradiance(0.5, 3.0, 1.0, 1.0) - 0.75).abs() < 1e-15);
    }
}
