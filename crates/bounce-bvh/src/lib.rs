//! A bounding volume hierarchy over triangles that answers one question: does anything block the
//! segment between two points? The CPU reference asks it in f64 ([`Bvh::occluded_exact`]); a
//! WGSL shader asks it in f32 from [`Bvh::gpu_words`] uploaded as a storage buffer, following
//! [`Bvh::occluded`] (and [`occluded_packed`], the same traversal reading only those words).
//! **This comment is the contract between the shader and this crate.**
//!
//! # Build
//! [`Bvh::build`] takes plain triangles `[[Vec3; 3]]` and skips (counting them in
//! [`Bvh::skipped`]) those with a non-finite vertex, a non-finite f32 edge, or zero area (the f64
//! cross product of the edges is exactly 0), and any past [`MAX_TRIANGLES`]. Binned SAH (16 bins
//! of the centroid bounds on each axis), leaves of at most [`LEAF_SIZE`] triangles; a node at
//! depth [`MAX_DEPTH`] (the root is depth 1) is a leaf whatever its size, so no path is longer and
//! a 32-entry stack always suffices. Deterministic. An empty input gives 0 nodes, and nothing is
//! ever occluded.
//!
//! Every box is widened by [`BOX_PAD`] times the largest coordinate magnitude of the scene, many
//! ulps: rounding in the f32 slab test (or a GPU's 2.5-ulp division) does not cull a triangle that
//! the triangle test hits, so the tree answers like a loop over all triangles.
//!
//! # The test (f32, in this order)
//! ```text
//! o = from; d = to - from
//! if any of from, to, d is not finite: not occluded
//! inv_i = 1.0 / (d_i if |d_i| > 1e-30 else 1e-30)        // per axis; never 0 * inf = NaN
//!
//! box (min, max):  t0 = (min - o) * inv; t1 = (max - o) * inv
//!                  lo = min(t0, t1); hi = max(t0, t1)     // per component
//!                  tnear = max(max(lo.x, lo.y), lo.z); tfar = min(min(hi.x, hi.y), hi.z)
//!                  hit: tnear <= tfar && tfar > T_MIN && tnear < T_MAX
//!
//! triangle (v0, e1, e2), two-sided Möller–Trumbore:
//!     p = cross(d, e2); det = dot(e1, p)
//!     if !(abs(det) >= 1e-30): miss
//!     inv_det = 1.0 / det; s = o - v0
//!     u = dot(s, p) * inv_det;           if !(u >= 0 && u <= 1): miss
//!     q = cross(s, e1)
//!     v = dot(d, q) * inv_det;           if !(v >= 0 && u + v <= 1): miss
//!     t = dot(e2, q) * inv_det;          hit: t > T_MIN && t < T_MAX
//! ```
//! The rejections are written as "not accepted" so that a NaN rejects (on the CPU; WGSL does not
//! promise NaN semantics, which is why non-finite segments are refused up front). The open range
//! `(T_MIN, T_MAX)` is what keeps a segment that starts or ends on a surface (a VPL on the floor,
//! a receiver on the wall) from being blocked by that surface.
//!
//! Traversal: any-hit, depth-first, iterative over a stack of 32 u32 node indices holding the
//! root at first. Pop a node; if its box is hit, a leaf tests its triangles in order and returns
//! `true` at the first hit, an interior node pushes its right child then its left (so the left is
//! popped next). The stack empty: `false`.
//!
//! The f64 test ([`Bvh::occluded_exact`]) is the same with `f64` throughout: triangles from their
//! f32 input vertices (edges formed in f64), a determinant that is exactly 0 as the only parallel
//! case, `1e-300` in place of `1e-30` in `inv`, and the boxes widened by [`EXACT_PAD`] times the
//! largest of the scene's and the segment's coordinates.
//!
//! # Packed layout ([`Bvh::gpu_words`], `array<vec4<f32>>`)
//! Integers are stored as the f32 with their bits (`f32::from_bits(u)`); the shader reads them
//! with `bitcast<u32>(w)`.
//! - Word 0, the header: `x` = node count, `y` = triangle count, `z` = `tri_off`, the word of
//!   triangle 0 (`1 + 2 * node_count`), `w` = 0; all as bits. Always present, so the buffer is
//!   never empty.
//! - Node `n` (the root is node 0) occupies words `1 + 2n` and `2 + 2n`:
//!   `a = (min.xyz, bits(first))`, `b = (max.xyz, bits(count))`. `count == 0`: an interior node,
//!   whose left child is node `n + 1` (depth-first order) and right child node `first`.
//!   `count > 0`: a leaf holding triangles `first .. first + count`.
//! - Triangle `t` occupies words `tri_off + 3t .. tri_off + 3t + 3`: `(v0, 0)`, `(e1, 0)`,
//!   `(e2, 0)` with `e1 = v1 - v0`, `e2 = v2 - v0` formed in f32 at build time, in the tree's
//!   triangle order ([`Bvh::input_indices`] maps it back to the input).
//!
//! A WGSL traversal (what [`occluded_packed`] does, line for line; the visit bound only guards
//! against a malformed buffer and is never reached by a well-formed one):
//! ```text
//! @group(..) @binding(..) var<storage, read> bvh: array<vec4<f32>>;
//! fn occluded(from: vec3<f32>, to: vec3<f32>) -> bool {
//!     let header = bitcast<vec4<u32>>(bvh[0]);
//!     let node_count = header.x; let tri_off = header.z;
//!     let d = to - from;
//!     if node_count == 0u || !all_finite(from, to, d) { return false; }
//!     let inv = 1.0 / select(vec3(1e-30), d, abs(d) > vec3(1e-30));
//!     var stack: array<u32, 32>; stack[0] = 0u; var len = 1u; var visits = 0u;
//!     while len > 0u && visits < node_count {
//!         visits += 1u; len -= 1u; let n = stack[len];
//!         let a = bvh[1u + 2u * n]; let b = bvh[2u + 2u * n];
//!         if !box_hit(a.xyz, b.xyz, from, inv) { continue; }
//!         let first = bitcast<u32>(a.w); let count = bitcast<u32>(b.w);
//!         if count > 0u {
//!             for (var t = first; t < first + count; t += 1u) {
//!                 let w = tri_off + 3u * t;
//!                 if triangle_hit(bvh[w].xyz, bvh[w + 1u].xyz, bvh[w + 2u].xyz, from, d) { return true; }
//!             }
//!         } else if len + 2u <= 32u {
//!             stack[len] = first; stack[len + 1u] = n + 1u; len += 2u;
//!         }
//!     }
//!     return false;
//! }
//! ```
//! `all_finite`, `box_hit` and `triangle_hit` are the steps of "The test" above. WGSL has no
//! `isnan` and may assume finite floats, so `all_finite` (e.g. `abs(x) <= 3.4028235e38` per
//! component) is best effort there; G-buffer and RSM positions are finite in practice. A GPU may
//! fuse multiplies and adds and divides to 2.5 ulp, so it agrees with [`Bvh::occluded`] except
//! for segments within rounding of a triangle's edge or plane (the box padding keeps the tree
//! out of that: only the triangle test can differ).
//!
//! # Map of the crate
//! - [`triangle`]: which triangles are kept and the two per-triangle tests.
//! - [`bvh`](Bvh): the tree and its accessors; `build`: binned SAH; `traverse`: the two any-hit
//!   traversals; `pack`: the GPU words and [`occluded_packed`].

