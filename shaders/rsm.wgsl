// Reflective shadow map from one light (directional, spot, or one face of a point light's cube):
// per texel, the reflected flux, the normal and the world position of the surface the light hits
// (RADIOMETRY.md, "Flux of one RSM texel").
//
// The flux of a texel is Phi_p = rho * w * texel_scale. The 16-bit flux target stores only the
// reflectance part rho * w, a value in 0..1 whatever the scene's scale and the light's colour and
// brightness: w in [0, 1] is the light's geometric weight of the texel. The gather multiplies by
// the per-channel texel flux (light.texel_scale, an f32 uniform), so no channel of the light can
// underflow f16 (a channel 1e-9 of the others would: the smallest subnormal is 6e-8).
//
// - Directional: texel_scale = E_L * A_t, the power through a texel's area A_t perpendicular to
//   the light, the same for every texel: w = 1.
// - Spot: the lamp sends the intensity I f(cos theta) (f the cone's smoothstep falloff, theta
//   the angle from the axis) into every direction, so into the texel's solid angle Omega_t goes
//   the flux I f Omega_t. All of it is intercepted by the surface the texel sees (the solid
//   angle already holds the distance and the surface's tilt: E dA = I cos / d^2 dA = I dOmega,
//   so there is no cosine and no distance here), and rho of it is reflected:
//   Phi_p = rho I f Omega_t. With texel_scale = I Omega_0, Omega_0 = (2 tan_half / res)^2 the
//   solid angle of a texel on the axis, the stored weight is w = f * Omega_t / Omega_0. A texel
//   centred at (x, y) on the tan plane (the plane at unit distance along the axis, where the map
//   covers [-tan_half, tan_half]^2) is at distance r = sqrt(1 + x^2 + y^2) from the lamp and
//   seen at cos = 1 / r, so Omega_t = Omega_0 cos / r^2 = Omega_0 (1 + x^2 + y^2)^(-3/2)
//   (bounce_scene perspective.rs) and cos theta = (1 + x^2 + y^2)^(-1/2): both <= 1.
// - Point (each cube face): w = 1, the stored value is rho. The point gather
//   (indirect_point.wgsl) integrates over the lamp's directions and multiplies by I itself.

#import "lib/raster.wgsl"
#import "lib/light.wgsl"
#import "lib/spot.wgsl"

@group(0) @binding(0) var<uniform> light: Light;

@vertex
fn vs_main(v: VertexIn, i: Instance) -> VertexOut {
    return scene_vertex(v, i, light.view_proj);
}

// The texel's share w in [0, 1] of the light's texel_scale (see the top comment). `frag` is the
// fragment's framebuffer position: the texel's centre, (column + 0.5, row + 0.5).
fn geometric_weight(frag: vec2<f32>) -> f32 {
    if light.kind != KIND_SPOT {
        // Directional: E_L A_t through every texel. Point: the gather multiplies I itself.
        return 1.0;
    }
    // The texel centre on the tan plane: x to the right, y up (row 0 is the top, at +tan_half).
    let tan_half = light.cone.z;
    let uv = frag * light.resolution.zw;
    let x = (2.0 * uv.x - 1.0) * tan_half;
    let y = (1.0 - 2.0 * uv.y) * tan_half;
    let r2 = 1.0 + x * x + y * y;
    let cos_theta = inverseSqrt(r2);
    // Omega_t / Omega_0 = (1 + x^2 + y^2)^(-3/2) = cos^3.
    let solid_angle_share = cos_theta * cos_theta * cos_theta;
    return spot_falloff(cos_theta, light.cone.y, light.cone.x) * solid_angle_share;
}

@fragment
fn fs_main(in: VertexOut) -> Targets {
    let texel = material_texel(in.uv);
    let albedo = texel_albedo(texel);
    // The interpolated normal, or the triangle's own where it has no direction (zero or NaN
    // vertex normals, opposite ones interpolating through zero; lib/raster.wgsl).
    let geometric = cross(dpdx(in.world), dpdy(in.world));
    var n = vertex_normal(in.normal, normalize(geometric)).n;
    // The lit side is the side facing the light, whatever the winding: for a spot or point light
    // the side facing the lamp.
    var towards_light = light.direction.xyz;
    if light.kind != KIND_DIRECTIONAL {
        towards_light = light.position.xyz - in.world;
    }
    if dot(n, towards_light) < 0.0 {
        n = -n;
    }
    cut_out(texel);
    return targets(albedo * geometric_weight(in.clip.xy), n, in.world);
}
