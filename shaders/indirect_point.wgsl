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
// the converged reference of the whole sphere (slow).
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

#import "lib/gbuffer.wgsl"
#import "lib/gather.wgsl"
#import "lib/samplers.wgsl"
#import "lib/sampling.wgsl"
#import "lib/image.wgsl"
#import "lib/math.wgsl"

// The cube RSM, a face per layer (light.texel_area is Omega_0 = (2 / res)^2, the solid angle of a
// face's axis texel).
@group(0) @binding(3) var rsm_flux: texture_cube<f32>;
@group(0) @binding(4) var rsm_normal: texture_cube<f32>;
@group(0) @binding(5) var rsm_position: texture_cube<f32>;
@group(0) @binding(10) var rsm_nearest: sampler;

// The direction of the centre of texel t (xy texel, z face) of a res x res cube face: the inverse
// of `cube_texel`'s table, (sc, tc) = (s, t) in [-1, 1] across the face.
fn texel_direction(t: vec3<i32>, res: i32) -> vec3<f32> {
    let st = (vec2<f32>(t.xy) + 0.5) / f32(res) * 2.0 - 1.0;
    let s = st.x;
    let u = st.y;
    switch t.z {
        case 1: { return vec3<f32>(-1.0, -u, s); }
        case 2: { return vec3<f32>(s, 1.0, u); }
        case 3: { return vec3<f32>(s, -1.0, -u); }
        case 4: { return vec3<f32>(s, -u, 1.0); }
        case 5: { return vec3<f32>(-s, -u, -1.0); }
        default: { return vec3<f32>(1.0, -u, -s); }
    }
}

// Texel t of a cube map of the RSM (see `texel_direction`).
fn rsm_texel(map: texture_cube<f32>, t: vec3<i32>) -> vec4<f32> {
    let res = i32(textureDimensions(map).x);
    return textureSampleLevel(map, rsm_nearest, texel_direction(t, res), 0.0);
}

// The layer and the texel a texture_cube lookup in direction `d` reads: the face of d's major
// axis and (s, t) = ((sc / |ma| + 1) / 2, (tc / |ma| + 1) / 2), exactly
// bounce_scene::light::cube::cube_face_uv (ties to x, then y, then z). (face, texel) in xyz;
// a zero or non-finite direction gives w = 0.
fn cube_texel(d: vec3<f32>, res: i32) -> vec4<i32> {
    let a = abs(d);
    // The major axis k, its sign and its magnitude.
    var k = 2;
    if a.x >= a.y && a.x >= a.z {
        k = 0;
    } else if a.y >= a.z {
        k = 1;
    }
    let positive = d[k] > 0.0;
    let s = select(-1.0, 1.0, positive);
    let ma = a[k];
    let face = 2 * k + select(1, 0, positive);
    // (sc, tc) of the table: +-x (-+z, -y), +-y (x, +-z), +-z (+-x, -y).
    var sc = s * d.x;
    var tc = -d.y;
    if k == 0 {
        sc = -s * d.z;
    } else if k == 1 {
        sc = d.x;
        tc = s * d.z;
    }
    if !(ma > 0.0 && ma < 3.0e38) {
        return vec4<i32>(0);
    }
    let st = vec2<f32>(0.5 * (sc / ma + 1.0), 0.5 * (tc / ma + 1.0)) * f32(res);
    let texel = clamp(vec2<i32>(floor(st)), vec2<i32>(0), vec2<i32>(res - 1));
    return vec4<i32>(texel, face, 1);
}

// rho_p G(x, x_p) of the cube texel `t` (xy texel, z face): the irradiance at (x, n) per unit of
// the lamp's intensity and solid angle, with the 1/d^2 singularity clamped at c^2 = c2 d_L^2.
fn texel_term(x: vec3<f32>, n: vec3<f32>, t: vec3<i32>, c2: f32) -> vec3<f32> {
    let xp = rsm_texel(rsm_position, t);
    if xp.w < 0.5 {
        return vec3<f32>(0.0);
    }
    let np = rsm_texel(rsm_normal, t).xyz;
    let d = x - xp.xyz;
    let d2 = dot(d, d);
    let num = max(0.0, dot(np, d)) * max(0.0, dot(n, -d));
    let to_lamp = xp.xyz - light.position.xyz;
    let m = max(d2, c2 * dot(to_lamp, to_lamp));
    if !(m > 0.0) {
        return vec3<f32>(0.0);
    }
    let rho_p = rsm_texel(rsm_flux, t).rgb;
    // (num / m) / (pi m), never m^2 (see indirect.wgsl).
    return rho_p * ((num / m) / (PI * m));
}

