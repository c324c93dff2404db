// Direct light from one directional or spot light with a PCF-filtered shadow map, added to the
// sum of the lights before it (`previous`): L_dir = rho / pi * E * V(x), with
// - directional: E = E_L max(0, n . w_L), w_L towards the light;
// - spot: E = I f(cos theta_s) max(0, n . l) / d^2, l the unit vector from x towards the lamp at
//   distance d, theta_s the angle between the axis and the ray lamp -> x, f the cone's falloff
//   (exactly bounce_scene::light::spot::spot_falloff; 0 outside the cone: no light there).
// Point lights have their own shader (direct_point.wgsl: a cube map).

struct Light {
    view_proj: mat4x4<f32>,
    // 0 directional, 1 spot
    kind: u32,
    // directional: towards the light; spot: towards the lamp along its axis (minus the axis)
    direction: vec4<f32>,
    // spot: the lamp
    position: vec4<f32>,
    irradiance: vec4<f32>,
    intensity: vec4<f32>,
    // spot: (cos outer, cos inner, tan of the half-angle, 0)
    cone: vec4<f32>,
    depth_range: f32,
}

struct ShadowParams {
    shadow_bias: f32,
    shadow_slope_bias: f32,
    shadow_pcf_radius: i32,
}

@group(0) @binding(0) var g_albedo: texture_2d<f32>;
@group(0) @binding(1) var g_normal: texture_2d<f32>;
@group(0) @binding(2) var g_position: texture_2d<f32>;
@group(0) @binding(3) var shadow_map: texture_depth_2d;
@group(0) @binding(4) var<uniform> light: Light;
@group(0) @binding(5) var<uniform> params: ShadowParams;
@group(0) @binding(6) var out_direct: texture_storage_2d<rgba32float, write>;
// The direct light of the lights before this one (zero for the first).
@group(0) @binding(7) var previous: texture_2d<f32>;

const PI: f32 = 3.14159265358979;
const KIND_SPOT: u32 = 1u;

// The spot falloff f(cos theta) = smoothstep(cos_outer, cos_inner, cos theta), exactly
// bounce_scene::light::spot::spot_falloff (the same code as in rsm.wgsl): a hard edge when
// cos_inner <= cos_outer (where WGSL's smoothstep is undefined), 0 for NaN.
fn spot_falloff(cos_theta: f32, cos_inner: f32, cos_outer: f32) -> f32 {
    let width = cos_inner - cos_outer;
    if width > 0.0 {
        let t = clamp((cos_theta - cos_outer) / width, 0.0, 1.0);
        if t != t {
            return 0.0;
        }
        return t * t * (3.0 - 2.0 * t);
    }
    return select(0.0, 1.0, cos_theta >= cos_outer);
}

// The spot's shadow test: the same PCF and normal offset as `visibility`, in the perspective
// map. A texel spans delta = 2 tan_half / res on the tan plane, so at distance d from the lamp
// it is about t = d delta wide (exactly on the axis, at the view depth; wider than that off it, so
// the margin is conservative): the normal offset (r + 1/2 + slope_bias) t sin(theta) and the depth
// bias shadow_bias * t grow with the distance as the texels do. The bias moves the looked-up point
// t * shadow_bias towards the lamp along its ray before it is projected: the perspective depth is
// not linear in distance, so a bias in NDC would be far too large near the lamp and vanish far
// from it. Map coordinates come from view_proj with the perspective divide. Taps outside the map
// are outside the cone (the cone is inscribed in the square map), where f = 0 anyway: lit.
fn spot_visibility(x: vec3<f32>, n: vec3<f32>, cos_theta: f32) -> f32 {
    let size = vec2<i32>(textureDimensions(shadow_map));
    let fsize = vec2<f32>(size);
    let lamp = light.position.xyz;
    let delta = 2.0 * light.cone.z / fsize.x;
    let texel = length(lamp - x) * delta;
    let sin_theta = sqrt(max(1.0 - cos_theta * cos_theta, 0.0));
    let r = params.shadow_pcf_radius;
    let offset = (f32(r) + 0.5 + params.shadow_slope_bias) * texel * sin_theta;
    let lookup = x + offset * n;
    let clip = light.view_proj * vec4<f32>(lookup, 1.0);
    if !(clip.w > 0.0) {
        // Behind the lamp: outside the cone.
        return 0.0;
    }
    let ndc = clip.xyz / clip.w;
    let st = vec2<f32>(ndc.x * 0.5 + 0.5, 0.5 - ndc.y * 0.5) * fsize;
    let ray = lookup - lamp;
    let biased = lookup - params.shadow_bias * texel * ray * inverseSqrt(max(dot(ray, ray), 1e-30));
    let biased_clip = light.view_proj * vec4<f32>(biased, 1.0);
    let depth = biased_clip.z / biased_clip.w;
    let centre = vec2<i32>(floor(st));
    var lit = 0.0;
    var taps = 0.0;
    for (var dy = -r; dy <= r; dy++) {
        for (var dx = -r; dx <= r; dx++) {
            let p = centre + vec2<i32>(dx, dy);
            taps += 1.0;
            if any(p < vec2<i32>(0)) || any(p >= size) {
                lit += 1.0;
                continue;
            }
            if depth <= textureLoad(shadow_map, p, 0) {
                lit += 1.0;
            }
        }
    }
    return lit / taps;
}

