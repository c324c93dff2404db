//! Which texels a sampler visits, with which weights, and the weighted sum over them.
//!
//! The sum takes the integrand as a closure of integer texel coordinates, so the estimators can be
//! tested on integrands with known integrals, not only on RSMs.

use glam::{DVec3, Vec2};

use crate::pattern::{PerPixelPattern, WeightedSample, stochastic_pattern};
use crate::sequence::{hammersley_bits, pixel_rotation, rotate, unit};
use crate::{GatherParams, Sampler};

/// The texels a sampler sums over, fixed for a whole gather.
#[derive(Debug, Clone, PartialEq)]
pub enum Footprint {
    /// Texel `floor(st + offset_i)` with weight `weight_i`.
    Samples(Vec<WeightedSample>),
    /// Like `Samples`, with the samples of the pixel being gathered (a per-pixel rotation).
    PerPixel(PerPixelPattern),
    /// Every texel whose centre lies within `radius` texels of `st`, weight 1.
    Disk { radius: f32 },
    /// Every texel of the map, weight 1; `st` is not used.
    Whole,
    /// The Hammersley points (24-bit), rotated per pixel, in [`MAP_STRATEGIES`] blocks: the
    /// whole map and squares around `floor(st)`, weighted by the balance heuristic (see
    /// [`map_sum`]).
    Map(Vec<[u32; 2]>),
}

impl Footprint {
    /// The footprint of `params.sampler` (the one place that maps samplers to texels).
    pub fn of(params: &GatherParams) -> Self {
        match params.sampler {
            Sampler::Paper | Sampler::Unbiased => Footprint::Samples(
                stochastic_pattern(params.sampler, params.vpl_count, params.radius_texels)
                    .unwrap_or_default(),
            ),
            Sampler::Rotated | Sampler::Hammersley => Footprint::PerPixel(
                PerPixelPattern::new(params.sampler, params.vpl_count, params.radius_texels)
                    .unwrap_or_else(|| PerPixelPattern {
                        base: Vec::new(),
                        radius_texels: params.radius_texels,
                        scale: 0.0,
                    }),
            ),
            Sampler::Full => Footprint::Disk {
                radius: params.radius_texels,
            },
            Sampler::Whole => Footprint::Whole,
            Sampler::Map => Footprint::Map(
                (0..params.vpl_count)
                    .map(|i| hammersley_bits(i, params.vpl_count))
                    .collect(),
            ),
        }
    }

    /// `sum weight * integrand(texel)` over the footprint around `st` in a `width x height` map,
    /// accumulated in f64. `st = None` (no RSM coordinate) gives 0 for the local footprints.
    ///
    /// - Samples: `p = st + offset` and `texel = floor(p)`, in f32 like the shader; texels off the
    ///   map are passed to the integrand, which returns 0 for them (the RSM lookup does).
    /// - Disk: texels `i` in `max(0, floor(st.x - r)) ..= min(width - 1, floor(st.x + r))` (likewise
    ///   `j`), row by row, kept when `(i + 0.5 - st.x)^2 + (j + 0.5 - st.y)^2 <= r^2` in f32.
    /// - Whole: all texels, row by row.
    ///
    /// A per-pixel footprint uses the samples of pixel `(0, 0)` here; see [`Footprint::sum_at`].
    pub fn sum(
        &self,
        st: Option<Vec2>,
        width: u32,
        height: u32,
        integrand: impl FnMut(i64, i64) -> DVec3,
    ) -> DVec3 {
        self.sum_at([0, 0], st, width, height, integrand)
    }

