// Temporal accumulation of the indirect light (in the manner of SVGF, Schied et al. HPG 2017):
// each pixel's demodulated lighting is blended with its history, the mean of the frames before
// it at the same surface point, found by reprojecting the pixel's world position into the
// previous frame.
//
// History: `index == 0` (a new plan, a resize, a reload, a parameter change) starts every
// pixel again. A light change does not: in its frame the history length is shortened by the
// pixel's temporal gradient, to (1 - lambda) of itself (gradient.wgsl: lambda 0 where the
// light did not change what the pixel sees, 1 where it changed it by 1 / temporal.gradient_scale
// or more), so history survives where the lighting stayed and drops where it moved, and what
// survives is relit by the change the gradient measured (lib/relight.wgsl); with
// temporal.gradients off the light change drops every pixel's history, as a reset did. A still camera over still objects reads the same pixel, whose surface is
// unchanged. Otherwise (the camera or an object moved) the pixel's surface point as it stood in
// the previous frame (its world position under last frame's model matrix, x plus `g_previous`,
// the G-buffer's fourth target: zero for a still object) is projected through the previous
// view-projection, and the 2x2 texels around it are read, keeping those whose previous G-buffer
// sample lies on that point's surface (lib/denoise.wgsl same_surface) with their bilinear
// weights; off screen, or none kept (a disocclusion: the floor a moving block uncovers saw the
// block there), the pixel starts again. The normal tested is this frame's: an object turning
// less than temporal.max_angle per frame keeps its history.
//
// Blend: with n = min(history length + 1, cap), mean' = mean + (x - mean) / n: up to the cap
// the exact mean of the frames (the frames' samples are independent: each rotates its pattern
// by the frame's seed), then a moving average. The cap is temporal.max_history, and
// temporal.motion_frames in a frame where an object moved: a moving object changes the
// indirect light wherever its bounce or its shadow falls, which no per-pixel test of the
// geometry sees, so while anything moves every history is a short moving average, and the
// stale part of it decays by (1 - 1/n) per frame (docs/converging.md measures the trail). Once
// the objects stop, the histories grow from there to temporal.max_history again. The first two
// moments of the luminance are kept the same way; the filter (atrous.wgsl) reads the variance
// they give.
//
// It runs on the grid the gather ran on (lib/grid.wgsl; lib/gbuffer.wgsl's bindings hold that
// grid's G-buffer, whose albedo is white, so the gather's output is already the lighting), and
// a reprojected full-resolution coordinate is mapped onto the grid.
//
// Inputs beyond lib/gbuffer.wgsl's: `g_previous` at full resolution (read at the pixel the
// grid sample copies, lib/grid.wgsl grid_source).
//
// Outputs: `out_lighting` (rgb the accumulated lighting, a the history length), `out_moments`
// (luminance mean and mean square).

#import "lib/gbuffer.wgsl"
#import "lib/grid.wgsl"
#import "lib/frame.wgsl"
#import "lib/image.wgsl"
#import "lib/camera.wgsl"
#import "lib/relight.wgsl"

@group(0) @binding(3) var indirect: texture_2d<f32>;
@group(0) @binding(4) var prev_normal: texture_2d<f32>;
@group(0) @binding(5) var prev_position: texture_2d<f32>;
@group(0) @binding(6) var history: texture_2d<f32>;
@group(0) @binding(7) var prev_moments: texture_2d<f32>;
@group(0) @binding(8) var<uniform> camera: Camera;
@group(0) @binding(9) var<uniform> frame: Frame;
@group(0) @binding(10) var<uniform> params: GridParams;
@group(0) @binding(11) var out_lighting: texture_storage_2d<rgba32float, write>;
@group(0) @binding(12) var out_moments: texture_storage_2d<rgba32float, write>;
@group(0) @binding(13) var g_previous: texture_2d<f32>;
// gradient.wgsl's output: r the share of the history a light change takes.
@group(0) @binding(14) var gradient: texture_2d<f32>;

// What the previous frame knew of a surface point: its mean lighting and history length, and
// its luminance moments; `weight` 0 when it had none.
struct Previous {
    lighting: vec4<f32>,
    moments: vec2<f32>,
    weight: f32,
}

