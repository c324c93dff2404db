// The temporal gradients' re-shading of a 2D map's gather (directional and spot lights;
// lib/frame_entries.wgsl's main_gradient through indirect_frame.wgsl's `frame_gradient`): the
// previous frame's gather at a grid texel re-evaluated with the previous frame's own VPLs under
// this frame's light, after A-SVGF (Schied, Peters and Dachsbacher, HPG 2018), which re-shades
// the same light sample.
//
// Re-evaluating the previous random numbers on this frame's map (as the gradients did first)
// measures the resampling as well as the light: a turning sun re-renders its map, so the same
// random numbers draw texels a few texels away, other points with other flux, and the relative
// change of a 64-VPL estimate measured that way is mostly that noise (docs/converging.md, "Light
// changes", measures it). Here the pass binds the map of the previous frame
// (`rsm.L.*@last_frame`), its importance and the light as it was (`light.L.record@last_frame`,
// lib/light_record.wgsl), so it draws exactly the previous frame's texels, and each texel's VPL
// keeps its point, normal and patch of surface; only its flux follows the light. A texel's flux
// is rho E dA (E the irradiance the light gave its patch dA), so under the new light it is the
// old flux times E_new / E_old at that point:
// - directional: E = E_L cos, the stored rho times A_t E_L,new cos_new / cos_old;
// - spot: E = I f cos / d^2, the stored rho f_old Omega_t / Omega_0 times
//   Omega_0 I_new (f_new cos_new / d_new^2) / (f_old cos_old / d_old^2);
// times the point's visibility from the new light: whether this frame's map, where the point
// projects, sees a surface no nearer the light than the point (within a texel's slope). The
// previous VPLs cannot hold the light of surface the new light reaches and the old one did not
// (a sun turning lights new floor as it shadows other floor): that part is drawn from this
// frame's map, its texels the previous map did not see, by the same test the other way round.
// A light that did not change (its record equal to its block to the bit) gathers as last frame
// did, so its value repeats last frame's to the bit. The re-shading follows
// lib/map_sampler.wgsl's `map` sampler (converge.ron's default); with another the previous map
// is gathered under this frame's Light block, and a map's further bounces (rsm.bounces > 1,
// whose flux does not scale with the first bounce's E alone) are re-shaded by the first
// bounce's ratio: approximations.
//
// Bindings besides the gather's: 27, 29 and 36 this frame's map (positions, flux, normals), 28
// the light's record.

#import "rsm_map.wgsl"
#import "light_record.wgsl"
#import "spot.wgsl"

@group(0) @binding(27) var rsm_position_now: texture_2d<f32>;
@group(0) @binding(28) var light_record: texture_2d<f32>;
@group(0) @binding(29) var rsm_flux_now: texture_2d<f32>;
@group(0) @binding(36) var rsm_normal_now: texture_2d<f32>;

// A light as the visibility test needs it: its view-projection, kind, direction (towards the
// light), lamp and texel size (lib/light.wgsl's members of the same names).
struct Seer {
    view_proj: mat4x4<f32>,
    kind: u32,
    direction: vec3<f32>,
    position: vec3<f32>,
    texel_size: f32,
}

fn seer_now() -> Seer {
    return Seer(light.view_proj, light.kind, light.direction.xyz, light.position.xyz, light.texel_size);
}

fn seer_then(was: RecordedLight) -> Seer {
    return Seer(was.view_proj, was.kind, was.direction, was.position, was.texel_size);
}

// The texel of a map of `size` texels of light `l` where point x projects (z 0: none).
fn map_texel(l: Seer, x: vec3<f32>, size: vec2<i32>) -> vec3<i32> {
    let clip = l.view_proj * vec4<f32>(x, 1.0);
    if !(clip.w > 0.0) {
        return vec3<i32>(0);
    }
    let ndc = clip.xyz / clip.w;
    let q = vec2<i32>(floor(vec2<f32>(ndc.x * 0.5 + 0.5, 0.5 - ndc.y * 0.5) * vec2<f32>(size)));
    return vec3<i32>(q, select(0, 1, all(q >= vec2<i32>(0)) && all(q < size)));
}

