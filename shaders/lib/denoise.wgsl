// What the temporal accumulation (temporal.wgsl) and the edge-aware filter (atrous.wgsl) share:
// the signal they work on and the G-buffer tests that tell one surface from another.
//
// Both work on the indirect light divided by the albedo ("demodulated"): the lighting, smooth
// across a texture's detail, which is multiplied back at the end; a channel of zero albedo has
// no indirect light and demodulates to zero.

// Rec. 709 luminance: the scalar whose moments estimate the noise.
fn luminance(c: vec3<f32>) -> f32 {
    return dot(c, vec3<f32>(0.2126, 0.7152, 0.0722));
}

fn demodulate(radiance: vec3<f32>, rho: vec3<f32>) -> vec3<f32> {
    return select(vec3<f32>(0.0), radiance / max(rho, vec3<f32>(1e-30)), rho > vec3<f32>(0.0));
}

// Whether the surface point `q` with normal `nq` continues the surface (x, n): within
// `max_distance` of x's tangent plane and normals within the angle whose cosine is `min_cos`.
fn same_surface(x: vec3<f32>, n: vec3<f32>, q: vec3<f32>, nq: vec3<f32>, max_distance: f32, min_cos: f32) -> bool {
    return abs(dot(n, q - x)) <= max_distance && dot(n, nq) >= min_cos;
}