    /// [`Footprint::sum`] for the receiver seen by G-buffer pixel `pixel` (which only the per-pixel
    /// footprints look at).
    pub fn sum_at(
        &self,
        pixel: [u32; 2],
        st: Option<Vec2>,
        width: u32,
        height: u32,
        mut integrand: impl FnMut(i64, i64) -> DVec3,
    ) -> DVec3 {
        let mut total = DVec3::ZERO;
        match (self, st) {
            (Footprint::Samples(samples), Some(st)) => {
                for sample in samples {
                    let (tx, ty) = sample_texel(st, sample.offset);
                    total += sample.weight * integrand(tx, ty);
                }
            }
            (Footprint::PerPixel(pattern), Some(st)) => {
                for sample in pattern.samples(pixel[0], pixel[1]) {
                    let (tx, ty) = sample_texel(st, sample.offset);
                    total += sample.weight * integrand(tx, ty);
                }
            }
            (&Footprint::Disk { radius }, Some(st)) => {
                let (i0, i1) = clipped_span(st.x, radius, width);
                let (j0, j1) = clipped_span(st.y, radius, height);
                let r2 = radius * radius;
                for j in j0..=j1 {
                    let dy = (j as f32 + 0.5) - st.y;
                    for i in i0..=i1 {
                        let dx = (i as f32 + 0.5) - st.x;
                        if dx * dx + dy * dy <= r2 {
                            total += integrand(i, j);
                        }
                    }
                }
            }
            (Footprint::Map(base), st) => {
                total += map_sum(base, pixel, st, width, height, integrand)
            }
            (Footprint::Whole, _) => {
                for j in 0..i64::from(height) {
                    for i in 0..i64::from(width) {
                        total += integrand(i, j);
                    }
                }
            }
            (Footprint::Samples(_) | Footprint::PerPixel(_) | Footprint::Disk { .. }, None) => {}
        }
        total
    }
}

/// The `map` sampler's strategies: the whole map and three squares around the receiver's texel.
pub const MAP_STRATEGIES: u32 = 4;

/// Half the side of square strategy `l` (1 to 3): 2, 8, 32 texels.
pub fn window_half(l: u32) -> i64 {
    2 << (2 * (l - 1))
}

/// How many of `count` sample indices fall in block `l` of `strategies`: those `i` with
/// `floor(i S / N) = l`.
pub fn block_size(l: u32, count: u32, strategies: u32) -> u32 {
    (count * (l + 1)).div_ceil(strategies) - (count * l).div_ceil(strategies)
}

/// The `map` estimate of the whole map's sum at G-buffer pixel `pixel` (shaders/lib/rsm_map.wgsl,
/// bit for bit in the texels it picks): sample `i` of the rotated Hammersley set belongs to block
/// `k = floor(i S / N)`; block 0 draws texel `floor(xi * (W, H))`, block `k > 0` the texel
/// `floor(st) - h + floor(xi * (2h + 1))` with `h = window_half(k)`, where `xi.x` is spread over
/// the block as `fract(S xi.x)`. Each texel counts `f(p) / sum_l n_l pdf_l(p)`. Without a
/// coordinate (`st = None`) only the whole map is sampled.
pub fn map_sum(
    base: &[[u32; 2]],
    pixel: [u32; 2],
    st: Option<Vec2>,
    width: u32,
    height: u32,
    mut integrand: impl FnMut(i64, i64) -> DVec3,
) -> DVec3 {
    let count = base.len() as u32;
    let strategies = if st.is_some() { MAP_STRATEGIES } else { 1 };
    let centre = st.map_or((0, 0), |st| (st.x.floor() as i64, st.y.floor() as i64));
    let rot = pixel_rotation(pixel[0], pixel[1]);
    let (w, h) = (width as f32, height as f32);
    let area = f64::from(width) * f64::from(height);
    let mut total = DVec3::ZERO;
    for (i, &[b0, b1]) in base.iter().enumerate() {
        let k = (i as u32 * strategies) / count.max(1);
        let x0 = (strategies as f32 * unit(rotate(b0, rot[0]))).fract();
        let x1 = unit(rotate(b1, rot[1]));
        let (tx, ty) = if k == 0 {
            (
                ((x0 * w).floor() as i64).min(i64::from(width) - 1),
                ((x1 * h).floor() as i64).min(i64::from(height) - 1),
            )
        } else {
            let half = window_half(k);
            let side = (2 * half + 1) as f32;
            (
                centre.0 - half + ((x0 * side).floor() as i64).min(2 * half),
                centre.1 - half + ((x1 * side).floor() as i64).min(2 * half),
            )
        };
        let mut density = f64::from(block_size(0, count, strategies)) / area;
        for l in 1..strategies {
            let half = window_half(l);
            if (tx - centre.0).abs() <= half && (ty - centre.1).abs() <= half {
                let side = (2 * half + 1) as f64;
                density += f64::from(block_size(l, count, strategies)) / (side * side);
            }
        }
        total += integrand(tx, ty) / density;
    }
    total
}

