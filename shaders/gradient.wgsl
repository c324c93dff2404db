// Temporal gradients (A-SVGF: Schied, Peters and Dachsbacher, HPG 2018), on the grid of
// pipelines/converge.ron: how much of each pixel's history a light change leaves usable, and
// how much the change relit it.
//
// In a frame where a light changed (`frame.lights_changed`), each light's gradient.L pass
// (lib/frame_entries.wgsl main_gradient) has re-evaluated, at one texel per stratum
// (lib/strata.wgsl), the previous frame's gather there under this frame's light, summed over
// the lights into `shade` (one texel per stratum); `old` is what the previous frame gathered
// there (indirect.lowres@last_frame). A 2D map's pass re-shades the previous frame's own VPLs
// (lib/reshade.wgsl: its map, importance and light of the previous frame, the VPLs' flux under
// the new light, plus the surface the new light newly reaches); a cube's re-evaluates the
// previous random numbers on this frame's maps. A light that did not change gives its previous
// value to the bit. Each grid texel takes the signed change over the 3x3 strata around its own
// (a box of about 9x9 grid texels at the default 3x3 grid texels a stratum) as a ratio of sums,
//     s = sum (l_new - l_old) / sum max(l_new, l_old)      (luminance, 0 where both are 0)
// over the samples on a surface facing its way (the samples of any facing where none does), not
// as the mean of the strata's ratios: a dark sample's small absolute change is a large ratio
// that would drop the history of a texel whose light barely changed. While a light keeps
// changing and the view stands still, s is averaged over GRADIENT_FRAMES frames (a moving
// average through this texture's previous frame): the re-shaded change of a 64-VPL gather is
// heavy-tailed (a VPL the new light no longer reaches, near the receiver, is a large part of
// it), and the light's own change keeps its sign from frame to frame where the noise does not.
// Then g = min(|s|, 1) and the history's share a light change takes:
//     lambda = clamp(g * temporal.gradient_scale, 0, 1)
// temporal.wgsl and edge_accumulate.wgsl shorten the pixel's history length by (1 - lambda)
// and relight what is left by s (lib/relight.wgsl).
//
// The re-evaluation is at the previous frame's grid sample (the gradient.L passes bind the grid's
// G-buffer of the previous frame), not this frame's: with jittered frames (taa.enabled) the grid
// sample moves within its pixel every frame, and the gather at the moved point would differ from
// the last frame's with the light unchanged. A stratum's change counts for the texels around it
// where its texel shows the surface it showed in the previous frame: with a still camera and
// still objects the same point, or another point of its pixel on the same plane (within
// temporal.max_distance of the scene's diagonal, normals within temporal.max_angle, the test
// temporal.wgsl keeps a history by); when the camera or an object moved, only the same point.
// Where no stratum around a texel has one (the camera moved as the light did), lambda is 1: the
// history starts again there, as all did before the gradients. With
// rsm.occlusion the gradient is the unoccluded gather's (indirect.lowres, before the shadow
// rays): a light's change moves its VPLs and their visibility with them, and the unoccluded
// light's relative change stands for both. With rsm.bounces > 1 the further bounces draw new
// samples every frame: a 2D map's re-shading scales the previous frame's bounce flux by the
// first bounce's change at its texel (an approximation), and a cube's re-evaluation sees the new
// samples' noise as a small gradient in the frames a light changes, and only in those.
//
// Outputs: `out_gradient` r lambda, g the blurred relative change |s|, b the samples it had,
// a the signed change s.

#import "lib/gbuffer.wgsl"
#import "lib/grid.wgsl"
#import "lib/frame.wgsl"
#import "lib/image.wgsl"
#import "lib/camera.wgsl"
#import "lib/strata.wgsl"
#import "lib/math.wgsl"

@group(0) @binding(3) var shade: texture_2d<f32>;
@group(0) @binding(4) var old: texture_2d<f32>;
@group(0) @binding(5) var prev_position: texture_2d<f32>;
@group(0) @binding(6) var<uniform> frame: Frame;
@group(0) @binding(7) var<uniform> params: GridParams;
@group(0) @binding(8) var<uniform> camera: Camera;
@group(0) @binding(9) var out_gradient: texture_storage_2d<rgba16float, write>;
@group(0) @binding(10) var prev_normal: texture_2d<f32>;
// This texture of the previous frame: its a channel, the signed change averaged over frames.
@group(0) @binding(11) var previous_gradient: texture_2d<f32>;

