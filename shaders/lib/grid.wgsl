// The grid of pipelines/converge.ron: sample (i, j) is the full-resolution pixel
// (i, j) * f + f / 2 (f = interp.factor, integer division; interp_gbuffer.wgsl copies it), and a
// full-resolution position p (continuous, in pixels) has the grid coordinate (p - f / 2) / f.
// What the passes that go between the two resolutions share (temporal.wgsl reprojects onto the
// grid, upsample.wgsl reads it back at full resolution and flags the edges).

#import "denoise.wgsl"

struct GridParams {
    temporal_max_history: i32,
    // a fraction of the scene's diagonal
    temporal_max_distance: f32,
    // degrees
    temporal_max_angle: f32,
    interp_factor: i32,
    // the history cap while objects move (temporal.wgsl)
    temporal_motion_frames: i32,
    // how fast a temporal gradient shortens a history (gradient.wgsl)
    temporal_gradient_scale: f32,
    // 0: a light change drops every history (the reset before the gradients)
    temporal_gradients: u32,
}

// The frames an edge pixel's own history of full-resolution gathers holds before upsample.wgsl
// shows it instead of the grid's (edge_accumulate.wgsl keeps it).
const EDGE_OWN_FRAMES: f32 = 4.0;

// The full-resolution pixel grid sample `texel` copies (interp_gbuffer.wgsl copies it; the
// temporal pass reads the previous positions there), for a full-resolution image of `full`
// pixels.
fn grid_source(texel: vec2<i32>, factor: i32, full: vec2<i32>) -> vec2<i32> {
    let f = max(factor, 1);
    return min(texel * f + vec2<i32>(f / 2), full - 1);
}

fn grid_coordinate(p: vec2<f32>, factor: i32) -> vec2<f32> {
    let f = max(factor, 1);
    return (p - f32(f / 2)) / f32(f);
}

// Where grid sample `texel`'s surface point x stood in the previous frame (`g_previous`: the
// G-buffer's fourth target at full resolution, read at the pixel the sample copies) and the
// grid coordinate it projected to then (continuous, texel centres at integers). `valid` is false
// behind the previous camera or beyond any sane coordinate.
struct Reprojected {
    x_prev: vec3<f32>,
    p: vec2<f32>,
    valid: bool,
}

fn reprojected(
    texel: vec2<i32>, x: vec3<f32>, g_previous: texture_2d<f32>, prev_view_proj: mat4x4<f32>,
    viewport: vec2<f32>, factor: i32,
) -> Reprojected {
    let full_size = vec2<i32>(textureDimensions(g_previous));
    let was = textureLoad(g_previous, grid_source(texel, factor, full_size), 0);
    // A G-buffer that has no previous position here (never: both targets are written by the
    // same fragments) reprojects where the point is now.
    let x_prev = previous_position(x, was);
    let full = previous_pixel(x_prev, prev_view_proj, viewport);
    let p = grid_coordinate(full.xy, factor);
    return Reprojected(x_prev, p, full.z > 0.5 && all(abs(p) < vec2<f32>(1.0e9)));
}

// Where the surface point now at `x` stood in the previous frame, from its texel `motion` of
// gbuffer.previous: gbuffer.wgsl's fs_motion stores the displacement (that position less this
// one, w = 1 on geometry), which is zero for whatever did not move and small for what did, so a
// half float holds it where it would not hold a world position.
fn previous_position(x: vec3<f32>, motion: vec4<f32>) -> vec3<f32> {
    return x + select(vec3<f32>(0.0), motion.xyz, motion.w > 0.5);
}

// Where the point x_prev was drawn in the previous frame: its full-resolution coordinate there
// (continuous, texel centres at integers) in xy; z is 0 behind the previous camera or beyond
// any sane coordinate, else 1.
fn previous_pixel(x_prev: vec3<f32>, prev_view_proj: mat4x4<f32>, viewport: vec2<f32>) -> vec3<f32> {
    let clip = prev_view_proj * vec4<f32>(x_prev, 1.0);
    if !(clip.w > 0.0) {
        return vec3<f32>(0.0);
    }
    let ndc = clip.xy / clip.w;
    // Texel centres at half-integers: the previous full-resolution pixel, less one half.
    let full = vec2<f32>(ndc.x * 0.5 + 0.5, 0.5 - ndc.y * 0.5) * viewport - 0.5;
    return vec3<f32>(full, select(0.0, 1.0, all(abs(full) < vec2<f32>(1.0e9))));
}

