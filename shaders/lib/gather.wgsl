// What the two RSM gathers (indirect.wgsl: directional and spot maps; indirect_point.wgsl: a
// point light's cube) share besides their map bindings (3 to 5): the light, the `rsm.params`
// block, the running sum over the lights (bindings 6 to 9), and, for the entry points that
// store it (`main_reservoir`, with rsm.occlusion), the running reservoir over the lights (12 to
// 15: one sample of all the lights' gathers, drawn in proportion to its light, for
// occlusion.wgsl's shadow ray; lib/reservoir.wgsl). An entry point that stores the sum alone
// binds none of them.

#import "light.wgsl"
#import "image.wgsl"
#import "reservoir.wgsl"

struct RsmParams {
    rsm_vpl_count: i32,
    rsm_radius: f32,
    rsm_strength: f32,
    // one of the SAMPLER_* constants (samplers.wgsl)
    rsm_sampler: u32,
    rsm_clamp_k: f32,
}

@group(0) @binding(6) var<uniform> light: Light;
@group(0) @binding(7) var<uniform> params: RsmParams;
@group(0) @binding(8) var out_indirect: texture_storage_2d<rgba32float, write>;
// The indirect light of the lights before this one (zero for the first): this pass adds its own.
@group(0) @binding(9) var previous: texture_2d<f32>;

// The reservoir of the lights before this one (W = 0 for the first): xyz the VPL, w = W; rgb the
// ratio. This pass merges its own into it.
@group(0) @binding(12) var previous_reservoir: texture_2d<f32>;
@group(0) @binding(13) var previous_emitted: texture_2d<f32>;
@group(0) @binding(14) var out_reservoir: texture_storage_2d<rgba32float, write>;
@group(0) @binding(15) var out_emitted: texture_storage_2d<rgba32float, write>;
// The chosen VPLs' normal and clamp, before this pass and after (`store_candidates` alone).
@group(0) @binding(18) var previous_vpl: texture_2d<f32>;
@group(0) @binding(19) var out_vpl: texture_storage_2d<rgba32float, write>;

// One RSM texel's term at a receiver (irradiance; for a cube, per unit of the lamp's intensity)
// and the texel as a VPL (unused when the term is 0), whose `emitted` is the term's irradiance
// per unit of vpl_geometry: `add_term` scales it to radiance.
struct VplTerm {
    irradiance: vec3<f32>,
    vpl: Vpl,
}

// The term of `vpl` (its `emitted` the texel's flux, or reflectance for a cube) at (x, n).
fn vpl_term(vpl: Vpl, x: vec3<f32>, n: vec3<f32>) -> VplTerm {
    return VplTerm(vpl.emitted * vpl_geometry(vpl, x, n), vpl);
}

fn no_term() -> VplTerm {
    return VplTerm(vec3<f32>(0.0), no_vpl());
}

// One light's gather at one pixel: its radiance (alpha 1 on geometry) and its reservoir.
struct Gathered {
    radiance: vec4<f32>,
    reservoir: Reservoir,
}

// A gather's reservoir at pixel `id` for this light: a random stream of its own per pixel, per
// frame (`shift`) and per light. `draw` false (the seed's gather): it draws nothing.
fn gather_reservoir(id: vec2<u32>, shift: vec2<u32>, draw: bool) -> Reservoir {
    let l = bitcast<vec4<u32>>(light.position + light.direction);
    let seed = pcg_hash(id.x ^ pcg_hash(id.y ^ pcg_hash(shift.x ^ pcg_hash(l.x ^ l.y ^ l.z))));
    return reservoir_start(draw, seed);
}

// Background and empty gathers: no light, an empty reservoir.
fn nothing_gathered() -> Gathered {
    return Gathered(vec4<f32>(0.0), reservoir_start(false, 0u));
}

// llvmpipe (lavapipe, and OpenGL on llvmpipe) ends the loops of a shader invocation after 65535
// iterations in all, silently (Mesa's LP_MAX_TGSI_LOOP_ITERATIONS is shared by every loop of a
// shader): a loop over every texel of a map stops part way, and the `whole` gather lost more of
// its light the larger the map. The whole gathers take this many texels an iteration (as many calls in the loop), so a map
// of up to 720² texels (a cube of up to 288² per face) stays within the limit
// (docs/rendering.md#the-whole-gather-and-llvmpipes-loop-limit).
const WHOLE_SPAN: i32 = 8;

// Adds term `t` to the gather's sum (irradiance) and to its reservoir, whose samples are
// radiance: `k` (rgb) times the term. `measure` is the texel's own share of the integral (a cube
// texel's solid angle: part of its VPL's light at any receiver), `inv_pdf` the sampler's weight
// (the reservoir's weights carry it, its VPLs do not).
fn add_term(
    sum: ptr<function, vec3<f32>>,
    res: ptr<function, Reservoir>,
    k: vec3<f32>,
    measure: f32,
    inv_pdf: f32,
    t: VplTerm,
) {
    let e = (inv_pdf * measure) * t.irradiance;
    *sum += e;
    if !(*res).enabled {
        return;
    }
    var vpl = t.vpl;
    vpl.emitted = (k * measure) * vpl.emitted;
    reservoir_add(res, k * e, vpl);
}

// Stores this light's `own` share plus the lights before it at invocation `id`, inside the image.
fn store_sum(id: vec3<u32>, own: Gathered) {
    textureStore(out_indirect, vec2<i32>(id.xy), accumulated(previous, id, own.radiance));
}

// This light's reservoir merged into `before`, the lights' before it (own's when it draws none).
fn merged_reservoir(own: Reservoir, before: Reservoir) -> Reservoir {
    if !own.enabled {
        return own;
    }
    var r = own;
    return reservoir_merge(before, own, next_unit(&r));
}

fn store_reservoir(pixel: vec2<i32>, r: Reservoir) {
    textureStore(out_reservoir, pixel, vec4<f32>(r.vpl.position, r.weight_sum));
    textureStore(out_emitted, pixel, vec4<f32>(r.vpl.emitted, 0.0));
}

// This light's reservoir merged into the lights' before it at `pixel`, stored; `shape` is the
// earlier VPL's normal and clamp where the pass keeps them (zero where it does not).
fn store_merged(pixel: vec2<i32>, own: Reservoir, shape: vec4<f32>) -> Reservoir {
    let before = reservoir_load_vpl(
        load_sum(previous_reservoir, pixel),
        load_sum(previous_emitted, pixel).rgb,
        shape,
    );
    let merged = merged_reservoir(own, before);
    store_reservoir(pixel, merged);
    return merged;
}

// `store_sum`, and the reservoirs likewise (`out_emitted` holds the chosen VPL's `emitted`).
fn store_gather(id: vec3<u32>, own: Gathered) {
    store_sum(id, own);
    store_merged(vec2<i32>(id.xy), own.reservoir, vec4<f32>(0.0));
}

// `store_gather` with the chosen VPLs' normal and clamp too, which reuse.wgsl needs to weigh
// them at other receivers (lib/frame_entries.wgsl's `main_candidates`).
fn store_candidates(id: vec3<u32>, own: Gathered) {
    store_sum(id, own);
    let pixel = vec2<i32>(id.xy);
    let merged = store_merged(pixel, own.reservoir, load_sum(previous_vpl, pixel));
    textureStore(out_vpl, pixel, vec4<f32>(merged.vpl.normal, merged.vpl.clamp2));
}
