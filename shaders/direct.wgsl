// Direct light from one directional or spot light with a PCF-filtered shadow map, added to the
// sum of the lights before it (`previous`): L_dir = rho / pi * E * V(x), with
// - directional: E = E_L max(0, n . w_L), w_L towards the light;
// - spot: E = I f(cos theta_s) max(0, n . l) / d^2, l the unit vector from x towards the lamp at
//   distance d, theta_s the angle between the axis and the ray lamp -> x, f the cone's falloff
//   (exactly bounce_scene::light::spot::spot_falloff; 0 outside the cone: no light there).
// Point lights have their own shader (direct_point.wgsl: a cube map).

#import "lib/gbuffer.wgsl"
#import "lib/light.wgsl"
#import "lib/pcf.wgsl"
#import "lib/spot.wgsl"
#import "lib/image.wgsl"
#import "lib/math.wgsl"

@group(0) @binding(3) var shadow_map: texture_2d<f32>;
@group(0) @binding(4) var<uniform> light: Light;
@group(0) @binding(5) var<uniform> params: ShadowParams;
@group(0) @binding(6) var out_direct: texture_storage_2d<rgba32float, write>;
// The direct light of the lights before this one (zero for the first).
@group(0) @binding(7) var previous: texture_2d<f32>;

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
    let fsize = vec2<f32>(textureDimensions(shadow_map));
    let lamp = light.position.xyz;
    let delta = 2.0 * light.cone.z / fsize.x;
    let texel = length(lamp - x) * delta;
    let lookup = x + normal_offset(params, texel, cos_theta) * n;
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
    return pcf(shadow_map, vec2<i32>(floor(st)), params.shadow_pcf_radius, depth);
}

// Fraction of the PCF footprint that sees the light, looked up at the normal offset
// (lib/pcf.wgsl: why, and how large).
fn visibility(x: vec3<f32>, n: vec3<f32>, cos_theta: f32) -> f32 {
    let fsize = vec2<f32>(textureDimensions(shadow_map));
    // The world size of a texel: the light's projection is orthographic, ndc = M x + b, and
    // a texel spans 2 / size of NDC along rows 0 and 1 of M.
    let vp = light.view_proj;
    let row_x = length(vec3<f32>(vp[0].x, vp[1].x, vp[2].x));
    let row_y = length(vec3<f32>(vp[0].y, vp[1].y, vp[2].y));
    let texel_x = 2.0 / (row_x * fsize.x);
    let texel_y = 2.0 / (row_y * fsize.y);
    let texel = max(texel_x, texel_y);
    let clip = vp * vec4<f32>(x + normal_offset(params, texel, cos_theta) * n, 1.0);
    let ndc = clip.xyz / clip.w;
    let st = vec2<f32>(ndc.x * 0.5 + 0.5, 0.5 - ndc.y * 0.5) * fsize;
    // The depth bias is shadow_bias texels of this shadow map (sqrt of a texel's area, so the
    // same as sqrt(A_t) of an RSM of the same size): the shadow map has its own resolution, and
    // the Light block's texel_size is the RSM's.
    let depth = ndc.z - params.shadow_bias * sqrt(texel_x * texel_y) / light.depth_range;
    return pcf(shadow_map, vec2<i32>(floor(st)), params.shadow_pcf_radius, depth);
}

// This light's direct radiance at G-buffer pixel `id`: (L_dir, 1), or 0 on the background.
fn direct_light(id: vec2<u32>) -> vec4<f32> {
    let s = surface(vec2<i32>(id));
    if !s.geometry {
        return vec4<f32>(0.0);
    }
    let n = normalize(s.n);
    var radiance = vec3<f32>(0.0);
    if light.kind == KIND_SPOT {
        let to_lamp = light.position.xyz - s.x;
        let d2 = dot(to_lamp, to_lamp);
        if d2 > 0.0 {
            let l = to_lamp * inverseSqrt(d2);
            let cos_theta = dot(n, l);
            // The ray lamp -> x against the axis (light.direction is minus the axis).
            let falloff = spot_falloff(dot(l, light.direction.xyz), light.cone.y, light.cone.x);
            if cos_theta > 0.0 && falloff > 0.0 {
                let irradiance = light.intensity.rgb * (falloff * cos_theta / d2);
                radiance = s.rho / PI * irradiance * spot_visibility(s.x, n, cos_theta);
            }
        }
    } else {
        let cos_theta = dot(n, light.direction.xyz);
        if cos_theta > 0.0 {
            radiance = s.rho / PI * light.irradiance.rgb * cos_theta * visibility(s.x, n, cos_theta);
        }
    }
    return vec4<f32>(radiance, 1.0);
}

@compute @workgroup_size(8, 8, 1)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    if inside(id, textureDimensions(out_direct)) {
        textureStore(out_direct, vec2<i32>(id.xy), accumulated(previous, id, direct_light(id.xy)));
    }
}
