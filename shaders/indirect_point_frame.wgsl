// One frame of an accumulated RSM gather from a point light's cube: the gather of
// indirect_point.wgsl with every sample pattern rotated by the frame's seed (see
// indirect_frame.wgsl). The entry points are lib/frame_entries.wgsl's.

#import "lib/rsm_cube.wgsl"
#import "lib/frame_entries.wgsl"

fn frame_gather(pixel: vec2<u32>, shift: vec2<u32>, draw: bool) -> Gathered {
    return gather_cube(pixel, shift, draw);
}

// The temporal gradients' re-evaluation: the previous random numbers on this frame's cube (not
// re-shaded as a 2D map's are, lib/reshade.wgsl: a moving point light's change is measured with
// its resampling's noise).
fn frame_gradient(pixel: vec2<u32>, shift: vec2<u32>) -> Gathered {
    return gather_cube(pixel, shift, false);
}
