// One-bounce indirect light gathered from the reflective shadow map.
//
// The estimator is specified in crates/bounce-reference (lib.rs), which computes the same thing
// on the CPU; keep the two identical. For a receiver x with normal n and albedo rho:
//   E_p = Phi_p * max(0, n_p . (x - x_p)) * max(0, n . (x_p - x)) / (pi * max(d^2, c^2)^2)
//   L_ind = strength * rho / pi * S, where S estimates the sum of E_p over the texels within
//   `radius` texels of x's RSM coordinate, c = clamp_k * texel size (RADIOMETRY.md).
// Samplers: paper (0), unbiased (1), full (2), whole (3, every texel: a reference, slow),
// rotated (4, unbiased with a per-pixel Cranley-Patterson rotation), hammersley (5, the N-point
// Hammersley set with the unbiased weights, rotated per pixel), map (6, the Hammersley set over
// the whole map, rotated per pixel: no radius, weight W H / N). The pixel is the invocation's id.
// The estimator lives in lib/rsm_map.wgsl, shared with indirect_frame.wgsl.
//
// Spot lights use the same texel-space estimator on their perspective map, with two changes:
// - the receiver's map coordinate is its perspective projection (view_proj and the divide, as
//   for any light; the orthographic case has clip.w = 1);
// - the clamp follows the VPL texel's footprint, which grows with its distance from the lamp:
//   c = k * d_L * sqrt(Omega_0), d_L = |x_p - lamp| and sqrt(Omega_0) = 2 tan_half / res the
//   side of a texel on the tan plane (light.texel_area is Omega_0). d_L sqrt(Omega_0) is the
//   world width of an axis texel at the VPL's distance: the directional clamp's sqrt(A_t), one
//   texel of the map where the VPL is. Off the axis a texel covers a little less perpendicular
//   to its ray (sqrt(Omega_t) = sqrt(Omega_0) cos^(3/2)), so this clamp is at most that much
//   larger; it never depends on the receiver. The bound of one texel is then
//   Phi_p / (pi c^2) = rho f I Omega_t / (pi k^2 d_L^2 Omega_0) <= rho I / (pi k^2 d_L^2).
// Directional lights are computed exactly as before (and as the CPU reference).
// Point lights have their own gather in direction space (indirect_point.wgsl).

#import "lib/rsm_map.wgsl"
#import "lib/image.wgsl"

@compute @workgroup_size(8, 8, 1)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    if inside(id, textureDimensions(out_indirect)) { store_sum(id, gather_map(id.xy, vec2<u32>(0u), false)); }
}

// With rsm.occlusion: the gather, and the sample its shadow ray tests (occlusion.wgsl).
@compute @workgroup_size(8, 8, 1)
fn main_reservoir(@builtin(global_invocation_id) id: vec3<u32>) {
    if inside(id, textureDimensions(out_indirect)) { store_gather(id, gather_map(id.xy, vec2<u32>(0u), true)); }
}
