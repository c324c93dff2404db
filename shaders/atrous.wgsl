// One iteration of an edge-aware à-trous wavelet filter (Dammertz et al. 2010, as SVGF uses it)
// on the accumulated, demodulated indirect lighting of temporal.wgsl, written so that it moves
// light between neighbours but neither adds nor removes any.
//
// Iteration i uses the 3x3 B-spline kernel k(o) = h(o.x) h(o.y), h = (1/4, 1/2, 1/4), dilated
// by 2^i pixels (the pipeline's passes run steps 1, 2, 4: together a 15x15 footprint of the
// grid); its weights sum to 1. Each tap q = p + o * step has an edge-stop weight w(p, q) in
// [0, 1], the product of three stops, each SYMMETRIC in p and q:
// - normal: max(0, n_p . n_q)^phi_normal, zero across a 90-degree edge;
// - plane: exp(-max(|n_p . (x_q - x_p)|, |n_q . (x_q - x_p)|) / (phi_plane * scene diagonal)),
//   small where either point lies off the other's tangent plane;
// - luminance: exp(-|l_p - l_q| / (phi_luminance * sigma_pq + eps)), sigma_pq the standard
//   deviation of l_p - l_q: sigma_pq² the sum of the two pixels' variances of their *means*
//   (variance / history length, from the moments). The filter fades as the history grows, so it
//   removes the noise of a short history and leaves the converged mean nearly untouched. Below
//   four frames the moments say little, so a pixel's variance is at least its own luminance
//   squared (a relative noise of one).
// A tap off the image or on the background has w = 0. Step 4 takes only pairs of pixels whose
// histories are both shorter than denoise.wide_frames (8): it is for the noise of the first
// frames; beyond them the narrower steps take as much out (docs/converging.md measures it) and a
// still view's frames skip its taps.
//
// Where the light goes is the screen: upsample.wgsl shows sample p's lighting on a_p pixels'
// worth (its footprint, footprint.wgsl: interp.factor² inside a surface, more or less at the
// grid's edges), so the screen's sum is sum_p a_p c_p. The output is
//   out_p = c_p + (1 / a_p) sum_o k(o) w(p, q) m(p, q) (c_q - c_p),   m(p, q) = min(a_p, a_q):
// what a stop rejects stays with the pixel, instead of the weights being normalised over the
// accepted taps (which gives the rejected share to the others, and since a dark pixel's narrow
// luminance stop rejects a bright neighbour more than the bright pixel's wide one rejects it,
// took light away from short histories). Why it keeps the light: sum_p a_p out_p = sum_p a_p c_p
// + sum over ordered pairs (p, q), q = p + o * step, of k(o) w(p, q) m(p, q) (c_q - c_p). The pair
// (q, p) is in that sum too (its offset is -o, a tap of q's kernel), with k(-o) = k(o),
// w(q, p) = w(p, q), m(q, p) = m(p, q) and c_p - c_q = -(c_q - c_p): the two cancel, and a pair
// with a tap off the image or on the background has w = 0 on both sides. So each channel's sum
// over the screen is unchanged, at every history length (tested: tests/engine/temporal/energy.rs);
// with equal footprints it is the grid's sum. And out_p = (1 - sum_o k w m / a_p) c_p + sum_o
// k w (m / a_p) c_q has non-negative weights (m <= a_p; the centre's at least k(0) = 1/4): no
// negative light, and a constant image is unchanged. A sample no pixel shows (a_p = 0) keeps its
// own.
//
// Entry points step1, step2 and step4 write the filtered lighting with its history length
// (alpha) kept; it runs on the grid the lighting was gathered on (bindings 0 to 2: that grid's
// G-buffer), and upsample.wgsl multiplies the albedo back at full resolution.

#import "lib/gbuffer.wgsl"
#import "lib/denoise.wgsl"
#import "lib/image.wgsl"
#import "lib/camera.wgsl"

struct DenoiseParams {
    denoise_phi_normal: f32,
    // a fraction of the scene's diagonal
    denoise_phi_plane: f32,
    denoise_phi_luminance: f32,
    // step 4 filters only pixels whose history is shorter (frames)
    denoise_wide_frames: i32,
}

@group(0) @binding(3) var src: texture_2d<f32>;
@group(0) @binding(4) var moments: texture_2d<f32>;
@group(0) @binding(5) var<uniform> camera: Camera;
@group(0) @binding(6) var<uniform> params: DenoiseParams;
@group(0) @binding(7) var out_filtered: texture_storage_2d<rgba32float, write>;
@group(0) @binding(8) var footprint: texture_2d<f32>;

