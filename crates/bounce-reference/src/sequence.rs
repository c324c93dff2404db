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

/// The 24-bit integer behind `xi(i, dim)`: `pcg_hash(2*i + dim) >> 8`; `2*i + dim` wraps like WGSL
/// `u32`.
pub fn sequence_bits(i: u32, dim: u32) -> u32 {
    pcg_hash(i.wrapping_mul(2).wrapping_add(dim)) >> 8
}

/// `xi(i, dim) = (pcg_hash(2*i + dim) >> 8) * 2^-24`, in `[0, 1)`; `2*i + dim` wraps like WGSL `u32`.
pub fn xi(i: u32, dim: u32) -> f32 {
    unit(sequence_bits(i, dim))
}

/// A 24-bit integer as a number in `[0, 1)`: `f32(bits) * 2^-24`. `bits < 2^24`, so the conversion
/// and the scaling are both exact.
pub fn unit(bits: u32) -> f32 {
    (bits & MASK_24) as f32 * (1.0 / 16_777_216.0)
}

/// The low 24 bits: sequences live on the `2^-24` grid so that every value is exact in f32.
pub const MASK_24: u32 = 0x00FF_FFFF;

/// The per-pixel Cranley-Patterson rotation of the `rotated` and `hammersley` samplers for the
/// G-buffer pixel `(px, py)`: `seed = pcg_hash(px + pcg_hash(py))`,
/// `rot_d = pcg_hash(seed + d) >> 8` for `d = 0, 1` (u32 arithmetic wraps).
pub fn pixel_rotation(px: u32, py: u32) -> [u32; 2] {
    let seed = pcg_hash(px.wrapping_add(pcg_hash(py)));
    [
        pcg_hash(seed.wrapping_add(DIM_RADIUS)) >> 8,
        pcg_hash(seed.wrapping_add(DIM_ANGLE)) >> 8,
    ]
}

/// A point of the 24-bit grid shifted by a rotation, modulo 1: `(bits + rot) & 0xFFFFFF`. Exact
/// integer arithmetic on both sides, so the rotated values are the same bits on the GPU.
pub fn rotate(bits: u32, rot: u32) -> u32 {
    bits.wrapping_add(rot) & MASK_24
}

/// The largest sample count [`hammersley_bits`] is exact for: `(2i + 1) * (2^23 mod N)` must fit
/// in a u32.
pub const HAMMERSLEY_MAX_COUNT: u32 = 46_340;

/// Point `i` of the `N`-point Hammersley set on the 24-bit grid:
/// `h0 = floor((i + 0.5) / N * 2^24)` computed exactly as
/// `(2i + 1) * q + ((2i + 1) * m) / N` with `q = 2^23 / N`, `m = 2^23 % N` (u32, exact for
/// `N <= 46340`), and `h1 = reverse_bits(i) >> 8`, the base-2 radical inverse of `i`.
/// `GatherParams::validate` rejects larger counts (the pipelines' `vpl_count` is at most 1024); for
/// them, and for `n = 0` (taken as 1), the result is still on the grid, never a panic.
pub fn hammersley_bits(i: u32, n: u32) -> [u32; 2] {
    let n = n.max(1);
    let (q, m) = (HALF_GRID / n, HALF_GRID % n);
    let odd = i.wrapping_mul(2).wrapping_add(1);
    let h0 = odd.wrapping_mul(q).wrapping_add(odd.wrapping_mul(m) / n);
    [h0 & MASK_24, i.reverse_bits() >> 8]
}

/// `2^23`: half of the 24-bit grid.
const HALF_GRID: u32 = 1 << 23;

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
    fn hammersley_bits_are_the_stratum_midpoints_and_the_radical_inverse() {
        for n in [1u32, 2, 3, 7, 8, 32, 100, 1000, 1024, HAMMERSLEY_MAX_COUNT] {
            for i in (0..n).step_by((n as usize / 97).max(1)) {
                let [h0, h1] = hammersley_bits(i, n);
                // floor((i + 0.5) / n * 2^24) in exact integer arithmetic (u64).
                let expected = ((2 * u64::from(i) + 1) << 23) / u64::from(n);
                assert_eq!(u64::from(h0), expected, "i {i} of {n}");
                assert!(h0 <= MASK_24);
                // The radical inverse: bit k of i becomes bit 23 - k of h1.
                let mut ri = 0u32;
                for k in 0..24 {
                    if i & (1 << k) != 0 {
                        ri |= 1 << (23 - k);
                    }
                }
                assert_eq!(h1, ri, "i {i}");
            }
        }
        assert_eq!(hammersley_bits(0, 4), [1 << 21, 0]);
        assert_eq!(hammersley_bits(1, 4), [3 << 21, 1 << 23]);
    }

    #[test]
    fn a_rotation_is_an_addition_modulo_one_on_the_grid() {
        assert_eq!(rotate(MASK_24, 1), 0);
        assert_eq!(rotate(5, 7), 12);
        assert_eq!(unit(rotate(1 << 23, 1 << 23)), 0.0);
        for (px, py) in [(0u32, 0u32), (1, 0), (0, 1), (1279, 719)] {
            let [a, b] = pixel_rotation(px, py);
            assert!(a <= MASK_24 && b <= MASK_24);
        }
        // Neighbouring pixels get unrelated rotations.
        assert_ne!(pixel_rotation(0, 0), pixel_rotation(1, 0));
        assert_ne!(pixel_rotation(1, 0), pixel_rotation(0, 1));
    }

    #[test]
    fn pixel_rotations_are_roughly_uniform() {
        // The same coarse chi-square as the sequence, over a 256x256 block of pixels.
        for dim in 0..2 {
            let mut bins = [0u32; 16];
            for py in 0..256 {
                for px in 0..256 {
                    bins[(unit(pixel_rotation(px, py)[dim]) * 16.0) as usize] += 1;
                }
            }
            let expected = 65536.0 / 16.0;
            let chi2: f64 = bins
                .iter()
                .map(|&b| (f64::from(b) - expected).powi(2) / expected)
                .sum();
            assert!(chi2 < 37.7, "dim {dim}: chi2 = {chi2}");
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
