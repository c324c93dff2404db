//! The gather itself: irradiance `S` and outgoing indirect radiance for one receiver or a whole
//! G-buffer, exactly as the crate docs specify it.

use std::f64::consts::PI;

use glam::{DVec3, Vec3, Vec4, Vec4Swizzles};

use crate::footprint::Footprint;
use crate::inputs::is_geometry;
use crate::projection::rsm_coordinate;
use crate::visibility::{Bvh, visible_contribution};
use crate::vpl::{PixelLight, clamp_distance_sq};
use crate::{GBuffer, GatherParams, Image4, LightSpace, ReferenceError, Rsm};

/// A gather whose inputs have been checked and whose sample pattern is built: the per-receiver
/// calls are then infallible and share the pattern. Without [`Gatherer::with_visibility`] every
/// VPL is visible, as in the GPU's RSM gather.
#[derive(Debug, Clone)]
pub struct Gatherer<'a> {
    rsm: &'a Rsm,
    light: LightSpace,
    params: GatherParams,
    footprint: Footprint,
    c2: f64,
    occluders: Option<&'a Bvh>,
}

impl<'a> Gatherer<'a> {
    /// Checks the RSM, the light and the parameters, and builds the footprint.
    pub fn new(
        rsm: &'a Rsm,
        light: &LightSpace,
        params: &GatherParams,
    ) -> Result<Self, ReferenceError> {
        params.validate()?;
        Self::with_footprint(rsm, light, params, Footprint::of(params))
    }

    /// A gather over a footprint of the caller's choice instead of `params.sampler`'s, for
    /// experiments and tests (e.g. independent sample patterns to measure variance); `params`
    /// still gives the clamp and the strength.
    pub fn with_footprint(
        rsm: &'a Rsm,
        light: &LightSpace,
        params: &GatherParams,
        footprint: Footprint,
    ) -> Result<Self, ReferenceError> {
        rsm.validate()?;
        light.validate()?;
        // Only the clamp and the strength matter here: check them as the sampler-free `Whole` would.
        GatherParams {
            sampler: crate::Sampler::Whole,
            ..*params
        }
        .validate()?;
        Ok(Self {
            rsm,
            light: *light,
            params: *params,
            footprint,
            c2: clamp_distance_sq(params.clamp_k, light.texel_area),
            occluders: None,
        })
    }

    /// The same gather with exact visibility (crate docs, "Visibility"): a texel's contribution
    /// counts only when no triangle of `occluders` blocks the segment from its VPL to the
    /// receiver. The texels and the weights are those of the gather without it.
    pub fn with_visibility(self, occluders: &'a Bvh) -> Self {
        Self {
            occluders: Some(occluders),
            ..self
        }
    }

