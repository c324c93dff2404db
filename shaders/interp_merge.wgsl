// The interpolated and the recomputed indirect light of pipelines/rsm_interpolated.ron: each pixel
// is non-zero in exactly one of the two (interpolate.wgsl), so their sum is the indirect image.
// The same kernel as composite.wgsl (lib/image.wgsl): with one of the two zero, the alpha of the
// sum (the larger) is the alpha of the one that is not.

#import "lib/image.wgsl"

@group(0) @binding(0) var interpolated: texture_2d<f32>;
@group(0) @binding(1) var recomputed: texture_2d<f32>;
@group(0) @binding(2) var out_indirect: texture_storage_2d<rgba32float, write>;

@compute @workgroup_size(8, 8, 1)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    if inside(id, textureDimensions(out_indirect)) {
        textureStore(out_indirect, vec2<i32>(id.xy), added(interpolated, recomputed, id));
    }
}
