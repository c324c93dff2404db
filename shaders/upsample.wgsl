// The accumulated, filtered lighting of the grid (temporal.wgsl, atrous.wgsl) at full
// resolution, times each pixel's own albedo: the indirect radiance.
//
// A pixel whose weighted grid samples (lib/grid.wgsl) all lie on its surface interpolates them
// bilinearly. An edge pixel takes its on-surface samples, or, with none, the sample of the 4x4
// around nearest its tangent plane among those facing its way; with edge.enabled it was also
// gathered at full resolution this frame (edge_mask.wgsl, `edge_indirect`), and its own history
// of those gathers (`edge_history`, rgb the mean lighting, a the frames), restarted by a reset or
// a camera move and kept here, is shown once it holds four frames. At f = 1 every pixel is its
// own sample and none is an edge.

#import "lib/gbuffer.wgsl"
#import "lib/grid.wgsl"
#import "lib/frame.wgsl"
#import "lib/image.wgsl"

struct Camera {
    scene_diagonal: f32,
}

@group(0) @binding(3) var lighting: texture_2d<f32>;
@group(0) @binding(4) var lo_normal: texture_2d<f32>;
@group(0) @binding(5) var lo_position: texture_2d<f32>;
@group(0) @binding(6) var<uniform> camera: Camera;
@group(0) @binding(7) var<uniform> params: GridParams;
// The edge pixels gathered at full resolution (edge_mask.wgsl: w = 1), and their gathers.
@group(0) @binding(13) var edge_mask: texture_2d<f32>;
@group(0) @binding(8) var edge_indirect: texture_2d<f32>;
@group(0) @binding(9) var edge_history: texture_2d<f32>;
@group(0) @binding(10) var<uniform> frame: Frame;
@group(0) @binding(11) var out_indirect: texture_storage_2d<rgba32float, write>;
@group(0) @binding(12) var out_edge: texture_storage_2d<rgba32float, write>;

// The grid's lighting at an edge pixel: its on-surface taps, or the nearest plane's sample.
fn from_grid(s: Surface, taps: Taps) -> vec3<f32> {
    let size = vec2<i32>(textureDimensions(lighting));
    var sum = vec3<f32>(0.0);
    var total = 0.0;
    for (var k = 0; k < 4; k++) {
        if (taps.on_surface & (1u << u32(k))) == 0u {
            continue;
        }
        let o = vec2<i32>(k & 1, k >> 1);
        let w = bilinear_weight(o, taps.t) + 1e-6;
        sum += w * textureLoad(lighting, clamp(taps.base + o, vec2<i32>(0), size - 1), 0).rgb;
        total += w;
    }
    if total > 0.0 {
        return sum / total;
    }
    var best = vec3<f32>(0.0);
    var nearest = 3.0e38;
    for (var dy = -1; dy <= 2; dy++) {
        for (var dx = -1; dx <= 2; dx++) {
            let q = clamp(taps.base + vec2<i32>(dx, dy), vec2<i32>(0), size - 1);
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
    if !s.geometry {
        textureStore(out_indirect, pixel, vec4<f32>(0.0));
        textureStore(out_edge, pixel, vec4<f32>(0.0));
        return;
    }
    let taps = grid_taps(pixel, s.x, s.n, lo_normal, lo_position, params, camera.scene_diagonal);
    var value = vec3<f32>(0.0);
    var edge = vec4<f32>(0.0);
    if taps.on_surface == taps.weighted {
        let size = vec2<i32>(textureDimensions(lighting));
        for (var k = 0; k < 4; k++) {
            let o = vec2<i32>(k & 1, k >> 1);
            let q = clamp(taps.base + o, vec2<i32>(0), size - 1);
            value += bilinear_weight(o, taps.t) * textureLoad(lighting, q, 0).rgb;
        }
    } else if textureLoad(edge_mask, pixel, 0).w < 0.5 {
        // Not gathered at full resolution (edge.enabled false).
        value = from_grid(s, taps);
    } else {
        let now = demodulate(textureLoad(edge_indirect, pixel, 0).rgb, s.rho);
        let prev = textureLoad(edge_history, pixel, 0);
        let keep = frame.index > 0u && frame.moved == 0u && all(abs(prev) < vec4<f32>(3.0e38));
        let length = select(0.0, prev.a, keep);
        let n = min(length + 1.0, f32(max(params.temporal_max_history, 1)));
        let mean = select(now, mix(prev.rgb, now, 1.0 / n), keep);
        edge = vec4<f32>(mean, n);
        value = select(from_grid(s, taps), mean, n >= 4.0);
    }
    textureStore(out_indirect, pixel, vec4<f32>(value * s.rho, 1.0));
    textureStore(out_edge, pixel, edge);
}
