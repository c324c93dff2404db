// The RSM gather of a point light's cube map, in direction space: the estimator of
// indirect_point.wgsl (whose top comment specifies it), here once for the shaders that run it:
// indirect_point.wgsl, one frame's gather, and indirect_point_frame.wgsl, a frame of an
// accumulation. Takes bindings 3 to 5 (the cube maps) and 10 (their nearest sampler) besides
// lib/gbuffer.wgsl's 0 to 2 and lib/gather.wgsl's 6 to 9.

#import "gbuffer.wgsl"
#import "gather.wgsl"
#import "samplers.wgsl"
#import "sampling.wgsl"
#import "math.wgsl"
#import "map_sampler.wgsl"
#import "cube.wgsl"

@group(0) @binding(3) var rsm_flux: texture_cube<f32>;
@group(0) @binding(4) var rsm_normal: texture_cube<f32>;
@group(0) @binding(5) var rsm_position: texture_cube<f32>;
@group(0) @binding(10) var rsm_nearest: sampler;

// Texel t of a cube map of the RSM (see `texel_direction`).
fn rsm_texel(map: texture_cube<f32>, t: vec3<i32>) -> vec4<f32> {
    let res = i32(textureDimensions(map).x);
    return textureSampleLevel(map, rsm_nearest, texel_direction(t, res), 0.0);
}

// rho_p G(x, x_p) of the cube texel `t` (xy texel, z face): the irradiance at (x, n) per unit of
// the lamp's intensity and solid angle, with the 1/d^2 singularity clamped at c^2 = c2 d_L^2.
fn texel_term(x: vec3<f32>, n: vec3<f32>, t: vec3<i32>, c2: f32) -> VplTerm {
    let xp = rsm_texel(rsm_position, t);
    if xp.w < 0.5 {
        return no_term();
    }
    let np = rsm_texel(rsm_normal, t).xyz;
    let to_lamp = xp.xyz - light.position.xyz;
    let rho_p = rsm_texel(rsm_flux, t).rgb;
    return vpl_term(Vpl(xp.xyz, np, rho_p, c2 * dot(to_lamp, to_lamp)), x, n);
}

// Where a span of the whole gather starts (`first`: texel, row, face) and what its terms need.
struct CubeRow {
    s: Surface,
    c2: f32,
    to_radiance: vec3<f32>,
    first: vec3<i32>,
    res: i32,
}

// The term of texel `first.x + k` of the span, weighted by its solid angle, if it is on the face.
fn for_whole_span_texel(
    e: ptr<function, vec3<f32>>,
    reservoir: ptr<function, Reservoir>,
    row: CubeRow,
    k: i32,
) {
    let tx = row.first.x + k;
    if tx >= row.res {
        return;
    }
    let t = vec3<i32>(tx, row.first.y, row.first.z);
    let omega = texel_solid_angle(t.xy, row.res);
    add_term(e, reservoir, row.to_radiance, omega, 1.0, texel_term(row.s.x, row.s.n, t, row.c2));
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

// The gather at G-buffer pixel `id`: (L_ind, 1), or 0 on the background, and its reservoir.
// `shift`: a rotation of every sample pattern, and `draw`, as in lib/rsm_map.wgsl.
fn gather_cube(id: vec2<u32>, shift: vec2<u32>, draw: bool) -> Gathered {
    return gather_cube_at(surface(vec2<i32>(id)), id, shift, draw);
}

// The same gather at receiver `s` (a G-buffer pixel, or a cube texel for the next bounce).
fn gather_cube_at(s: Surface, id: vec2<u32>, shift: vec2<u32>, draw: bool) -> Gathered {
    if !s.geometry {
        return nothing_gathered();
    }
    let res = i32(textureDimensions(rsm_position).x);
    let c2 = params.rsm_clamp_k * params.rsm_clamp_k * light.texel_area;
    let sampler = params.rsm_sampler;

    // E / I: the integral over the lamp's directions of rho_p G.
    var e = vec3<f32>(0.0);
    // Each term's radiance per unit of E / I, for the reservoir.
    let to_radiance = params.rsm_strength * s.rho / PI * light.intensity.rgb;
    var reservoir = gather_reservoir(id, shift, draw);
    if sampler == SAMPLER_WHOLE {
        // Eight texels an iteration (lib/gather.wgsl's WHOLE_SPAN: llvmpipe's loop limit).
        for (var face = 0; face < 6; face++) {
            for (var ty = 0; ty < res; ty++) {
                for (var tx = 0; tx < res; tx += WHOLE_SPAN) {
                    let row = CubeRow(s, c2, to_radiance, vec3<i32>(tx, ty, face), res);
                    for_whole_span_texel(&e, &reservoir, row, 0);
                    for_whole_span_texel(&e, &reservoir, row, 1);
                    for_whole_span_texel(&e, &reservoir, row, 2);
                    for_whole_span_texel(&e, &reservoir, row, 3);
                    for_whole_span_texel(&e, &reservoir, row, 4);
                    for_whole_span_texel(&e, &reservoir, row, 5);
                    for_whole_span_texel(&e, &reservoir, row, 6);
                    for_whole_span_texel(&e, &reservoir, row, 7);
                }
            }
        }
    } else if sampler == SAMPLER_MAP {
        // The whole sphere: lib/map_sampler.wgsl's strategies over the six faces as one map of
        // 6 res x res texels (face after face), around the receiver's own texel (the one in its
        // direction from the lamp), each texel weighted by its solid angle.
        let count = u32(max(params.rsm_vpl_count, 1));
        let samples = pattern(id, count, true, true, shift);
        let size = vec2<i32>(6 * res, res);
        let own = cube_texel(s.x - light.position.xyz, res);
        let centre = vec2<i32>(own.z * res + own.x, own.y);
        let strategies = map_sampler(count, centre, size, own.w == 1);
        for (var i = 0u; i < count; i++) {
            let m = map_sample(i, pattern_bits(samples, i), strategies);
            if m.weight > 0.0 {
                let t = strip_texel(m.p, res);
                let omega = texel_solid_angle(t.xy, res);
                add_term(&e, &reservoir, to_radiance, omega, m.weight, texel_term(s.x, s.n, t, c2));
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
            let samples = pattern(id, count, hammersley, per_pixel, shift);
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
                    add_term(&sum, &reservoir, to_radiance, 1.0, 1.0, texel_term(s.x, s.n, t.xyz, c2));
                }
            }
            let scale = omega_cone / f32(count);
            e = sum * scale;
            reservoir_scale(&reservoir, scale);
        }
    }
    let radiance = params.rsm_strength * s.rho / PI * (light.intensity.rgb * e);
    return Gathered(vec4<f32>(radiance, 1.0), reservoir);
}
