// Spatiotemporal reuse of the grid's reservoirs (ReSTIR: Bitterli et al., SIGGRAPH 2020), so
// that each pixel's sample follows its own receiver: the lights' gathers draw candidates from
// the whole map (the `map` sampler: most of a map may face away from a pixel, and its samples
// then bring nothing), and each keeps one, drawn in proportion to its unshadowed light at the
// pixel (lib/reservoir.wgsl). This pass resamples, at each grid pixel q, the candidates of q,
// of `reuse.neighbours` random grid pixels within `reuse.radius` texels on q's surface, and q's
// reservoir of the previous frame (reprojected, its M capped at `reuse.history` frames of
// candidates), by the target p_q(y) = luminance(emitted_y G_q(y)): the unshadowed light of
// VPL y at q. Each source r holds a sample y_r with wsum_r = p_r(y_r) W_r (W_r its unbiased
// contribution weight, p_r the target at r's own receiver) and counts M_r candidates. Each is
// weighed by the balance heuristic over the sources (generalised RIS, as ReSTIR's later papers
// do, rather than the first paper's 1/Z):
//   w_r = M_r wsum_r p_q(y_r) / sum_j M_j p_j(y_r),
// one y drawn in proportion to w_r, and W = sum_r w_r / p_q(y): f_q(y) W estimates q's
// unshadowed light without bias, because every source draws from the whole map and so could
// have drawn any y where its own target is positive; and unlike 1/Z, a sample that a neighbour
// drew far from a contact line and that q sees close up is weighed by how likely every source
// was to draw it, not by q's target alone, which kept 1/Z's estimate spiky. occlusion.wgsl then
// traces the one shadow ray to y, and f_q(y) W V(y) is unbiased for the visible light
// (visibility is not in the target, so no reuse across an occluder biases it).
//
// Where the estimate is not unbiased: a previous frame's VPL is kept as it was, so in a frame
// where objects moved (the maps changed) the history is stale; its M is capped at
// temporal.motion_frames frames then, as temporal.wgsl caps its own history. A change of a
// parameter of the gathers resets the history (the Frame block's index 0); in a frame where a
// light changed the previous VPLs' flux is the old light's, so that frame resamples none of them
// (the accumulation keeps its own history by the temporal gradients, gradient.wgsl).
//
// Out: `out_indirect` the estimate f_q(y) W (what occlusion.wgsl and temporal.wgsl read as the
// gather); the reservoir as the gathers store it, with `out_reservoir.w` = p_q(y) W (so the shadow
// ray takes away all of it) and `out_emitted.a` = M, the next frame's history.

#import "lib/gbuffer.wgsl"
#import "lib/grid.wgsl"
#import "lib/frame.wgsl"
#import "lib/image.wgsl"
#import "lib/camera.wgsl"
#import "lib/reservoir.wgsl"

struct ReuseParams {
    rsm_vpl_count: i32,
    reuse_neighbours: i32,
    // grid texels
    reuse_radius: f32,
    // frames of candidates
    reuse_history: i32,
}

// This frame's candidates: the lights' merged reservoirs (lib/gather.wgsl's store_candidates).
@group(0) @binding(3) var candidate: texture_2d<f32>;
@group(0) @binding(4) var candidate_emitted: texture_2d<f32>;
@group(0) @binding(5) var candidate_vpl: texture_2d<f32>;
// This pass's output of the previous frame, and the grid's G-buffer then.
@group(0) @binding(6) var history: texture_2d<f32>;
@group(0) @binding(7) var history_emitted: texture_2d<f32>;
@group(0) @binding(8) var history_vpl: texture_2d<f32>;
@group(0) @binding(9) var prev_normal: texture_2d<f32>;
@group(0) @binding(10) var prev_position: texture_2d<f32>;
@group(0) @binding(11) var g_previous: texture_2d<f32>;
@group(0) @binding(12) var<uniform> camera: Camera;
@group(0) @binding(13) var<uniform> frame: Frame;
@group(0) @binding(14) var<uniform> grid: GridParams;
@group(0) @binding(15) var<uniform> params: ReuseParams;
@group(0) @binding(16) var out_indirect: texture_storage_2d<rgba32float, write>;
@group(0) @binding(17) var out_reservoir: texture_storage_2d<rgba32float, write>;
@group(0) @binding(18) var out_emitted: texture_storage_2d<rgba32float, write>;
@group(0) @binding(19) var out_vpl: texture_storage_2d<rgba32float, write>;

