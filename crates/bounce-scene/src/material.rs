//! Lambertian materials as the renderer sees them: a linear albedo, optionally modulated by an
//! sRGB texture.

use crate::texture::TextureImage;

/// The albedo of a material that has no `Kd` (and of the default material): the 0.8 grey most OBJ
/// tools assume.
pub const DEFAULT_ALBEDO: [f32; 3] = [0.8; 3];

/// How an albedo map's coordinates outside [0, 1] wrap (glTF's `wrapS`/`wrapT`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Wrap {
    #[default]
    Repeat,
    ClampToEdge,
    MirroredRepeat,
}

/// How the GPU samples a material's albedo map: per axis wrapping, and nearest or linear
/// filtering when magnified and minified (maps have no mipmaps). The default, repeat and
/// linear, is what OBJ textures get.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct Sampling {
    pub wrap_u: Wrap,
    pub wrap_v: Wrap,
    pub mag_nearest: bool,
    pub min_nearest: bool,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Material {
    pub name: String,
    /// Linear diffuse reflectance (MTL `Kd`), each channel in [0, 1].
    pub albedo: [f32; 3],
    pub albedo_texture: Option<TextureImage>,
    /// Cut-out (glTF's `alphaMode: MASK`): the surface is absent where its albedo map's alpha
    /// is below this (the file's `alphaCutoff` over its base colour factor's alpha, so that the
    /// test is on the map alone), in the G-buffer, the shadow maps and the RSMs alike. `None`:
    /// opaque.
    pub alpha_cutoff: Option<f32>,
    /// How the GPU samples `albedo_texture`.
    pub sampling: Sampling,
}

impl Material {
    /// What faces without a material (or all faces, when the MTL is missing) are drawn with.
    pub fn default_material() -> Self {
        Self {
            name: "default".into(),
            albedo: DEFAULT_ALBEDO,
            albedo_texture: None,
            alpha_cutoff: None,
            sampling: Sampling::default(),
        }
    }

    /// Linear albedo at `uv`: `Kd` times the decoded texture, as the MTL specification defines
    /// `map_Kd` (a multiplier of `Kd`).
    pub fn albedo_at(&self, uv: [f32; 2]) -> [f32; 3] {
        match &self.albedo_texture {
            None => self.albedo,
            Some(texture) => {
                let t = texture.sample_linear_nearest(uv);
                [
                    self.albedo[0] * t[0],
                    self.albedo[1] * t[1],
                    self.albedo[2] * t[2],
                ]
            }
        }
    }
}
