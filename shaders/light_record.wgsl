// A light's Light block as texels (lib/light_record.wgsl), for the temporal gradients of the
// next frame (pipelines/converge.ron reads `light.L.record@last_frame`).

#import "lib/light.wgsl"
#import "lib/light_record.wgsl"

@group(0) @binding(0) var<uniform> light: Light;
@group(0) @binding(1) var out_record: texture_storage_2d<rgba32float, write>;

@compute @workgroup_size(8, 1, 1)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = i32(id.x);
    if i < LIGHT_RECORD_TEXELS {
        textureStore(out_record, vec2<i32>(i, 0), light_record_texel(i));
    }
}
