// The sum of two radiance images, texel by texel (the kernel is lib/image.wgsl's `added`).
// `main` writes it in 32-bit floats: rsm.ron's composite, direct plus one-bounce indirect light,
// the outgoing radiance (the seed's tests hold it to closed forms at 1e-4); and
// rsm_interpolated.ron's interp_merge, the interpolated plus the recomputed indirect light, where
// each pixel is non-zero in exactly one of the two (interpolate.wgsl), so their sum is the
// indirect image and the alpha of the sum (the larger) is that of the one that is not zero.
// `main_half` writes it in half floats rounded to nearest (lib/math.wgsl's `half_nearest`):
// converge.ron's composite and converge_oidn.ron's composite_settled, whose sum is only
// anti-aliased, displayed or read back, which 11 significant bits serve at half the memory.

#import "lib/image.wgsl"
#import "lib/math.wgsl"

@group(0) @binding(0) var a: texture_2d<f32>;
@group(0) @binding(1) var b: texture_2d<f32>;
@group(0) @binding(2) var out_sum: texture_storage_2d<rgba32float, write>;
@group(0) @binding(3) var out_half: texture_storage_2d<rgba16float, write>;

@compute @workgroup_size(8, 8, 1)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    if inside(id, textureDimensions(out_sum)) {
        textureStore(out_sum, vec2<i32>(id.xy), added(a, b, id));
    }
}

@compute @workgroup_size(8, 8, 1)
fn main_half(@builtin(global_invocation_id) id: vec3<u32>) {
    if inside(id, textureDimensions(out_half)) {
        textureStore(out_half, vec2<i32>(id.xy), half_nearest(added(a, b, id)));
    }
}
