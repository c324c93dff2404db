//! Further bounces of a light's RSM (the GPU's `shaders/lib/bounce.wgsl`): each texel `p` of the
//! map, a surface the light sees, gathers the previous bounce's texels like any receiver and
//! reflects that light as its own flux for the next bounce, in the units the map stores:
//!
//! `stored_next(p) = stored_1(p) * E_prev(p) / E_direct(p)` (per channel),
//!
//! with `stored_1` the texel's first-bounce value (its reflectance times the light's weight),
//! `E_prev` the irradiance the previous bounce's texels give it (this crate's gather, with exact
//! visibility if asked) and `E_direct` the light's own irradiance there, which the caller gives:
//! the texel's flux `Phi_1 = rho E_direct A_p` is rescaled to `rho E_prev A_p`, its area `A_p`
//! never needed. A texel with no surface or with `E_direct` not positive in every channel gets 0.

use glam::{Vec3, Vec4Swizzles};

use crate::gather::Gatherer;
use crate::{Bvh, GatherParams, Image4, LightSpace, ReferenceError, Rsm};

/// The next bounce's stored values of the texels of `receivers` (their position, normal and
/// first-bounce value in `flux`), gathering the previous bounce from `vpls` (same light space;
/// `vpls.flux` is that bounce's stored value) with `params`, and with exact visibility against
/// `occluders` if given. `direct(x, n)` is the light's irradiance (rgb) at a texel.
pub fn next_bounce(
    receivers: &Rsm,
    vpls: &Rsm,
    light: &LightSpace,
    params: &GatherParams,
    occluders: Option<&Bvh>,
    direct: impl Fn(Vec3, Vec3) -> Vec3,
) -> Result<Image4, ReferenceError> {
    receivers.validate()?;
    let mut gatherer = Gatherer::new(vpls, light, params)?;
    if let Some(bvh) = occluders {
        gatherer = gatherer.with_visibility(bvh);
    }
    let texel = |image: &Image4, x: u32, y: u32| image.get(x, y).map(glam::Vec4::from_array);
    Ok(Image4::from_fn(
        receivers.width(),
        receivers.height(),
        |x, y| {
            let (Some(position), Some(normal), Some(first)) = (
                texel(&receivers.position, x, y),
                texel(&receivers.normal, x, y),
                texel(&receivers.flux, x, y),
            ) else {
                return [0.0; 4];
            };
            if position.w < 0.5 {
                return [0.0; 4];
            }
            let e_direct = direct(position.xyz(), normal.xyz());
            if !e_direct.cmpgt(Vec3::ZERO).all() {
                return [0.0; 4];
            }
            let e = gatherer.irradiance_at(position.xyz(), normal.xyz());
            let next: [f32; 3] = std::array::from_fn(|c| {
                (f64::from(first[c]) * e[c] / f64::from(e_direct[c])) as f32
            });
            [next[0], next[1], next[2], 1.0]
        },
    ))
}
