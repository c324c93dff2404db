//! The lights' maps as the estimates take them: every valid texel of every map, a VPL with its
//! light, its clamp and what it reflects of a further bounce.

use bounce_reference::vpl::{PixelLight, clamp_distance_sq};
use bounce_reference::{DirectLight, LightSpace, Rsm};
use glam::{DVec3, Vec3};

use crate::EffectsError;

/// One light's map as read back (a point light's cube as one map of its six faces stacked, its
/// texels' flux carrying their solid angle, as the reference gathers it), its light space and
/// the light's own irradiance, which further bounces divide by.
#[derive(Debug, Clone, PartialEq)]
pub struct LightMaps {
    pub rsm: Rsm,
    pub space: LightSpace,
    pub direct: DirectLight,
}

/// A texel of a light's map with a surface and some flux.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Vpl {
    /// Index of its light in the list of maps.
    pub light: usize,
    pub texel: PixelLight,
    /// Its light's clamp distance squared (`clamp_k^2 * texel_area`).
    pub c2: f64,
    /// `Phi_1 / E_direct` per channel: the flux it reflects at the next bounce per unit of the
    /// irradiance it receives (next_bounce's rule); zero where the light's own irradiance is not
    /// positive in every channel (such a texel passes no bounce on).
    pub reflect: DVec3,
}

/// The ITU-R BT.709 luminance of an rgb value.
pub fn luminance(c: DVec3) -> f64 {
    0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z
}

/// The VPLs of every map, in map order, texels row by row; `clamp_k` as the gather's.
pub fn vpls(maps: &[LightMaps], clamp_k: f32) -> Result<Vec<Vpl>, EffectsError> {
    let mut out = Vec::new();
    for (light, m) in maps.iter().enumerate() {
        m.rsm.validate()?;
        m.space.validate()?;
        let c2 = clamp_distance_sq(clamp_k, m.space.texel_area);
        for y in 0..m.rsm.height() {
            for x in 0..m.rsm.width() {
                let Some(texel) =
                    PixelLight::from_rsm(&m.rsm, m.space.texel_flux, x.into(), y.into())
                else {
                    continue;
                };
                let flux = texel.flux.as_dvec3();
                if !flux.is_finite() || luminance(flux) <= 0.0 {
                    continue;
                }
                out.push(Vpl {
                    light,
                    texel,
                    c2,
                    reflect: reflect(m.direct, &texel),
                });
            }
        }
    }
    Ok(out)
}

fn reflect(direct: DirectLight, texel: &PixelLight) -> DVec3 {
    let e: Vec3 = direct.at(texel.position, texel.normal);
    if e.cmpgt(Vec3::ZERO).all() {
        texel.flux.as_dvec3() / e.as_dvec3()
    } else {
        DVec3::ZERO
    }
}
