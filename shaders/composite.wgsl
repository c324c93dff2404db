// Outgoing radiance: direct plus one-bounce indirect.

@group(0) @binding(0) var direct: texture_2d<f32>;
@group(0) @binding(1) var indirect: texture_2d<f32>;
@group(0) @binding(2) var out_hdr: texture_storage_2d<rgba32float, write>;

@compute @workgroup_size(8, 8, 1)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let size = textureDimensions(out_hdr);
    if id.x >= size.x || id.y >= size.y {
        return;
    }
    let pixel = vec2<i32>(id.xy);
    let d = textureLoad(direct, pixel, 0);
    let i = textureLoad(indirect, pixel, 0);
    textureStore(out_hdr, pixel, vec4<f32>(d.rgb + i.rgb, max(d.a, i.a)));
}
