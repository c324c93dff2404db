// The next bounce of a point light's cube RSM (lib/bounce.wgsl): one invocation per texel of each
// face (global_invocation_id.z is the face). The cube's texels are the receivers (bindings 21 to
// 23, loaded by face), the previous bounce's cube the VPLs (bindings 3 to 5), gathered with
// lib/rsm_cube.wgsl's estimator. Writes the bounce's own flux and the running total, both cubes.

#import "lib/rsm_cube.wgsl"
#import "lib/bounce.wgsl"
#import "lib/frame.wgsl"

@group(0) @binding(11) var<uniform> frame: Frame;
@group(0) @binding(18) var previous_total: texture_2d_array<f32>;
@group(0) @binding(19) var out_flux: texture_storage_2d_array<rgba16float, write>;
@group(0) @binding(20) var out_total: texture_storage_2d_array<rgba16float, write>;
// The receivers: the cube's first-bounce value, normal and position, by face.
@group(0) @binding(21) var recv_flux: texture_2d_array<f32>;
@group(0) @binding(22) var recv_normal: texture_2d_array<f32>;
@group(0) @binding(23) var recv_position: texture_2d_array<f32>;

fn cube_surface(texel: vec2<i32>, face: i32) -> Surface {
    let p = textureLoad(recv_position, texel, face, 0);
    if p.w < 0.5 {
        return Surface(false, vec3<f32>(0.0), vec3<f32>(0.0), vec3<f32>(0.0));
    }
    let n = textureLoad(recv_normal, texel, face, 0).xyz;
    return Surface(true, p.xyz, n, textureLoad(recv_flux, texel, face, 0).rgb);
}

fn bounce_texel(id: vec3<u32>, shift: vec2<u32>) {
    let size = textureDimensions(out_flux);
    if id.x >= size.x || id.y >= size.y || id.z >= 6u {
        return;
    }
    let texel = vec2<i32>(id.xy);
    let face = i32(id.z);
    let s = cube_surface(texel, face);
    // The per-pixel patterns follow the texel's place in the six faces stacked.
    let pattern_id = vec2<u32>(id.x, id.y + id.z * size.y);
    let g = gather_cube_at(s, pattern_id, shift, bounce_params.rsm_occlusion != 0u);
    let flux = next_bounce(s, g);
    textureStore(out_flux, texel, face, vec4<f32>(flux, 1.0));
    let before = textureLoad(previous_total, texel, face, 0);
    textureStore(out_total, texel, face, vec4<f32>(before.rgb + flux, before.a));
}

@compute @workgroup_size(8, 8, 1)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    bounce_texel(id, vec2<u32>(0u));
}

@compute @workgroup_size(8, 8, 1)
fn main_frame(@builtin(global_invocation_id) id: vec3<u32>) {
    bounce_texel(id, frame_shift(frame.seed));
}
