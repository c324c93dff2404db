// The next bounce of a point light's cube RSM (lib/bounce.wgsl): the pass runs once per face
// (`light.face`; the engine binds that face of the outputs: OpenGL cannot store to a cube map
// as a 2D array), one invocation per texel. The cube's texels are the receivers (bindings 21 to
// 23), the previous bounce's cube the VPLs (bindings 3 to 5), gathered with lib/rsm_cube.wgsl's
// estimator; every cube is read by direction with the nearest sampler, as the gather reads it
// (a 2D-array view of a cube reads zeros on OpenGL). Writes the bounce's own flux and the
// running total.

#import "lib/rsm_cube.wgsl"
#import "lib/bounce.wgsl"
#import "lib/frame.wgsl"
#import "lib/image.wgsl"

@group(0) @binding(11) var<uniform> frame: Frame;
@group(0) @binding(18) var previous_total: texture_cube<f32>;
// This face of the bounce's own flux and of the total.
@group(0) @binding(19) var out_flux: texture_storage_2d<rgba16float, write>;
@group(0) @binding(20) var out_total: texture_storage_2d<rgba16float, write>;
// The receivers: the cube's first-bounce value, normal and position.
@group(0) @binding(21) var recv_flux: texture_cube<f32>;
@group(0) @binding(22) var recv_normal: texture_cube<f32>;
@group(0) @binding(23) var recv_position: texture_cube<f32>;

fn cube_surface(t: vec3<i32>) -> Surface {
    let p = rsm_texel(recv_position, t);
    if p.w < 0.5 {
        return Surface(false, vec3<f32>(0.0), vec3<f32>(0.0), vec3<f32>(0.0));
    }
    return Surface(true, p.xyz, rsm_texel(recv_normal, t).xyz, rsm_texel(recv_flux, t).rgb);
}

fn bounce_texel(id: vec3<u32>, shift: vec2<u32>) {
    let size = textureDimensions(out_flux);
    if !inside(id, size) {
        return;
    }
    let t = vec3<i32>(vec2<i32>(id.xy), i32(light.face));
    let s = cube_surface(t);
    // The per-pixel patterns follow the texel's place in the six faces stacked.
    let pattern_id = vec2<u32>(id.x, id.y + light.face * size.y);
    let g = gather_cube_at(s, pattern_id, shift, bounce_params.rsm_occlusion != 0u);
    let flux = next_bounce(s, g);
    textureStore(out_flux, t.xy, vec4<f32>(flux, 1.0));
    let before = rsm_texel(previous_total, t);
    textureStore(out_total, t.xy, vec4<f32>(before.rgb + flux, before.a));
}

@compute @workgroup_size(8, 8, 1)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    bounce_texel(id, vec2<u32>(0u));
}

@compute @workgroup_size(8, 8, 1)
fn main_frame(@builtin(global_invocation_id) id: vec3<u32>) {
    bounce_texel(id, frame_shift(frame.seed));
}
