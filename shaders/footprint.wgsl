// Each grid sample's footprint: the sum, over the full-resolution pixels, of the weight
// upsample.wgsl gives the sample when it reads the grid (lib/grid.wgsl grid_weights), so the
// screen's sum of the upsampled lighting is sum_p a_p c_p. Where every pixel around a sample lies
// on its surface the bilinear weights make a_p = interp.factor² exactly; at the grid's edges they
// do not: a pixel with one on-surface tap takes all its light from it, a sample whose cell is
// mostly another surface's pixels lends its light to few. atrous.wgsl moves light between samples
// in proportion to it, so that filtering changes where the light is on the screen, not how much
// there is of it.
//
// It matters while a history is short: from EDGE_OWN_FRAMES frames on, the edge pixels show
// their own history (upsample.wgsl) rather than the grid's, and the filter's weights have
// narrowed with the variance of the mean; there a sample counts as covering interp.factor²
// pixels, as inside a surface, and this pass costs nothing. What it leaves out: an edge pixel
// with no tap on its surface, which shows the nearest plane's sample of the 4x4 around.

#import "lib/gbuffer.wgsl"
#import "lib/grid.wgsl"
#import "lib/image.wgsl"
#import "lib/camera.wgsl"

@group(0) @binding(3) var lo_normal: texture_2d<f32>;
@group(0) @binding(4) var lo_position: texture_2d<f32>;
@group(0) @binding(5) var<uniform> camera: Camera;
@group(0) @binding(6) var<uniform> params: GridParams;
@group(0) @binding(7) var out_footprint: texture_storage_2d<r32float, write>;
// The accumulated lighting (temporal.wgsl): a is the history's length.
@group(0) @binding(8) var lighting: texture_2d<f32>;

// The full-resolution pixels with `texel` among their taps: those whose cell's corner (the base
// tap) is texel - 1 or texel, less the first, where the weight of texel is zero; on the grid's
// first and last rows and columns also those beyond, whose taps are clamped onto it.
fn window(texel: vec2<i32>, grid: vec2<i32>, full: vec2<i32>) -> array<vec2<i32>, 2> {
    let f = max(params.interp_factor, 1);
    let first = select((texel - 1) * f + f / 2 + 1, vec2<i32>(0), texel == vec2<i32>(0));
    let last = select((texel + 1) * f + f / 2 - 1, full - 1, texel == grid - 1);
    return array<vec2<i32>, 2>(max(first, vec2<i32>(0)), min(last, full - 1));
}

fn footprint(texel: vec2<i32>) -> f32 {
    let grid = vec2<i32>(textureDimensions(lo_position));
    if textureLoad(lo_position, texel, 0).w < 0.5 {
        return 0.0;
    }
    let f = f32(max(params.interp_factor, 1));
    let bounds = window(texel, grid, vec2<i32>(textureDimensions(g_position)));
    // Zero rows where the history is long enough for the edge pixels' own (what is left then
    // is the interior's f²): llvmpipe leaves a loop once no lane goes on, so a long history
    // costs nothing here.
    let short = textureLoad(lighting, texel, 0).a < EDGE_OWN_FRAMES;
    let rows = select(0, bounds[1].y - bounds[0].y + 1, short);
    var a = select(f * f, 0.0, short);
    for (var dy = 0; dy < rows; dy++) {
        for (var x = bounds[0].x; x <= bounds[1].x; x++) {
            let pixel = vec2<i32>(x, bounds[0].y + dy);
            let s = surface(pixel);
            if !s.geometry {
                continue;
            }
            let taps = grid_taps(pixel, s.x, s.n, lo_normal, lo_position, params, camera.scene_diagonal);
            let w = grid_weights(taps);
            for (var k = 0; k < 4; k++) {
                let q = clamp(taps.base + vec2<i32>(k & 1, k >> 1), vec2<i32>(0), grid - 1);
                a += select(0.0, w[k], all(q == texel));
            }
        }
    }
    return a;
}

@compute @workgroup_size(8, 8, 1)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    if inside(id, textureDimensions(out_footprint)) {
        let texel = vec2<i32>(id.xy);
        textureStore(out_footprint, texel, vec4<f32>(footprint(texel), 0.0, 0.0, 0.0));
    }
}
