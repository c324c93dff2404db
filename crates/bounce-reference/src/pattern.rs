//! The sample pattern of the stochastic samplers: positions in the disk (from [`crate::sequence`])
//! and the weight each sample's `E_p` gets.
//!
//! Paper and unbiased use one pattern for every pixel (the spec's fixed pattern), built once per
//! gather. Rotated and Hammersley keep the 24-bit base points once per gather and rotate them per
//! pixel ([`PerPixelPattern`]).

use std::f64::consts::PI;

use glam::Vec2;

use crate::Sampler;
use crate::sequence::{
    DIM_ANGLE, DIM_RADIUS, hammersley_bits, pixel_rotation, rotate, sequence_bits, unit, xi,
};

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
    (disk_offset(xi1, xi2, radius_texels), xi1)
}

/// The polar mapping of `(xi1, xi2)`: `angle = 2 pi xi2`,
/// `offset = (r * xi1) * (sin angle, cos angle)`, in f32 and in this order, like the shader.
pub fn disk_offset(xi1: f32, xi2: f32, radius_texels: f32) -> Vec2 {
    let angle = TAU_F32 * xi2;
    (radius_texels * xi1) * Vec2::new(angle.sin(), angle.cos())
}

/// The base points of a per-pixel sampler, on the 24-bit grid, and the weight scale: sample `i`
/// of pixel `(px, py)` is `b_d = (base_i[d] + rot_d(px, py)) & 0xFFFFFF`, `xi_d = b_d * 2^-24`,
/// at the polar offset of `(xi1, xi2)`, with the unbiased weight `2 pi r^2 xi1 / N`.
#[derive(Debug, Clone, PartialEq)]
pub struct PerPixelPattern {
    /// `[bits(i, 0), bits(i, 1)]` (rotated) or the Hammersley point `i` (hammersley).
    pub base: Vec<[u32; 2]>,
    pub radius_texels: f32,
    /// `pi r^2 / N`: the weight of a sample is `scale * 2 * xi1`.
    pub scale: f64,
}

impl PerPixelPattern {
    /// The pattern of `sampler` for `N = vpl_count`, or `None` for the samplers that are not
    /// per-pixel.
    pub fn new(sampler: Sampler, vpl_count: u32, radius_texels: f32) -> Option<Self> {
        let base = match sampler {
            Sampler::Rotated => (0..vpl_count)
                .map(|i| [sequence_bits(i, DIM_RADIUS), sequence_bits(i, DIM_ANGLE)])
                .collect(),
            Sampler::Hammersley => (0..vpl_count)
                .map(|i| hammersley_bits(i, vpl_count))
                .collect(),
            Sampler::Paper | Sampler::Unbiased | Sampler::Full | Sampler::Whole | Sampler::Map => {
                return None;
            }
        };
        let r = f64::from(radius_texels);
        Some(Self {
            base,
            radius_texels,
            scale: PI * r * r / f64::from(vpl_count.max(1)),
        })
    }

    /// The weighted samples at G-buffer pixel `(px, py)`.
    pub fn samples(&self, px: u32, py: u32) -> impl Iterator<Item = WeightedSample> + '_ {
        let rot = pixel_rotation(px, py);
        self.base.iter().map(move |&[b0, b1]| {
            let xi1 = unit(rotate(b0, rot[0]));
            let xi2 = unit(rotate(b1, rot[1]));
            WeightedSample {
                offset: disk_offset(xi1, xi2, self.radius_texels),
                weight: self.scale * (2.0 * f64::from(xi1)),
            }
        })
    }
}

/// The `N` weighted samples of a fixed-pattern sampler (paper, unbiased), or `None` for the others
/// (the enumerating ones and the per-pixel ones, see [`PerPixelPattern`]).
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
        Sampler::Full | Sampler::Whole | Sampler::Rotated | Sampler::Hammersley | Sampler::Map => {
            return None;
        }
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
        assert_eq!(stochastic_pattern(Sampler::Rotated, n, 3.0), None);
        assert_eq!(PerPixelPattern::new(Sampler::Unbiased, n, 3.0), None);
    }

    #[test]
    fn rotated_samples_follow_the_formula_and_differ_per_pixel() {
        let pattern = PerPixelPattern::new(Sampler::Rotated, 16, 5.0).unwrap();
        let rot = pixel_rotation(7, 3);
        for (i, s) in pattern.samples(7, 3).enumerate() {
            let i = i as u32;
            let b0 = (sequence_bits(i, 0) + rot[0]) % (1 << 24);
            let b1 = (sequence_bits(i, 1) + rot[1]) % (1 << 24);
            let (xi1, xi2) = (b0 as f32 / 16_777_216.0, b1 as f32 / 16_777_216.0);
            assert_eq!(s.offset, disk_offset(xi1, xi2, 5.0));
            assert_eq!(s.weight, PI * 25.0 / 16.0 * 2.0 * f64::from(xi1));
            assert!(s.offset.length() <= 5.0 * 1.000_001);
        }
        let a: Vec<_> = pattern.samples(0, 0).collect();
        let b: Vec<_> = pattern.samples(1, 0).collect();
        assert_ne!(a, b);
    }

    #[test]
    fn the_unrotated_rotated_pattern_is_the_unbiased_one() {
        // With a zero rotation the base points are exactly the unbiased sampler's samples.
        let pattern = PerPixelPattern::new(Sampler::Rotated, 32, 9.0).unwrap();
        let unbiased = stochastic_pattern(Sampler::Unbiased, 32, 9.0).unwrap();
        for (&[b0, b1], u) in pattern.base.iter().zip(&unbiased) {
            let (xi1, xi2) = (unit(b0), unit(b1));
            assert_eq!(disk_offset(xi1, xi2, 9.0), u.offset);
            assert_eq!(pattern.scale * 2.0 * f64::from(xi1), u.weight);
        }
    }

    #[test]
    fn hammersley_radii_are_stratified_at_every_pixel() {
        // Rotating the strata midpoints modulo 1 keeps one radius per stratum of width 1/N.
        let n = 64;
        let pattern = PerPixelPattern::new(Sampler::Hammersley, n, 1.0).unwrap();
        for (px, py) in [(0, 0), (5, 9), (1000, 3)] {
            let mut strata = vec![0u32; n as usize];
            for s in pattern.samples(px, py) {
                let xi1 = s.weight / (2.0 * pattern.scale);
                strata[(xi1 * f64::from(n)) as usize] += 1;
            }
            assert!(
                strata.iter().all(|&c| c == 1),
                "pixel ({px}, {py}): {strata:?}"
            );
        }
    }
}
