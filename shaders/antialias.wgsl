// The colour history that turns jittered frames into an anti-aliased image (temporal
// anti-aliasing in the manner of Karis, "High Quality Temporal Supersampling", SIGGRAPH 2014).
// The camera's projection moves by a sub-pixel offset each frame (the pipeline's `jitter`
// parameter, crates/bounce-gpu/src/jitter.rs), so the G-buffer and everything drawn from it
// sample a different point of each pixel's footprint; this pass averages those samples.
//
// Weights. Frame k of a still view counts k times (the blend is 2 / (n + 1) for the n-th
// frame): the indirect light it averages is itself a running mean that improves frame by frame,
// and equal weights would give the noisy first frames as much say as the last (variance 2/n of
// one frame's where the indirect history alone has 1/n; linear weights give 4/(3n), at the cost
// of 3/4 of the jitter's samples). n = min(index + 1, window + steady, temporal.max_history):
// the whole still view, a short history while anything moves, and from there growing again once
// it stops (`steady`: frames since the last move; a light's change counts as a move, the direct
// light's shadows moving with it). The window is taa.motion_frames, or the shorter
// taa.light_frames in a frame where a light changed: its shadows and highlights move in place,
// where the variance clip finds no disocclusion, and a long history trails them.
//
// Motion. A still view keeps each pixel's own history. When the camera or an object moves, the
// pixel's surface point as it stood last frame (gbuffer.previous) is projected through the
// previous view-projection and the history read there (Catmull-Rom), if the previous frame's grid
// G-buffer saw the same surface near there (lib/denoise.wgsl same_surface on the 3x3 grid samples
// around the nearest; none: a disocclusion, which starts again). The history is then clipped towards the
// mean of the current 3x3 neighbourhood, into the box of one standard deviation around it
// (variance clipping, Salvi 2016), rather than clamped to the neighbourhood's min-max: the
// indirect light's remaining noise makes min-max boxes wide enough to keep a moving block's
// ghost, and clipping along the line to the mean keeps the colour's hue where a clamp per
// channel would shift it. The background (no surface) keeps its history while nothing moves
// and starts again otherwise.
//
// Inputs: `current` (`main`, `main_full`), or the sum of `current` and `current_indirect`
// (`main_sum`: the direct and the indirect light, added texel by texel as sum.wgsl adds
// them, so that the default frame needs no full-resolution texture of their sum).
// Outputs: `out_colour` (`main`, `main_sum`, half floats) or `out_colour_full` (`main_full`,
// 32-bit): rgb the accumulated radiance, a the accumulated coverage (the share of the pixel's
// samples that hit geometry, as a supersampled image's alpha).

#import "lib/gbuffer.wgsl"
#import "lib/grid.wgsl"
#import "lib/frame.wgsl"
#import "lib/image.wgsl"
#import "lib/camera.wgsl"
#import "lib/math.wgsl"

struct AntialiasParams {
    temporal_max_history: i32,
    taa_motion_frames: i32,
    taa_light_frames: i32,
    interp_factor: i32,
    temporal_max_distance: f32,
    temporal_max_angle: f32,
}

@group(0) @binding(3) var current: texture_2d<f32>;
@group(0) @binding(4) var history: texture_2d<f32>;
@group(0) @binding(5) var g_previous: texture_2d<f32>;
@group(0) @binding(6) var prev_grid_position: texture_2d<f32>;
@group(0) @binding(7) var prev_grid_normal: texture_2d<f32>;
@group(0) @binding(8) var<uniform> camera: Camera;
@group(0) @binding(9) var<uniform> frame: Frame;
@group(0) @binding(10) var<uniform> params: AntialiasParams;
@group(0) @binding(11) var out_colour: texture_storage_2d<rgba16float, write>;
@group(0) @binding(12) var out_colour_full: texture_storage_2d<rgba32float, write>;
@group(0) @binding(13) var current_indirect: texture_2d<f32>;

// This frame's radiance at q: `a`'s texel, plus `b`'s where the entry point sums two images
// (the textures are arguments so that an entry point binds only those it reads).
fn current_at(a: texture_2d<f32>, b: texture_2d<f32>, sum: bool, q: vec2<i32>) -> vec4<f32> {
    let c = textureLoad(a, q, 0);
    if sum {
        return add_light(c, textureLoad(b, q, 0));
    }
    return c;
}

