// The builtin `Light` block, one per light (bounce_shader::contract, Builtin::Light). The engine
// fills every member by name at the offset naga reflects, so the whole block is declared once,
// here, and each shader binds it: `@group(0) @binding(N) var<uniform> light: Light;`.
// For a point light's raster passes (six faces) view_proj is the face's.

struct Light {
    view_proj: mat4x4<f32>,
    inv_view_proj: mat4x4<f32>,
    // KIND_DIRECTIONAL, KIND_SPOT or KIND_POINT
    kind: u32,
    // directional: towards the light; spot: towards the lamp along its axis (minus the axis)
    direction: vec4<f32>,
    // spot and point: the lamp
    position: vec4<f32>,
    // directional: E_L (rgb, W/m^2)
    irradiance: vec4<f32>,
    // spot and point: I (rgb, W/sr; a spot's along its axis)
    intensity: vec4<f32>,
    // spot: (cos outer, cos inner, tan of the half-angle, 0)
    cone: vec4<f32>,
    // spot and point: (near, far, 0, 0) of the projection (of each face's, for a point light)
    near_far: vec4<f32>,
    // the power through one texel of the light's maps per unit of stored value: directional
    // E_L A_t, spot and point I Omega_0 (rsm.wgsl stores its flux scaled down by it)
    texel_scale: vec4<f32>,
    // directional: A_t, the world area of a texel perpendicular to the light; spot and point:
    // Omega_0 = (2 tan_half / res)^2, the solid angle of a texel on the (face's) axis
    texel_area: f32,
    // sqrt(texel_area)
    texel_size: f32,
    // world depth covered by the light's projection
    depth_range: f32,
    // (width, height, 1 / width, 1 / height) of the maps
    resolution: vec4<f32>,
    // the cube face of a pass that runs once per face (a point light's raster passes, the cube's
    // bounces), 0 otherwise
    face: u32,
}

const KIND_DIRECTIONAL: u32 = 0u;
const KIND_SPOT: u32 = 1u;
const KIND_POINT: u32 = 2u;
