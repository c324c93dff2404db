// The RSM gather of a 2D map (directional and spot lights): the estimator of indirect.wgsl
// (whose top comment specifies it), here once for the shaders that run it: indirect.wgsl, one
// frame's gather, and indirect_frame.wgsl, a frame of an accumulation. Takes bindings 3 to 5
// (the map) besides lib/gbuffer.wgsl's 0 to 2 and lib/gather.wgsl's 6 to 9.

#import "gbuffer.wgsl"
#import "gather.wgsl"
#import "samplers.wgsl"
#import "sampling.wgsl"
#import "math.wgsl"
#import "map_sampler.wgsl"

@group(0) @binding(3) var rsm_flux: texture_2d<f32>;
@group(0) @binding(4) var rsm_normal: texture_2d<f32>;
@group(0) @binding(5) var rsm_position: texture_2d<f32>;

// Irradiance at (x, n) from the RSM texel p, with the 1/d^2 singularity clamped.
fn texel_irradiance(x: vec3<f32>, n: vec3<f32>, p: vec2<i32>, size: vec2<i32>, c2: f32) -> VplTerm {
    if any(p < vec2<i32>(0)) || any(p >= size) {
        return no_term();
    }
    let xp = textureLoad(rsm_position, p, 0);
    if xp.w < 0.5 {
        return no_term();
    }
    let np = textureLoad(rsm_normal, p, 0).xyz;
    // Directional: c2 = k^2 A_t. Spot: c2 = k^2 Omega_0, scaled by the VPL's d_L^2 (top comment).
    var clamp2 = c2;
    if light.kind == KIND_SPOT {
        let to_lamp = xp.xyz - light.position.xyz;
        clamp2 = c2 * dot(to_lamp, to_lamp);
    }
    // Phi_p = stored reflectance * texel_scale per channel: E_L A_t, or a spot's I Omega_0 (the
    // stored value holds f Omega_t / Omega_0; see rsm.wgsl).
    let phi = textureLoad(rsm_flux, p, 0).rgb * light.texel_scale.rgb;
    return vpl_term(Vpl(xp.xyz, np, phi, clamp2), x, n);
}

// Where a span of the whole gather starts and what its terms need.
struct MapRow {
    x: vec3<f32>,
    n: vec3<f32>,
    c2: f32,
    to_radiance: vec3<f32>,
    first: vec2<i32>,
    size: vec2<i32>,
}

// The term of texel `first.x + k` of the span (none past the map's edge).
fn for_whole_span_texel(
    sum: ptr<function, vec3<f32>>,
    reservoir: ptr<function, Reservoir>,
    row: MapRow,
    k: i32,
) {
    let p = row.first + vec2<i32>(k, 0);
    add_term(sum, reservoir, row.to_radiance, 1.0, 1.0, texel_irradiance(row.x, row.n, p, row.size, row.c2));
}

// The gather at G-buffer pixel `id` (inside the image): (L_ind, 1), or 0 on the background, and
// its reservoir (lib/gather.wgsl).
// `shift` moves every sample pattern by a Cranley-Patterson rotation (24 bits per dimension):
// zero for one frame on its own, a new one per frame when frames are accumulated
// (indirect_frame.wgsl). `draw`: also draw the reservoir's sample (the entry points that store it).
fn gather_map(id: vec2<u32>, shift: vec2<u32>, draw: bool) -> Gathered {
    return gather_map_at(surface(vec2<i32>(id)), id, shift, draw);
}