// The history at `pixel`'s surface point, or a negative alpha where there is none to keep.
fn reprojected_history(s: Surface, pixel: vec2<i32>, size: vec2<i32>) -> vec4<f32> {
    let none = vec4<f32>(0.0, 0.0, 0.0, -1.0);
    if frame.index == 0u {
        return none;
    }
    if FRAME_STILL || (frame.moved == 0u && frame.objects_moved == 0u) {
        return textureLoad(history, pixel, 0);
    }
    if !s.geometry {
        return none;
    }
    let was = textureLoad(g_previous, pixel, 0);
    let x_prev = previous_position(s.x, was);
    let full = previous_pixel(x_prev, frame.prev_view_proj, camera.viewport.xy);
    if full.z < 0.5 || !seen_before(x_prev, s.n, full.xy) {
        return none;
    }
    return catmull_rom(vec2<f32>(pixel) + nearest_motion(pixel, size, full.xy - vec2<f32>(pixel)), size);
}

// The motion (previous coordinate less this one, in pixels) of the 3x3 neighbourhood's surface
// nearest the camera, `own` where that is the pixel's own or did not stand in the previous view:
// at a silhouette the anti-aliased edge of the history moved with the surface in front (Karis's
// velocity dilation), and reading it by the motion of the surface behind drags the edge a pixel
// behind. Only the nearest is reprojected.
fn nearest_motion(pixel: vec2<i32>, size: vec2<i32>, own: vec2<f32>) -> vec2<f32> {
    var nearest = distance(textureLoad(g_position, pixel, 0).xyz, camera.position.xyz);
    var at = pixel;
    for (var k = 0; k < 9; k++) {
        let q = pixel + vec2<i32>(k % 3, k / 3) - 1;
        if k == 4 || any(q < vec2<i32>(0)) || any(q >= size) {
            continue;
        }
        let xq = textureLoad(g_position, q, 0);
        let d = distance(xq.xyz, camera.position.xyz);
        if xq.w > 0.5 && d < nearest {
            nearest = d;
            at = q;
        }
    }
    let xq = textureLoad(g_position, at, 0).xyz;
    let was = textureLoad(g_previous, at, 0);
    let p = previous_pixel(previous_position(xq, was), frame.prev_view_proj,
        camera.viewport.xy);
    return select(own, p.xy - vec2<f32>(at), p.z > 0.5 && any(at != pixel));
}

// Whether the previous frame's grid saw the surface (x_prev, n) near full-resolution coordinate p:
// any of the 3x3 grid samples around the nearest one. Not only the 2x2 that weigh in there: at a
// silhouette those may all lie on the other surface, and a pixel that drops its history there
// shows the frame's own staircase again; a surface that was not there at all (a disocclusion, a
// cut) has none of the nine.
fn seen_before(x_prev: vec3<f32>, n: vec3<f32>, p: vec2<f32>) -> bool {
    let grid = grid_coordinate(p, params.interp_factor);
    let base = vec2<i32>(floor(grid + 0.5));
    let grid_size = vec2<i32>(textureDimensions(prev_grid_position));
    let max_distance = params.temporal_max_distance * camera.scene_diagonal;
    let min_cos = cos(radians(params.temporal_max_angle));
    for (var k = 0; k < 9; k++) {
        let q = clamp(base + vec2<i32>(k % 3, k / 3) - 1, vec2<i32>(0), grid_size - 1);
        let xq = textureLoad(prev_grid_position, q, 0);
        let nq = textureLoad(prev_grid_normal, q, 0).xyz;
        if xq.w > 0.5 && same_surface(x_prev, n, xq.xyz, nq, max_distance, min_cos) {
            return true;
        }
    }
    return false;
}

// The history at continuous coordinate p (texel centres at integers), read through the 4x4
// Catmull-Rom kernel (as Karis's does: a bilinear read blurs the history a little every frame it
// moves, and the blur adds up over the frames it keeps) less its four corners, whose weights are
// products of the two negative lobes (each at most 1/182 of the total); taps off the image are left
// out, and a negative alpha says none is on it. The kernel's negative lobes can undershoot at an edge: the
// result is kept non-negative, and the variance clip bounds it anyway.
fn catmull_rom(p: vec2<f32>, size: vec2<i32>) -> vec4<f32> {
    let base = vec2<i32>(floor(p));
    let f = p - floor(p);
    var w = array<vec2<f32>, 4>(
        f * (-0.5 + f * (1.0 - 0.5 * f)),
        1.0 + f * f * (-2.5 + 1.5 * f),
        f * (0.5 + f * (2.0 - 1.5 * f)),
        f * f * (-0.5 + 0.5 * f),
    );
    var sum = vec4<f32>(0.0);
    var weight = 0.0;
    for (var j = 0; j < 4; j++) {
        for (var i = 0; i < 4; i++) {
            let q = base + vec2<i32>(i - 1, j - 1);
            let corner = (i == 0 || i == 3) && (j == 0 || j == 3);
            if corner || any(q < vec2<i32>(0)) || any(q >= size) {
                continue;
            }
            let wq = w[i].x * w[j].y;
            sum += wq * textureLoad(history, q, 0);
            weight += wq;
        }
    }
    if weight < 1e-3 {
        return vec4<f32>(0.0, 0.0, 0.0, -1.0);
    }
    return max(sum / weight, vec4<f32>(0.0));
}