const MAX_NEIGHBOURS: i32 = 8;
// q itself, the neighbours, the history.
const MAX_SOURCES: i32 = 10;

// The target at a receiver: the luminance of the VPL's unshadowed light there.
fn target_at(v: Vpl, x: vec3<f32>, n: vec3<f32>) -> f32 {
    return luminance_of(v.emitted) * vpl_geometry(v, x, n);
}

// One source of samples: its receiver, its candidate count and its reservoir (weight_sum: wsum).
struct Source {
    x: vec3<f32>,
    n: vec3<f32>,
    m: f32,
    r: Reservoir,
}

var<private> sources: array<Source, MAX_SOURCES>;
var<private> source_count: i32;

fn load_candidate(p: vec2<i32>) -> Reservoir {
    return reservoir_load_vpl(
        textureLoad(candidate, p, 0),
        textureLoad(candidate_emitted, p, 0).rgb,
        textureLoad(candidate_vpl, p, 0),
    );
}

// A source joins (none without candidates, or beyond the room).
fn add_source(s: Source) {
    if source_count < MAX_SOURCES && s.m > 0.0 {
        sources[source_count] = s;
        source_count += 1;
    }
}

// The resampled reservoir at receiver (x, n): the chosen VPL, W, and the candidates it counts.
struct Resampled {
    chosen: Vpl,
    w: f32,
    m: f32,
}

// sum_j M_j p_j(y): how likely the sources together were to draw y (the balance heuristic's
// denominator).
fn drawn_by_all(y: Vpl) -> f32 {
    var sum = 0.0;
    for (var j = 0; j < source_count; j++) {
        sum += sources[j].m * target_at(y, sources[j].x, sources[j].n);
    }
    return sum;
}

fn resample(x: vec3<f32>, n: vec3<f32>, seed: u32) -> Resampled {
    var state = seed;
    var out = Resampled(no_vpl(), 0.0, 0.0);
    var weight_sum = 0.0;
    for (var i = 0; i < source_count; i++) {
        let s = sources[i];
        out.m += s.m;
        let denominator = drawn_by_all(s.r.vpl);
        if !(s.r.weight_sum > 0.0 && denominator > 0.0) {
            continue;
        }
        let w = s.m * s.r.weight_sum * target_at(s.r.vpl, x, n) / denominator;
        if !(w > 0.0 && w < 3.0e38) {
            continue;
        }
        weight_sum += w;
        state = pcg_hash(state);
        if unit(state >> 8u) * weight_sum < w {
            out.chosen = s.r.vpl;
        }
    }
    let p = target_at(out.chosen, x, n);
    if weight_sum > 0.0 && p > 0.0 {
        out.w = weight_sum / p;
    }
    return out;
}

// Up to `reuse.neighbours` grid pixels within `reuse.radius` of `pixel` on its surface.
fn add_neighbours(s: Surface, pixel: vec2<i32>, size: vec2<i32>, seed: u32) {
    var state = seed;
    let m = f32(max(params.rsm_vpl_count, 1));
    let max_distance = grid.temporal_max_distance * camera.scene_diagonal;
    let min_cos = cos(radians(grid.temporal_max_angle));
    let count = min(params.reuse_neighbours, MAX_NEIGHBOURS);
    for (var i = 0; i < count; i++) {
        state = pcg_hash(state);
        let radius = params.reuse_radius * sqrt(unit(state >> 8u));
        state = pcg_hash(state);
        let angle = 6.2831855 * unit(state >> 8u);
        let offset = vec2<i32>(round(radius * vec2<f32>(cos(angle), sin(angle))));
        let q = pixel + offset;
        if all(offset == vec2<i32>(0)) || any(q < vec2<i32>(0)) || any(q >= size) {
            continue;
        }
        let xq = textureLoad(g_position, q, 0);
        let nq = textureLoad(g_normal, q, 0).xyz;
        if xq.w < 0.5 || !same_surface(s.x, s.n, xq.xyz, nq, max_distance, min_cos) {
            continue;
        }
        add_source(Source(xq.xyz, nq, m, load_candidate(q)));
    }
}

