// The accumulated, filtered lighting of the low-resolution grid (temporal.wgsl, atrous.wgsl) at
// full resolution, times each pixel's own albedo: the indirect radiance.
//
// Grid sample (i, j) is the full-resolution pixel (i, j) * f + f / 2 (f = interp.factor). A pixel
// p reads the 2x2 samples around its grid coordinate (p - f / 2) / f with their bilinear weights,
// keeping those on p's surface (lib/denoise.wgsl same_surface, with the temporal pass's
// thresholds): the filter's edge stops, applied once more. Where none of the four is, the 3x3
// samples around are searched for the one nearest p's tangent plane among those facing its way
// (a thin feature between samples); with none, the pixel gets no indirect light. At f = 1 every
// pixel is its own sample.

#import "lib/gbuffer.wgsl"
#import "lib/denoise.wgsl"
#import "lib/image.wgsl"

struct Camera {
    scene_diagonal: f32,
}

struct GridParams {
    temporal_max_distance: f32,
    temporal_max_angle: f32,
    interp_factor: i32,
}

@group(0) @binding(3) var lighting: texture_2d<f32>;
@group(0) @binding(4) var lo_normal: texture_2d<f32>;
@group(0) @binding(5) var lo_position: texture_2d<f32>;
@group(0) @binding(6) var<uniform> camera: Camera;
@group(0) @binding(7) var<uniform> params: GridParams;
@group(0) @binding(8) var out_indirect: texture_storage_2d<rgba32float, write>;

fn upsampled(s: Surface, pixel: vec2<i32>) -> vec3<f32> {
    let size = vec2<i32>(textureDimensions(lighting));
    let f = max(params.interp_factor, 1);
    let u = (vec2<f32>(pixel) - f32(f / 2)) / f32(f);
    let base = vec2<i32>(floor(u));
    let t = u - floor(u);
    let max_distance = params.temporal_max_distance * camera.scene_diagonal;
    let min_cos = cos(radians(params.temporal_max_angle));
    var sum = vec3<f32>(0.0);
    var total = 0.0;
    for (var k = 0; k < 4; k++) {
        let o = vec2<i32>(k & 1, k >> 1);
        let q = clamp(base + o, vec2<i32>(0), size - 1);
        let xq = textureLoad(lo_position, q, 0);
        let nq = textureLoad(lo_normal, q, 0).xyz;
        if xq.w < 0.5 || !same_surface(s.x, s.n, xq.xyz, nq, max_distance, min_cos) {
            continue;
        }
        let w = select(1.0 - t.x, t.x, o.x == 1) * select(1.0 - t.y, t.y, o.y == 1) + 1e-6;
        sum += w * textureLoad(lighting, q, 0).rgb;
        total += w;
    }
    if total > 0.0 {
        return sum / total;
    }
    var best = vec3<f32>(0.0);
    var nearest = 3.0e38;
    for (var dy = -1; dy <= 2; dy++) {
        for (var dx = -1; dx <= 2; dx++) {
            let q = clamp(base + vec2<i32>(dx, dy), vec2<i32>(0), size - 1);
            let xq = textureLoad(lo_position, q, 0);
            let nq = textureLoad(lo_normal, q, 0).xyz;
            let d = abs(dot(s.n, xq.xyz - s.x));
            if xq.w > 0.5 && dot(s.n, nq) > 0.0 && d < nearest {
                nearest = d;
                best = textureLoad(lighting, q, 0).rgb;
            }
        }
    }
    return best;
}

@compute @workgroup_size(8, 8, 1)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    if !inside(id, textureDimensions(out_indirect)) {
        return;
    }
    let pixel = vec2<i32>(id.xy);
    let s = surface(pixel);
    var value = vec4<f32>(0.0);
    if s.geometry {
        value = vec4<f32>(upsampled(s, pixel) * s.rho, 1.0);
    }
    textureStore(out_indirect, pixel, value);
}
