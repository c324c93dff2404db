// Outgoing radiance: direct plus one-bounce indirect (the kernel is lib/image.wgsl's, which
// interp_merge.wgsl runs too).

#import "lib/image.wgsl"

@group(0) @binding(0) var direct: texture_2d<f32>;
@group(0) @binding(1) var indirect: texture_2d<f32>;
@group(0) @binding(2) var out_hdr: texture_storage_2d<rgba32float, write>;

@compute @workgroup_size(8, 8, 1)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    if inside(id, textureDimensions(out_hdr)) {
        textureStore(out_hdr, vec2<i32>(id.xy), added(direct, indirect, id));
    }
}