// Whether light `l` reaches point xp (cos_theta towards the light), given `seen`, what its map
// holds where xp projects: a surface no nearer the light than xp, within the depth a texel's
// width spans on a plane tilted by the light's angle (and one texel more).
fn reaches(l: Seer, seen: vec4<f32>, xp: vec3<f32>, cos_theta: f32) -> bool {
    if seen.w < 0.5 {
        return false;
    }
    var gap = dot(seen.xyz - xp, l.direction);
    var texel = l.texel_size;
    if l.kind == KIND_SPOT {
        let d = length(xp - l.position);
        gap = d - length(seen.xyz - l.position);
        texel = l.texel_size * d;
    }
    let tan_theta = sqrt(max(1.0 - cos_theta * cos_theta, 0.0)) / max(cos_theta, 0.1);
    return gap <= texel * (1.0 + 1.5 * tan_theta);
}

// Whether this frame's light reaches xp: this frame's map where it projects.
fn lit_now(xp: vec3<f32>, cos_new: f32) -> f32 {
    let l = seer_now();
    let q = map_texel(l, xp, vec2<i32>(textureDimensions(rsm_position_now)));
    if q.z == 0 {
        return 0.0;
    }
    return select(0.0, 1.0, reaches(l, textureLoad(rsm_position_now, q.xy, 0), xp, cos_new));
}

// Whether the previous frame's light reached xp: the previous frame's map where it projects.
fn lit_then(xp: vec3<f32>, cos_old: f32, was: RecordedLight) -> bool {
    let l = seer_then(was);
    let q = map_texel(l, xp, vec2<i32>(textureDimensions(rsm_position)));
    return q.z != 0 && reaches(l, textureLoad(rsm_position, q.xy, 0), xp, cos_old);
}

// A spot's E / I at (xp, np): f cos / d^2, for a lamp at `lamp` with `axis` towards it.
fn spot_shape(xp: vec3<f32>, np: vec3<f32>, lamp: vec3<f32>, axis: vec3<f32>, cone: vec4<f32>) -> vec2<f32> {
    let to_lamp = lamp - xp;
    let d2 = dot(to_lamp, to_lamp);
    let l = to_lamp * inverseSqrt(max(d2, 1e-30));
    let cos_theta = dot(np, l);
    let f = spot_falloff(dot(l, axis), cone.y, cone.x);
    return vec2<f32>(f * max(cos_theta, 0.0) / max(d2, 1e-30), cos_theta);
}

// The flux under this frame's light of the previous map's texel (point xp, normal np, stored
// value `stored`) that the light `was` lit (see the top).
fn reshaded_flux(xp: vec3<f32>, np: vec3<f32>, stored: vec3<f32>, was: RecordedLight) -> vec3<f32> {
    var ratio = 0.0;
    var colour = light.irradiance.rgb;
    var cos_new = dot(np, light.direction.xyz);
    if light.kind == KIND_SPOT {
        colour = light.intensity.rgb;
        let now = spot_shape(xp, np, light.position.xyz, light.direction.xyz, light.cone);
        let then = spot_shape(xp, np, was.position, was.direction, was.cone).x;
        cos_new = now.y;
        ratio = select(0.0, now.x / then, then > 0.0);
    } else {
        ratio = max(cos_new, 0.0) / max(dot(np, was.direction), 1e-3);
    }
    if !(ratio > 0.0) {
        return vec3<f32>(0.0);
    }
    return stored * (was.texel_area * ratio * lit_now(xp, cos_new)) * colour;
}

// The irradiance at (x, n) of the previous map's texel p under this frame's light.
fn reshaded_irradiance(x: vec3<f32>, n: vec3<f32>, p: vec2<i32>, size: vec2<i32>, c2: f32, was: RecordedLight) -> vec3<f32> {
    if any(p < vec2<i32>(0)) || any(p >= size) {
        return vec3<f32>(0.0);
    }
    let xp = textureLoad(rsm_position, p, 0);
    if xp.w < 0.5 {
        return vec3<f32>(0.0);
    }
    let np = textureLoad(rsm_normal, p, 0).xyz;
    var clamp2 = c2;
    if was.kind == KIND_SPOT {
        let to_lamp = xp.xyz - was.position;
        clamp2 = c2 * dot(to_lamp, to_lamp);
    }
    let phi = reshaded_flux(xp.xyz, np, textureLoad(rsm_flux, p, 0).rgb, was);
    return vpl_term(Vpl(xp.xyz, np, phi, clamp2), x, n).irradiance;
}

