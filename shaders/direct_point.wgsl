// Direct light from one point light with a PCF-filtered cube shadow map, added to the sum of the
// lights before it (`previous`):
//   L_dir = rho / pi * I max(0, n . l) / d^2 * V(x),
// l the unit vector from x towards the lamp at distance d, I the intensity (W/sr, the same in
// every direction).
//
// Shadows: the cube's face for the direction lamp -> x (its major axis, as a texture_cube lookup
// selects it; bounce_scene::light::cube) stores the perspective depth along that axis,
// far / (far - near) * (1 - near / |ma|), |ma| the largest magnitude of the coordinates of
// x - lamp (CubeLightView::depth). The receiver's own depth is computed with the same formula and
// compared by the pipeline's `Compare` sampler (LessEqual, bilinear: 2x2 hardware PCF on top of
// the taps below). A face texel spans 2 / res on the face's tan plane, so at distance d it is about
// t = d 2 / res wide (exactly on the face's axis at depth |ma|; off it, wider than what the
// lookup needs, so the margins are conservative). As in direct.wgsl the receiver is looked up at
// x + delta n, delta = (r + 1/2 + slope_bias) t sin(theta), and its depth is biased by
// shadow_bias * t towards the lamp along the face's axis before the perspective formula.
// PCF: (2r + 1)^2 taps offset in the plane of the receiver's major face by whole texels t; each
// tap compares its own depth (its own major axis, so a tap across a face edge compares against
// the depth that face stores: no seam).

#import "lib/gbuffer.wgsl"
#import "lib/light.wgsl"
#import "lib/pcf.wgsl"
#import "lib/image.wgsl"
#import "lib/math.wgsl"

@group(0) @binding(3) var shadow_map: texture_depth_cube;
@group(0) @binding(4) var shadow_sampler: sampler_comparison;
@group(0) @binding(5) var<uniform> light: Light;
@group(0) @binding(6) var<uniform> params: ShadowParams;
@group(0) @binding(7) var out_direct: texture_storage_2d<rgba32float, write>;
// The direct light of the lights before this one (zero for the first).
@group(0) @binding(8) var previous: texture_2d<f32>;

// The depth the cube stores for a point at `d` from the lamp whose major-axis magnitude, moved
// `bias` towards the lamp, is `ma - bias` (CubeLightView::depth); never nearer than `near`.
fn cube_depth(ma: f32, bias: f32) -> f32 {
    let near = light.near_far.x;
    let far = light.near_far.y;
    let z = max(ma - bias, near);
    return far / (far - near) * (1.0 - near / z);
}

// The two world axes of the face plane of the major axis of `d` (any order: the taps are symmetric).
fn face_axes(d: vec3<f32>) -> mat2x3<f32> {
    let a = abs(d);
    if a.x >= a.y && a.x >= a.z {
        return mat2x3<f32>(vec3<f32>(0.0, 0.0, 1.0), vec3<f32>(0.0, 1.0, 0.0));
    }
    if a.y >= a.z {
        return mat2x3<f32>(vec3<f32>(1.0, 0.0, 0.0), vec3<f32>(0.0, 0.0, 1.0));
    }
    return mat2x3<f32>(vec3<f32>(1.0, 0.0, 0.0), vec3<f32>(0.0, 1.0, 0.0));
}

fn max_abs(d: vec3<f32>) -> f32 {
    let a = abs(d);
    return max(a.x, max(a.y, a.z));
}

// Fraction of the PCF footprint that sees the lamp.
fn visibility(x: vec3<f32>, n: vec3<f32>, cos_theta: f32) -> f32 {
    let res = f32(textureDimensions(shadow_map).x);
    let lamp = light.position.xyz;
    let texel = length(x - lamp) * 2.0 / res;
    let r = params.shadow_pcf_radius;
    let d = x + normal_offset(params, texel, cos_theta) * n - lamp;
    let bias = params.shadow_bias * texel;
    let axes = face_axes(d);
    var lit = 0.0;
    var taps = 0.0;
    for (var dy = -r; dy <= r; dy++) {
        for (var dx = -r; dx <= r; dx++) {
            let q = d + texel * (f32(dx) * axes[0] + f32(dy) * axes[1]);
            let ma = max_abs(q);
            taps += 1.0;
            if !(ma > 0.0) {
                lit += 1.0;
                continue;
            }
            lit += textureSampleCompareLevel(shadow_map, shadow_sampler, q, cube_depth(ma, bias));
        }
    }
    return lit / taps;
}

// This light's direct radiance at G-buffer pixel `id`: (L_dir, 1), or 0 on the background.
fn direct_light(id: vec2<u32>) -> vec4<f32> {
    let s = surface(vec2<i32>(id));
    if !s.geometry {
        return vec4<f32>(0.0);
    }
    let n = normalize(s.n);
    let to_lamp = light.position.xyz - s.x;
    let d2 = dot(to_lamp, to_lamp);
    var radiance = vec3<f32>(0.0);
    if d2 > 0.0 {
        let l = to_lamp * inverseSqrt(d2);
        let cos_theta = dot(n, l);
        if cos_theta > 0.0 {
            let irradiance = light.intensity.rgb * (cos_theta / d2);
            radiance = s.rho / PI * irradiance * visibility(s.x, n, cos_theta);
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
