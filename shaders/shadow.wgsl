// Depth from the light only: the shadow map used by the direct light, with RSM on or off.

#import "lib/vertex.wgsl"
#import "lib/light.wgsl"

@group(0) @binding(0) var<uniform> light: Light;

@vertex
fn vs_main(v: VertexIn, i: Instance) -> @builtin(position) vec4<f32> {
    return light.view_proj * vec4<f32>(world_position(v, i), 1.0);
}