// The same gather at receiver `s` (lib/gbuffer.wgsl's Surface: a G-buffer pixel, or an RSM texel
// for the next bounce, lib/bounce.wgsl), whose per-pixel patterns follow `id`.
fn gather_map_at(s: Surface, id: vec2<u32>, shift: vec2<u32>, draw: bool) -> Gathered {
    // Normals are used as stored (unit length from the G-buffer and RSM passes), as the reference does.
    if !s.geometry {
        return nothing_gathered();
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
    // Each term's radiance per unit of irradiance, for the reservoir.
    let to_radiance = params.rsm_strength * s.rho / PI;
    var reservoir = gather_reservoir(id, shift, draw);
    // Behind the light, or a projection that overflowed: no RSM coordinate, no indirect light.
    let has_coordinate = clip.w > 0.0 && all(abs(st) < vec2<f32>(3.0e38));
    let sampler = params.rsm_sampler;
    if sampler == SAMPLER_WHOLE {
        // Every texel of the map, row by row: the converged reference (slow: reference only).
        // Eight texels an iteration (lib/gather.wgsl's WHOLE_SPAN: llvmpipe's loop limit).
        for (var ty = 0; ty < rsm_size.y; ty++) {
            for (var tx = 0; tx < rsm_size.x; tx += WHOLE_SPAN) {
                let row = MapRow(x, n, c2, to_radiance, vec2<i32>(tx, ty), rsm_size);
                for_whole_span_texel(&sum, &reservoir, row, 0);
                for_whole_span_texel(&sum, &reservoir, row, 1);
                for_whole_span_texel(&sum, &reservoir, row, 2);
                for_whole_span_texel(&sum, &reservoir, row, 3);
                for_whole_span_texel(&sum, &reservoir, row, 4);
                for_whole_span_texel(&sum, &reservoir, row, 5);
                for_whole_span_texel(&sum, &reservoir, row, 6);
                for_whole_span_texel(&sum, &reservoir, row, 7);
            }
        }
    } else if sampler == SAMPLER_MAP {
        // The whole map's sum, estimated without bias by lib/map_sampler.wgsl's strategies
        // (the receiver's texel floor(st)): the N Hammersley points (rotated per pixel and per
        // frame) in blocks of consecutive indices, one per strategy.
        let samples = pattern(id, count, true, true, shift);
        let strategies = map_sampler(count, vec2<i32>(floor(st)), rsm_size, has_coordinate);
        for (var i = 0u; i < count; i++) {
            let m = map_sample(i, pattern_bits(samples, i), strategies);
            add_term(&sum, &reservoir, to_radiance, 1.0, m.weight, texel_irradiance(x, n, m.p, rsm_size, c2));
        }
    } else if has_coordinate && sampler == SAMPLER_FULL {
        let lo = max(vec2<i32>(floor(st - vec2<f32>(r))), vec2<i32>(0));
        let hi = min(vec2<i32>(floor(st + vec2<f32>(r))), rsm_size - 1);
        for (var ty = lo.y; ty <= hi.y; ty++) {
            for (var tx = lo.x; tx <= hi.x; tx++) {
                let dx = f32(tx) + 0.5 - st.x;
                let dy = f32(ty) + 0.5 - st.y;
                if dx * dx + dy * dy <= r * r {
                    add_term(&sum, &reservoir, to_radiance, 1.0, 1.0, texel_irradiance(x, n, vec2<i32>(tx, ty), rsm_size, c2));
                }
            }
        }
    } else if has_coordinate {
        // Paper and unbiased share one pattern for all pixels (no rotation); rotated and
        // hammersley rotate theirs by a hash of the pixel. All but paper use the unbiased weights.
        let unbiased = sampler != SAMPLER_PAPER;
        let hammersley = sampler == SAMPLER_HAMMERSLEY;
        let per_pixel = sampler == SAMPLER_ROTATED || hammersley;
        let samples = pattern(id, count, hammersley, per_pixel, shift);
        for (var i = 0u; i < count; i++) {
            let bits = pattern_bits(samples, i);
            let xi1 = unit(bits.x);
            let angle = 6.2831855 * unit(bits.y);
            let offset = (r * xi1) * vec2<f32>(sin(angle), cos(angle));
            let p = vec2<i32>(floor(st + offset));
            let weight = select(xi1 * xi1, 2.0 * PI * r * r * xi1, unbiased);
            add_term(&sum, &reservoir, to_radiance, 1.0, weight, texel_irradiance(x, n, p, rsm_size, c2));
        }
        // The paper's xi1^2 weights are normalised to be exact for a constant integrand.
        let scale = select(3.0 * PI * r * r, 1.0, unbiased) / f32(count);
        sum *= scale;
        reservoir_scale(&reservoir, scale);
    }
    return Gathered(vec4<f32>(to_radiance * sum, 1.0), reservoir);
}
