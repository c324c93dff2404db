// The interpolated and the recomputed indirect light of pipelines/rsm_interpolated.ron: each pixel
// is non-zero in exactly one of the two (interpolate.wgsl), so their sum is the indirect image.

@group(0) @binding(0) var interpolated: texture_2d<f32>;
@group(0) @binding(1) var recomputed: texture_2d<f32>;
@group(0) @binding(2) var out_indirect: texture_storage_2d<rgba32float, write>;

@compute @workgroup_size(8, 8, 1)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let size = textureDimensions(out_indirect);
    if id.x >= size.x || id.y >= size.y {
        return;
    }
    let pixel = vec2<i32>(id.xy);
    let sum = textureLoad(interpolated, pixel, 0) + textureLoad(recomputed, pixel, 0);
    textureStore(out_indirect, pixel, sum);
}
