// One frame of an accumulated RSM gather (directional and spot lights): the gather of
// indirect.wgsl with every sample pattern rotated by the frame's seed, so successive frames draw
// independent samples and their mean converges to the gather's expectation (the whole map's
// sum with `rsm.sampler = map`). The entry points are lib/frame_entries.wgsl's.

#import "lib/rsm_map.wgsl"
#import "lib/reshade.wgsl"
#import "lib/frame_entries.wgsl"

fn frame_gather(pixel: vec2<u32>, shift: vec2<u32>, draw: bool) -> Gathered {
    return gather_map(pixel, shift, draw);
}

// The temporal gradients' re-evaluation: last frame's VPLs under this frame's light.
fn frame_gradient(pixel: vec2<u32>, shift: vec2<u32>) -> Gathered {
    return reshade_map(pixel, shift);
}
