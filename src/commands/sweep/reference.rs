//! The references of a sweep, computed on the CPU by `bounce-reference` from the read-back maps,
//! on a fixed pseudo-random subset of the geometry pixels, and the errors against them.

use anyhow::{Result, anyhow};
use bounce_reference::{
    Bvh, GBuffer, GatherParams, Gatherer, Image4, LightSpace, Rsm, is_geometry, pcg_hash,
};

/// Up to `count` geometry pixels (row-major indices), chosen by a hash of the index so that the
/// subset is spread over the image and does not line up with the interpolation grid; all of them
/// when there are fewer. Sorted, so the same inputs always give the same subset.
pub fn choose_pixels(position: &Image4, count: usize) -> Vec<usize> {
    let mut geometry: Vec<(u32, usize)> = position
        .data
        .iter()
        .enumerate()
        .filter(|(_, p)| is_geometry(p[3]))
        .map(|(i, _)| (pcg_hash(i as u32 ^ 0x9E37_79B9), i))
        .collect();
    geometry.sort_unstable();
    geometry.truncate(count);
    let mut chosen: Vec<usize> = geometry.into_iter().map(|(_, i)| i).collect();
    chosen.sort_unstable();
    chosen
}

/// The reference indirect radiance at `pixels`, with `params` (the reference's sampler) and,
/// given `occluders`, exact visibility; spread over the machine's cores.
pub fn radiance_at(
    gbuffer: &GBuffer,
    rsm: &Rsm,
    light: &LightSpace,
    params: &GatherParams,
    pixels: &[usize],
    occluders: Option<&Bvh>,
) -> Result<Vec<[f64; 3]>> {
    gbuffer.validate()?;
    let mut gatherer = Gatherer::new(rsm, light, params)?;
    if let Some(bvh) = occluders {
        gatherer = gatherer.with_visibility(bvh);
    }
    let width = gbuffer.width().max(1) as usize;
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let chunk = pixels.len().div_ceil(threads).max(1);
    let results: Vec<Vec<[f64; 3]>> = std::thread::scope(|scope| {
        let handles: Vec<_> = pixels
            .chunks(chunk)
            .map(|part| {
                let gatherer = &gatherer;
                scope.spawn(move || {
                    part.iter()
                        .map(|&i| {
                            let (x, y) = ((i % width) as u32, (i / width) as u32);
                            let t = gatherer.pixel(gbuffer, x, y);
                            [f64::from(t[0]), f64::from(t[1]), f64::from(t[2])]
                        })
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().map_err(|_| anyhow!("a reference thread panicked")))
            .collect::<Result<Vec<_>>>()
    })?;
    Ok(results.into_iter().flatten().collect())
}

/// `sqrt(sum (a - b)^2 / sum r^2)` over `count` pixels (`k`) and rgb (`c`): the error `a - b`
/// relative to the magnitude `r` (the reference itself, or the final image the error is part of).
pub fn relative_rmse(
    count: usize,
    test: impl Fn(usize, usize) -> f64,
    reference: impl Fn(usize, usize) -> f64,
    magnitude: impl Fn(usize, usize) -> f64,
) -> f64 {
    let (mut err2, mut mag2) = (0.0, 0.0);
    for k in 0..count {
        for c in 0..3 {
            let d = test(k, c) - reference(k, c);
            err2 += d * d;
            let m = magnitude(k, c);
            mag2 += m * m;
        }
    }
    if err2 == 0.0 && mag2 == 0.0 {
        0.0
    } else {
        (err2 / mag2).sqrt()
    }
}

/// The four errors of a point: its indirect image and its final image (direct + indirect), each
/// against `full` at the point's own RSM resolution and against `whole` at the finest one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Errors {
    pub indirect_full: f64,
    pub final_full: f64,
    pub indirect_whole: f64,
    pub final_whole: f64,
}

/// The errors of a point whose indirect and direct images are `indirect` and `direct`, with the
/// references `full` (same RSM, same radius), `whole` (finest RSM) and the finest RSM's direct
/// light `direct_ref`, all at `pixels`.
pub fn errors(
    pixels: &[usize],
    indirect: &Image4,
    direct: &Image4,
    full: &[[f64; 3]],
    whole: &[[f64; 3]],
    direct_ref: &Image4,
) -> Errors {
    let at = |image: &Image4, k: usize, c: usize| {
        image
            .data
            .get(pixels[k])
            .map_or(f64::NAN, |p| f64::from(p[c]))
    };
    let ind = |k: usize, c: usize| at(indirect, k, c);
    let dir = |k: usize, c: usize| at(direct, k, c);
    let dref = |k: usize, c: usize| at(direct_ref, k, c);
    let n = pixels.len();
    Errors {
        indirect_full: relative_rmse(n, ind, |k, c| full[k][c], |k, c| full[k][c]),
        final_full: relative_rmse(n, ind, |k, c| full[k][c], |k, c| dir(k, c) + full[k][c]),
        indirect_whole: relative_rmse(n, ind, |k, c| whole[k][c], |k, c| whole[k][c]),
        final_whole: relative_rmse(
            n,
            |k, c| dir(k, c) + ind(k, c),
            |k, c| dref(k, c) + whole[k][c],
            |k, c| dref(k, c) + whole[k][c],
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_subset_is_geometry_only_spread_and_deterministic() {
        let position = Image4::from_fn(64, 32, |x, _| {
            [0.0, 0.0, 0.0, if x < 48 { 1.0 } else { 0.0 }]
        });
        let a = choose_pixels(&position, 200);
        assert_eq!(a, choose_pixels(&position, 200));
        assert_eq!(a.len(), 200);
        assert!(a.iter().all(|&i| i % 64 < 48));
        // Spread: every quarter of the geometry's rows has some of them.
        for q in 0..4 {
            assert!(a.iter().any(|&i| (i / 64) / 8 == q), "quarter {q}");
        }
        assert_eq!(choose_pixels(&position, 10_000).len(), 48 * 32);
    }

    #[test]
    fn relative_rmse_uses_the_given_magnitude() {
        let e = relative_rmse(2, |_, _| 1.0, |_, _| 0.0, |_, _| 2.0);
        assert!((e - 0.5).abs() < 1e-12);
        assert_eq!(relative_rmse(2, |_, _| 0.0, |_, _| 0.0, |_, _| 0.0), 0.0);
    }
}
