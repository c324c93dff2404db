// The grid's edge pixels with their own gathers (pipelines/converge.ron with edge.enabled): an
// edge pixel (edge_mask.wgsl, w = 1) was gathered at full resolution this frame
// (`edge_indirect`); its history of those gathers (`edge_history`: rgb the mean lighting, a the
// frames) is kept here, restarted by a reset or a camera move (no reprojection for these few
// pixels), and shown, times the albedo, once it holds four frames. Every other pixel, and an edge
// pixel with a shorter history, keeps the upsampled grid's value (`grid`).

#import "lib/gbuffer.wgsl"
#import "lib/denoise.wgsl"
#import "lib/frame.wgsl"
#import "lib/image.wgsl"

struct EdgeParams {
    temporal_max_history: i32,
}

@group(0) @binding(7) var<uniform> frame: Frame;
@group(0) @binding(8) var<uniform> params: EdgeParams;
@group(0) @binding(3) var grid: texture_2d<f32>;
@group(0) @binding(4) var edge_mask: texture_2d<f32>;
@group(0) @binding(5) var edge_indirect: texture_2d<f32>;
@group(0) @binding(6) var edge_history: texture_2d<f32>;
@group(0) @binding(9) var out_indirect: texture_storage_2d<rgba32float, write>;
@group(0) @binding(10) var out_edge: texture_storage_2d<rgba32float, write>;

fn merge(pixel: vec2<i32>) {
    var value = textureLoad(grid, pixel, 0);
    var edge = vec4<f32>(0.0);
    if textureLoad(edge_mask, pixel, 0).w > 0.5 {
        let s = surface(pixel);
        let now = demodulate(textureLoad(edge_indirect, pixel, 0).rgb, s.rho);
        let prev = textureLoad(edge_history, pixel, 0);
        let keep = frame.index > 0u && frame.moved == 0u && all(abs(prev) < vec4<f32>(3.0e38));
        let length = select(0.0, prev.a, keep);
        let n = min(length + 1.0, f32(max(params.temporal_max_history, 1)));
        let mean = select(now, mix(prev.rgb, now, 1.0 / n), keep);
        edge = vec4<f32>(mean, n);
        if n >= 4.0 {
            value = vec4<f32>(mean * s.rho, 1.0);
        }
    }
    textureStore(out_indirect, pixel, value);
    textureStore(out_edge, pixel, edge);
}

@compute @workgroup_size(8, 8, 1)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    if inside(id, textureDimensions(out_indirect)) { merge(vec2<i32>(id.xy)); }
}
