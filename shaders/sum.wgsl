// The sum of two radiance images, texel by texel (the kernel is lib/image.wgsl's `added`), in
// 32-bit floats (converge.ron's frame stores its sum in half floats: composite.wgsl). Two passes
// run it: rsm.ron's composite, direct plus one-bounce indirect light, the outgoing
// radiance; and rsm_interpolated.ron's interp_merge, the interpolated plus the recomputed indirect
// light, where each pixel is non-zero in exactly one of the two (interpolate.wgsl), so their sum
// is the indirect image and the alpha of the sum (the larger) is that of the one that is not zero.

#import "lib/image.wgsl"

@group(0) @binding(0) var a: texture_2d<f32>;
@group(0) @binding(1) var b: texture_2d<f32>;
@group(0) @binding(2) var out_sum: texture_storage_2d<rgba32float, write>;

@compute @workgroup_size(8, 8, 1)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    if inside(id, textureDimensions(out_sum)) {
        textureStore(out_sum, vec2<i32>(id.xy), added(a, b, id));
    }
}
