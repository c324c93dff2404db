// One frame of an accumulated RSM gather from a point light's cube: the gather of
// indirect_point.wgsl with every sample pattern rotated by the frame's seed (see
// indirect_frame.wgsl).

#import "lib/rsm_cube.wgsl"
#import "lib/frame.wgsl"
#import "lib/image.wgsl"

@group(0) @binding(11) var<uniform> frame: Frame;

@compute @workgroup_size(8, 8, 1)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    if inside(id, textureDimensions(out_indirect)) { store_sum(id, gather_cube(id.xy, frame_shift(frame.seed), false)); }
}

// With rsm.occlusion: the gather, and the sample its shadow ray tests (occlusion.wgsl).
@compute @workgroup_size(8, 8, 1)
fn main_reservoir(@builtin(global_invocation_id) id: vec3<u32>) {
    if inside(id, textureDimensions(out_indirect)) { store_gather(id, gather_cube(id.xy, frame_shift(frame.seed), true)); }
}
