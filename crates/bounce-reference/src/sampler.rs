//! Which estimator of the disk sum a gather uses, and the parameters of a gather.
//!
//! To add a sampler (e.g. a rotated or a Hammersley pattern): a variant here, listed in `ALL`. Every
//! `match` on `Sampler` is exhaustive (no `_` arm), so the compiler then points at each place that
//! needs an arm: the name, the two properties below, `Footprint::of` and the weights in
//! `pattern.rs`.

use crate::ReferenceError;

/// The estimator of `S`, the sum of `E_p` over the RSM texels around the receiver.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Sampler {
    /// The paper's weights: `S = 3 pi r^2 / N * sum xi1^2 E_p`. Exact for a constant integrand,
    /// biased otherwise; kept so the report can show what the heuristic costs.
    Paper,
    /// Importance weights of the polar mapping: `S = 1/N * sum 2 pi r^2 xi1 E_p`. Unbiased for
    /// the disk integral.
    Unbiased,
    /// Every texel whose centre lies in the disk of radius `r`: the sampling-error-free reference.
    Full,
    /// Every texel of the RSM: no radius bias either.
    Whole,
    /// The unbiased estimator with the sequence rotated per pixel (Cranley-Patterson, by a hash
    /// of the pixel): the same cost, the paper's structured artifacts traded for noise.
    Rotated,
    /// The unbiased estimator on the `N`-point Hammersley set (stratified radius, radical-inverse
    /// angle), rotated per pixel like `Rotated`: randomised quasi-Monte Carlo.
    Hammersley,
    /// The `N`-point Hammersley set over the whole map, rotated per pixel: texel
    /// `floor(xi * (W, H))`, weight `W H / N`. Unbiased for the whole map's sum (no radius), the
    /// sampler the converging pipeline accumulates over frames (each frame rotates it again).
    Map,
}

impl Sampler {
    /// Every sampler, in the order of the docs; the index in this list is the option index of
    /// `rsm.sampler` in the shipped pipelines and the `SAMPLER_*` constants of
    /// shaders/lib/samplers.wgsl (crates/bounce-shader/tests/samplers.rs checks all three).
    pub const ALL: [Sampler; 7] = [
        Sampler::Paper,
        Sampler::Unbiased,
        Sampler::Full,
        Sampler::Whole,
        Sampler::Rotated,
        Sampler::Hammersley,
        Sampler::Map,
    ];

    /// The name used on the command line, in pipeline files and in reports.
    pub fn name(self) -> &'static str {
        match self {
            Sampler::Paper => "paper",
            Sampler::Unbiased => "unbiased",
            Sampler::Full => "full",
            Sampler::Whole => "whole",
            Sampler::Rotated => "rotated",
            Sampler::Hammersley => "hammersley",
            Sampler::Map => "map",
        }
    }

    /// The index of the sampler in [`Sampler::ALL`]: the value of the shader's `rsm_sampler`.
    pub fn index(self) -> u32 {
        match self {
            Sampler::Paper => 0,
            Sampler::Unbiased => 1,
            Sampler::Full => 2,
            Sampler::Whole => 3,
            Sampler::Rotated => 4,
            Sampler::Hammersley => 5,
            Sampler::Map => 6,
        }
    }

    /// The sampler called `name` (exact, lower case).
    pub fn from_name(name: &str) -> Result<Self, ReferenceError> {
        Self::ALL
            .into_iter()
            .find(|s| s.name() == name)
            .ok_or_else(|| ReferenceError::UnknownSampler {
                name: name.to_owned(),
                known: Self::ALL.map(Sampler::name).join(", "),
            })
    }

    /// Whether the sampler draws `vpl_count` samples (and so needs `vpl_count > 0`).
    pub fn is_stochastic(self) -> bool {
        match self {
            Sampler::Paper
            | Sampler::Unbiased
            | Sampler::Rotated
            | Sampler::Hammersley
            | Sampler::Map => true,
            Sampler::Full | Sampler::Whole => false,
        }
    }

    /// Whether the sample pattern depends on the pixel (a per-pixel rotation), so that the
    /// estimate at a receiver depends on which G-buffer pixel it is.
    pub fn is_per_pixel(self) -> bool {
        match self {
            Sampler::Rotated | Sampler::Hammersley | Sampler::Map => true,
            Sampler::Paper | Sampler::Unbiased | Sampler::Full | Sampler::Whole => false,
        }
    }

    /// Whether the sampler looks only at a disk of `radius_texels` around the receiver.
    pub fn uses_radius(self) -> bool {
        match self {
            Sampler::Paper
            | Sampler::Unbiased
            | Sampler::Full
            | Sampler::Rotated
            | Sampler::Hammersley => true,
            Sampler::Whole | Sampler::Map => false,
        }
    }
}

