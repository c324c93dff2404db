//! The share of the indirect light that VPL visibility blocks, by shadow rays between pairs of
//! G-buffer pixels and VPLs drawn in proportion to their unoccluded contribution.

use bounce_reference::vpl::geometric_factor;
use bounce_reference::{Bvh, GBuffer, is_geometry};
use glam::{DVec3, Vec3, Vec4, Vec4Swizzles};

use crate::maps::{LightMaps, Vpl, luminance, vpls};
use crate::random::{Cdf, Random};
use crate::{EffectsError, Estimate};

struct Receiver {
    position: Vec3,
    normal: Vec3,
    albedo: DVec3,
}

/// `L(rho * Phi_p * G)`: the luminance the VPL adds to the receiver's indirect light, without
/// visibility, in the gather's order (bounce-reference's `PixelLight::irradiance_at`).
fn contribution(r: &Receiver, v: &Vpl) -> f64 {
    let g = geometric_factor(v.texel.position, v.texel.normal, r.position, r.normal, v.c2);
    luminance(r.albedo * v.texel.flux.as_dvec3() * g)
}

fn receivers(gbuffer: &GBuffer) -> Result<Vec<Receiver>, EffectsError> {
    gbuffer.validate()?;
    let texel = |image: &bounce_reference::Image4, i: usize| Vec4::from_array(image.data[i]);
    Ok((0..gbuffer.position.data.len())
        .filter(|&i| is_geometry(gbuffer.position.data[i][3]))
        .map(|i| Receiver {
            position: texel(&gbuffer.position, i).xyz(),
            normal: texel(&gbuffer.normal, i).xyz(),
            albedo: texel(&gbuffer.albedo, i).xyz().as_dvec3(),
        })
        .collect())
}

/// The share of the whole-map indirect light of `gbuffer`'s geometry pixels that `occluders`
/// block between the VPLs of `maps` and the pixels (the crate docs' `B`), from `rays` shadow rays
/// (bounce-bvh's exact test, as the reference's). Each ray's pair is drawn in proportion to its
/// unoccluded contribution, so the blocked fraction of the rays estimates `B` without bias and
/// the binomial standard error is its uncertainty. No light at all gives a share of 0 from 0
/// rays.
pub fn blocked_share(
    gbuffer: &GBuffer,
    maps: &[LightMaps],
    occluders: &Bvh,
    clamp_k: f32,
    rays: usize,
    seed: u64,
) -> Result<Estimate, EffectsError> {
    if rays == 0 {
        return Err(EffectsError::NoSamples {
            what: "the blocked share",
        });
    }
    let receivers = receivers(gbuffer)?;
    let vpls = vpls(maps, clamp_k)?;
    let pixels = Cdf::new(
        receivers
            .iter()
            .map(|r| vpls.iter().map(|v| contribution(r, v)).sum::<f64>()),
    );
    let mut random = Random::new(seed);
    let mut blocked = 0;
    for _ in 0..rays {
        let Some(i) = pixels.draw(&mut random) else {
            // No pixel receives any indirect light: there is nothing to block.
            return Ok(Estimate {
                value: 0.0,
                std_error: 0.0,
                samples: 0,
            });
        };
        let r = &receivers[i];
        let texels = Cdf::new(vpls.iter().map(|v| contribution(r, v)));
        let v = &vpls[texels.draw(&mut random).expect("the pixel has light")];
        if occluders.occluded_exact(v.texel.position, r.position) {
            blocked += 1;
        }
    }
    Ok(Estimate::proportion(blocked, rays))
}
