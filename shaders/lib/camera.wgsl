// The builtin `Camera` block (bounce_shader::contract, Builtin::Camera), declared whole, once: the
// engine fills every member by name at the offset naga reflects, so each shader binds it as
// `@group(0) @binding(N) var<uniform> camera: Camera;` and reads what it needs.

struct Camera {
    view_proj: mat4x4<f32>,
    inv_view_proj: mat4x4<f32>,
    view: mat4x4<f32>,
    // xyz, w = 1
    position: vec4<f32>,
    // (width, height, 1 / width, 1 / height) of the camera's target (the full-resolution image)
    viewport: vec4<f32>,
    // the length of the scene bounds' diagonal: the unit every tolerance is relative to
    scene_diagonal: f32,
}