// Frames the signed change is averaged over while a light keeps changing.
const GRADIENT_FRAMES: f32 = 8.0;

// Whether grid texel t shows the surface it showed in the previous frame (see the top).
fn same_sample(t: vec2<i32>) -> bool {
    let now = textureLoad(g_position, t, 0);
    let was = textureLoad(prev_position, t, 0);
    if now.w < 0.5 || was.w < 0.5 {
        return false;
    }
    if frame.moved != 0u || frame.objects_moved != 0u {
        return distance(now.xyz, was.xyz) <= 1e-4 * camera.scene_diagonal;
    }
    let n = textureLoad(g_normal, t, 0).xyz;
    let n_was = textureLoad(prev_normal, t, 0).xyz;
    let plane = abs(dot(now.xyz - was.xyz, n_was));
    return plane <= params.temporal_max_distance * camera.scene_diagonal
        && dot(n, n_was) >= cos(radians(params.temporal_max_angle));
}

// Stratum s's change l_new - l_old, max(l_new, l_old), and whether it has them.
fn stratum_gradient(s: vec2<i32>, block: vec2<i32>, size: vec2<i32>) -> vec3<f32> {
    let t = stratum_texel(s, block, frame.seed);
    if any(s < vec2<i32>(0)) || any(s >= vec2<i32>(textureDimensions(shade))) || any(t >= size) {
        return vec3<f32>(0.0);
    }
    if !same_sample(t) {
        return vec3<f32>(0.0);
    }
    let l_new = max(luminance(textureLoad(shade, s, 0).rgb), 0.0);
    let l_old = max(luminance(textureLoad(old, t, 0).rgb), 0.0);
    let m = max(l_new, l_old);
    // Past f32's range (a bad frame) the change is total.
    if !(m < 3.0e38) {
        return vec3<f32>(1.0, 1.0, 1.0);
    }
    return vec3<f32>(l_new - l_old, m, 1.0);
}

@compute @workgroup_size(8, 8, 1)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let size = vec2<i32>(textureDimensions(out_gradient));
    if !inside(id, vec2<u32>(size)) {
        return;
    }
    let pixel = vec2<i32>(id.xy);
    let s = surface(pixel);
    if FRAME_LIGHTS_STEADY || frame.lights_changed == 0u || frame.index == 0u || !s.geometry {
        textureStore(out_gradient, pixel, vec4<f32>(0.0, 0.0, 0.0, 1.0));
        return;
    }
    let block = stratum_block(size, vec2<i32>(textureDimensions(shade)));
    let home = pixel / block;
    var facing = vec3<f32>(0.0);
    var any_way = vec3<f32>(0.0);
    for (var k = 0; k < 9; k++) {
        let st = home + vec2<i32>(k % 3 - 1, k / 3 - 1);
        let g = stratum_gradient(st, block, size);
        any_way += g;
        let nt = textureLoad(g_normal, stratum_texel(st, block, frame.seed), 0).xyz;
        if g.z > 0.0 && dot(nt, s.n) > 0.9 {
            facing += g;
        }
    }
    let used = select(any_way, facing, facing.z > 0.0);
    // No light before or after (both 0): no change; no sample at all: a total one.
    var signed = select(0.0, used.x / used.y, used.y > 0.0);
    // While the light keeps changing and the view stands still, the mean over a few frames.
    let before = textureLoad(previous_gradient, pixel, 0);
    if before.b > 0.0 && used.z > 0.0 && frame.moved == 0u && frame.objects_moved == 0u {
        signed = mix(before.a, signed, 1.0 / GRADIENT_FRAMES);
    }
    let g = select(1.0, min(abs(signed), 1.0), used.z > 0.0);
    let lambda = clamp(g * params.temporal_gradient_scale, 0.0, 1.0);
    textureStore(out_gradient, pixel, half_nearest(vec4<f32>(lambda, g, used.z, signed)));
}
