// One-bounce indirect light from a point light's cube RSM, gathered in direction space.
//
// A point light of intensity I sends I dOmega into every solid angle dOmega around it; the surface
// its ray in direction w hits first (x_p(w), normal n_p(w), albedo rho_p(w): the cube RSM's texel
// for w) reflects rho_p I dOmega of it (rsm.wgsl stores w = 1: the texel holds rho_p). So the
// irradiance at a receiver x with normal n from the bounce is the integral over the lamp's
// directions
//   E(x) = int rho_p(w) I G(x, w) dOmega(w),
//   G = max(0, n_p . (x - x_p)) max(0, n . (x_p - x)) / (pi max(d^2, c^2)^2),  d = |x - x_p|,
// the texel-space sum of indirect.wgsl with Phi_p / Omega_t = rho_p I. As there, the gather
// covers only the directions near the receiver's own: a cone of half-angle alpha around the
// direction a = (x - lamp) / |x - lamp|, with tan(alpha) = radius * 2 / res (the `rsm.radius`
// texels of the map, a texel spanning 2 / res of a face's tan plane), and solid angle
// Omega_cone = 2 pi (1 - cos alpha). With N = rsm.vpl_count directions w_i uniform in the cone
// (density 1 / Omega_cone):
//   E ~ (Omega_cone / N) sum_i rho_p(w_i) I G(x, w_i),     L_ind = strength * rho / pi * E.
// Samplers: paper and unbiased use one pattern for every pixel (the pcg sequence of lib/sampling.wgsl;
// on the sphere the paper's radial weights have no meaning, so both are this unbiased estimator);
// rotated rotates it per pixel (Cranley-Patterson); hammersley and full use the N-point
// Hammersley set rotated per pixel (full does not enumerate the cone's texels here); whole (3)
// sums every texel of the six faces with its solid angle Omega_t (bounce_scene perspective.rs):
//   E = I sum_texels rho_p G Omega_t,
// the converged reference of the whole sphere (slow); map (6) draws N of those texels with the
// Hammersley set, rotated per pixel, each weighted by its solid angle times 6 res^2 / N.
// The estimator lives in lib/rsm_cube.wgsl, shared with indirect_point_frame.wgsl.
//
// Each direction is looked up as (face, texel) with the cube face selection of
// bounce_scene::light::cube (cube_face_uv, the Vulkan table), and that texel is read by sampling
// the cube with a nearest sampler in the direction of its centre, which selects exactly it (the
// centre is strictly inside its face and its texel). Not `textureLoad` on the six layers as a
// texture_2d_array: wgpu's OpenGL backend makes every square six-layer texture a GL cube map,
// which a 2D-array view cannot read (it reads zeros).
// Nothing in the estimator refers to a face: the cone, the samples and their weights live on the
// sphere of directions, so a cone that straddles an edge or a corner of the cube takes its
// directions from two or three faces with the same weights, and neighbouring receivers on either
// side of a face boundary run the same computation. Only the storage changes across the boundary
// (texels of one face to those of the next), not the estimator: no seam. (A disk of texels in one
// face's (s, t), like the spot's, would be cut at the face's edge.)
//
// Clamp: c = k * d_L * sqrt(Omega_0), d_L = |x_p - lamp|, sqrt(Omega_0) = 2 / res: the world width
// of a face's axis texel at the VPL's distance, as for spot lights (indirect.wgsl).

#import "lib/rsm_cube.wgsl"
#import "lib/image.wgsl"

@compute @workgroup_size(8, 8, 1)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    if inside(id, textureDimensions(out_indirect)) { store_sum(id, gather_cube(id.xy, vec2<u32>(0u), false)); }
}

// With rsm.occlusion: the gather, and the sample its shadow ray tests (occlusion.wgsl).
@compute @workgroup_size(8, 8, 1)
fn main_reservoir(@builtin(global_invocation_id) id: vec3<u32>) {
    if inside(id, textureDimensions(out_indirect)) { store_gather(id, gather_cube(id.xy, vec2<u32>(0u), true)); }
}
