// One-bounce indirect light gathered from the reflective shadow map.
//
// The estimator is specified in crates/bounce-reference (lib.rs), which computes the same thing
// on the CPU; keep the two identical. For a receiver x with normal n and albedo rho:
//   E_p = Phi_p * max(0, n_p . (x - x_p)) * max(0, n . (x_p - x)) / (pi * max(d^2, c^2)^2)
//   L_ind = strength * rho / pi * S, where S estimates the sum of E_p over the texels within
//   `radius` texels of x's RSM coordinate, c = clamp_k * texel size (RADIOMETRY.md).
// Samplers: paper (0), unbiased (1), full (2), whole (3, every texel: a reference, slow),
// rotated (4, unbiased with a per-pixel Cranley-Patterson rotation), hammersley (5, the N-point
// Hammersley set with the unbiased weights, rotated per pixel). The pixel is the invocation's id.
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

#import "lib/gbuffer.wgsl"
#import "lib/gather.wgsl"
#import "lib/samplers.wgsl"
#import "lib/sampling.wgsl"
#import "lib/image.wgsl"
#import "lib/math.wgsl"

@group(0) @binding(3) var rsm_flux: texture_2d<f32>;
@group(0) @binding(4) var rsm_normal: texture_2d<f32>;
@group(0) @binding(5) var rsm_position: texture_2d<f32>;

// Irradiance at (x, n) from the RSM texel p, with the 1/d^2 singularity clamped.
fn texel_irradiance(x: vec3<f32>, n: vec3<f32>, p: vec2<i32>, size: vec2<i32>, c2: f32) -> vec3<f32> {
    if any(p < vec2<i32>(0)) || any(p >= size) {
        return vec3<f32>(0.0);
    }
    let xp = textureLoad(rsm_position, p, 0);
    if xp.w < 0.5 {
        return vec3<f32>(0.0);
    }
    let np = textureLoad(rsm_normal, p, 0).xyz;
    let d = x - xp.xyz;
    let d2 = dot(d, d);
    let num = max(0.0, dot(np, d)) * max(0.0, dot(n, -d));
    // Directional: c2 = k^2 A_t. Spot: c2 = k^2 Omega_0, scaled by the VPL's d_L^2 (top comment).
    var clamp2 = c2;
    if light.kind == KIND_SPOT {
        let to_lamp = xp.xyz - light.position.xyz;
        clamp2 = c2 * dot(to_lamp, to_lamp);
    }
    let m = max(d2, clamp2);
    if !(m > 0.0) {
        return vec3<f32>(0.0);
    }
    // Phi_p = stored reflectance * texel_flux per channel: E_L A_t, or a spot's I Omega_0 (the
    // stored value holds f Omega_t / Omega_0; see rsm.wgsl).
    let phi = textureLoad(rsm_flux, p, 0).rgb * light.texel_flux.rgb;
    // (num / m) / (pi m), never m^2: num <= d2 <= m, so no intermediate leaves f32's range for
    // any distance whose square is finite (m^2 overflows beyond 1.8e9 units, underflows below 3e-10).
    return phi * ((num / m) / (PI * m));
}

// The gather at G-buffer pixel `id` (inside the image): (L_ind, 1), or 0 on the background.
fn gather(id: vec2<u32>) -> vec4<f32> {
    // Normals are used as stored (unit length from the G-buffer and RSM passes), as the reference does.
    let s = surface(vec2<i32>(id));
    if !s.geometry {
        return vec4<f32>(0.0);
    }
    let x = s.x;
    let n = s.n;

    let rsm_size = vec2<i32>(textureDimensions(rsm_position));
    let clip = light.view_proj * vec4<f32>(x, 1.0);
    let ndc = clip.xyz / clip.w;
    let st = vec2<f32>(ndc.x * 0.5 + 0.5, 0.5 - ndc.y * 0.5) * vec2<f32>(rsm_size);
    let c2 = params.rsm_clamp_k * params.rsm_clamp_k * light.texel_area;
    let r = params.rsm_radius;
    let count = u32(max(params.rsm_vpl_count, 1));

    var sum = vec3<f32>(0.0);
    // Behind the light, or a projection that overflowed: no RSM coordinate, no indirect light.
    let has_coordinate = clip.w > 0.0 && all(abs(st) < vec2<f32>(3.0e38));
    let sampler = params.rsm_sampler;
    if sampler == SAMPLER_WHOLE {
        // Every texel of the map, row by row: the converged reference (slow: reference only).
        for (var ty = 0; ty < rsm_size.y; ty++) {
            for (var tx = 0; tx < rsm_size.x; tx++) {
                sum += texel_irradiance(x, n, vec2<i32>(tx, ty), rsm_size, c2);
            }
        }
    } else if has_coordinate && sampler == SAMPLER_FULL {
        let lo = max(vec2<i32>(floor(st - vec2<f32>(r))), vec2<i32>(0));
        let hi = min(vec2<i32>(floor(st + vec2<f32>(r))), rsm_size - 1);
        for (var ty = lo.y; ty <= hi.y; ty++) {
            for (var tx = lo.x; tx <= hi.x; tx++) {
                let dx = f32(tx) + 0.5 - st.x;
                let dy = f32(ty) + 0.5 - st.y;
                if dx * dx + dy * dy <= r * r {
                    sum += texel_irradiance(x, n, vec2<i32>(tx, ty), rsm_size, c2);
                }
            }
        }
    } else if has_coordinate {
        // Paper and unbiased share one pattern for all pixels (no rotation); rotated and
        // hammersley rotate theirs by a hash of the pixel. All but paper use the unbiased weights.
        let unbiased = sampler != SAMPLER_PAPER;
        let hammersley = sampler == SAMPLER_HAMMERSLEY;
        let per_pixel = sampler == SAMPLER_ROTATED || hammersley;
        let samples = pattern(id, count, hammersley, per_pixel);
        for (var i = 0u; i < count; i++) {
            let bits = pattern_bits(samples, i);
            let xi1 = unit(bits.x);
            let angle = 6.2831855 * unit(bits.y);
            let offset = (r * xi1) * vec2<f32>(sin(angle), cos(angle));
            let p = vec2<i32>(floor(st + offset));
            let weight = select(xi1 * xi1, 2.0 * PI * r * r * xi1, unbiased);
            sum += weight * texel_irradiance(x, n, p, rsm_size, c2);
        }
        if unbiased {
            sum /= f32(count);
        } else {
            // The paper's xi1^2 weights, normalised to be exact for a constant integrand.
            sum *= 3.0 * PI * r * r / f32(count);
        }
    }
    let radiance = params.rsm_strength * s.rho / PI * sum;
    return vec4<f32>(radiance, 1.0);
}

@compute @workgroup_size(8, 8, 1)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    if inside(id, textureDimensions(out_indirect)) {
        textureStore(out_indirect, vec2<i32>(id.xy), accumulated(previous, id, gather(id.xy)));
    }
}