impl std::fmt::Display for Sampler {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for Sampler {
    type Err = ReferenceError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Self::from_name(s)
    }
}

/// The parameters of one gather (the shader's uniforms).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GatherParams {
    pub sampler: Sampler,
    /// `N`, the number of samples of the stochastic samplers; ignored by `Full` and `Whole`.
    pub vpl_count: u32,
    /// `r`, the disk radius in RSM texels; ignored by `Whole`.
    pub radius_texels: f32,
    /// Scale of the indirect term; 1.0 is physically calibrated.
    pub strength: f32,
    /// `k` of the clamp `d^2 >= k^2 * texel_area`; 0 turns the clamp off.
    pub clamp_k: f32,
}

impl GatherParams {
    /// Every texel of the map (`Sampler::Whole`), strength 1, clamp `k`: the converged
    /// gather the references compare with.
    pub fn whole(clamp_k: f32) -> GatherParams {
        GatherParams {
            sampler: Sampler::Whole,
            vpl_count: 1,
            radius_texels: 0.0,
            strength: 1.0,
            clamp_k,
        }
    }

    /// Checks the parameters the chosen sampler uses (an unused one may hold anything).
    pub fn validate(&self) -> Result<(), ReferenceError> {
        let invalid = |name, value: f64, reason| ReferenceError::InvalidParameter {
            name,
            value,
            reason,
        };
        if self.sampler.is_stochastic() && self.vpl_count == 0 {
            return Err(invalid(
                "vpl_count",
                0.0,
                "a stochastic sampler needs >= 1 sample",
            ));
        }
        if self.sampler == Sampler::Hammersley
            && self.vpl_count > crate::sequence::HAMMERSLEY_MAX_COUNT
        {
            return Err(invalid(
                "vpl_count",
                f64::from(self.vpl_count),
                "the Hammersley points are exact for at most 46340 samples",
            ));
        }
        let r = self.radius_texels;
        if self.sampler.uses_radius() && !(r.is_finite() && r >= 0.0) {
            return Err(invalid(
                "radius_texels",
                f64::from(r),
                "must be finite and >= 0",
            ));
        }
        if !self.strength.is_finite() {
            return Err(invalid(
                "strength",
                f64::from(self.strength),
                "must be finite",
            ));
        }
        if !(self.clamp_k.is_finite() && self.clamp_k >= 0.0) {
            return Err(invalid(
                "clamp_k",
                f64::from(self.clamp_k),
                "must be finite and >= 0",
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        for sampler in Sampler::ALL {
            assert_eq!(Sampler::from_name(sampler.name()), Ok(sampler));
            assert_eq!(sampler.to_string().parse::<Sampler>(), Ok(sampler));
        }
        assert_eq!(
            Sampler::ALL.map(Sampler::name),
            [
                "paper",
                "unbiased",
                "full",
                "whole",
                "rotated",
                "hammersley",
                "map"
            ]
        );
        for (i, sampler) in Sampler::ALL.into_iter().enumerate() {
            assert_eq!(sampler.index() as usize, i);
        }
    }

    #[test]
    fn an_unknown_name_lists_the_known_ones() {
        let err = Sampler::from_name("Paper").unwrap_err();
        assert_eq!(
            err.to_string(),
            "unknown sampler \"Paper\"; known samplers: paper, unbiased, full, whole, rotated, hammersley, map"
        );
    }

    #[test]
    fn validate_checks_only_what_the_sampler_uses() {
        let base = GatherParams {
            sampler: Sampler::Whole,
            vpl_count: 0,
            radius_texels: f32::NAN,
            strength: 1.0,
            clamp_k: 1.0,
        };
        assert_eq!(base.validate(), Ok(()));
        let full = GatherParams {
            sampler: Sampler::Full,
            ..base
        };
        assert!(full.validate().is_err());
        let unbiased = GatherParams {
            sampler: Sampler::Unbiased,
            radius_texels: 4.0,
            ..base
        };
        assert!(unbiased.validate().is_err());
        assert_eq!(
            GatherParams {
                vpl_count: 1,
                ..unbiased
            }
            .validate(),
            Ok(())
        );
        let hammersley = GatherParams {
            sampler: Sampler::Hammersley,
            radius_texels: 4.0,
            vpl_count: 46_340,
            ..base
        };
        assert_eq!(hammersley.validate(), Ok(()));
        assert!(
            GatherParams {
                vpl_count: 46_341,
                ..hammersley
            }
            .validate()
            .is_err()
        );
        assert!(
            GatherParams {
                clamp_k: -1.0,
                ..base
            }
            .validate()
            .is_err()
        );
        assert!(
            GatherParams {
                strength: f32::INFINITY,
                ..base
            }
            .validate()
            .is_err()
        );
    }
}
