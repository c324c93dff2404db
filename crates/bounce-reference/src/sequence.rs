//! The sample sequence shared bit for bit with the shader: a PCG hash of the sample index.
//!
//! Integer arithmetic wraps on both sides (WGSL `u32` wraps), and the 24-bit result scaled by 2^-24 is
//! exact in f32, so both sides see the same `xi` values exactly.

/// The PCG-RXS-M-XS hash (Jarzynski & Olano 2020, "Hash Functions for GPU Rendering").
pub fn pcg_hash(v: u32) -> u32 {
    let state = v.wrapping_mul(747_796_405).wrapping_add(2_891_336_453);
    // `state >> 28` is at most 15, so the shift is at most 19: never an overflowing shift.
    let word = ((state >> ((state >> 28) + 4)) ^ state).wrapping_mul(277_803_737);
    (word >> 22) ^ word
}

/// Dimension 0 of a sample: `xi1`, the radial fraction.
pub const DIM_RADIUS: u32 = 0;
/// Dimension 1 of a sample: `xi2`, the angular fraction.
pub const DIM_ANGLE: u32 = 1;

/// `xi(i, dim) = (pcg_hash(2*i + dim) >> 8) * 2^-24`, in `[0, 1)`; `2*i + dim` wraps like WGSL `u32`.
pub fn xi(i: u32, dim: u32) -> f32 {
    let bits = pcg_hash(i.wrapping_mul(2).wrapping_add(dim)) >> 8;
    // `bits < 2^24`, so the conversion and the scaling are both exact.
    bits as f32 * (1.0 / 16_777_216.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pcg_hash_matches_an_independent_implementation() {
        // Values from a Python transcription of the same formula (masking to 32 bits by hand).
        let expected = [
            (0u32, 129_708_002u32),
            (1, 2_831_084_092),
            (2, 2_055_130_248),
            (12_345, 4_099_845_390),
            (u32::MAX, 3_861_530_882),
        ];
        for (v, h) in expected {
            assert_eq!(pcg_hash(v), h, "pcg_hash({v})");
        }
    }

    #[test]
    fn xi_is_in_unit_interval_and_exact_on_the_24_bit_grid() {
        for i in 0..4096 {
            for dim in [DIM_RADIUS, DIM_ANGLE] {
                let value = xi(i, dim);
                assert!((0.0..1.0).contains(&value));
                let scaled = f64::from(value) * 16_777_216.0;
                assert_eq!(
                    scaled,
                    scaled.trunc(),
                    "xi({i}, {dim}) is off the 2^-24 grid"
                );
                assert_eq!(scaled as u32, pcg_hash(2 * i + dim) >> 8);
            }
        }
    }

    #[test]
    fn xi_is_roughly_uniform_in_both_dimensions() {
        // A coarse chi-square on 16 bins: a badly broken hash fails it by orders of magnitude.
        let n = 1 << 16;
        for dim in [DIM_RADIUS, DIM_ANGLE] {
            let mut bins = [0u32; 16];
            for i in 0..n {
                bins[(xi(i, dim) * 16.0) as usize] += 1;
            }
            let expected = f64::from(n) / 16.0;
            let chi2: f64 = bins
                .iter()
                .map(|&b| (f64::from(b) - expected).powi(2) / expected)
                .sum();
            // 15 degrees of freedom: the 99.9% quantile is about 37.7.
            assert!(chi2 < 37.7, "dim {dim}: chi2 = {chi2}");
        }
    }
}
