//! The sample pattern of the stochastic samplers: positions in the disk (from [`crate::sequence`])
//! and the weight each sample's `E_p` gets.
//!
//! One pattern serves every pixel (the spec's fixed pattern), so it is built once per gather.

use std::f64::consts::PI;

use glam::Vec2;

use crate::Sampler;
use crate::sequence::{DIM_ANGLE, DIM_RADIUS, xi};

/// `2 pi` as the shader's f32 literal (6.2831855).
const TAU_F32: f32 = std::f32::consts::TAU;

/// One sample: an offset from the receiver's RSM coordinate, in texels, and its weight in `S`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WeightedSample {
    pub offset: Vec2,
    /// `S = sum_i weight_i * E_p(texel_i)`; the `1/N` is folded in.
    pub weight: f64,
}

/// Sample `i` of the polar mapping: `angle = 2 pi xi2`, `offset = r * xi1 * (sin angle, cos angle)`,
/// in f32 and in this order (`(r * xi1) * vec2(sin, cos)`) like the shader. Returns the offset and
/// `xi1` (the weights need it).
pub fn disk_sample(i: u32, radius_texels: f32) -> (Vec2, f32) {
    let xi1 = xi(i, DIM_RADIUS);
    let xi2 = xi(i, DIM_ANGLE);
    let angle = TAU_F32 * xi2;
    let offset = (radius_texels * xi1) * Vec2::new(angle.sin(), angle.cos());
    (offset, xi1)
}

/// The `N` weighted samples of a stochastic sampler, or `None` for the enumerating ones.
///
/// - Paper: `weight = 3 pi r^2 / N * xi1^2` (`E[xi1^2] = 1/3`: exact for a constant integrand).
/// - Unbiased: `weight = 2 pi r^2 xi1 / N` (`1 / pdf`, the pdf per texel area being
///   `1 / (2 pi r^2 xi1)`).
pub fn stochastic_pattern(
    sampler: Sampler,
    vpl_count: u32,
    radius_texels: f32,
) -> Option<Vec<WeightedSample>> {
    let weight_of: fn(f64) -> f64 = match sampler {
        Sampler::Paper => |xi1| 3.0 * xi1 * xi1,
        Sampler::Unbiased => |xi1| 2.0 * xi1,
        Sampler::Full | Sampler::Whole => return None,
    };
    let r = f64::from(radius_texels);
    let scale = PI * r * r / f64::from(vpl_count.max(1));
    let samples = (0..vpl_count)
        .map(|i| {
            let (offset, xi1) = disk_sample(i, radius_texels);
            WeightedSample {
                offset,
                weight: scale * weight_of(f64::from(xi1)),
            }
        })
        .collect();
    Some(samples)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn samples_lie_in_the_disk() {
        for i in 0..1000 {
            let (offset, xi1) = disk_sample(i, 10.0);
            assert!(offset.length() <= 10.0 * 1.000_001, "sample {i}: {offset}");
            assert!((offset.length() - 10.0 * xi1).abs() < 1e-4);
        }
    }

    #[test]
    fn first_sample_follows_the_formula() {
        let xi1 = xi(0, 0);
        let xi2 = xi(0, 1);
        let (offset, got_xi1) = disk_sample(0, 4.0);
        assert_eq!(got_xi1, xi1);
        let angle = 6.283_185_5_f32 * xi2;
        assert_eq!(
            offset,
            Vec2::new(4.0 * xi1 * angle.sin(), 4.0 * xi1 * angle.cos())
        );
    }

    #[test]
    fn weights_fold_in_the_normalisation() {
        let n = 64;
        let paper = stochastic_pattern(Sampler::Paper, n, 3.0).unwrap();
        let unbiased = stochastic_pattern(Sampler::Unbiased, n, 3.0).unwrap();
        assert_eq!(paper.len(), 64);
        for (i, (p, u)) in paper.iter().zip(&unbiased).enumerate() {
            let xi1 = f64::from(xi(i as u32, 0));
            let area = PI * 9.0;
            assert!((p.weight - 3.0 * area * xi1 * xi1 / 64.0).abs() < 1e-12);
            assert!((u.weight - 2.0 * area * xi1 / 64.0).abs() < 1e-12);
            assert_eq!(p.offset, u.offset);
        }
        assert_eq!(stochastic_pattern(Sampler::Full, n, 3.0), None);
        assert_eq!(stochastic_pattern(Sampler::Whole, n, 3.0), None);
    }
}
