// The history of the grid's edge pixels (pipelines/converge.ron with edge.enabled), one
// invocation per entry of the edge list, in list space (lib/pixel_list.wgsl): the pixel's own
// gathers at full resolution this frame (`edge_indirect`) averaged over the frames since the
// camera and the objects last moved (`edge_history`: rgb the mean lighting, a the frames; no
// reprojection for these few pixels), shortened in a frame where a light changed as the grid's
// history is (gradient.wgsl's lambda at the pixel's grid texel, and relit by its change:
// lib/relight.wgsl), restarted by a reset, a camera
// move, a frame in which an
// object moved (its surfaces and its light moved with it: the grid's value shows there while
// anything moves, as while the camera moves), or a pixel the previous frame's list did not hold.
// The pixel's entry of the previous list is found by its previous index (`previous_index`,
// edge_index.wgsl's output then): a pixel that joins or leaves the list moves every entry after
// it, and the others keep their histories. upsample.wgsl shows it, times the albedo, once it
// holds four frames.

#import "lib/gbuffer.wgsl"
#import "lib/denoise.wgsl"
#import "lib/frame.wgsl"
#import "lib/pixel_list.wgsl"

#import "lib/grid.wgsl"
#import "lib/relight.wgsl"


@group(0) @binding(7) var<uniform> frame: Frame;
@group(0) @binding(8) var<uniform> params: GridParams;
@group(0) @binding(5) var edge_indirect: texture_2d<f32>;
@group(0) @binding(6) var edge_history: texture_2d<f32>;
@group(0) @binding(9) var previous_list: texture_2d<f32>;
@group(0) @binding(10) var out_edge: texture_storage_2d<rgba32float, write>;
@group(0) @binding(11) var previous_index: texture_2d<f32>;
@group(0) @binding(12) var gradient: texture_2d<f32>;

// The gradient at the grid texel nearest the pixel.
fn gradient_at(pixel: vec2<i32>) -> vec4<f32> {
    let size = vec2<i32>(textureDimensions(gradient));
    let p = grid_coordinate(vec2<f32>(pixel), params.interp_factor);
    let texel = clamp(vec2<i32>(round(p)), vec2<i32>(0), size - 1);
    return textureLoad(gradient, texel, 0);
}

// The share of the history a light change leaves (temporal.wgsl's kept_share there).
fn kept_share(pixel: vec2<i32>) -> f32 {
    if frame.lights_changed == 0u {
        return 1.0;
    }
    if params.temporal_gradients == 0u {
        return 0.0;
    }
    return 1.0 - clamp(gradient_at(pixel).r, 0.0, 1.0);
}

// The factor the light change puts on the history (temporal.wgsl's relit there).
fn relit(pixel: vec2<i32>) -> f32 {
    if frame.lights_changed == 0u || params.temporal_gradients == 0u {
        return 1.0;
    }
    return relit_factor(gradient_at(pixel));
}

fn accumulate(e: ListEntry) {
    let s = surface(e.pixel);
    let now = demodulate(textureLoad(edge_indirect, e.texel, 0).rgb, s.rho);
    let was = list_find(previous_list, textureLoad(previous_index, e.pixel, 0).x, e.pixel);
    let listed = was.x >= 0;
    let prev = textureLoad(edge_history, max(was, vec2<i32>(0)), 0);
    let keep = frame.index > 0u && frame.moved == 0u && frame.objects_moved == 0u && listed
        && all(abs(prev) < vec4<f32>(3.0e38));
    let length = select(0.0, prev.a, keep) * kept_share(e.pixel);
    let n = min(length + 1.0, f32(max(params.temporal_max_history, 1)));
    let mean = select(now, mix(relit(e.pixel) * prev.rgb, now, 1.0 / n), keep);
    textureStore(out_edge, e.texel, vec4<f32>(mean, n));
}

@compute @workgroup_size(64, 1, 1)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let e = list_entry(id);
    if e.valid { accumulate(e); }
}
