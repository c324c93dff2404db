// The camera's G-buffer as the full-screen compute passes read it (gbuffer.wgsl writes it): it
// takes bindings 0 to 2 of group 0, so a shader that imports this module starts its own at 3.

@group(0) @binding(0) var g_albedo: texture_2d<f32>;
@group(0) @binding(1) var g_normal: texture_2d<f32>;
@group(0) @binding(2) var g_position: texture_2d<f32>;

// One G-buffer pixel: the world position x, the normal n as stored (unit length from the G-buffer
// pass), the albedo rho; `geometry` is false on the background (position w = 0), where the other
// members are 0.
struct Surface {
    geometry: bool,
    x: vec3<f32>,
    n: vec3<f32>,
    rho: vec3<f32>,
}

fn surface(pixel: vec2<i32>) -> Surface {
    let position = textureLoad(g_position, pixel, 0);
    if position.w < 0.5 {
        return Surface(false, vec3<f32>(0.0), vec3<f32>(0.0), vec3<f32>(0.0));
    }
    let n = textureLoad(g_normal, pixel, 0).xyz;
    return Surface(true, position.xyz, n, textureLoad(g_albedo, pixel, 0).rgb);
}
