// G-buffer from the camera: linear albedo, world normal (facing the viewer), world position.

struct Camera {
    view_proj: mat4x4<f32>,
    position: vec4<f32>,
}
@group(0) @binding(0) var<uniform> camera: Camera;

// Group 1 is the material, bound by the engine per draw.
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
    out.clip = camera.view_proj * vec4<f32>(v.position, 1.0);
    out.world = v.position;
    out.normal = v.normal;
    out.uv = v.uv;
    return out;
}

struct GBuffer {
    @location(0) albedo: vec4<f32>,
    @location(1) normal: vec4<f32>,
    @location(2) position: vec4<f32>,
}

@fragment
fn fs_main(in: VertexOut, @builtin(front_facing) front: bool) -> GBuffer {
    // The albedo map is an sRGB texture: sampling returns linear reflectance.
    let albedo = material.albedo.rgb * textureSample(albedo_map, albedo_sampler, in.uv).rgb;
    // The interpolated normal, or the triangle's own where it has no direction: vertex normals
    // can be zero or NaN in a mesh built in code, and opposite vertex normals interpolate through
    // zero. The geometric normal is taken in uniform control flow (derivatives need it), oriented
    // like the interpolated one would be: towards the front side.
    let geometric = cross(dpdx(in.world), dpdy(in.world));
    let to_eye = camera.position.xyz - in.world;
    let n_geo = normalize(select(geometric, -geometric, dot(geometric, to_eye) < 0.0));
    let len2 = dot(in.normal, in.normal);
    // Normals are unit length (or nearly) when valid: 1e-12 is a dimensionless threshold.
    var n = n_geo;
    if len2 > 1e-12 && len2 < 3.0e38 {
        n = in.normal * inverseSqrt(len2);
        // Surfaces are two-sided: a single-sided quad seen from behind still shades sensibly.
        if !front {
            n = -n;
        }
    }
    var out: GBuffer;
    out.albedo = vec4<f32>(albedo, 1.0);
    out.normal = vec4<f32>(n, 0.0);
    // w = 1 marks geometry; the clear value 0 marks background.
    out.position = vec4<f32>(in.world, 1.0);
    return out;
}
