//! CPU reference of the RSM indirect gather (Dachsbacher & Stamminger 2005, calibrated as in
//! `RADIOMETRY.md`), closed forms to check it against, and image error metrics.
//!
//! It takes the images the GPU read back (plain f32 RGBA arrays) and computes what the indirect
//! compute shader computes, so tests can compare the two. **This comment is the contract between
//! the shader and this crate**: the shader follows it to the letter, and so does the code.
//!
//! # Specification of the gather
//!
//! ## Inputs
//! - Images are row-major, y down: texel `(x, y)` is at index `y * width + x`. Texel `i` covers
//!   the continuous coordinates `[i, i + 1)`, its centre is `i + 0.5`.
//! - G-buffer (camera view, world space): `albedo.rgb` = linear albedo `rho`, `normal.xyz` = unit
//!   normal `n`, `position.xyz` = world position `x`; `position.w` is 1 on geometry, 0 on the
//!   background.
//! - RSM (light view, world space, any `W x H`): `flux.rgb` = the texel's reflectance
//!   `rho_p * w_p` as the 16-bit `rsm.flux` texture stores it (`w_p` in `[0, 1]` is the light's
//!   geometric weight of the texel: 1 for a directional light, a spot light's falloff or solid-angle
//!   share), `normal.xyz` = `n_p`, `position.xyz` = `x_p`; `position.w` is 1 where a surface was
//!   hit, 0 where the texel is empty. Texels are read with `textureLoad` (nearest), never filtered.
//!   Normals are used as stored, not renormalised. The light's colour and brightness are never in
//!   the texture: a channel 1e-9 of the others would underflow f16 (smallest subnormal 6e-8).
//! - Light space: `VP` (world to clip, the matrix that rendered the RSM, wgpu conventions: NDC y
//!   up, z in [0, 1]), `texel_area` = `A_t`, the world area of one texel perpendicular to the
//!   light, and `texel_flux` = the power through one texel per channel, `E_L * A_t` for a
//!   directional light (f32 rgb; the Light block's `texel_flux` field).
//! - Parameters: `sampler`, `N` = `vpl_count` (>= 1 for the stochastic samplers paper, unbiased,
//!   rotated and hammersley; <= 46340 for hammersley), `r` = `radius_texels` (>= 0), `strength`,
//!   `k` = `clamp_k` (>= 0; 0 turns the clamp off).
//! - The pixel `(px, py)`: the G-buffer texel's integer coordinates (the shader's
//!   `global_invocation_id.xy`). Only the per-pixel samplers (rotated, hammersley) use it.
//!
//! ## Per G-buffer pixel
//! If `!(position.w > 0.5)` the output is `(0, 0, 0, 0)`. Otherwise, with `x`, `n`, `rho` as above:
//!
//! 1. **RSM coordinate** (f32): `clip = VP * vec4(x, 1)`. If `!(clip.w > 0)` there is no
//!    coordinate. Else `ndc = clip.xyz / clip.w`, `uv = (ndc.x * 0.5 + 0.5, 0.5 - ndc.y * 0.5)`,
//!    `st = uv * vec2(W, H)`; if `st` is not finite there is no coordinate. Without a coordinate
//!    the samplers give `S = 0`, except Whole, which does not use `st`.
//! 2. **Clamp**: `c2 = k^2 * texel_area` (a squared world distance).
//! 3. **Contribution of RSM texel `p`** at integer coordinates `(i, j)`: 0 if `(i, j)` is outside
//!    the RSM or `position_p.w < 0.5`. Else
//!    `Phi_p = flux_p.rgb * texel_flux` (f32, per channel: the texel's reflected flux in W),
//!    `d = x - x_p`, `d2 = dot(d, d)`,
//!    `num = max(0, dot(n_p, d)) * max(0, dot(n, -d))`, `m = max(d2, c2)`,
//!    `E_p = Phi_p * ((num / m) / (PI * m))` if `m > 0`, else 0, in that order: `m^2` is never
//!    formed (it overflows f32 for distances beyond 1.8e9, where `num / m <= 1` does not).
//!    (Back-facing pairs give `num = 0` exactly, coplanar ones 0 or a product of two rounding
//!    errors, about `1e-13 d2`; for `c2 > 0` this is never `0/0`.)
//! 4. **Sequence** (u32 arithmetic wraps; every value is a 24-bit integer `b`, used as
//!    `unit(b) = f32(b) * (1.0 / 16777216.0)`, exact in f32):
//!    ```text
//!    pcg_hash(v) { state = v * 747796405 + 2891336453;
//!                  word = ((state >> ((state >> 28) + 4)) ^ state) * 277803737;
//!                  return (word >> 22) ^ word; }
//!    bits(i, dim) = pcg_hash(2 * i + dim) >> 8
//!    xi(i, dim) = unit(bits(i, dim))
//!    ```
//!    - paper, unbiased: `xi1_i = xi(i, 0)`, `xi2_i = xi(i, 1)`: the same pattern serves every
//!      pixel.
//!    - rotated: the same base points, rotated per pixel (Cranley-Patterson):
//!      `b_d = (bits(i, d) + rot_d) & 0xFFFFFF`, `xi1_i = unit(b_0)`, `xi2_i = unit(b_1)`, with
//!      ```text
//!      seed  = pcg_hash(px + pcg_hash(py))
//!      rot_d = pcg_hash(seed + d) >> 8          // d = 0, 1
//!      ```
//!    - hammersley: the `N`-point Hammersley set, rotated per pixel the same way:
//!      `b_d = (h_d(i) + rot_d) & 0xFFFFFF` with
//!      ```text
//!      q = 8388608 / N, m = 8388608 % N        // 2^23, integer division
//!      h_0(i) = (2i + 1) * q + ((2i + 1) * m) / N   // = floor((i + 0.5) / N * 2^24), exact
//!      h_1(i) = reverseBits(i) >> 8            // the base-2 radical inverse of i, 24 bits
//!      ```
//! 5. **Sample `i`** (f32, in this order): `angle = 6.2831855 * xi2_i`,
//!    `offset = (r * xi1_i) * vec2(sin(angle), cos(angle))`, `p = st + offset`,
//!    `texel_i = vec2<i32>(floor(p))`.
//! 6. **Samplers**, `S` = irradiance (rgb):
//!    - `paper`: `S = (3 * PI * r^2 / N) * sum_{i<N} xi1_i^2 * E_p(texel_i)`
//!    - `unbiased`, `rotated`, `hammersley`:
//!      `S = (1 / N) * sum_{i<N} (2 * PI * r^2 * xi1_i) * E_p(texel_i)` (the inverse density of
//!      the polar mapping: unbiased for the disk sum whatever the rotation)
//!    - `full`: `S = sum of E_p` over the texels `(i, j)` with
//!      `i` in `max(0, floor(st.x - r)) ..= min(W - 1, floor(st.x + r))`, `j` likewise with `st.y`
//!      and `H`, kept when `(i + 0.5 - st.x)^2 + (j + 0.5 - st.y)^2 <= r^2` (f32).
//!    - `whole`: `S = sum of E_p` over every texel of the RSM.
//! 7. **Output**: `L_ind = strength * rho / PI * S` (rgb), alpha 1.
//!
//! ## Visibility (optional, CPU only for now)
//! The RSM gather above ignores what lies between a VPL and the receiver. With occluders
//! ([`Gatherer::with_visibility`], a [`Bvh`] of plain triangles, e.g. from
//! [`indexed_triangles`]), step 3's contribution becomes `E_p * V`, where `V = 0` when a triangle
//! blocks the segment from `x_p` to `x` and `V = 1` otherwise:
//! - the segment is `x_p + t (x - x_p)` over the open interval `t` in `(T_MIN, T_MAX)` =
//!   `(1e-4, 1 - 1e-4)` of bounce-bvh, so the surfaces the VPL and the receiver lie on do not
//!   block it (a VPL on the floor seen by a receiver on the wall beside it is visible);
//! - the test is [`Bvh::occluded_exact`]: Möller–Trumbore in f64 from the triangles' f32
//!   vertices (two-sided), over boxes padded so that rounding never culls a hit;
//! - only contributions with a positive channel are tested; an occluded one is multiplied by 0
//!   (a NaN stays NaN);
//! - the samplers pick the same texels with the same weights as without visibility: visibility
//!   only removes terms.
//!
//! ## Precision, and what to expect when comparing
//! Steps 1 and 5 choose the texels, so this crate does them in f32 in the order written; `Phi_p`
//! is the same f32 product on both sides. Everything else after the texel choice (`E_p`, the
//! weights, the sums) is f64 here and f32 on the GPU, so the two agree to f32 rounding. The GPU's `sin`, `cos`, division and possible FMA contraction are not
//! correctly rounded, so a sample within an ulp of a texel edge can land in the neighbouring texel
//! on one side only: compare with [`relative_rmse`] and [`max_relative_error`] under a tolerance,
//! not bit for bit. The sequences and rotations of step 4 are integer arithmetic: the `xi` values
//! are the same bits on both sides.
//!
//! ## Conventions worth knowing
//! - The validity tests are `position.w > 0.5` (G-buffer) and `position_p.w < 0.5` rejects (RSM),
//!   both as written: a NaN `w` is background in the G-buffer, but counts as a texel in the RSM,
//!   so corrupt RSM data shows up as NaN instead of being hidden.
//! - `full` with a radius covering the RSM visits the same texels in the same order as `whole`.
//! - [`clamp_energy_loss`] measures the share of the whole-RSM irradiance the clamp removes
//!   (clamped vs `c2 = 0` sums over the geometry pixels; `d2 = 0` pairs add 0 to both).
//! - Entry points check sizes and parameters and return [`ReferenceError`]; nothing panics on
//!   malformed readbacks (a lookup past a short buffer reads as an empty texel).
//!
//! # Map of the crate
//! - [`image`](Image4), [`inputs`](GBuffer): the data; [`sampler`](Sampler): samplers and parameters.
//! - [`sequence`], [`pattern`]: the sample sequences, the per-pixel rotation, and the weighted
//!   patterns built from them.
//! - [`projection`](rsm_coordinate), [`vpl`](PixelLight), [`footprint`](Footprint): steps 1, 3, 6.
//! - [`gather`](mod@gather): the whole computation; [`clamp_loss`](clamp_energy_loss).
//! - [`visibility`]: the `V` of the optional exact visibility, and occluder triangles from an
//!   indexed mesh.
//! - [`bounce`](next_bounce): a further bounce of a light's map (`rsm.bounces`), as the GPU's
//!   shaders/lib/bounce.wgsl computes it.
//! - [`closed_form`]: analytic irradiance of lit disks and squares; [`metrics`]: image errors.
//! - [`spot_plane`]: the exact one-bounce irradiance from a spot-lit Lambertian patch, by
//!   [`quadrature`] (Gauss–Legendre, adaptive): what a spot light's gather converges to.

