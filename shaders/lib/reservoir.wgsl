// One of a gather's samples, drawn in proportion to its luminance as the gather streams them
// (weighted reservoir sampling, the resampling step of ReSTIR), so that one shadow ray per pixel
// (occlusion.wgsl) estimates without bias the light that occluders take away:
//   U = sum_i c_i (the unoccluded gather), W = sum_i w_i, w_i = luminance(c_i), sample s drawn
//   with probability w_s / W: E[(1 - V_s) c_s W / w_s] = sum_i (1 - V_i) c_i,
// so U - (1 - V_s) (c_s / w_s) W is an unbiased estimate of the visible sum sum_i V_i c_i. Its
// luminance is exactly 0 when the ray is blocked and exactly U when it is not (W = lum(U)); a
// channel of a sample coloured unlike the sum may go below 0 for that frame (an unbiased frame:
// accumulation averages it out). Reservoirs of successive lights merge by the same rule.
// The sample is kept as a whole VPL (`Vpl`), so reuse.wgsl can weigh it at other receivers.

#import "sampling.wgsl"
#import "math.wgsl"

// A virtual point light: an RSM texel as a sample, with what it takes to evaluate its light at
// any receiver (reuse.wgsl moves samples between pixels and frames): the light a receiver (x, n)
// of white albedo gets from it is `emitted` times `vpl_geometry`.
struct Vpl {
    // world space
    position: vec3<f32>,
    // unit length, as the map stores it
    normal: vec3<f32>,
    // radiance per unit of vpl_geometry: the texel's flux (times its solid angle for a cube, and
    // the gather's factor to radiance), per unit of the sampled measure
    emitted: vec3<f32>,
    // the 1/d^2 clamp: d^2 is taken as at least this (lib/rsm_map.wgsl, lib/rsm_cube.wgsl)
    clamp2: f32,
}

// The geometry term G of a VPL at receiver (x, n): cos at the VPL times cos at the receiver over
// pi m^2, m the clamped squared distance; (num / m) / (pi m), never m^2, so no intermediate
// leaves f32's range for any distance whose square is finite (num <= d^2 <= m).
fn vpl_geometry(v: Vpl, x: vec3<f32>, n: vec3<f32>) -> f32 {
    let d = x - v.position;
    let num = max(0.0, dot(v.normal, d)) * max(0.0, dot(n, -d));
    let m = max(dot(d, d), v.clamp2);
    if !(m > 0.0 && m < 3.0e38) {
        return 0.0;
    }
    return (num / m) / (PI * m);
}

fn no_vpl() -> Vpl {
    return Vpl(vec3<f32>(0.0), vec3<f32>(0.0), vec3<f32>(0.0), 0.0);
}

struct Reservoir {
    // the chosen sample
    vpl: Vpl,
    // W: the sum of the weights seen
    weight_sum: f32,
    // the stream's random state
    state: u32,
    // false: nothing is drawn (the seed's gather, rsm.occlusion off)
    enabled: bool,
}

// A reservoir for the samples of one gather, whose radiance is `scale` times its terms (the
// weights are the luminance of the radiance, so reservoirs of different lights compare).
fn reservoir_start(enabled: bool, seed: u32) -> Reservoir {
    return Reservoir(no_vpl(), 0.0, seed, enabled);
}

fn luminance_of(c: vec3<f32>) -> f32 {
    return dot(c, vec3<f32>(0.2126, 0.7152, 0.0722));
}

fn next_unit(r: ptr<function, Reservoir>) -> f32 {
    (*r).state = pcg_hash((*r).state);
    return unit((*r).state >> 8u);
}

// Sample of radiance `c` from `vpl`. A zero, negative or NaN weight is never drawn.
fn reservoir_add(r: ptr<function, Reservoir>, c: vec3<f32>, vpl: Vpl) {
    let w = luminance_of(c);
    if !(*r).enabled || !(w > 0.0 && w < 3.0e38) {
        return;
    }
    (*r).weight_sum += w;
    if next_unit(r) * (*r).weight_sum < w {
        (*r).vpl = vpl;
    }
}

// c_s / w_s: the chosen sample's radiance per unit of its weight (its colour; the sample's
// radiance is its VPL's `emitted` times a scalar).
fn reservoir_ratio(r: Reservoir) -> vec3<f32> {
    let l = luminance_of(r.vpl.emitted);
    return select(vec3<f32>(0.0), r.vpl.emitted / l, l > 0.0);
}

// A reservoir as the gathers store it: `stored` = (VPL position, W), `emitted` the VPL's
// (rgb); what a shadow ray needs of it (the VPL's normal and clamp are not read).
fn reservoir_load(stored: vec4<f32>, emitted: vec3<f32>) -> Reservoir {
    return reservoir_load_vpl(stored, emitted, vec4<f32>(0.0));
}

// The whole reservoir, with its VPL's normal and clamp (`shape`: normal xyz, clamp2 w).
fn reservoir_load_vpl(stored: vec4<f32>, emitted: vec3<f32>, shape: vec4<f32>) -> Reservoir {
    let vpl = Vpl(stored.xyz, shape.xyz, emitted, shape.w);
    return Reservoir(vpl, stored.w, 0u, true);
}

// The loop's samples were summed with a final factor `k` (>= 0): so is W.
fn reservoir_scale(r: ptr<function, Reservoir>, k: f32) {
    (*r).weight_sum *= k;
}

// `b` merged into `a` (a's lights before b's): the union's reservoir, with one random number.
fn reservoir_merge(a: Reservoir, b: Reservoir, u: f32) -> Reservoir {
    var out = a;
    out.weight_sum = a.weight_sum + b.weight_sum;
    if b.weight_sum > 0.0 && u * out.weight_sum < b.weight_sum {
        out.vpl = b.vpl;
    }
    return out;
}
