// What a light change did to a pixel's light, as a factor for its history (temporal.wgsl,
// edge_accumulate.wgsl): gradient.wgsl's signed relative change s of the re-shaded previous
// gather (its output's a channel, over max(l_new, l_old), averaged over the frames a light
// keeps changing in) as l_new / l_old: 1 + s where the light fell, 1 / (1 - s) where it rose.
// A history kept through a moving light is relit by it rather than lagging the light (the
// gradient's lambda still drops what the change makes unusable); 1 where no strata measured.
fn relit_factor(g: vec4<f32>) -> f32 {
    if !(g.b > 0.0) || !(abs(g.a) <= 1.0) {
        return 1.0;
    }
    let s = clamp(g.a, -0.5, 0.5);
    return select(1.0 + s, 1.0 / (1.0 - s), s > 0.0);
}
