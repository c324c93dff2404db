// The next bounce of a light's RSM (rsm.bounces): each texel p, a surface the light sees, gathers
// the light of the previous bounce's texels like any receiver, and reflects it as its own flux
// for the next bounce, in the units the RSM stores:
//   stored_next = stored_1 * E_prev(p) / E_direct(p),
// where stored_1 is the texel's first-bounce value (its reflectance times the light's weight),
// E_prev the irradiance the previous bounce's texels give it (the gather, with the VPLs'
// visibility when rsm.occlusion is on) and E_direct the light's own irradiance at p: the texel's
// flux Phi_1 = rho E_direct A_p is scaled to Phi_next = rho E_prev A_p without knowing its area
// A_p. bounce_map.wgsl and bounce_cube.wgsl are its entry points; crates/bounce-reference
// (`next_bounce`) computes the same on the CPU.
//
// A texel whose light arrives at grazing incidence covers an unbounded area of the map: E_direct
// is floored at BOUNCE_MIN_COS of normal incidence, so such a texel cannot amplify its bounce
// without bound (it reflects less than it should). A spot's texels at the rim of its cone
// (falloff below BOUNCE_MIN_FALLOFF) reflect no further bounce: the light barely sees them.
// What the light does not see at all (a directional light's shadowed and back-facing surfaces)
// has no texel and reflects nothing further: that is the RSM's limit, not a bug here.

#import "gather.wgsl"
#import "spot.wgsl"
#import "shadow_ray.wgsl"

const BOUNCE_MIN_COS: f32 = 0.1;
const BOUNCE_MIN_FALLOFF: f32 = 1e-3;

struct BounceParams {
    // 1: test the VPLs' visibility (one ray per texel, lib/reservoir.wgsl)
    rsm_occlusion: u32,
}

@group(0) @binding(16) var<uniform> bounce_params: BounceParams;

// E_direct at (x, n): rgb; 0 where the texel reflects no further bounce.
fn direct_irradiance(x: vec3<f32>, n: vec3<f32>) -> vec3<f32> {
    if light.kind == KIND_DIRECTIONAL {
        return light.irradiance.rgb * max(dot(n, light.direction.xyz), BOUNCE_MIN_COS);
    }
    let to_lamp = light.position.xyz - x;
    let d2 = dot(to_lamp, to_lamp);
    if !(d2 > 0.0) {
        return vec3<f32>(0.0);
    }
    let l = to_lamp * inverseSqrt(d2);
    var falloff = 1.0;
    if light.kind == KIND_SPOT {
        falloff = spot_falloff(dot(l, light.direction.xyz), light.cone.y, light.cone.x);
        if falloff < BOUNCE_MIN_FALLOFF {
            return vec3<f32>(0.0);
        }
    }
    return light.intensity.rgb * (falloff * max(dot(n, l), BOUNCE_MIN_COS) / d2);
}

// The gather `g` at receiver texel `s` (whose rho is the texel's stored_1) with its shadow ray
// when rsm.occlusion is on, as the next bounce's stored value.
fn next_bounce(s: Surface, g: Gathered) -> vec3<f32> {
    let e_direct = direct_irradiance(s.x, s.n);
    if !s.geometry || !all(e_direct > vec3<f32>(0.0)) || !(params.rsm_strength > 0.0) {
        return vec3<f32>(0.0);
    }
    let radiance = visible_gather(g.radiance.rgb, g.reservoir, s.x);
    // radiance = strength * stored_1 / pi * E_prev: the bounce itself is not scaled by strength.
    return radiance * (PI / params.rsm_strength) / e_direct;
}