// An orthonormal pair perpendicular to the unit vector `a` (Duff et al. 2017, branchless).
fn basis(a: vec3<f32>) -> mat2x3<f32> {
    let s = select(-1.0, 1.0, a.z >= 0.0);
    let p = -1.0 / (s + a.z);
    let q = a.x * a.y * p;
    return mat2x3<f32>(
        vec3<f32>(1.0 + s * a.x * a.x * p, s * q, -s * a.x),
        vec3<f32>(q, s + a.y * a.y * p, -a.y),
    );
}

// The gather at G-buffer pixel `id`: (L_ind, 1), or 0 on the background.
fn gather(id: vec2<u32>) -> vec4<f32> {
    let s = surface(vec2<i32>(id));
    if !s.geometry {
        return vec4<f32>(0.0);
    }
    let res = i32(textureDimensions(rsm_position).x);
    let c2 = params.rsm_clamp_k * params.rsm_clamp_k * light.texel_area;
    let sampler = params.rsm_sampler;

    // E / I: the integral over the lamp's directions of rho_p G.
    var e = vec3<f32>(0.0);
    if sampler == SAMPLER_WHOLE {
        let delta = 2.0 / f32(res);
        for (var face = 0; face < 6; face++) {
            for (var ty = 0; ty < res; ty++) {
                let v = 1.0 - (f32(ty) + 0.5) * delta;
                for (var tx = 0; tx < res; tx++) {
                    let u = (f32(tx) + 0.5) * delta - 1.0;
                    let r2 = 1.0 + u * u + v * v;
                    let omega = delta * delta / (r2 * sqrt(r2));
                    e += omega * texel_term(s.x, s.n, vec3<i32>(tx, ty, face), c2);
                }
            }
        }
    } else {
        let axis = s.x - light.position.xyz;
        let dist2 = dot(axis, axis);
        let tan_alpha = params.rsm_radius * 2.0 / f32(res);
        let t2 = tan_alpha * tan_alpha;
        // 1 - cos(alpha) without cancellation: sin^2 / (1 + cos), sin^2 = t^2 / (1 + t^2).
        let cos_alpha = inverseSqrt(1.0 + t2);
        let one_minus_cos = (t2 / (1.0 + t2)) / (1.0 + cos_alpha);
        let omega_cone = 2.0 * PI * one_minus_cos;
        if dist2 > 0.0 && dist2 < 3.0e38 && omega_cone > 0.0 {
            let a = axis * inverseSqrt(dist2);
            let uv = basis(a);
            let count = u32(max(params.rsm_vpl_count, 1));
            let hammersley = sampler == SAMPLER_HAMMERSLEY || sampler == SAMPLER_FULL;
            let per_pixel = sampler == SAMPLER_ROTATED || hammersley;
            let samples = pattern(id, count, hammersley, per_pixel);
            var sum = vec3<f32>(0.0);
            for (var i = 0u; i < count; i++) {
                let bits = pattern_bits(samples, i);
                // Uniform in the cone: 1 - cos(theta) = xi1 (1 - cos(alpha)).
                let h = unit(bits.x) * one_minus_cos;
                let cos_theta = 1.0 - h;
                let sin_theta = sqrt(max(h * (2.0 - h), 0.0));
                let phi = 6.2831855 * unit(bits.y);
                let w = cos_theta * a + sin_theta * (cos(phi) * uv[0] + sin(phi) * uv[1]);
                let t = cube_texel(w, res);
                if t.w == 1 {
                    sum += texel_term(s.x, s.n, t.xyz, c2);
                }
            }
            e = sum * (omega_cone / f32(count));
        }
    }
    let radiance = params.rsm_strength * s.rho / PI * (light.intensity.rgb * e);
    return vec4<f32>(radiance, 1.0);
}

@compute @workgroup_size(8, 8, 1)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    if inside(id, textureDimensions(out_indirect)) {
        textureStore(out_indirect, vec2<i32>(id.xy), accumulated(previous, id, gather(id.xy)));
    }
}