fn reproject(s: Surface, pixel: vec2<i32>, size: vec2<i32>) -> Previous {
    var none = Previous(vec4<f32>(0.0), vec2<f32>(0.0), 0.0);
    if frame.index == 0u {
        return none;
    }
    if FRAME_STILL || (frame.moved == 0u && frame.objects_moved == 0u) {
        return Previous(textureLoad(history, pixel, 0), textureLoad(prev_moments, pixel, 0).xy, 1.0);
    }
    let r = reprojected(pixel, s.x, g_previous, frame.prev_view_proj, camera.viewport.xy,
        params.interp_factor);
    if !r.valid {
        return none;
    }
    let x_prev = r.x_prev;
    let p = r.p;
    let base = vec2<i32>(floor(p));
    let f = p - floor(p);
    let max_distance = params.temporal_max_distance * camera.scene_diagonal;
    let min_cos = cos(radians(params.temporal_max_angle));
    var acc = none;
    for (var k = 0; k < 4; k++) {
        let o = vec2<i32>(k & 1, k >> 1);
        let q = base + o;
        if any(q < vec2<i32>(0)) || any(q >= size) {
            continue;
        }
        let xq = textureLoad(prev_position, q, 0);
        let nq = textureLoad(prev_normal, q, 0).xyz;
        if xq.w < 0.5 || !same_surface(x_prev, s.n, xq.xyz, nq, max_distance, min_cos) {
            continue;
        }
        let w = bilinear_weight(o, f);
        acc.lighting += w * textureLoad(history, q, 0);
        acc.moments += w * textureLoad(prev_moments, q, 0).xy;
        acc.weight += w;
    }
    if acc.weight < 1e-3 {
        return none;
    }
    return Previous(acc.lighting / acc.weight, acc.moments / acc.weight, 1.0);
}

// The factor a light change puts on the history (lib/relight.wgsl; 1 in a frame with none).
fn relit(pixel: vec2<i32>) -> f32 {
    if FRAME_LIGHTS_STEADY || frame.lights_changed == 0u || params.temporal_gradients == 0u {
        return 1.0;
    }
    return relit_factor(textureLoad(gradient, pixel, 0));
}

// The share of the history a light change leaves (1 in a frame with none).
fn kept_share(pixel: vec2<i32>) -> f32 {
    if FRAME_LIGHTS_STEADY || frame.lights_changed == 0u {
        return 1.0;
    }
    if params.temporal_gradients == 0u {
        return 0.0;
    }
    return 1.0 - clamp(textureLoad(gradient, pixel, 0).r, 0.0, 1.0);
}

@compute @workgroup_size(8, 8, 1)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let size = vec2<i32>(textureDimensions(out_lighting));
    if !inside(id, vec2<u32>(size)) {
        return;
    }
    let pixel = vec2<i32>(id.xy);
    let s = surface(pixel);
    if !s.geometry {
        // A still view keeps the history of a sample that sees the background this frame: with
        // jittered frames a grid sample at a silhouette sees the surface in some and the
        // background in others, and its surface's history must not start again each time.
        // Not through a light change: the gradients measure no change at a background sample,
        // and the surface's history would come back unshortened.
        let keep = frame.index > 0u && frame.moved == 0u && frame.objects_moved == 0u
            && frame.lights_changed == 0u;
        textureStore(out_lighting, pixel, select(vec4<f32>(0.0), textureLoad(history, pixel, 0), keep));
        textureStore(out_moments, pixel, select(vec4<f32>(0.0), textureLoad(prev_moments, pixel, 0), keep));
        return;
    }
    let now = demodulate(textureLoad(indirect, pixel, 0).rgb, s.rho);
    let l = luminance(now);
    let previous = reproject(s, pixel, size);
    // A history that is not finite (it never is, but a bad frame must not live on) is dropped.
    let usable = previous.weight > 0.0 && all(abs(previous.lighting) < vec4<f32>(3.0e38))
        && all(abs(previous.moments) < vec2<f32>(3.0e38));
    let length = select(0.0, previous.lighting.a, usable) * kept_share(pixel);
    let cap = select(params.temporal_max_history,
        min(params.temporal_motion_frames, params.temporal_max_history), frame.objects_moved != 0u);
    let n = min(length + 1.0, f32(max(cap, 1)));
    let alpha = 1.0 / n;
    let r = relit(pixel);
    let lighting = select(now, mix(r * previous.lighting.rgb, now, alpha), usable);
    let moments = select(vec2<f32>(l, l * l), mix(previous.moments * vec2<f32>(r, r * r), vec2<f32>(l, l * l), alpha), usable);
    textureStore(out_lighting, pixel, vec4<f32>(lighting, n));
    textureStore(out_moments, pixel, vec4<f32>(moments, 0.0, 1.0));
}
