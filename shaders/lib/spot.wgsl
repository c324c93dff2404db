// The spot falloff f(cos theta) = smoothstep(cos_outer, cos_inner, cos theta), exactly
// bounce_scene::light::spot::spot_falloff (the RSM and the direct light use this one function):
// a hard edge when cos_inner <= cos_outer (where WGSL's smoothstep is undefined), and 0 for NaN
// (clamp and the comparisons keep NaN out of the result).
fn spot_falloff(cos_theta: f32, cos_inner: f32, cos_outer: f32) -> f32 {
    let width = cos_inner - cos_outer;
    if width > 0.0 {
        let t = clamp((cos_theta - cos_outer) / width, 0.0, 1.0);
        if t != t {
            return 0.0;
        }
        return t * t * (3.0 - 2.0 * t);
    }
    return select(0.0, 1.0, cos_theta >= cos_outer);
}