// What the edge stops read of one grid pixel: its surface, its lighting c and luminance l, and
// the variance of its mean lighting's luminance, and its footprint a on the screen.
struct Tap {
    s: Surface,
    c: vec3<f32>,
    l: f32,
    variance_of_mean: f32,
    a: f32,
    // the history's length, in frames
    length: f32,
}

fn tap(pixel: vec2<i32>) -> Tap {
    let s = surface(pixel);
    let lighting = textureLoad(src, pixel, 0);
    let l = luminance(lighting.rgb);
    let m = textureLoad(moments, pixel, 0).xy;
    let length = max(lighting.a, 1.0);
    var variance = max(m.y - m.x * m.x, 0.0);
    if length < 4.0 {
        variance = max(variance, l * l);
    }
    let a = textureLoad(footprint, pixel, 0).x;
    return Tap(s, lighting.rgb, l, variance / length, a, lighting.a);
}

fn kernel_weight(o: i32) -> f32 {
    return select(0.25, 0.5, o == 0);
}

// The edge-stop weight of the pair: the same number from either side (every term is symmetric
// in p and q, evaluated the same way in both invocations).
fn edge_stop(p: Tap, q: Tap) -> f32 {
    let d = q.s.x - p.s.x;
    let w_normal = pow(max(dot(p.s.n, q.s.n), 0.0), params.denoise_phi_normal);
    let plane = params.denoise_phi_plane * camera.scene_diagonal + 1e-30;
    let off_plane = max(abs(dot(p.s.n, d)), abs(dot(q.s.n, d))) / plane;
    let sigma = params.denoise_phi_luminance * sqrt(p.variance_of_mean + q.variance_of_mean) + 1e-10;
    // The plane's and the luminance's stops in one exponential (one fewer a tap).
    return w_normal * exp(-(off_plane + abs(p.l - q.l) / sigma));
}

// The history length from which a step leaves a pixel as it is: step 4's is
// denoise.wide_frames, the others' none. A pair of pixels is filtered only if both are below it,
// so the pair's two terms still cancel (the light is kept) where long and short histories meet.
fn step_limit(step: i32) -> f32 {
    return select(3.0e38, f32(params.denoise_wide_frames), step == 4);
}

fn filtered(pixel: vec2<i32>, step: i32) -> vec4<f32> {
    let p = tap(pixel);
    if !p.s.geometry {
        return vec4<f32>(0.0);
    }
    let size = vec2<i32>(textureDimensions(src));
    var moved = vec3<f32>(0.0);
    let limit = step_limit(step);
    // No rows at all past the limit: llvmpipe leaves a loop once no lane goes on, so a still
    // view's long histories do not pay for the taps.
    let last_row = select(1, -2, p.length >= limit);
    for (var dy = -1; dy <= last_row; dy++) {
        for (var dx = -1; dx <= 1; dx++) {
            let q = pixel + vec2<i32>(dx, dy) * step;
            if (dx == 0 && dy == 0) || any(q < vec2<i32>(0)) || any(q >= size) {
                continue;
            }
            let t = tap(q);
            if !t.s.geometry || t.length >= limit {
                continue;
            }
            let w = kernel_weight(dx) * kernel_weight(dy) * edge_stop(p, t) * min(p.a, t.a);
            moved += w * (t.c - p.c);
        }
    }
    // moved is 0 where a_p is: every m(p, q) is then 0.
    return vec4<f32>(p.c + moved / max(p.a, 1e-30), textureLoad(src, pixel, 0).a);
}

// One invocation of iteration `step` (the entry points below, one per pass).
fn run(id: vec3<u32>, step: i32) {
    if inside(id, textureDimensions(out_filtered)) {
        textureStore(out_filtered, vec2<i32>(id.xy), filtered(vec2<i32>(id.xy), step));
    }
}

@compute @workgroup_size(8, 8, 1)
fn step1(@builtin(global_invocation_id) id: vec3<u32>) { run(id, 1); }

@compute @workgroup_size(8, 8, 1)
fn step2(@builtin(global_invocation_id) id: vec3<u32>) { run(id, 2); }

@compute @workgroup_size(8, 8, 1)
fn step4(@builtin(global_invocation_id) id: vec3<u32>) { run(id, 4); }