// The previous frame's reservoir of q's surface point: the grid texel it reprojects to (of the
// 2x2 around it, the nearest that saw the same surface), with its receiver then. None on a
// reset, off screen or at a disocclusion.
fn previous_source(s: Surface, pixel: vec2<i32>, size: vec2<i32>) -> Source {
    let none = Source(vec3<f32>(0.0), vec3<f32>(0.0), 0.0, reservoir_start(false, 0u));
    if frame.index == 0u || frame.lights_changed != 0u {
        return none;
    }
    var q = pixel;
    var x_prev = s.x;
    if frame.moved != 0u || frame.objects_moved != 0u {
        let r = reprojected(pixel, s.x, g_previous, frame.prev_view_proj, camera.viewport.xy,
            grid.interp_factor);
        if !r.valid {
            return none;
        }
        x_prev = r.x_prev;
        let p = r.p;
        q = vec2<i32>(round(p));
    }
    if any(q < vec2<i32>(0)) || any(q >= size) {
        return none;
    }
    let xq = textureLoad(prev_position, q, 0);
    let nq = textureLoad(prev_normal, q, 0).xyz;
    let max_distance = grid.temporal_max_distance * camera.scene_diagonal;
    let min_cos = cos(radians(grid.temporal_max_angle));
    if xq.w < 0.5 || !same_surface(x_prev, s.n, xq.xyz, nq, max_distance, min_cos) {
        return none;
    }
    let emitted = textureLoad(history_emitted, q, 0);
    let r = reservoir_load_vpl(textureLoad(history, q, 0), emitted.rgb, textureLoad(history_vpl, q, 0));
    var frames = f32(max(params.reuse_history, 0));
    if frame.objects_moved != 0u {
        frames = min(frames, f32(max(grid.temporal_motion_frames, 0)));
    }
    let m = min(emitted.a, frames * f32(max(params.rsm_vpl_count, 1)));
    // A history that is not finite (it never is, but a bad frame must not live on) is dropped.
    if !(m > 0.0 && r.weight_sum < 3.0e38 && all(abs(r.vpl.position) < vec3<f32>(3.0e38))) {
        return none;
    }
    return Source(xq.xyz, nq, m, r);
}

fn store(pixel: vec2<i32>, estimate: vec3<f32>, y: Vpl, weight: f32, m: f32) {
    textureStore(out_indirect, pixel, vec4<f32>(estimate, 1.0));
    textureStore(out_reservoir, pixel, vec4<f32>(y.position, weight));
    textureStore(out_emitted, pixel, vec4<f32>(y.emitted, m));
    textureStore(out_vpl, pixel, vec4<f32>(y.normal, y.clamp2));
}

@compute @workgroup_size(8, 8, 1)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let size = vec2<i32>(textureDimensions(out_indirect));
    if !inside(id, vec2<u32>(size)) {
        return;
    }
    let pixel = vec2<i32>(id.xy);
    let s = surface(pixel);
    if !s.geometry {
        store(pixel, vec3<f32>(0.0), no_vpl(), 0.0, 0.0);
        return;
    }
    let seed = pcg_hash(id.x ^ pcg_hash(id.y ^ pcg_hash(frame.seed ^ 0x5bd1e995u)));
    let m = f32(max(params.rsm_vpl_count, 1));
    add_source(Source(s.x, s.n, m, load_candidate(pixel)));
    add_neighbours(s, pixel, size, pcg_hash(seed));
    add_source(previous_source(s, pixel, size));
    let r = resample(s.x, s.n, seed);
    let y = r.chosen;
    let p = target_at(y, s.x, s.n);
    store(pixel, y.emitted * (vpl_geometry(y, s.x, s.n) * r.w), y, p * r.w, r.m);
}
