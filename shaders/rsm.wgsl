// Reflective shadow map from a directional light: per texel, the reflected flux, the normal and
// the world position of the surface the light hits (RADIOMETRY.md, "Flux of one RSM texel").
//
// The flux of a texel is Phi_p = rho * E_L * A_t. It is stored divided by A_t * flux_scale
// (flux_scale = max component of E_L): a value in 0..1 that does not depend on the scene's
// scale or the light's brightness. The gather multiplies both back.

struct Light {
    view_proj: mat4x4<f32>,
    direction: vec4<f32>,
    irradiance: vec4<f32>,
    flux_scale: f32,
}
@group(0) @binding(0) var<uniform> light: Light;

struct Material {
    albedo: vec4<f32>,
}
@group(1) @binding(0) var<uniform> material: Material;
@group(1) @binding(1) var albedo_map: texture_2d<f32>;
@group(1) @binding(2) var albedo_sampler: sampler;

struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) uv: vec2<f32>,
}

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) uv: vec2<f32>,
}

@vertex
fn vs_main(v: VertexIn) -> VertexOut {
    var out: VertexOut;
    out.clip = light.view_proj * vec4<f32>(v.position, 1.0);
    out.world = v.position;
    out.normal = v.normal;
    out.uv = v.uv;
    return out;
}

struct RsmTexel {
    @location(0) flux: vec4<f32>,
    @location(1) normal: vec4<f32>,
    @location(2) position: vec4<f32>,
}

@fragment
fn fs_main(in: VertexOut) -> RsmTexel {
    let albedo = material.albedo.rgb * textureSample(albedo_map, albedo_sampler, in.uv).rgb;
    // The interpolated normal, or the triangle's own where it has no direction (zero or NaN
    // vertex normals, opposite ones interpolating through zero; see gbuffer.wgsl).
    let geometric = cross(dpdx(in.world), dpdy(in.world));
    let len2 = dot(in.normal, in.normal);
    var n = normalize(geometric);
    if len2 > 1e-12 && len2 < 3.0e38 {
        n = in.normal * inverseSqrt(len2);
    }
    // The lit side is the side facing the light, whatever the winding.
    if dot(n, light.direction.xyz) < 0.0 {
        n = -n;
    }
    var out: RsmTexel;
    out.flux = vec4<f32>(albedo * light.irradiance.rgb / light.flux_scale, 1.0);
    out.normal = vec4<f32>(n, 0.0);
    out.position = vec4<f32>(in.world, 1.0);
    return out;
}