    /// The occluders of [`Gatherer::with_visibility`], if any.
    pub fn occluders(&self) -> Option<&'a Bvh> {
        self.occluders
    }

    /// The squared clamp distance `c2 = clamp_k^2 * texel_area` this gather uses.
    pub fn clamp_distance_sq(&self) -> f64 {
        self.c2
    }

    /// `S`, the irradiance (W/m^2, rgb) at world point `x` with normal `n`. A per-pixel sampler
    /// (rotated, hammersley) uses the pattern of pixel `(0, 0)`: see [`Self::irradiance_at_pixel`].
    pub fn irradiance_at(&self, x: Vec3, n: Vec3) -> [f64; 3] {
        self.irradiance([0, 0], x, n).to_array()
    }

    /// `S` at world point `x` with normal `n`, seen by G-buffer pixel `pixel` (the pixel sets the
    /// rotation of the per-pixel samplers; the others ignore it).
    pub fn irradiance_at_pixel(&self, pixel: [u32; 2], x: Vec3, n: Vec3) -> [f64; 3] {
        self.irradiance(pixel, x, n).to_array()
    }

    /// `L_ind = strength * rho / pi * S` for a receiver of albedo `rho` (pixel `(0, 0)`).
    pub fn radiance_at(&self, rho: Vec3, x: Vec3, n: Vec3) -> [f64; 3] {
        self.radiance([0, 0], rho, x, n).to_array()
    }

    /// `L_ind` for a receiver of albedo `rho` seen by G-buffer pixel `pixel`.
    pub fn radiance_at_pixel(&self, pixel: [u32; 2], rho: Vec3, x: Vec3, n: Vec3) -> [f64; 3] {
        self.radiance(pixel, rho, x, n).to_array()
    }

    /// The output texel for G-buffer texel `(px, py)`: `(L_ind, 1)` on geometry
    /// (`position.w > 0.5`), `(0, 0, 0, 0)` on the background and outside the G-buffer.
    pub fn pixel(&self, gbuffer: &GBuffer, px: u32, py: u32) -> [f32; 4] {
        let texel = |image: &Image4| image.get(px, py).map(Vec4::from_array);
        let (Some(position), Some(normal), Some(albedo)) = (
            texel(&gbuffer.position),
            texel(&gbuffer.normal),
            texel(&gbuffer.albedo),
        ) else {
            return [0.0; 4];
        };
        if !is_geometry(position.w) {
            return [0.0; 4];
        }
        let l = self.radiance([px, py], albedo.xyz(), position.xyz(), normal.xyz());
        [l.x as f32, l.y as f32, l.z as f32, 1.0]
    }

    /// The output image for a whole G-buffer (checked to have consistent sizes).
    pub fn image(&self, gbuffer: &GBuffer) -> Result<Image4, ReferenceError> {
        gbuffer.validate()?;
        Ok(Image4::from_fn(
            gbuffer.width(),
            gbuffer.height(),
            |x, y| self.pixel(gbuffer, x, y),
        ))
    }

    fn irradiance(&self, pixel: [u32; 2], x: Vec3, n: Vec3) -> DVec3 {
        let (width, height) = (self.rsm.width(), self.rsm.height());
        let st = rsm_coordinate(&self.light, width, height, x);
        self.footprint.sum_at(pixel, st, width, height, |tx, ty| {
            PixelLight::from_rsm(self.rsm, self.light.texel_flux, tx, ty).map_or(
                DVec3::ZERO,
                |vpl| {
                    visible_contribution(self.occluders, &vpl, x, vpl.irradiance_at(x, n, self.c2))
                },
            )
        })
    }

    fn radiance(&self, pixel: [u32; 2], rho: Vec3, x: Vec3, n: Vec3) -> DVec3 {
        f64::from(self.params.strength) * rho.as_dvec3() / PI * self.irradiance(pixel, x, n)
    }
}

/// The indirect radiance image of the whole G-buffer: what the shader writes.
pub fn gather(
    gbuffer: &GBuffer,
    rsm: &Rsm,
    light: &LightSpace,
    params: &GatherParams,
) -> Result<Image4, ReferenceError> {
    Gatherer::new(rsm, light, params)?.image(gbuffer)
}

/// `S` at a single receiver (world position `x`, normal `n`); for many receivers build a
/// [`Gatherer`] once instead. Per-pixel samplers use pixel `(0, 0)`'s rotation.
pub fn gather_irradiance_at(
    rsm: &Rsm,
    light: &LightSpace,
    params: &GatherParams,
    x: Vec3,
    n: Vec3,
) -> Result<[f64; 3], ReferenceError> {
    Ok(Gatherer::new(rsm, light, params)?.irradiance_at(x, n))
}

/// `L_ind` at a single receiver of albedo `rho` (per-pixel samplers: pixel `(0, 0)`).
pub fn gather_radiance_at(
    rsm: &Rsm,
    light: &LightSpace,
    params: &GatherParams,
    rho: Vec3,
    x: Vec3,
    n: Vec3,
) -> Result<[f64; 3], ReferenceError> {
    Ok(Gatherer::new(rsm, light, params)?.radiance_at(rho, x, n))
}
