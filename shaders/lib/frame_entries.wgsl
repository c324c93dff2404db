// The entry points of one frame of an accumulated RSM gather (indirect_frame.wgsl for a 2D map,
// indirect_point_frame.wgsl for a point light's cube): each rotates every sample pattern by a
// Cranley-Patterson shift drawn from the Frame block's seed, so successive frames draw
// independent samples and their mean converges to the gather's expectation. The importer
// defines `frame_gather(pixel, shift, draw) -> Gathered`, its light kind's gather.
//
// - main: the gather at each pixel of the output, with the light's importance
//   (rsm_importance.wgsl) as one more strategy of the `map` sampler (lib/map_sampler.wgsl);
// - main_candidates: the same, and the sample the shadow ray tests (rsm.occlusion,
//   occlusion.wgsl) with its whole VPL, the candidates reuse.wgsl resamples;
// - main_list, main_list_reservoir: the gather without importance, and with its sample, at the
//   pixels of a list (lib/pixel_list.wgsl: converge.ron's grid edges at full resolution), one
//   invocation per entry, stored in list space;
// - main_gradient: the temporal gradients' re-evaluation (gradient.wgsl), one invocation per
//   stratum (lib/strata.wgsl) of the grid, at its texel, in a frame where a light changed: the
//   previous frame's gather there (its seed, its surface sample and its importance: the pass
//   binds the grid's G-buffer and the light's importance of the previous frame) under this
//   frame's light, so where the light did not change it is the previous frame's value to the
//   bit, stored at the stratum. Zero in other frames. The importer defines
//   `frame_gradient(pixel, shift) -> Gathered`: a 2D map's re-shades the previous frame's VPLs
//   (lib/reshade.wgsl), a cube's gathers this frame's maps with the previous random numbers.

#import "frame.wgsl"
#import "image.wgsl"
#import "pixel_list.wgsl"
#import "strata.wgsl"

@group(0) @binding(11) var<uniform> frame: Frame;

// The grid's gathers read the light's importance (lib/map_sampler.wgsl's importance strategy).
@compute @workgroup_size(8, 8, 1)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    if inside(id, textureDimensions(out_indirect)) {
        load_importance();
        store_sum(id, frame_gather(id.xy, frame_shift(frame.seed), false));
    }
}

@compute @workgroup_size(8, 8, 1)
fn main_candidates(@builtin(global_invocation_id) id: vec3<u32>) {
    if inside(id, textureDimensions(out_indirect)) {
        load_importance();
        store_candidates(id, frame_gather(id.xy, frame_shift(frame.seed), true));
    }
}

@compute @workgroup_size(64, 1, 1)
fn main_list(@builtin(global_invocation_id) id: vec3<u32>) {
    let e = list_entry(id);
    if e.valid {
        store_sum(vec3<u32>(vec2<u32>(e.texel), 0u), frame_gather(vec2<u32>(e.pixel), frame_shift(frame.seed), false));
    }
}

@compute @workgroup_size(64, 1, 1)
fn main_list_reservoir(@builtin(global_invocation_id) id: vec3<u32>) {
    let e = list_entry(id);
    if e.valid {
        store_gather(vec3<u32>(vec2<u32>(e.texel), 0u), frame_gather(vec2<u32>(e.pixel), frame_shift(frame.seed), true));
    }
}

@compute @workgroup_size(8, 8, 1)
fn main_gradient(@builtin(global_invocation_id) id: vec3<u32>) {
    let strata = vec2<i32>(textureDimensions(out_indirect));
    if !inside(id, vec2<u32>(strata)) {
        return;
    }
    let grid = vec2<i32>(textureDimensions(g_position));
    let texel = stratum_texel(vec2<i32>(id.xy), stratum_block(grid, strata), frame.seed);
    if FRAME_LIGHTS_STEADY || frame.lights_changed == 0u || frame.index == 0u
        || any(texel >= grid) {
        textureStore(out_indirect, vec2<i32>(id.xy), vec4<f32>(0.0));
        return;
    }
    load_importance();
    store_sum(id, frame_gradient(vec2<u32>(texel), frame_shift(frame.prev_seed)));
}
