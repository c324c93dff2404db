// What the two RSM gathers (indirect.wgsl: directional and spot maps; indirect_point.wgsl: a
// point light's cube) share besides their map bindings (3 to 5): the light, the `rsm.params`
// block, and the running sum over the lights (bindings 6 to 9).

#import "light.wgsl"
#import "image.wgsl"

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

// Stores this light's `own` share plus the lights before it at invocation `id`, inside the image.
fn store_sum(id: vec3<u32>, own: vec4<f32>) {
    textureStore(out_indirect, vec2<i32>(id.xy), accumulated(previous, id, own));
}
