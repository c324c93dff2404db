// Depth from the light only: the shadow map used by the direct light, with RSM on or off.

#import "lib/light.wgsl"

@group(0) @binding(0) var<uniform> light: Light;

struct VertexIn {
    @location(0) position: vec3<f32>,
}

@vertex
fn vs_main(v: VertexIn) -> @builtin(position) vec4<f32> {
    return light.view_proj * vec4<f32>(v.position, 1.0);
}
