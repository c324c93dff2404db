//! The power of further bounces against the first, by random paths through the lights' maps.

use bounce_reference::Bvh;
use bounce_reference::vpl::geometric_factor;
use glam::DVec3;

use crate::maps::{LightMaps, Vpl, luminance, vpls};
use crate::random::{Cdf, Random};
use crate::{EffectsError, Estimate};

/// The reflected power of each bounce of the lights' maps.
#[derive(Debug, Clone, PartialEq)]
pub struct BouncePowers {
    /// `P_1`, the luminance of the flux the maps' texels reflect (exact: a sum over them).
    pub first: f64,
    /// `P_k / P_1` for `k = 2, 3, ...`: entry `k - 2`.
    pub relative: Vec<Estimate>,
}

impl BouncePowers {
    /// `P_k / P_1`, for `k >= 2` up to the bounces estimated.
    pub fn relative_to_first(&self, k: u32) -> Option<Estimate> {
        self.relative.get((k as usize).checked_sub(2)?).copied()
    }

    /// `P_k / P_(k-1)`: what bounce `k` carries of the bounce before it.
    pub fn ratio(&self, k: u32) -> Option<Estimate> {
        let this = self.relative_to_first(k)?;
        match k {
            2 => Some(this),
            _ => Some(this.ratio(self.relative_to_first(k - 1)?)),
        }
    }
}

/// `P_k / P_1` for `k` in `2..=max_bounce`, as bounce-reference's `next_bounce` iteration of
/// whole maps computes the bounces (with exact visibility against `occluders` if given), each from
/// `paths` random paths: the first texel drawn in proportion to its flux's luminance, each
/// further one among the texels of the same light that pass a bounce on, in proportion to what
/// it receives from the one before and passes on (visibility aside). The bounce lengths use
/// independent samples.
pub fn bounce_powers(
    maps: &[LightMaps],
    occluders: Option<&Bvh>,
    clamp_k: f32,
    max_bounce: u32,
    paths: usize,
    seed: u64,
) -> Result<BouncePowers, EffectsError> {
    if paths == 0 {
        return Err(EffectsError::NoSamples {
            what: "the bounce powers",
        });
    }
    let vpls = vpls(maps, clamp_k)?;
    let sources = Cdf::new(vpls.iter().map(|v| luminance(v.texel.flux.as_dvec3())));
    let mut receivers: Vec<Vec<usize>> = vec![Vec::new(); maps.len()];
    for (i, v) in vpls.iter().enumerate() {
        if v.reflect != DVec3::ZERO {
            receivers[v.light].push(i);
        }
    }
    let first = sources.total();
    let walk = Walk {
        vpls: &vpls,
        sources: &sources,
        receivers: &receivers,
        occluders,
    };
    let relative = (2..=max_bounce)
        .map(|k| {
            let mut random = Random::new(seed ^ (u64::from(k) << 32));
            let values: Vec<f64> = (0..paths).map(|_| walk.path(k, &mut random)).collect();
            if first > 0.0 {
                Estimate::mean_of(&values).scaled(first)
            } else {
                Estimate {
                    value: 0.0,
                    std_error: 0.0,
                    samples: paths,
                }
            }
        })
        .collect();
    Ok(BouncePowers { first, relative })
}

struct Walk<'a> {
    vpls: &'a [Vpl],
    sources: &'a Cdf,
    receivers: &'a [Vec<usize>],
    occluders: Option<&'a Bvh>,
}

impl Walk<'_> {
    /// One path of `k` texels: its contribution to `P_k` over its probability. Each texel after
    /// the first is drawn in proportion to `G(prev, q) L(reflect_q)`, what it would receive and
    /// pass on without visibility, so the weights vary little; the shadow ray decides the rest.
    fn path(&self, k: u32, random: &mut Random) -> f64 {
        let Some(s) = self.sources.draw(random) else {
            return 0.0;
        };
        let mut prev = &self.vpls[s];
        let mut carried = prev.texel.flux.as_dvec3();
        let mut weight = self.sources.total() / luminance(carried);
        let texels = &self.receivers[prev.light];
        for _ in 1..k {
            let (a, c2) = (prev.texel, prev.c2);
            let g = |q: &Vpl| {
                geometric_factor(a.position, a.normal, q.texel.position, q.texel.normal, c2)
            };
            let next = Cdf::new(texels.iter().map(|&i| {
                let q = &self.vpls[i];
                g(q) * luminance(q.reflect)
            }));
            let Some(j) = next.draw(random) else {
                return 0.0;
            };
            let q = &self.vpls[texels[j]];
            if self
                .occluders
                .is_some_and(|bvh| bvh.occluded_exact(a.position, q.texel.position))
            {
                return 0.0;
            }
            let gq = g(q);
            weight *= next.total() / (gq * luminance(q.reflect));
            carried = carried * gq * q.reflect;
            prev = q;
        }
        weight * luminance(carried)
    }
}
