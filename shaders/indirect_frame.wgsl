// One frame of an accumulated RSM gather (directional and spot lights): the gather of
// indirect.wgsl with every sample pattern rotated by the frame's seed, so successive frames draw
// independent samples and their mean converges to the gather's expectation (the whole map's
// sum with `rsm.sampler = map`).

#import "lib/rsm_map.wgsl"
#import "lib/frame.wgsl"
#import "lib/image.wgsl"
#import "lib/pixel_list.wgsl"

@group(0) @binding(11) var<uniform> frame: Frame;

@compute @workgroup_size(8, 8, 1)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    if inside(id, textureDimensions(out_indirect)) { store_sum(id, gather_map(id.xy, frame_shift(frame.seed), false)); }
}

// With rsm.occlusion: the gather, and the sample its shadow ray tests (occlusion.wgsl).
@compute @workgroup_size(8, 8, 1)
fn main_reservoir(@builtin(global_invocation_id) id: vec3<u32>) {
    if inside(id, textureDimensions(out_indirect)) { store_gather(id, gather_map(id.xy, frame_shift(frame.seed), true)); }
}

// The same two gathers at the pixels of a list (lib/pixel_list.wgsl: converge.ron's grid edges at
// full resolution), one invocation per entry, stored in list space.
@compute @workgroup_size(64, 1, 1)
fn main_list(@builtin(global_invocation_id) id: vec3<u32>) {
    let e = list_entry(id);
    if e.valid {
        store_sum(vec3<u32>(vec2<u32>(e.texel), 0u), gather_map(vec2<u32>(e.pixel), frame_shift(frame.seed), false));
    }
}

@compute @workgroup_size(64, 1, 1)
fn main_list_reservoir(@builtin(global_invocation_id) id: vec3<u32>) {
    let e = list_entry(id);
    if e.valid {
        store_gather(vec3<u32>(vec2<u32>(e.texel), 0u), gather_map(vec2<u32>(e.pixel), frame_shift(frame.seed), true));
    }
}
