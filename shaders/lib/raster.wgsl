// What the scene's raster passes (gbuffer.wgsl from the camera, rsm.wgsl from a light) share:
// the engine's vertex layout (lib/vertex.wgsl) and group 1, the material, bound per draw
// (bounce_shader::contract).

#import "vertex.wgsl"

struct Material {
    // rgb: the linear albedo; w: the cut-out threshold on the map's alpha (glTF's alphaMode
    // MASK), 0 for an opaque material, which then cuts nothing out.
    albedo: vec4<f32>,
}
@group(1) @binding(0) var<uniform> material: Material;
@group(1) @binding(1) var albedo_map: texture_2d<f32>;
@group(1) @binding(2) var albedo_sampler: sampler;

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) uv: vec2<f32>,
}

// A scene vertex seen through `view_proj` (the camera's or the light's), world-space attributes.
fn scene_vertex(v: VertexIn, i: Instance, view_proj: mat4x4<f32>) -> VertexOut {
    var out: VertexOut;
    out.world = world_position(v, i);
    out.clip = view_proj * vec4<f32>(out.world, 1.0);
    out.normal = world_normal(v, i);
    out.uv = v.uv;
    return out;
}

// The albedo map at `uv`: an sRGB texture, so sampling returns linear reflectance (and alpha).
fn material_texel(uv: vec2<f32>) -> vec4<f32> {
    return textureSample(albedo_map, albedo_sampler, uv);
}

// The surface's linear albedo: the material's times its map's texel.
fn texel_albedo(texel: vec4<f32>) -> vec3<f32> {
    return material.albedo.rgb * texel.rgb;
}

// Where a masked material's map is transparent the surface is absent (in the G-buffer, the
// shadow maps and the RSMs alike). Called last, after the derivatives and samples a fragment
// takes: they need uniform control flow.
fn cut_out(texel: vec4<f32>) {
    if texel.a < material.albedo.w {
        discard;
    }
}

// The interpolated normal made unit length, or `fallback` where it has no direction: vertex
// normals can be zero or NaN in a mesh built in code, and opposite vertex normals interpolate
// through zero. Normals are unit length (or nearly) when valid: 1e-12 is a dimensionless
// threshold. The second member says which one it is.
struct Normal {
    n: vec3<f32>,
    interpolated: bool,
}

fn vertex_normal(normal: vec3<f32>, fallback: vec3<f32>) -> Normal {
    let len2 = dot(normal, normal);
    if len2 > 1e-12 && len2 < 3.0e38 {
        return Normal(normal * inverseSqrt(len2), true);
    }
    return Normal(fallback, false);
}

// The three colour targets of both passes: 0 a colour (the G-buffer's albedo, the RSM's share of
// the texel flux), 1 the normal (w = 0), 2 the world position (w = 1 marks geometry; the clear
// value 0 marks background).
struct Targets {
    @location(0) colour: vec4<f32>,
    @location(1) normal: vec4<f32>,
    @location(2) position: vec4<f32>,
}

fn targets(colour: vec3<f32>, n: vec3<f32>, world: vec3<f32>) -> Targets {
    return Targets(vec4<f32>(colour, 1.0), vec4<f32>(n, 0.0), vec4<f32>(world, 1.0));
}