/// `floor(st + offset)` in f32, as integer texel coordinates. `as` saturates like WGSL's
/// f32 -> i32; a saturated texel is off the map.
fn sample_texel(st: Vec2, offset: Vec2) -> (i64, i64) {
    let p = st + offset;
    (p.x.floor() as i64, p.y.floor() as i64)
}

/// `max(0, floor(c - r)) ..= min(size - 1, floor(c + r))`; empty (`lo > hi`) when the disk misses
/// the map or the map is empty.
fn clipped_span(centre: f32, radius: f32, size: u32) -> (i64, i64) {
    let lo = ((centre - radius).floor() as i64).max(0);
    let hi = ((centre + radius).floor() as i64).min(i64::from(size) - 1);
    (lo, hi)
}

#[cfg(test)]
mod tests {
    use std::f64::consts::PI;

    use super::*;
    use crate::sequence::{DIM_RADIUS, xi};

    /// A map large enough that no sample leaves it: the integrand alone decides.
    const HUGE: u32 = 1 << 20;

    fn params(sampler: Sampler, vpl_count: u32, radius: f32) -> GatherParams {
        GatherParams {
            sampler,
            vpl_count,
            radius_texels: radius,
            strength: 1.0,
            clamp_k: 1.0,
        }
    }

    fn estimate(sampler: Sampler, n: u32, r: f32, f: impl Fn(f64) -> f64) -> f64 {
        let st = Vec2::splat(HUGE as f32 / 2.0 + 0.5);
        let centre = glam::DVec2::new(f64::from(st.x), f64::from(st.y));
        Footprint::of(&params(sampler, n, r))
            .sum(Some(st), HUGE, HUGE, |i, j| {
                let texel_centre = glam::DVec2::new(i as f64 + 0.5, j as f64 + 0.5);
                DVec3::splat(f(texel_centre.distance(centre)))
            })
            .x
    }

    #[test]
    fn paper_and_unbiased_are_exact_in_expectation_for_a_constant() {
        // With a constant integrand each estimate is `pi r^2` times the sample mean of `3 xi1^2`
        // (paper) or `2 xi1` (unbiased): exact in expectation, and within the sampling error of
        // those means. The tolerance is 4 standard deviations of the sample mean.
        let r = 12.0f32;
        let area = PI * f64::from(r * r);
        for n in [256u32, 4096, 65536] {
            let mean = |w: fn(f64) -> f64| {
                (0..n).map(|i| w(f64::from(xi(i, DIM_RADIUS)))).sum::<f64>() / f64::from(n)
            };
            let paper = estimate(Sampler::Paper, n, r, |_| 1.0);
            let unbiased = estimate(Sampler::Unbiased, n, r, |_| 1.0);
            // The estimates are exactly area times those means (the integrand does not vary).
            assert!((paper / area - mean(|x| 3.0 * x * x)).abs() < 1e-12);
            assert!((unbiased / area - mean(|x| 2.0 * x)).abs() < 1e-12);
            // sd of 3 xi^2 is sqrt(9/5 - 1) = 0.894; of 2 xi it is sqrt(4/3 - 1) = 0.577.
            let sqrt_n = f64::from(n).sqrt();
            assert!(
                (paper / area - 1.0).abs() < 4.0 * 0.894 / sqrt_n,
                "n {n}: {paper}"
            );
            assert!(
                (unbiased / area - 1.0).abs() < 4.0 * 0.577 / sqrt_n,
                "n {n}: {unbiased}"
            );
        }
    }

    #[test]
    fn paper_is_biased_for_a_non_constant_integrand() {
        // f(u) = |u - st|: the disk integral is 2 pi r^3 / 3, the paper weights converge to
        // 3 pi r^2 E[xi1^2 * r xi1] = 3 pi r^3 / 4, i.e. 9/8 of it; the unbiased ones to 1.
        let r = 200.0f32;
        let exact = 2.0 * PI * f64::from(r).powi(3) / 3.0;
        let n = 1 << 18;
        let paper = estimate(Sampler::Paper, n, r, |d| d) / exact;
        let unbiased = estimate(Sampler::Unbiased, n, r, |d| d) / exact;
        let full = estimate(Sampler::Full, 0, r, |d| d) / exact;
        assert!((paper - 9.0 / 8.0).abs() < 0.01, "paper / exact = {paper}");
        assert!(
            (unbiased - 1.0).abs() < 0.01,
            "unbiased / exact = {unbiased}"
        );
        assert!((full - 1.0).abs() < 0.001, "full / exact = {full}");
    }

