// One iteration of an edge-aware à-trous wavelet filter (Dammertz et al. 2010, as SVGF uses it)
// on the accumulated, demodulated indirect lighting of temporal.wgsl.
//
// Iteration i convolves with the 3x3 B-spline kernel h = (1/4, 1/2, 1/4)^2 dilated by 2^i
// pixels (the pipeline's passes run steps 1, 2, 4: together a 15x15 footprint of the grid), each tap
// weighted by three edge stops:
// - normal: max(0, n_p . n_q)^phi_normal, zero across a 90-degree edge;
// - plane: exp(-|n_p . (x_q - x_p)| / (phi_plane * scene diagonal)), small for a surface in
//   front of or behind p's tangent plane;
// - luminance: exp(-|l_p - l_q| / (phi_luminance * sigma + eps)), sigma the standard deviation
//   of p's mean: sqrt(variance / history length) from the moments. The filter thus fades as
//   the history grows: it removes the noise of a short history and leaves the converged mean
//   nearly untouched. Below four frames the moments say little, so sigma is taken as p's own
//   luminance (a relative noise of one).
// The weights are normalised: a constant image is left unchanged. Entry points step1, step2
// and step4 write the filtered lighting with its history length (alpha) kept; it runs on
// the grid the lighting was gathered on (bindings 0 to 2: that grid's G-buffer), and
// upsample.wgsl multiplies the albedo back at full resolution.

#import "lib/gbuffer.wgsl"
#import "lib/denoise.wgsl"
#import "lib/image.wgsl"
#import "lib/camera.wgsl"

struct DenoiseParams {
    denoise_phi_normal: f32,
    // a fraction of the scene's diagonal
    denoise_phi_plane: f32,
    denoise_phi_luminance: f32,
}

@group(0) @binding(3) var src: texture_2d<f32>;
@group(0) @binding(4) var moments: texture_2d<f32>;
@group(0) @binding(5) var<uniform> camera: Camera;
@group(0) @binding(6) var<uniform> params: DenoiseParams;
@group(0) @binding(7) var out_filtered: texture_storage_2d<rgba32float, write>;

fn kernel_weight(o: i32) -> f32 {
    return select(0.25, 0.5, o == 0);
}

fn filtered(pixel: vec2<i32>, step: i32) -> vec4<f32> {
    let centre = textureLoad(src, pixel, 0);
    let s = surface(pixel);
    if !s.geometry {
        return vec4<f32>(0.0);
    }
    let size = vec2<i32>(textureDimensions(src));
    let l = luminance(centre.rgb);
    let m = textureLoad(moments, pixel, 0).xy;
    let length = max(centre.a, 1.0);
    var variance = max(m.y - m.x * m.x, 0.0);
    if length < 4.0 {
        variance = max(variance, l * l);
    }
    let sigma = params.denoise_phi_luminance * sqrt(variance / length) + 1e-10;
    let plane = params.denoise_phi_plane * camera.scene_diagonal + 1e-30;
    var sum = vec3<f32>(0.0);
    var total = 0.0;
    for (var dy = -1; dy <= 1; dy++) {
        for (var dx = -1; dx <= 1; dx++) {
            let q = pixel + vec2<i32>(dx, dy) * step;
            if any(q < vec2<i32>(0)) || any(q >= size) {
                continue;
            }
            let xq = textureLoad(g_position, q, 0);
            if xq.w < 0.5 {
                continue;
            }
            let nq = textureLoad(g_normal, q, 0).xyz;
            let c = textureLoad(src, q, 0).rgb;
            let w_normal = pow(max(dot(s.n, nq), 0.0), params.denoise_phi_normal);
            let w_plane = exp(-abs(dot(s.n, xq.xyz - s.x)) / plane);
            let w_lum = exp(-abs(luminance(c) - l) / sigma);
            let w = kernel_weight(dx) * kernel_weight(dy) * w_normal * w_plane * w_lum;
            sum += w * c;
            total += w;
        }
    }
    // The centre's own weight is 1/4 (normal, plane and luminance stops are 1 there).
    return vec4<f32>(sum / max(total, 1e-30), centre.a);
}

// One invocation of iteration `step` (the entry points below, one per pass).
fn run(id: vec3<u32>, step: i32) {
    if inside(id, textureDimensions(out_filtered)) {
        textureStore(out_filtered, vec2<i32>(id.xy), filtered(vec2<i32>(id.xy), step));
    }
}

@compute @workgroup_size(8, 8, 1)
fn step1(@builtin(global_invocation_id) id: vec3<u32>) { run(id, 1); }

@compute @workgroup_size(8, 8, 1)
fn step2(@builtin(global_invocation_id) id: vec3<u32>) { run(id, 2); }

@compute @workgroup_size(8, 8, 1)
fn step4(@builtin(global_invocation_id) id: vec3<u32>) { run(id, 4); }

