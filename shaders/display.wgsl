// Maps the requested view to display colours: exposure and sRGB encoding for radiance,
// sRGB for reflectance, 0.5 + 0.5 v for unit vectors, the scene bounds for positions.

struct View {
    bounds_min: vec4<f32>,
    bounds_max: vec4<f32>,
    // (width, height, 1 / width, 1 / height) of the output.
    output_size: vec4<f32>,
    mode: u32,
}

struct DisplayParams {
    display_exposure: f32,
}

@group(0) @binding(0) var src: texture_2d<f32>;
@group(0) @binding(1) var<uniform> view: View;
@group(0) @binding(2) var<uniform> params: DisplayParams;

@vertex
fn vs_main(@builtin(vertex_index) i: u32) -> @builtin(position) vec4<f32> {
    // One triangle that covers the screen.
    let uv = vec2<f32>(f32((i << 1u) & 2u), f32(i & 2u));
    return vec4<f32>(uv * 2.0 - 1.0, 0.0, 1.0);
}

fn srgb_encode(linear: vec3<f32>) -> vec3<f32> {
    let c = clamp(linear, vec3<f32>(0.0), vec3<f32>(1.0));
    let low = c * 12.92;
    let high = 1.055 * pow(c, vec3<f32>(1.0 / 2.4)) - 0.055;
    return select(high, low, c <= vec3<f32>(0.0031308));
}

@fragment
fn fs_main(@builtin(position) frag: vec4<f32>) -> @location(0) vec4<f32> {
    // The view may have another size than the output (an RSM shown full screen): scale.
    let src_size = vec2<f32>(textureDimensions(src));
    let pixel = vec2<i32>(floor(frag.xy * src_size * view.output_size.zw));
    let texel = textureLoad(src, min(pixel, vec2<i32>(src_size) - 1), 0);
    var colour: vec3<f32>;
    switch view.mode {
        case 0u: {
            colour = srgb_encode(texel.rgb * exp2(params.display_exposure));
        }
        case 1u: {
            colour = srgb_encode(texel.rgb);
        }
        case 2u: {
            colour = select(vec3<f32>(0.0), 0.5 + 0.5 * texel.xyz, any(texel.xyz != vec3<f32>(0.0)));
        }
        default: {
            let extent = max(view.bounds_max.xyz - view.bounds_min.xyz, vec3<f32>(1e-30));
            colour = select(vec3<f32>(0.0), (texel.xyz - view.bounds_min.xyz) / extent, texel.w > 0.5);
        }
    }
    return vec4<f32>(colour, 1.0);
}
