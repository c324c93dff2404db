// The importance of a point light's cube, its six faces as one map of 6 res x res texels, face
// after face (lib/importance.wgsl says what and why; lib/map_sampler.wgsl draws from it).

#import "lib/importance.wgsl"
#import "lib/cube.wgsl"

@group(0) @binding(0) var rsm_flux: texture_cube<f32>;
@group(0) @binding(1) var rsm_normal: texture_cube<f32>;
@group(0) @binding(2) var rsm_position: texture_cube<f32>;
@group(0) @binding(9) var rsm_nearest: sampler;

fn cube_at(map: texture_cube<f32>, t: vec3<i32>, res: i32) -> vec4<f32> {
    return textureSampleLevel(map, rsm_nearest, texel_direction(t, res), 0.0);
}

fn texel_vpl(p: vec2<i32>) -> Vpl {
    let res = i32(textureDimensions(rsm_position).x);
    let t = strip_texel(p, res);
    let xp = cube_at(rsm_position, t, res);
    if xp.w < 0.5 {
        return no_vpl();
    }
    let rho = cube_at(rsm_flux, t, res).rgb;
    let phi = luminance_of(rho * light.intensity.rgb) * texel_solid_angle(t.xy, res);
    return Vpl(xp.xyz, cube_at(rsm_normal, t, res).xyz, vec3<f32>(phi), 0.0);
}

@compute @workgroup_size(8, 8, 1)
fn main(@builtin(local_invocation_id) lid: vec3<u32>, @builtin(local_invocation_index) i: u32) {
    let res = i32(textureDimensions(rsm_position).x);
    store_importance(lid, i, vec2<i32>(6 * res, res));
}