mod build;
mod bvh;
mod pack;
mod refit;
mod traverse;
pub mod triangle;

pub use bvh::{Bvh, Node};
pub use pack::occluded_packed;
pub use triangle::{Triangle, triangle_blocks, triangle_blocks_exact};

/// The open parameter range of a blocking hit starts here: a hit at the segment's start (a
/// surface the segment leaves from) does not count.
pub const T_MIN: f32 = 1e-4;
/// ...and ends here: a hit at the segment's end (the surface it arrives at) does not count.
pub const T_MAX: f32 = 1.0 - 1e-4;
/// The longest root-to-leaf path, in nodes. The WGSL stack has 32 entries, and a path of `k`
/// nodes needs at most `k`.
pub const MAX_DEPTH: usize = 30;
/// The WGSL traversal's stack length, mirrored on the CPU.
pub const STACK_SIZE: usize = 32;
/// Triangles per leaf, except in a leaf forced at [`MAX_DEPTH`].
pub const LEAF_SIZE: usize = 4;
/// The most triangles a tree keeps (the rest are skipped): every count and word offset of the
/// packed layout then fits in a u32 (`1 + 2 * 2N + 3N < 2^32`).
pub const MAX_TRIANGLES: usize = 1 << 28;
/// Box padding of the f32 test, relative to the scene's largest coordinate magnitude: 2^-18, 64
/// ulps of that magnitude.
pub const BOX_PAD: f32 = 1.0 / 262_144.0;
/// Box padding of the f64 test, relative to the largest coordinate of the scene and the segment:
/// far above f64 rounding (1e-16), far below anything that changes which boxes are visited.
pub const EXACT_PAD: f64 = 1e-9;