pub mod bounce;
pub mod clamp_loss;
pub mod closed_form;
mod error;
pub mod footprint;
pub mod gather;
mod image;
mod inputs;
pub mod metrics;
pub mod pattern;
pub mod projection;
pub mod quadrature;
mod sampler;
pub mod sequence;
pub mod spot_plane;
pub mod visibility;
pub mod vpl;

pub use bounce::{BOUNCE_MIN_COS, DirectLight, next_bounce};
pub use clamp_loss::{ClampEnergyLoss, clamp_energy_loss};
pub use closed_form::{disk_irradiance, square_irradiance};
pub use error::ReferenceError;
pub use footprint::Footprint;
pub use gather::{Gatherer, gather, gather_irradiance_at, gather_radiance_at};
pub use image::Image4;
pub use inputs::{GBuffer, LightSpace, Rsm, is_geometry};
pub use metrics::{geometry_mask, has_non_finite, max_relative_error, mean_rgb, relative_rmse};
pub use pattern::{PerPixelPattern, WeightedSample};
pub use projection::rsm_coordinate;
pub use quadrature::{AdaptiveOptions, Integral};
pub use sampler::{GatherParams, Sampler};
pub use sequence::{hammersley_bits, pcg_hash, pixel_rotation, xi};
pub use spot_plane::{
    LambertianPatch, Receiver, SpotSource, spot_irradiance, spot_plane_irradiance,
    spot_plane_irradiance_fixed,
};
pub use visibility::{Bvh, indexed_triangles};
pub use vpl::PixelLight;
