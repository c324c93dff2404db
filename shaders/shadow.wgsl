// Depth from the light only: the shadow map used by the direct light, with RSM on or off. The
// fragment stage only cuts out a masked material's transparent texels (lib/raster.wgsl); an
// opaque material's threshold is 0, which keeps every fragment.

#import "lib/raster.wgsl"
#import "lib/light.wgsl"

@group(0) @binding(0) var<uniform> light: Light;

struct ShadowOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) uv: vec2<f32>,
}

@vertex
fn vs_main(v: VertexIn, i: Instance) -> ShadowOut {
    return ShadowOut(light.view_proj * vec4<f32>(world_position(v, i), 1.0), v.uv);
}

@fragment
fn fs_main(in: ShadowOut) {
    cut_out(material_texel(in.uv));
}
