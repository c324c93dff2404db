// The next bounce of a directional or spot light's RSM (lib/bounce.wgsl): one invocation per
// texel of the map. The texels are the receivers (bindings 0 to 2: the RSM's flux as the
// texels' first-bounce value, normal and position), the previous bounce's flux the VPLs
// (bindings 3 to 5), gathered with lib/rsm_map.wgsl's estimator (`rsm.sampler`). Writes the
// bounce's own flux (for the bounce after it) and the running total (what the gathers read).

#import "lib/rsm_map.wgsl"
#import "lib/bounce.wgsl"
#import "lib/frame.wgsl"
#import "lib/image.wgsl"

@group(0) @binding(11) var<uniform> frame: Frame;
// The total before this bounce (the RSM's flux for the second), to which this one adds.
@group(0) @binding(18) var previous_total: texture_2d<f32>;
@group(0) @binding(19) var out_flux: texture_storage_2d<rgba16float, write>;
@group(0) @binding(20) var out_total: texture_storage_2d<rgba16float, write>;

fn bounce_texel(id: vec3<u32>, shift: vec2<u32>) {
    let texel = vec2<i32>(id.xy);
    let s = surface(texel);
    let flux = next_bounce(s, gather_map_at(s, id.xy, shift, bounce_params.rsm_occlusion != 0u));
    textureStore(out_flux, texel, vec4<f32>(flux, 1.0));
    let before = textureLoad(previous_total, texel, 0);
    textureStore(out_total, texel, vec4<f32>(before.rgb + flux, before.a));
}

// One frame on its own (pipelines/rsm.ron).
@compute @workgroup_size(8, 8, 1)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    if inside(id, textureDimensions(out_flux)) { bounce_texel(id, vec2<u32>(0u)); }
}

// A frame of an accumulation: new samples each frame (pipelines/converge.ron).
@compute @workgroup_size(8, 8, 1)
fn main_frame(@builtin(global_invocation_id) id: vec3<u32>) {
    if inside(id, textureDimensions(out_flux)) { bounce_texel(id, frame_shift(frame.seed)); }
}
