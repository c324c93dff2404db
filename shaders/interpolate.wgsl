// Screen-space interpolation of the indirect light (Dachsbacher & Stamminger 2005, section 4.2),
// the full-resolution half of pipelines/rsm_interpolated.ron.
//
// The gather ran on a low-resolution grid (interp_gbuffer.wgsl, indirect.wgsl): low-res texel
// (i, j) holds strength / pi * S at the full-resolution pixel s(i) = min(i * f + f / 2, size - 1).
// For each pixel p, the four low-res samples around it (i0 = clamp(floor((p - f / 2) / f)),
// i1 = min(i0 + 1, last), per axis) are tested:
//   agree(k) = w_k > 0.5 (geometry)
//              && |n . (x_k - x)| < interp_max_distance * scene_diagonal   (same tangent plane)
//              && n . n_k > cos(interp_max_angle)                           (similar normal)
// Both tests are strict, so a threshold of 0 rejects every sample. With at least
// interp_min_samples agreeing (of the four, repeated ones at the border counted each time) and a
// positive bilinear weight among them, the pixel gets rho * sum(w_k L_k) / sum(w_k) over the
// agreeing ones, w_k its bilinear weight between s(i0) and s(i1). Otherwise it is recomputed: it is
// written to `out_recompute` with w = 1 (the full-resolution pass `indirect` gathers exactly those
// pixels) and its interpolated value is 0; `interp_merge` adds the two.

#import "lib/gbuffer.wgsl"
#import "lib/math.wgsl"
#import "lib/camera.wgsl"

struct InterpParams {
    interp_factor: i32,
    interp_max_distance: f32,
    interp_max_angle: f32,
    interp_min_samples: i32,
}

@group(0) @binding(3) var lo_normal: texture_2d<f32>;
@group(0) @binding(4) var lo_position: texture_2d<f32>;
@group(0) @binding(5) var lo_indirect: texture_2d<f32>;
@group(0) @binding(6) var<uniform> camera: Camera;
@group(0) @binding(7) var<uniform> params: InterpParams;
@group(0) @binding(8) var out_indirect: texture_storage_2d<rgba32float, write>;
@group(0) @binding(9) var out_recompute: texture_storage_2d<rgba32float, write>;

// The two low-res indices around full-res coordinate p on one axis, and p's bilinear fraction
// between their sample positions.
struct Span {
    i0: i32,
    i1: i32,
    t: f32,
}

fn span(p: i32, lo_size: i32, full_size: i32, f: i32) -> Span {
    let half = f / 2;
    let u = p - half;
    // floor((p - f/2) / f): u >= -half > -f, so a negative u is index -1, clamped to 0.
    let i0 = clamp(select(u / f, 0, u < 0), 0, lo_size - 1);
    let i1 = min(i0 + 1, lo_size - 1);
    let s0 = min(i0 * f + half, full_size - 1);
    let s1 = min(i1 * f + half, full_size - 1);
    var t = 0.0;
    if s1 > s0 {
        t = clamp(f32(p - s0) / f32(s1 - s0), 0.0, 1.0);
    }
    return Span(i0, i1, t);
}

// The agreeing samples so far: their count, bilinear weight and weighted sum.
struct Acc {
    count: i32,
    weight: f32,
    sum: vec3<f32>,
}

// Adds low-res sample `c` of bilinear weight `w` if it lies on the surface of (x, n).
fn corner(acc: Acc, c: vec2<i32>, w: f32, x: vec3<f32>, n: vec3<f32>, max_distance: f32,
          min_cos: f32) -> Acc {
    let xk = textureLoad(lo_position, c, 0);
    let nk = textureLoad(lo_normal, c, 0).xyz;
    if xk.w > 0.5 && abs(dot(n, xk.xyz - x)) < max_distance && dot(n, nk) > min_cos {
        return Acc(acc.count + 1, acc.weight + w, acc.sum + w * textureLoad(lo_indirect, c, 0).rgb);
    }
    return acc;
}

@compute @workgroup_size(8, 8, 1)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let size = textureDimensions(out_indirect);
    if id.x >= size.x || id.y >= size.y {
        return;
    }
    let pixel = vec2<i32>(id.xy);
    let position = textureLoad(g_position, pixel, 0);
    if !(position.w > 0.5) {
        textureStore(out_indirect, pixel, vec4<f32>(0.0));
        textureStore(out_recompute, pixel, vec4<f32>(0.0));
        return;
    }
    let x = position.xyz;
    let n = textureLoad(g_normal, pixel, 0).xyz;
    let rho = textureLoad(g_albedo, pixel, 0).rgb;

    let f = max(params.interp_factor, 1);
    let lo_size = vec2<i32>(textureDimensions(lo_position));
    let full_size = vec2<i32>(size);
    let sx = span(pixel.x, lo_size.x, full_size.x, f);
    let sy = span(pixel.y, lo_size.y, full_size.y, f);
    let max_distance = params.interp_max_distance * camera.scene_diagonal;
    let min_cos = cos(params.interp_max_angle * (PI / 180.0));

    // The four corners, unrolled: a loop over private arrays would index them dynamically,
    // which software rasterisers (lavapipe) turn into slow per-lane memory.
    var acc = Acc(0, 0.0, vec3<f32>(0.0));
    acc = corner(acc, vec2<i32>(sx.i0, sy.i0), (1.0 - sx.t) * (1.0 - sy.t), x, n, max_distance, min_cos);
    acc = corner(acc, vec2<i32>(sx.i1, sy.i0), sx.t * (1.0 - sy.t), x, n, max_distance, min_cos);
    acc = corner(acc, vec2<i32>(sx.i0, sy.i1), (1.0 - sx.t) * sy.t, x, n, max_distance, min_cos);
    acc = corner(acc, vec2<i32>(sx.i1, sy.i1), sx.t * sy.t, x, n, max_distance, min_cos);
    let agreeing = acc.count;
    let weight_sum = acc.weight;
    let sum = acc.sum;
    if agreeing >= params.interp_min_samples && weight_sum > 1e-6 {
        textureStore(out_indirect, pixel, vec4<f32>(rho * (sum / weight_sum), 1.0));
        textureStore(out_recompute, pixel, vec4<f32>(x, 0.0));
    } else {
        textureStore(out_indirect, pixel, vec4<f32>(0.0));
        textureStore(out_recompute, pixel, vec4<f32>(x, 1.0));
    }
}