// Whether the previous frame's light lit the point xp (normal np) of this frame's map: whether
// a VPL of the previous map stands for it.
fn lit_before(xp: vec3<f32>, np: vec3<f32>, was: RecordedLight) -> bool {
    var cos_old = dot(np, was.direction);
    if was.kind == KIND_SPOT {
        let then = spot_shape(xp, np, was.position, was.direction, was.cone);
        if !(then.x > 0.0) {
            return false;
        }
        cos_old = then.y;
    }
    return cos_old > 0.0 && lit_then(xp, cos_old, was);
}

// The irradiance at (x, n) of this frame's map's texel p where the previous frame's light did
// not reach it (zero where it did: the re-shaded VPLs hold that light).
fn gained_irradiance(x: vec3<f32>, n: vec3<f32>, p: vec2<i32>, c2: f32, was: RecordedLight) -> vec3<f32> {
    let xp = textureLoad(rsm_position_now, p, 0);
    if xp.w < 0.5 {
        return vec3<f32>(0.0);
    }
    let np = textureLoad(rsm_normal_now, p, 0).xyz;
    if lit_before(xp.xyz, np, was) {
        return vec3<f32>(0.0);
    }
    var clamp2 = c2;
    if light.kind == KIND_SPOT {
        let to_lamp = xp.xyz - light.position.xyz;
        clamp2 = c2 * dot(to_lamp, to_lamp);
    }
    let phi = textureLoad(rsm_flux_now, p, 0).rgb * light.texel_scale.rgb;
    return vpl_term(Vpl(xp.xyz, np, phi, clamp2), x, n).irradiance;
}

// A receiver's `map` sampler on a map of `size` texels of a light with `view_proj` (its
// window's centre the receiver's texel), and its sample pattern, as gather_map_at draws them.
struct MapDraw {
    samples: Pattern,
    sampler: MapSampler,
    count: u32,
}

fn map_draw_at(x: vec3<f32>, view_proj: mat4x4<f32>, size: vec2<i32>, id: vec2<u32>, shift: vec2<u32>) -> MapDraw {
    let clip = view_proj * vec4<f32>(x, 1.0);
    let ndc = clip.xyz / clip.w;
    let st = vec2<f32>(ndc.x * 0.5 + 0.5, 0.5 - ndc.y * 0.5) * vec2<f32>(size);
    let has_coordinate = clip.w > 0.0 && all(abs(st) < vec2<f32>(3.0e38));
    let count = u32(max(params.rsm_vpl_count, 1));
    let samples = pattern(id, count, true, true, shift);
    return MapDraw(samples, map_sampler(count, vec2<i32>(floor(st)), size, has_coordinate), count);
}

// The previous frame's gather at grid texel `id` (the previous frame's G-buffer, maps,
// importance and `shift`) under this frame's light: gather_map_at's `map` sampler with the
// light `was` drew them under, re-shaded, plus the light of the surface this frame's light
// reaches and the previous one did not, which no previous VPL holds: drawn from this frame's
// map (the whole map and the windows; the importance bound is the previous frame's), where the
// previous map did not see it.
fn reshade_map(id: vec2<u32>, shift: vec2<u32>) -> Gathered {
    let was = recorded_light(light_record);
    let s = surface(vec2<i32>(id));
    if was.same || !s.geometry || params.rsm_sampler != SAMPLER_MAP {
        return gather_map(id, shift, false);
    }
    let old_size = vec2<i32>(textureDimensions(rsm_position));
    let c2_old = params.rsm_clamp_k * params.rsm_clamp_k * was.texel_area;
    let old = map_draw_at(s.x, was.view_proj, old_size, id, shift);
    var sum = vec3<f32>(0.0);
    for (var i = 0u; i < old.count; i++) {
        let m = map_sample(i, pattern_bits(old.samples, i), old.sampler);
        sum += m.weight * reshaded_irradiance(s.x, s.n, m.p, old_size, c2_old, was);
    }
    importance_ready = false;
    let size = vec2<i32>(textureDimensions(rsm_position_now));
    let c2 = params.rsm_clamp_k * params.rsm_clamp_k * light.texel_area;
    let now = map_draw_at(s.x, light.view_proj, size, id, shift);
    for (var i = 0u; i < now.count; i++) {
        let m = map_sample(i, pattern_bits(now.samples, i), now.sampler);
        if m.weight > 0.0 {
            sum += m.weight * gained_irradiance(s.x, s.n, m.p, c2, was);
        }
    }
    let to_radiance = params.rsm_strength * s.rho / PI;
    return Gathered(vec4<f32>(to_radiance * sum, 1.0), reservoir_start(false, 0u));
}
