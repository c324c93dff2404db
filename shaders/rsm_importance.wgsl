// The importance of a directional or spot light's map (lib/importance.wgsl says what and why).

#import "lib/importance.wgsl"

@group(0) @binding(0) var rsm_flux: texture_2d<f32>;
@group(0) @binding(1) var rsm_normal: texture_2d<f32>;
@group(0) @binding(2) var rsm_position: texture_2d<f32>;

fn texel_vpl(p: vec2<i32>) -> Vpl {
    let xp = textureLoad(rsm_position, p, 0);
    if xp.w < 0.5 {
        return no_vpl();
    }
    let phi = luminance_of(textureLoad(rsm_flux, p, 0).rgb * light.texel_scale.rgb);
    return Vpl(xp.xyz, textureLoad(rsm_normal, p, 0).xyz, vec3<f32>(phi), 0.0);
}

@compute @workgroup_size(8, 8, 1)
fn main(@builtin(local_invocation_id) lid: vec3<u32>, @builtin(local_invocation_index) i: u32) {
    store_importance(lid, i, vec2<i32>(textureDimensions(rsm_position)));
}
