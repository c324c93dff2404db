// Each listed pixel's place in the edge list (pipelines/converge.ron, edge.enabled), so that
// upsample.wgsl finds a pixel's own history in list space (lib/pixel_list.wgsl `list_find`).
// Written at the listed pixels alone: an index left from an earlier list is caught by
// `list_find`, which checks that the entry it points to is the pixel.

#import "lib/pixel_list.wgsl"

@group(0) @binding(0) var out_index: texture_storage_2d<r32float, write>;

@compute @workgroup_size(64, 1, 1)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let e = list_entry(id);
    if e.valid {
        textureStore(out_index, e.pixel, vec4<f32>(f32(e.index), 0.0, 0.0, 0.0));
    }
}