// `h` clipped towards the mean of the current 3x3 neighbourhood of `pixel`, into the box of one
// standard deviation per channel around it.
fn clipped(
    h: vec3<f32>, pixel: vec2<i32>, size: vec2<i32>, a: texture_2d<f32>, b: texture_2d<f32>,
    sum: bool,
) -> vec3<f32> {
    var m1 = vec3<f32>(0.0);
    var m2 = vec3<f32>(0.0);
    for (var dy = -1; dy <= 1; dy++) {
        for (var dx = -1; dx <= 1; dx++) {
            let q = clamp(pixel + vec2<i32>(dx, dy), vec2<i32>(0), size - 1);
            let c = current_at(a, b, sum, q).rgb;
            m1 += c;
            m2 += c * c;
        }
    }
    let mean = m1 / 9.0;
    let sigma = sqrt(max(m2 / 9.0 - mean * mean, vec3<f32>(0.0)));
    let d = h - mean;
    // The largest factor along d that stays within the box; 1 when h is inside it.
    let reach = abs(d) / max(sigma, vec3<f32>(1e-30));
    let t = max(reach.x, max(reach.y, reach.z));
    return select(h, mean + d / t, t > 1.0);
}

// The colour history at `pixel` of an image of `size`: this frame's sample (`a`, plus `b` if
// `sum`) blended into the reprojected, clipped history.
fn accumulated_colour(
    pixel: vec2<i32>, size: vec2<i32>, a: texture_2d<f32>, b: texture_2d<f32>, sum: bool,
) -> vec4<f32> {
    // A sample that is not finite (it never is, but a bad frame must not live on) counts as none.
    let raw = current_at(a, b, sum, pixel);
    let now = select(vec4<f32>(0.0), raw, all(abs(raw) < vec4<f32>(3.0e38)));
    let h = reprojected_history(surface(pixel), pixel, size);
    let usable = h.a >= 0.0 && all(abs(h) < vec4<f32>(3.0e38));
    // A light change moves the direct light's shadows and highlights in place: the history is
    // clipped then as in motion (`steady` is 0 in its frame, so its length is short too).
    let moving = !FRAME_STILL
        && (frame.moved != 0u || frame.objects_moved != 0u || frame.lights_changed != 0u);
    let kept = select(h.rgb, clipped(h.rgb, pixel, size, a, b, sum), moving);
    let window = select(params.taa_motion_frames,
        min(params.taa_motion_frames, params.taa_light_frames),
        !FRAME_LIGHTS_STEADY && frame.lights_changed != 0u);
    let cap = min(min(frame.index + 1u, u32(max(window, 1)) + frame.steady),
        u32(max(params.temporal_max_history, 1)));
    let blended = mix(vec4<f32>(kept, h.a), now, 2.0 / (f32(cap) + 1.0));
    return select(now, blended, usable);
}

// The history of `current` (plus `b` if `sum`) into `out_colour`, in half floats rounded to
// nearest.
fn store_half(id: vec3<u32>, b: texture_2d<f32>, sum: bool) {
    let size = vec2<i32>(textureDimensions(out_colour));
    if inside(id, vec2<u32>(size)) {
        let pixel = vec2<i32>(id.xy);
        textureStore(out_colour, pixel, half_nearest(accumulated_colour(pixel, size, current, b, sum)));
    }
}

// The indirect light's history.
@compute @workgroup_size(8, 8, 1)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    store_half(id, current, false);
}

// The final image's history, of the direct (`current`) and the indirect light
// (`current_indirect`) summed.
@compute @workgroup_size(8, 8, 1)
fn main_sum(@builtin(global_invocation_id) id: vec3<u32>) {
    store_half(id, current_indirect, true);
}

// The direct light's history, in 32-bit floats as the direct light itself (parts/lights.ron's
// `direct`, which the seed's tests hold to closed forms at 1e-4), which it forwards with
// taa.enabled off.
@compute @workgroup_size(8, 8, 1)
fn main_full(@builtin(global_invocation_id) id: vec3<u32>) {
    let size = vec2<i32>(textureDimensions(out_colour_full));
    if inside(id, vec2<u32>(size)) {
        let pixel = vec2<i32>(id.xy);
        textureStore(out_colour_full, pixel, accumulated_colour(pixel, size, current, current, false));
    }
}
