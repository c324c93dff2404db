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
//! [`DirectLight`] is `E_direct` as the GPU computes it.

use glam::{Vec3, Vec4Swizzles};

/// The GPU's floor on the direct irradiance's cosine (shaders/lib/bounce.wgsl): a texel the
/// light meets at grazing incidence covers an unbounded area of the map.
pub const BOUNCE_MIN_COS: f32 = 0.1;

/// The GPU's threshold below which a spot's texel (at the rim of its cone) passes no further
/// bounce on.
pub const BOUNCE_MIN_FALLOFF: f32 = 1e-3;

/// The light's own irradiance at a texel, `E_direct`, as shaders/lib/bounce.wgsl computes it (the
/// cosine floored at [`BOUNCE_MIN_COS`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DirectLight {
    /// `E_L` (rgb) and the unit direction towards the light.
    Directional { irradiance: Vec3, to_light: Vec3 },
    /// `I` (rgb) and the lamp's position.
    Point { intensity: Vec3, position: Vec3 },
    /// `I` (rgb) along the axis, the lamp's position, the unit axis (the direction the light
    /// travels) and the cosines of the cone's outer and inner angles: the falloff is
    /// `smoothstep(cos_outer, cos_inner, cos)` (bounce_scene's spot_falloff).
    Spot {
        intensity: Vec3,
        position: Vec3,
        axis: Vec3,
        cos_outer: f32,
        cos_inner: f32,
    },
}

fn smoothstep(edge0: f32, edge1: f32, x: f32) -> f32 {
    let width = edge1 - edge0;
    if width.is_nan() || width <= 0.0 {
        return if x >= edge1 { 1.0 } else { 0.0 };
    }
    let t = ((x - edge0) / width).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

impl DirectLight {
    /// `E_direct` at `x` with normal `n`.
    pub fn at(&self, x: Vec3, n: Vec3) -> Vec3 {
        match *self {
            DirectLight::Directional {
                irradiance,
                to_light,
            } => irradiance * n.dot(to_light).max(BOUNCE_MIN_COS),
            DirectLight::Point {
                intensity,
                position,
            } => lamp(intensity, position, 1.0, x, n),
            DirectLight::Spot {
                intensity,
                position,
                axis,
                cos_outer,
                cos_inner,
            } => {
                let to_x = (x - position).normalize_or_zero();
                let falloff = smoothstep(cos_outer, cos_inner, to_x.dot(axis));
                if falloff < BOUNCE_MIN_FALLOFF {
                    Vec3::ZERO
                } else {
                    lamp(intensity, position, falloff, x, n)
                }
            }
        }
    }
}

/// `I f cos / d²` of a lamp at `position`, the cosine floored.
fn lamp(intensity: Vec3, position: Vec3, falloff: f32, x: Vec3, n: Vec3) -> Vec3 {
    let to_lamp = position - x;
    let d2 = to_lamp.length_squared();
    if d2 > 0.0 {
        intensity * (falloff * n.dot(to_lamp / d2.sqrt()).max(BOUNCE_MIN_COS) / d2)
    } else {
        Vec3::ZERO
    }
}

use crate::gather::Gatherer;
use crate::{Bvh, GatherParams, Image4, LightSpace, ReferenceError, Rsm};

/// The next bounce's stored values of the texels of `receivers` (their position, normal and
/// first-bounce value in `flux`), gathering the previous bounce from `vpls` (same light space;
/// `vpls.flux` is that bounce's stored value) with `params`, and with exact visibility against
/// `occluders` if given. `direct(x, n)` is the light's irradiance (rgb) at a texel (for the GPU's,
/// [`DirectLight::at`]). The texels are spread over the machine's cores.
pub fn next_bounce(
    receivers: &Rsm,
    vpls: &Rsm,
    light: &LightSpace,
    params: &GatherParams,
    occluders: Option<&Bvh>,
    direct: impl Fn(Vec3, Vec3) -> Vec3 + Sync,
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
