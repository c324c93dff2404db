// The shadow ray of a gather's reservoir (lib/reservoir.wgsl) against the scene's triangles
// (lib/bvh.wgsl): where the segment from the drawn VPL to the receiver is blocked, the sample's
// share comes off the unoccluded gather, U - (c_s / w_s) W, the unbiased estimate of the visible
// one. occlusion.wgsl traces it for the camera's pixels, lib/bounce.wgsl for a map's texels.

#import "reservoir.wgsl"
#import "bvh.wgsl"

// The gather `unoccluded` (rgb) at receiver `x` with the visibility of `r`'s sample.
fn visible_gather(unoccluded: vec3<f32>, r: Reservoir, x: vec3<f32>) -> vec3<f32> {
    if r.enabled && r.weight_sum > 0.0 && occluded(r.vpl.position, x) {
        return unoccluded - reservoir_ratio(r) * r.weight_sum;
    }
    return unoccluded;
}
