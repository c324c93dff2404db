// The visibility of the pixel lights (rsm.occlusion): one shadow ray per pixel, to the VPL the
// lights' gathers drew in proportion to its light (their reservoir, lib/reservoir.wgsl), against
// the scene's triangles (lib/bvh.wgsl). Where the ray is blocked the sample's share is taken
// away: `indirect - (c_s / w_s) W`, an unbiased estimate of the visible gather whose noise
// temporal accumulation removes (pipelines/converge.ron). Any light kind: the reservoir holds
// world positions. The CPU reference with exact visibility (bounce-reference, `with_visibility`)
// is what this converges to.

#import "lib/image.wgsl"
#import "lib/shadow_ray.wgsl"
#import "lib/pixel_list.wgsl"

@group(0) @binding(0) var g_position: texture_2d<f32>;
@group(0) @binding(1) var indirect: texture_2d<f32>;
@group(0) @binding(2) var reservoir: texture_2d<f32>;
@group(0) @binding(3) var emitted: texture_2d<f32>;
// binding 17: the scene's BVH (lib/bvh.wgsl, through lib/shadow_ray.wgsl)
@group(0) @binding(5) var out_indirect: texture_storage_2d<rgba32float, write>;

// At the G-buffer's `pixel`, whose gather and reservoir are at `texel` (the same pixel, or its
// entry's texel in list space).
fn visible_share(pixel: vec2<i32>, texel: vec2<i32>) -> vec4<f32> {
    let unoccluded = textureLoad(indirect, texel, 0);
    let x = textureLoad(g_position, pixel, 0);
    if !(x.w > 0.5) {
        return unoccluded;
    }
    let r = reservoir_load(textureLoad(reservoir, texel, 0), textureLoad(emitted, texel, 0).rgb);
    return vec4<f32>(visible_gather(unoccluded.rgb, r, x.xyz), unoccluded.a);
}

@compute @workgroup_size(8, 8, 1)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    if inside(id, textureDimensions(out_indirect)) {
        let pixel = vec2<i32>(id.xy);
        textureStore(out_indirect, pixel, visible_share(pixel, pixel));
    }
}

// The same at the pixels of a list (lib/pixel_list.wgsl), one invocation per entry, in list space.
@compute @workgroup_size(64, 1, 1)
fn main_list(@builtin(global_invocation_id) id: vec3<u32>) {
    let e = list_entry(id);
    if e.valid {
        textureStore(out_indirect, e.texel, visible_share(e.pixel, e.texel));
    }
}
