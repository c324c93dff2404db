// The scene's vertices as every raster pass reads them: the mesh's attributes (locations 0 to 2)
// and the instance of the object drawn (locations 3 to 13), as bounce_shader::contract lays them
// out. A pass that draws depth only imports this alone; lib/raster.wgsl adds the material.

struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) uv: vec2<f32>,
}

// Where the object a vertex belongs to stands, one per instance (bounce_shader::contract's
// INSTANCE_ATTRIBUTES): the model matrix by columns, the matrix that takes its normals to world
// space (the inverse transpose of the model's linear part; w of the first column is 1 when the
// scale is not uniform, so normals need renormalising per vertex), and the model matrix of the
// previous frame, which motion vectors are made of.
struct Instance {
    @location(3) model_0: vec4<f32>,
    @location(4) model_1: vec4<f32>,
    @location(5) model_2: vec4<f32>,
    @location(6) model_3: vec4<f32>,
    @location(7) normal_0: vec4<f32>,
    @location(8) normal_1: vec4<f32>,
    @location(9) normal_2: vec4<f32>,
    @location(10) previous_0: vec4<f32>,
    @location(11) previous_1: vec4<f32>,
    @location(12) previous_2: vec4<f32>,
    @location(13) previous_3: vec4<f32>,
}

fn instance_model(i: Instance) -> mat4x4<f32> {
    return mat4x4<f32>(i.model_0, i.model_1, i.model_2, i.model_3);
}

fn instance_previous_model(i: Instance) -> mat4x4<f32> {
    return mat4x4<f32>(i.previous_0, i.previous_1, i.previous_2, i.previous_3);
}

// A vertex position in world space. The identity model leaves it bit for bit as it is (x * 1 +
// y * 0 + ... is exact), so a scene of one untransformed mesh rasterises as before objects.
fn world_position(v: VertexIn, i: Instance) -> vec3<f32> {
    return (instance_model(i) * vec4<f32>(v.position, 1.0)).xyz;
}

// Where the same vertex stood in the previous frame, in world space (its position under last
// frame's model matrix): interpolated like `world_position`, it is where the surface point a
// fragment sees was a frame ago, which the temporal passes reproject instead of its position
// now, so a moving object's history follows it. For an object that did not move it is
// `world_position` (the same matrix, the same arithmetic; tests/engine/motion.rs checks it to
// 1e-6 of the scene's diagonal).
fn previous_world_position(v: VertexIn, i: Instance) -> vec3<f32> {
    return (instance_previous_model(i) * vec4<f32>(v.position, 1.0)).xyz;
}

// The vertex normal in world space. Under uniform scale its length is the same at every vertex,
// and the fragment's normalisation (vertex_normal) takes care of it; under non-uniform scale it
// is renormalised here, so that interpolation weighs the vertices as their unit normals would.
fn world_normal(v: VertexIn, i: Instance) -> vec3<f32> {
    let n = mat3x3<f32>(i.normal_0.xyz, i.normal_1.xyz, i.normal_2.xyz) * v.normal;
    let len2 = dot(n, n);
    if i.normal_0.w != 0.0 && len2 > 1e-30 && len2 < 3.0e38 {
        return n * inverseSqrt(len2);
    }
    return n;
}
