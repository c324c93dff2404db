// The frame's outgoing radiance: direct plus indirect light, texel by texel (lib/image.wgsl's
// `added`, as sum.wgsl), in half floats rounded to nearest (lib/math.wgsl's `half_nearest`).
// converge.ron's `composite` and converge_oidn.ron's `composite_settled` run it: what they write
// is only anti-aliased, displayed or read back, which 11 significant bits serve at half the
// memory of a 32-bit texel. (rsm.ron's sum stays in 32 bits: the seed's tests hold its image to
// closed forms at 1e-4.)

#import "lib/image.wgsl"
#import "lib/math.wgsl"

@group(0) @binding(0) var a: texture_2d<f32>;
@group(0) @binding(1) var b: texture_2d<f32>;
@group(0) @binding(2) var out_sum: texture_storage_2d<rgba16float, write>;

@compute @workgroup_size(8, 8, 1)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    if inside(id, textureDimensions(out_sum)) {
        textureStore(out_sum, vec2<i32>(id.xy), half_nearest(added(a, b, id)));
    }
}
