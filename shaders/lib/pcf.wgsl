// Shadow tests shared by the direct-light shaders (direct.wgsl: directional and spot maps;
// direct_point.wgsl: a point light's cube).

// The `shadow.*` parameters.
struct ShadowParams {
    shadow_bias: f32,
    shadow_slope_bias: f32,
    shadow_pcf_radius: i32,
}

// The normal offset: the receiver is looked up at x + delta * n, not at x.
//
// A plane tilted by theta from the light gets deeper by tan(theta) texels of depth per texel
// across the map, so the PCF taps r + 1/2 texels away see the receiver's own surface that much
// deeper than x; a fixed depth bias large enough for grazing light would detach every shadow from
// its caster, and one capped below it leaves acne on every grazing surface. Offsetting by delta
// along n moves the lookup delta cos(theta) towards the light and delta sin(theta) sideways, a
// margin of delta / cos(theta) at the centre and delta / cos(theta) - (r + 1/2) t tan(theta) at
// the outermost tap, which is positive for delta > (r + 1/2) t sin(theta) at every angle:
// delta = (r + 1/2 + slope_bias) t sin(theta), t the larger side of a texel. The constant bias
// (texels of depth) covers rounding. Every length is a texel of the map, so the tests scale with
// the scene and the resolution.
fn normal_offset(params: ShadowParams, texel: f32, cos_theta: f32) -> f32 {
    let sin_theta = sqrt(max(1.0 - cos_theta * cos_theta, 0.0));
    return (f32(params.shadow_pcf_radius) + 0.5 + params.shadow_slope_bias) * texel * sin_theta;
}

// Percentage-closer filtering by loads: the fraction of the (2r + 1)^2 texels around `centre`
// of `map` whose stored depth is at least `depth`. A tap outside the map is lit: for a
// directional light that is outside the fitted scene bounds, where nothing casts a shadow; for a
// spot, outside the cone (inscribed in the square map), where its falloff is 0 anyway. The map is
// a depth texture read as texture_2d<f32>: `textureLoad` of a texture_depth_2d has no GLSL
// translation, so the OpenGL backend could not run this pass.
fn pcf(map: texture_2d<f32>, centre: vec2<i32>, r: i32, depth: f32) -> f32 {
    let size = vec2<i32>(textureDimensions(map));
    var lit = 0.0;
    var taps = 0.0;
    for (var dy = -r; dy <= r; dy++) {
        for (var dx = -r; dx <= r; dx++) {
            let p = centre + vec2<i32>(dx, dy);
            taps += 1.0;
            if any(p < vec2<i32>(0)) || any(p >= size) {
                lit += 1.0;
                continue;
            }
            if depth <= textureLoad(map, p, 0).r {
                lit += 1.0;
            }
        }
    }
    return lit / taps;
}
