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
@group(0) @binding(13) var previous_ratio: texture_2d<f32>;
@group(0) @binding(14) var out_reservoir: texture_storage_2d<rgba32float, write>;
@group(0) @binding(15) var out_ratio: texture_storage_2d<rgba32float, write>;

// One RSM texel's term at a receiver (irradiance; for a cube, per unit of the lamp's intensity)
// and the texel's position (its VPL; unused when the term is 0).
struct VplTerm {
    irradiance: vec3<f32>,
    position: vec3<f32>,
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

// Adds term `t` with weight `w` to the gather's sum (irradiance) and to its reservoir, whose
// samples are radiance: `k` (rgb) times the term.

fn add_term(sum: ptr<function, vec3<f32>>, res: ptr<function, Reservoir>, k: vec3<f32>, w: f32, t: VplTerm) {
    let e = w * t.irradiance;
    *sum += e;
    reservoir_add(res, k * e, t.position);
}

// Stores this light's `own` share plus the lights before it at invocation `id`, inside the image.
fn store_sum(id: vec3<u32>, own: Gathered) {
    textureStore(out_indirect, vec2<i32>(id.xy), accumulated(previous, id, own.radiance));
}

// `store_sum`, and the reservoirs likewise.
fn store_gather(id: vec3<u32>, own: Gathered) {
    store_sum(id, own);
    let pixel = vec2<i32>(id.xy);
    var merged = own.reservoir;
    if own.reservoir.enabled {
        let before = reservoir_load(
            textureLoad(previous_reservoir, pixel, 0),
            textureLoad(previous_ratio, pixel, 0).rgb,
        );
        var r = own.reservoir;
        merged = reservoir_merge(before, own.reservoir, next_unit(&r));
    }
    textureStore(out_reservoir, pixel, vec4<f32>(merged.position, merged.weight_sum));
    textureStore(out_ratio, pixel, vec4<f32>(merged.ratio, 0.0));
}
