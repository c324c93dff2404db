// One frame of an accumulated RSM gather (directional and spot lights): the gather of
// indirect.wgsl with every sample pattern rotated by the frame's seed, so successive frames draw
// independent samples and their mean converges to the gather's expectation (the whole map's
// sum with `rsm.sampler = map`).

#import "lib/rsm_map.wgsl"
#import "lib/frame.wgsl"
#import "lib/image.wgsl"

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
