// The grid's edge pixels as a list (pipelines/converge.ron, edge.enabled; lib/pixel_list.wgsl
// says how it is laid out): the pixels upsample.wgsl found on an edge of the grid in the
// previous frame (or, while the camera stands still, in one of the three before it) (`edge_flags`, its second output), so that the gathers, the shadow rays and the
// accumulation at full resolution run once per edge pixel (a small share of the frame, which
// docs/converging.md measures) rather than once per pixel. The previous frame's, because the
// edges are known once the frame has been upsampled; a camera move restarts the edges'
// histories anyway, and the frame after it lists the new edges.
//
// One workgroup, in raster order: each invocation counts the flags of its run of consecutive
// pixels, a prefix sum over the runs gives each its first entry, and each writes its pixels
// from there. The order is part of the contract: edge_accumulate.wgsl keeps an entry's history
// when the entry holds the same pixel as in the previous frame, so a list must come out the
// same from the same flags (appending through an atomic counter would not, on every GPU).
// Pixels beyond the list's room are left out (texel 0's y counts them); they keep the grid's
// value. (A list over several workgroups would need a storage buffer.)

#import "lib/pixel_list.wgsl"
#import "lib/frame.wgsl"

@group(0) @binding(0) var edge_flags: texture_2d<f32>;
@group(0) @binding(1) var out_list: texture_storage_2d<rgba32float, write>;
@group(0) @binding(2) var<uniform> frame: Frame;

const LANES: u32 = 256u;

var<workgroup> first_entry: array<u32, LANES>;

// Pixel p of the frame in raster order.
fn raster_pixel(p: u32, width: u32) -> vec2<u32> {
    let yx = div_rem(p, width);
    return vec2<u32>(yx.y, yx.x);
}

// The pixel after `at` in raster order.
fn next_pixel(at: vec2<u32>, width: u32) -> vec2<u32> {
    return select(vec2<u32>(at.x + 1u, at.y), vec2<u32>(0u, at.y + 1u), at.x + 1u == width);
}

@compute @workgroup_size(256, 1, 1)
fn main(@builtin(local_invocation_index) lane: u32) {
    let size = textureDimensions(edge_flags);
    let list = textureDimensions(out_list);
    // Texel 0 is the count.
    let room = list.x * list.y - 1u;
    let pixels = size.x * size.y;
    let run = (pixels + LANES - 1u) / LANES;
    let start = min(lane * run, pixels);
    let end = min(start + run, pixels);
    var count = 0u;
    // The run walks the rows from its first pixel: one division per run, not per pixel (on
    // llvmpipe a division is several loads' worth, and this one workgroup runs on one thread).
    let first = raster_pixel(start, size.x);
    var at = first;
    // A history's first frame trusts no flags: they are another history's (a new renderer may
    // hold an earlier one's textures), and every renderer must list the same pixels from the
    // same frames.
    for (var p = start; p < end && frame.index > 0u; p++) {
        count += u32(textureLoad(edge_flags, at, 0).x > 0.0);
        at = next_pixel(at, size.x);
    }
    first_entry[lane] = count;
    workgroupBarrier();
    if lane == 0u {
        var sum = 0u;
        for (var l = 0u; l < LANES; l++) {
            let c = first_entry[l];
            first_entry[l] = sum;
            sum += c;
        }
        let listed = min(sum, room);
        textureStore(out_list, vec2<i32>(0), vec4<f32>(f32(listed), f32(sum - listed), 0.0, 0.0));
    }
    workgroupBarrier();
    var k = first_entry[lane];
    at = first;
    var texel = list_texel(k + 1u, list.x);
    for (var p = start; p < end && k < room && frame.index > 0u; p++) {
        if textureLoad(edge_flags, at, 0).x > 0.0 {
            textureStore(out_list, texel, vec4<f32>(vec2<f32>(at), 0.0, 1.0));
            k++;
            texel = vec2<i32>(next_pixel(vec2<u32>(texel), list.x));
        }
        at = next_pixel(at, size.x);
    }
}
