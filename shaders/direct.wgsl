// Direct light from a directional light with a PCF-filtered shadow map:
// L_dir = rho / pi * E_L * max(0, n . w_L) * V(x).

struct Light {
    view_proj: mat4x4<f32>,
    direction: vec4<f32>,
    irradiance: vec4<f32>,
    texel_size: f32,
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

const PI: f32 = 3.14159265358979;

// Fraction of the PCF footprint that sees the light. Biases are in texels of the shadow map,
// converted to light-space depth, so they scale with the scene and the map resolution.
fn visibility(x: vec3<f32>, n: vec3<f32>, cos_theta: f32) -> f32 {
    let clip = light.view_proj * vec4<f32>(x, 1.0);
    let ndc = clip.xyz / clip.w;
    let size = vec2<i32>(textureDimensions(shadow_map));
    let st = vec2<f32>(ndc.x * 0.5 + 0.5, 0.5 - ndc.y * 0.5) * vec2<f32>(size);
    let tan_theta = sqrt(max(1.0 - cos_theta * cos_theta, 0.0)) / max(cos_theta, 0.1);
    let bias_texels = params.shadow_bias + params.shadow_slope_bias * tan_theta;
    let depth = ndc.z - bias_texels * light.texel_size / light.depth_range;
    let centre = vec2<i32>(floor(st));
    let r = params.shadow_pcf_radius;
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
    if position.w < 0.5 {
        textureStore(out_direct, pixel, vec4<f32>(0.0, 0.0, 0.0, 0.0));
        return;
    }
    let x = position.xyz;
    let n = normalize(textureLoad(g_normal, pixel, 0).xyz);
    let rho = textureLoad(g_albedo, pixel, 0).rgb;
    let cos_theta = dot(n, light.direction.xyz);
    var radiance = vec3<f32>(0.0);
    if cos_theta > 0.0 {
        radiance = rho / PI * light.irradiance.rgb * cos_theta * visibility(x, n, cos_theta);
    }
    textureStore(out_direct, pixel, vec4<f32>(radiance, 1.0));
}
