// One of a gather's samples, drawn in proportion to its luminance as the gather streams them
// (weighted reservoir sampling, the resampling step of ReSTIR), so that one shadow ray per pixel
// (occlusion.wgsl) estimates without bias the light that occluders take away:
//   U = sum_i c_i (the unoccluded gather), W = sum_i w_i, w_i = luminance(c_i), sample s drawn
//   with probability w_s / W: E[(1 - V_s) c_s W / w_s] = sum_i (1 - V_i) c_i,
// so U - (1 - V_s) (c_s / w_s) W is an unbiased estimate of the visible sum sum_i V_i c_i. Its
// luminance is exactly 0 when the ray is blocked and exactly U when it is not (W = lum(U)); a
// channel of a sample coloured unlike the sum may go below 0 for that frame (an unbiased frame:
// accumulation averages it out). Reservoirs of successive lights merge by the same rule.

#import "sampling.wgsl"

struct Reservoir {
    // the chosen sample's VPL, world space
    position: vec3<f32>,
    // c_s / w_s: the chosen sample's radiance per unit of its weight (its colour)
    ratio: vec3<f32>,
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
    return Reservoir(vec3<f32>(0.0), vec3<f32>(0.0), 0.0, seed, enabled);
}

fn luminance_of(c: vec3<f32>) -> f32 {
    return dot(c, vec3<f32>(0.2126, 0.7152, 0.0722));
}

fn next_unit(r: ptr<function, Reservoir>) -> f32 {
    (*r).state = pcg_hash((*r).state);
    return unit((*r).state >> 8u);
}

// Sample of radiance `c` from the VPL at `position`. A zero, negative or NaN weight is never
// drawn.
fn reservoir_add(r: ptr<function, Reservoir>, c: vec3<f32>, position: vec3<f32>) {
    let w = luminance_of(c);
    if !(*r).enabled || !(w > 0.0 && w < 3.0e38) {
        return;
    }
    (*r).weight_sum += w;
    if next_unit(r) * (*r).weight_sum < w {
        (*r).position = position;
        (*r).ratio = c / w;
    }
}

// A reservoir as the gathers store it: `stored` = (VPL position, W), `ratio` its rgb.
fn reservoir_load(stored: vec4<f32>, ratio: vec3<f32>) -> Reservoir {
    return Reservoir(stored.xyz, ratio, stored.w, 0u, true);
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
        out.position = b.position;
        out.ratio = b.ratio;
    }
    return out;
}
