//! What the optional effects of the RSM pipelines are worth on one scene, and which of them to
//! turn on within a frame budget (docs/effects.md).
//!
//! # The estimates
//! Both take the light maps and the camera's G-buffer as the CPU reference takes them (plain
//! read-back images, [`LightMaps`]), and the scene's triangles in a [`Bvh`], and return an
//! [`Estimate`]: a value and its standard error, from a few hundred to a few thousand random
//! samples (deterministic for a seed).
//! - [`blocked_share`]: the share of the indirect light that VPL visibility (`rsm.occlusion`)
//!   removes, `B = 1 - sum_x L(rho_x E_vis(x)) / sum_x L(rho_x E(x))` over the G-buffer's
//!   geometry pixels, every texel of every map gathered (`L` the luminance): what the whole-map
//!   gather with exact visibility (bounce-reference's `with_visibility`) says. Pairs
//!   `(x, p)` are drawn in proportion to their unoccluded contribution (as the reservoir of
//!   shaders/occlusion.wgsl draws its VPL, but over the pixels too), so each shadow ray is a
//!   Bernoulli trial whose mean is exactly `B`.
//! - [`bounce_powers`]: the power of bounces 2 and 3 against bounce 1's,
//!   `P_k / P_1` with `P_k` the luminance of the flux every texel of the maps reflects at bounce
//!   `k`, as bounce-reference's `next_bounce` iteration (whole map, with exact visibility if
//!   asked) computes it: paths of `k` texels, the first drawn in proportion to its flux, each
//!   next among the light's own texels (bounces do not cross lights) in proportion to what it
//!   receives from the one before and passes on, a shadow ray per step.
//!
//! # The choice
//! [`choose`] takes the estimates, each configuration's measured frame time and a budget and
//! returns the configuration whose estimated error (the share of the exact indirect light that
//! what is left off changes) is least within the budget, keeping the previous choice unless the
//! new one is better by more than the hysteresis; [`Choice::explain`] says why, per effect.

mod blocked;
mod bounces;
mod choice;
mod error;
mod estimate;
mod explain;
mod maps;
mod random;
mod running;

pub use blocked::blocked_share;
pub use bounces::{BouncePowers, bounce_powers};
pub use choice::{Budget, Candidate, Choice, Config, Fixed, Hysteresis, Worth, choose};
pub use error::EffectsError;
pub use estimate::Estimate;
pub use maps::{LightMaps, Vpl, luminance};
pub use running::Tracker;

pub use bounce_reference::{Bvh, DirectLight};
