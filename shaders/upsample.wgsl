// The accumulated, filtered lighting of the grid (temporal.wgsl, atrous.wgsl) at full
// resolution, times each pixel's own albedo: the indirect radiance.
//
// A pixel whose weighted grid samples (lib/grid.wgsl) all lie on its surface interpolates them
// bilinearly. An edge pixel (flagged in `out_flags`) shows its own history of full-resolution
// gathers once it holds four frames (edge_accumulate.wgsl, with edge.enabled), else its
// on-surface samples, or, with none, the sample of the 4x4 around nearest its tangent plane
// among those facing its way. At f = 1 every pixel is its own sample.

#import "lib/gbuffer.wgsl"
#import "lib/grid.wgsl"
#import "lib/image.wgsl"
#import "lib/camera.wgsl"
#import "lib/pixel_list.wgsl"
#import "lib/frame.wgsl"
#import "lib/math.wgsl"

@group(0) @binding(6) var<uniform> camera: Camera;
@group(0) @binding(7) var<uniform> params: GridParams;
@group(0) @binding(3) var lighting: texture_2d<f32>;
@group(0) @binding(4) var lo_normal: texture_2d<f32>;
@group(0) @binding(5) var lo_position: texture_2d<f32>;
@group(0) @binding(8) var out_indirect: texture_storage_2d<rgba16float, write>;
// Every pixel's flag, 1 on an edge of the grid: next frame's edge list (edge_list.wgsl).
@group(0) @binding(9) var out_flags: texture_storage_2d<rgba8unorm, write>;
// The edge pixels with their own gathers (edge.enabled): the list (lib/pixel_list.wgsl), each
// listed pixel's place in it (edge_index.wgsl), and in list space their history (rgb the mean
// lighting, a the frames; edge_accumulate.wgsl). All empty without edge.enabled.
@group(0) @binding(10) var edge_list: texture_2d<f32>;
@group(0) @binding(11) var edge_index: texture_2d<f32>;
@group(0) @binding(12) var edge_lighting: texture_2d<f32>;
@group(0) @binding(13) var previous_flags: texture_2d<f32>;
@group(0) @binding(14) var<uniform> frame: Frame;

// The grid's lighting at a pixel: its taps with the weights of lib/grid.wgsl grid_weights
// (bilinear off the edges, the on-surface taps' on them), or on an edge with no tap on its
// surface the nearest plane's sample; a is 0 where no sample of the 4x4 faces the pixel's way.
fn from_grid(s: Surface, taps: Taps) -> vec4<f32> {
    let size = vec2<i32>(textureDimensions(lighting));
    let w = grid_weights(taps);
    let total = w.x + w.y + w.z + w.w;
    if total > 0.0 {
        return vec4<f32>(read_grid(lighting, taps, w), 1.0);
    }
    var best = vec4<f32>(0.0);
    var nearest = 3.0e38;
    // The search's bound is zero for every lane that does not search, those whose invocation
    // returned included: llvmpipe runs a branch's code in every lane of a SIMD group, but leaves
    // a loop once no lane goes on (docs/backends.md#specialised-frames), and this search, needed
    // by a few pixels at the grid's edges, was most of the pass.
    let searched = select(0, 16, s.geometry && total == 0.0);
    for (var k = 0; k < searched; k++) {
        let q = clamp(taps.base + vec2<i32>(k & 3, k >> 2) - 1, vec2<i32>(0), size - 1);
        let xq = textureLoad(lo_position, q, 0);
        let nq = textureLoad(lo_normal, q, 0).xyz;
        let d = abs(dot(s.n, xq.xyz - s.x));
        if xq.w > 0.5 && dot(s.n, nq) > 0.0 && d < nearest {
            nearest = d;
            best = vec4<f32>(textureLoad(lighting, q, 0).rgb, 1.0);
        }
    }
    return best;
}

fn upsample_pixel(pixel: vec2<i32>) {
    let s = surface(pixel);
    if !s.geometry {
        textureStore(out_indirect, pixel, vec4<f32>(0.0));
        textureStore(out_flags, pixel, vec4<f32>(0.0));
        return;
    }
    var edge = 0.0;
    let taps = grid_taps(pixel, s.x, s.n, lo_normal, lo_position, params, camera.scene_diagonal);
    let grid = from_grid(s, taps);
    var value = grid.rgb;
    if taps.on_surface != taps.weighted {
        edge = 1.0;
        let texel = list_find(edge_list, textureLoad(edge_index, pixel, 0).x, pixel);
        var own = vec4<f32>(0.0);
        if texel.x >= 0 {
            own = textureLoad(edge_lighting, texel, 0);
        }
        // Its own history once it holds EDGE_OWN_FRAMES frames; before, the grid's, unless none
        // of the grid faces it.
        value = select(grid.rgb, own.rgb, own.a >= EDGE_OWN_FRAMES || (grid.a == 0.0 && own.a > 0.0));
    }
    textureStore(out_indirect, pixel, half_nearest(vec4<f32>(value * s.rho, 1.0)));
    textureStore(out_flags, pixel, vec4<f32>(flag(pixel, edge)));
}

// The pixel's flag for next frame's edge list: 1 on an edge; while the camera stands still, a
// pixel that was on one stays listed for three frames more (the flag falls by a quarter a frame),
// so that jittered frames, whose edges move by a pixel from one frame to the next, keep an edge
// pixel's own history growing rather than starting it again each time it comes back.
fn flag(pixel: vec2<i32>, edge: f32) -> f32 {
    if edge > 0.0 || frame.index == 0u || frame.moved != 0u {
        return edge;
    }
    return max(textureLoad(previous_flags, pixel, 0).x - 0.25, 0.0);
}

@compute @workgroup_size(8, 8, 1)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    if inside(id, textureDimensions(out_indirect)) { upsample_pixel(vec2<i32>(id.xy)); }
}
