// The low-resolution G-buffer of the screen-space interpolation (pipelines/rsm_interpolated.ron):
// low-res texel (i, j) is the full-resolution G-buffer pixel at its sample position
//   s = min((i, j) * f + f / 2, size - 1)     (f = interp.factor, integer division)
// copied as it is (point samples, never filtered), except the albedo, which is white: the gather
// on this grid then yields strength / pi * S, and the interpolation multiplies each pixel's own
// albedo back, so texture detail is never blurred.

// grid_source: the sample position above, which converge.ron's temporal pass reads too.
#import "lib/grid.wgsl"

struct InterpParams {
    interp_factor: i32,
}

@group(0) @binding(0) var g_normal: texture_2d<f32>;
@group(0) @binding(1) var g_position: texture_2d<f32>;
@group(0) @binding(2) var<uniform> params: InterpParams;
@group(0) @binding(3) var out_albedo: texture_storage_2d<rgba16float, write>;
@group(0) @binding(4) var out_normal: texture_storage_2d<rgba16float, write>;
@group(0) @binding(5) var out_position: texture_storage_2d<rgba32float, write>;

@compute @workgroup_size(8, 8, 1)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let size = textureDimensions(out_position);
    if id.x >= size.x || id.y >= size.y {
        return;
    }
    let texel = vec2<i32>(id.xy);
    let source = grid_source(texel, params.interp_factor, vec2<i32>(textureDimensions(g_position)));
    textureStore(out_albedo, texel, vec4<f32>(1.0));
    textureStore(out_normal, texel, textureLoad(g_normal, source, 0));
    textureStore(out_position, texel, textureLoad(g_position, source, 0));
}