// The bilinear weight of tap o (0 or 1 per axis) at fraction t.
fn bilinear_weight(o: vec2<i32>, t: vec2<f32>) -> f32 {
    return select(1.0 - t.x, t.x, o.x == 1) * select(1.0 - t.y, t.y, o.y == 1);
}

// The 2x2 grid samples around full-resolution pixel `pixel` that carry weight and lie on the
// surface (x, n): a bit per tap (bit k: tap (k & 1, k >> 1)), and the bits of the taps that carry
// weight. A pixel is on an edge of the grid when the two differ.
struct Taps {
    base: vec2<i32>,
    t: vec2<f32>,
    on_surface: u32,
    weighted: u32,
}

fn grid_taps(
    pixel: vec2<i32>, x: vec3<f32>, n: vec3<f32>, lo_normal: texture_2d<f32>,
    lo_position: texture_2d<f32>, params: GridParams, scene_diagonal: f32,
) -> Taps {
    let size = vec2<i32>(textureDimensions(lo_position));
    let u = grid_coordinate(vec2<f32>(pixel), params.interp_factor);
    let base = vec2<i32>(floor(u));
    let t = u - floor(u);
    let max_distance = params.temporal_max_distance * scene_diagonal;
    let min_cos = cos(radians(params.temporal_max_angle));
    var taps = Taps(base, t, 0u, 0u);
    for (var k = 0; k < 4; k++) {
        let o = vec2<i32>(k & 1, k >> 1);
        if bilinear_weight(o, t) <= 0.0 {
            continue;
        }
        taps.weighted |= 1u << u32(k);
        let q = clamp(base + o, vec2<i32>(0), size - 1);
        let xq = textureLoad(lo_position, q, 0);
        let nq = textureLoad(lo_normal, q, 0).xyz;
        if xq.w > 0.5 && same_surface(x, n, xq.xyz, nq, max_distance, min_cos) {
            taps.on_surface |= 1u << u32(k);
        }
    }
    return taps;
}

// The weight upsample.wgsl gives each of a pixel's taps when it reads the grid (component k: tap
// (k & 1, k >> 1)): the bilinear weights where every tap that carries weight lies on the pixel's
// surface; else the on-surface taps' bilinear weights renormalised (each at least 1e-6, so that
// an on-surface tap at the far side of the cell still counts), and zero for all four where none
// lies on it. footprint.wgsl sums them per grid sample, so that the filter (atrous.wgsl) can move
// light between samples without changing what reaches the screen.
fn grid_weights(taps: Taps) -> vec4<f32> {
    let edge = taps.on_surface != taps.weighted;
    var w = vec4<f32>(0.0);
    for (var k = 0; k < 4; k++) {
        let b = bilinear_weight(vec2<i32>(k & 1, k >> 1), taps.t);
        let on = (taps.on_surface & (1u << u32(k))) != 0u;
        w[k] = select(b, select(0.0, b + 1e-6, on), edge);
    }
    let total = w.x + w.y + w.z + w.w;
    return select(w, w / total, edge && total > 0.0);
}

// The grid's lighting at a pixel, read with its tap weights (grid_weights).
fn read_grid(lighting: texture_2d<f32>, taps: Taps, w: vec4<f32>) -> vec3<f32> {
    let size = vec2<i32>(textureDimensions(lighting));
    var value = vec3<f32>(0.0);
    for (var k = 0; k < 4; k++) {
        let q = clamp(taps.base + vec2<i32>(k & 1, k >> 1), vec2<i32>(0), size - 1);
        value += w[k] * textureLoad(lighting, q, 0).rgb;
    }
    return value;
}
