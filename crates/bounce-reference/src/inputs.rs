//! The read-back inputs of the gather: the camera's G-buffer, the light's RSM and the light's
//! projection. Plain data; `validate` checks the sizes agree.

use glam::{Mat4, Vec3};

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

/// The light's reflective shadow map, world space, as the GPU stores it. `flux.rgb` is the texel's
/// reflectance `rho_p * w_p` (`w_p` in `[0, 1]` a geometric weight of the light, 1 for a
/// directional light), so that a 16-bit texture holds it whatever the light's colour and
/// brightness; the reflected flux in W is `Phi_p = flux.rgb * texel_flux` with the light's
/// per-channel [`LightSpace::texel_flux`]. `position.w` is 1 where a surface was hit, 0 for empty
/// texels. Need not be square.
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

/// The light's projection, the world area of one RSM texel and the light's flux through it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LightSpace {
    /// World to clip space of the light view that rendered the RSM, in wgpu's conventions: NDC y up,
    /// z in [0, 1] (glam's `camera::rh::proj::directx`).
    pub view_projection: Mat4,
    /// `A_t`: the area one texel covers, measured perpendicular to the light (world units squared).
    /// It sets the clamp distance, `c2 = clamp_k^2 * texel_area`.
    pub texel_area: f32,
    /// The power (W, rgb) the light sends through one texel: `E_L * A_t` per channel for a
    /// directional light (the Light block's `texel_scale`, computed in f32). Each
    /// texel's flux is its stored reflectance times this.
    pub texel_flux: Vec3,
}

impl LightSpace {
    /// Checks that `texel_area` and every channel of `texel_flux` are finite and non-negative.
    pub fn validate(&self) -> Result<(), ReferenceError> {
        let checks = [
            ("texel_area", self.texel_area),
            ("texel_flux.r", self.texel_flux.x),
            ("texel_flux.g", self.texel_flux.y),
            ("texel_flux.b", self.texel_flux.z),
        ];
        for (name, value) in checks {
            if !(value.is_finite() && value >= 0.0) {
                return Err(ReferenceError::InvalidParameter {
                    name,
                    value: f64::from(value),
                    reason: "must be finite and >= 0",
                });
            }
        }
        Ok(())
    }
}