// Fraction of the PCF footprint that sees the light.
//
// The receiver is looked up at x + delta * n (normal offset), not at x. A plane tilted by theta
// from the light gets deeper by tan(theta) texels of depth per texel across the map, so the PCF
// taps r + 1/2 texels away see the receiver's own surface that much deeper than x; a fixed depth
// bias large enough for grazing light would detach every shadow from its caster, and one capped
// below it leaves acne on every grazing surface. Offsetting by delta along n moves the lookup
// delta cos(theta) towards the light and delta sin(theta) sideways, a margin of delta / cos(theta)
// at the centre and delta / cos(theta) - (r + 1/2) t tan(theta) at the outermost tap, which is
// positive for delta > (r + 1/2) t sin(theta) at every angle: delta = (r + 1/2 + slope_bias) t
// sin(theta), t the larger side of a texel. The constant bias (texels of depth) covers rounding.
// Every length is a texel of this map, so the tests scale with the scene and the resolution.
fn visibility(x: vec3<f32>, n: vec3<f32>, cos_theta: f32) -> f32 {
    let size = vec2<i32>(textureDimensions(shadow_map));
    let fsize = vec2<f32>(size);
    // The world size of a texel: the light's projection is orthographic, ndc = M x + b, and
    // a texel spans 2 / size of NDC along rows 0 and 1 of M.
    let vp = light.view_proj;
    let row_x = length(vec3<f32>(vp[0].x, vp[1].x, vp[2].x));
    let row_y = length(vec3<f32>(vp[0].y, vp[1].y, vp[2].y));
    let texel_x = 2.0 / (row_x * fsize.x);
    let texel_y = 2.0 / (row_y * fsize.y);
    let texel = max(texel_x, texel_y);
    let sin_theta = sqrt(max(1.0 - cos_theta * cos_theta, 0.0));
    let r = params.shadow_pcf_radius;
    let offset = (f32(r) + 0.5 + params.shadow_slope_bias) * texel * sin_theta;
    let clip = vp * vec4<f32>(x + offset * n, 1.0);
    let ndc = clip.xyz / clip.w;
    let st = vec2<f32>(ndc.x * 0.5 + 0.5, 0.5 - ndc.y * 0.5) * fsize;
    // The depth bias is shadow_bias texels of this shadow map (sqrt of a texel's area, so the
    // same as sqrt(A_t) of an RSM of the same size): the shadow map has its own resolution, and
    // the Light block's texel_size is the RSM's.
    let depth = ndc.z - params.shadow_bias * sqrt(texel_x * texel_y) / light.depth_range;
    let centre = vec2<i32>(floor(st));
    var lit = 0.0;
    var taps = 0.0;
    for (var dy = -r; dy <= r; dy++) {
        for (var dx = -r; dx <= r; dx++) {
            let p = centre + vec2<i32>(dx, dy);
            taps += 1.0;
            // Outside the map is outside the fitted scene bounds: nothing there casts a shadow.
            if any(p < vec2<i32>(0)) || any(p >= size) {
                lit += 1.0;
                continue;
            }
            if depth <= textureLoad(shadow_map, p, 0) {
                lit += 1.0;
            }
        }
    }
    return lit / taps;
}

@compute @workgroup_size(8, 8, 1)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let size = textureDimensions(out_direct);
    if id.x >= size.x || id.y >= size.y {
        return;
    }
    let pixel = vec2<i32>(id.xy);
    let position = textureLoad(g_position, pixel, 0);
    let before = textureLoad(previous, pixel, 0);
    if position.w < 0.5 {
        textureStore(out_direct, pixel, before);
        return;
    }
    let x = position.xyz;
    let n = normalize(textureLoad(g_normal, pixel, 0).xyz);
    let rho = textureLoad(g_albedo, pixel, 0).rgb;
    var radiance = vec3<f32>(0.0);
    if light.kind == KIND_SPOT {
        let to_lamp = light.position.xyz - x;
        let d2 = dot(to_lamp, to_lamp);
        if d2 > 0.0 {
            let l = to_lamp * inverseSqrt(d2);
            let cos_theta = dot(n, l);
            // The ray lamp -> x against the axis (light.direction is minus the axis).
            let falloff = spot_falloff(dot(l, light.direction.xyz), light.cone.y, light.cone.x);
            if cos_theta > 0.0 && falloff > 0.0 {
                let irradiance = light.intensity.rgb * (falloff * cos_theta / d2);
                radiance = rho / PI * irradiance * spot_visibility(x, n, cos_theta);
            }
        }
    } else {
        let cos_theta = dot(n, light.direction.xyz);
        if cos_theta > 0.0 {
            radiance = rho / PI * light.irradiance.rgb * cos_theta * visibility(x, n, cos_theta);
        }
    }
    textureStore(out_direct, pixel, vec4<f32>(before.rgb + radiance, 1.0));
}
