//! The read-back inputs of the gather: the camera's G-buffer, the light's RSM and the light's
//! projection. Plain data; `validate` checks the sizes agree.

use glam::Mat4;

use crate::{Image4, ReferenceError};

/// The camera's G-buffer, world space. `position.w` is 1 where there is geometry and 0 for the
/// background; `normal.xyz` is unit length; `albedo.rgb` is linear.
#[derive(Debug, Clone, PartialEq)]
pub struct GBuffer {
    pub albedo: Image4,
    pub normal: Image4,
    pub position: Image4,
}

impl GBuffer {
    /// Checks each image's data length and that all three have one size.
    pub fn validate(&self) -> Result<(), ReferenceError> {
        self.albedo.validate("gbuffer.albedo")?;
        self.normal.validate("gbuffer.normal")?;
        self.position.validate("gbuffer.position")?;
        self.albedo
            .check_same_size("gbuffer.albedo", &self.position, "gbuffer.position")?;
        self.normal
            .check_same_size("gbuffer.normal", &self.position, "gbuffer.position")
    }

    pub fn width(&self) -> u32 {
        self.position.width
    }

    pub fn height(&self) -> u32 {
        self.position.height
    }
}

/// Whether a G-buffer texel holds geometry: `position.w > 0.5`, the one test the gather, the clamp
/// measurement and the metrics' mask share. A NaN `w` is background.
pub fn is_geometry(position_w: f32) -> bool {
    position_w > 0.5
}

/// The light's reflective shadow map, world space. `flux.rgb` is the reflected flux `Phi_p` of the
/// texel in W (`rho_p * E_L * A_t` for a directional light); `position.w` is 1 where a surface was
/// hit, 0 for empty texels. Need not be square.
#[derive(Debug, Clone, PartialEq)]
pub struct Rsm {
    pub flux: Image4,
    pub normal: Image4,
    pub position: Image4,
}

impl Rsm {
    /// Checks each image's data length and that all three have one size.
    pub fn validate(&self) -> Result<(), ReferenceError> {
        self.flux.validate("rsm.flux")?;
        self.normal.validate("rsm.normal")?;
        self.position.validate("rsm.position")?;
        self.flux
            .check_same_size("rsm.flux", &self.position, "rsm.position")?;
        self.normal
            .check_same_size("rsm.normal", &self.position, "rsm.position")
    }

    pub fn width(&self) -> u32 {
        self.position.width
    }

    pub fn height(&self) -> u32 {
        self.position.height
    }
}

/// The light's projection and the world area of one RSM texel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LightSpace {
    /// World to clip space of the light view that rendered the RSM, in wgpu's conventions: NDC y up,
    /// z in [0, 1] (glam's `camera::rh::proj::directx`).
    pub view_projection: Mat4,
    /// `A_t`: the area one texel covers, measured perpendicular to the light (world units squared).
    /// It sets the clamp distance, `c2 = clamp_k^2 * texel_area`.
    pub texel_area: f32,
}

impl LightSpace {
    /// Checks that `texel_area` is a finite, non-negative area.
    pub fn validate(&self) -> Result<(), ReferenceError> {
        if self.texel_area.is_finite() && self.texel_area >= 0.0 {
            Ok(())
        } else {
            Err(ReferenceError::InvalidParameter {
                name: "texel_area",
                value: f64::from(self.texel_area),
                reason: "must be finite and >= 0",
            })
        }
    }
}