    #[test]
    fn disk_counts_the_lattice_points_in_the_circle() {
        // st at a texel corner: centres are at half-integer offsets. Count them by brute force.
        let st = Vec2::new(10.0, 10.0);
        let r = 3.0f32;
        let count = Footprint::Disk { radius: r }
            .sum(Some(st), 20, 20, |_, _| DVec3::ONE)
            .x;
        let mut expected = 0;
        for j in 0..20 {
            for i in 0..20 {
                let (dx, dy) = (i as f32 + 0.5 - 10.0, j as f32 + 0.5 - 10.0);
                if dx * dx + dy * dy <= 9.0 {
                    expected += 1;
                }
            }
        }
        assert_eq!(count, f64::from(expected));
        assert_eq!(expected, 32);
    }

    #[test]
    fn disk_is_clipped_to_the_map() {
        let mut visited = Vec::new();
        Footprint::Disk { radius: 1e9 }.sum(Some(Vec2::new(-5.0, 1.0)), 3, 2, |i, j| {
            visited.push((i, j));
            DVec3::ZERO
        });
        assert_eq!(visited, [(0, 0), (1, 0), (2, 0), (0, 1), (1, 1), (2, 1)]);
    }

    #[test]
    fn local_footprints_need_a_coordinate_and_whole_does_not() {
        let one = |_, _| DVec3::ONE;
        assert_eq!(
            Footprint::Disk { radius: 5.0 }.sum(None, 4, 4, one),
            DVec3::ZERO
        );
        assert_eq!(
            Footprint::of(&params(Sampler::Unbiased, 8, 5.0)).sum(None, 4, 4, one),
            DVec3::ZERO
        );
        assert_eq!(Footprint::Whole.sum(None, 4, 3, one), DVec3::splat(12.0));
    }

    #[test]
    fn map_is_unbiased_for_the_whole_map_over_pixel_rotations() {
        // A 64x64 map, an integrand peaked at the receiver (as 1/d^2 is) plus a constant: the
        // mean of the map estimate over many pixels (each its own rotation) is the exact sum.
        let (w, h) = (64u32, 64u32);
        let st = Vec2::new(20.3, 41.7);
        let f = |i: i64, j: i64| {
            if i < 0 || j < 0 || i >= i64::from(w) || j >= i64::from(h) {
                return DVec3::ZERO;
            }
            let d2 = (i as f64 + 0.5 - 20.3).powi(2) + (j as f64 + 0.5 - 41.7).powi(2);
            DVec3::splat(1.0 + 50.0 / d2.max(1.0))
        };
        let exact: f64 = (0..i64::from(h))
            .flat_map(|j| (0..i64::from(w)).map(move |i| (i, j)))
            .map(|(i, j)| f(i, j).x)
            .sum();
        let footprint = Footprint::of(&params(Sampler::Map, 32, 0.0));
        let pixels = 4000u32;
        let mean = (0..pixels)
            .map(|p| footprint.sum_at([p % 97, p / 97], Some(st), w, h, f).x)
            .sum::<f64>()
            / f64::from(pixels);
        assert!(
            (mean / exact - 1.0).abs() < 0.01,
            "mean {mean}, exact {exact}"
        );
        // Without a coordinate the whole map is sampled uniformly: still unbiased.
        let uniform = (0..pixels)
            .map(|p| footprint.sum_at([p % 97, p / 97], None, w, h, f).x)
            .sum::<f64>()
            / f64::from(pixels);
        assert!(
            (uniform / exact - 1.0).abs() < 0.02,
            "uniform {uniform}, exact {exact}"
        );
    }

    #[test]
    fn map_blocks_cover_every_index_once() {
        for count in [1u32, 3, 4, 7, 32, 33, 1000] {
            let total: u32 = (0..MAP_STRATEGIES)
                .map(|l| block_size(l, count, MAP_STRATEGIES))
                .sum();
            assert_eq!(total, count);
            for l in 0..MAP_STRATEGIES {
                let by_index = (0..count)
                    .filter(|i| i * MAP_STRATEGIES / count == l)
                    .count();
                assert_eq!(block_size(l, count, MAP_STRATEGIES) as usize, by_index);
            }
        }
    }
}
