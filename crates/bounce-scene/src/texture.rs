//! Diffuse textures as decoded from `map_Kd`: 8-bit sRGB-encoded RGBA, kept encoded so the GPU can
//! upload them to an `*Srgb` format and let the sampler decode; the CPU reference decodes here.

use std::path::Path;

#[derive(Clone, Debug, PartialEq)]
pub struct TextureImage {
    pub width: u32,
    pub height: u32,
    /// Row-major, top row first (as image files store them), 4 bytes per texel.
    pub rgba8_srgb: Vec<u8>,
}

impl TextureImage {
    /// Decodes an image file (PNG or EXR, the formats this workspace enables). The error is the
    /// reason only; the caller knows which material and file it belongs to.
    pub(crate) fn load(path: &Path) -> Result<Self, String> {
        let reader = image::ImageReader::open(path)
            .map_err(|e| e.to_string())?
            .with_guessed_format()
            .map_err(|e| e.to_string())?;
        let decoded = reader.decode().map_err(|e| e.to_string())?;
        Self::from_decoded(decoded)
    }

    /// Decodes an encoded image in memory (a glTF's PNG or JPEG), its format guessed from its
    /// bytes. The error is the reason only.
    pub(crate) fn decode(bytes: &[u8]) -> Result<Self, String> {
        let decoded = image::load_from_memory(bytes).map_err(|e| e.to_string())?;
        Self::from_decoded(decoded)
    }

    fn from_decoded(decoded: image::DynamicImage) -> Result<Self, String> {
        // Note: an EXR is linear; converting it to 8 bits and calling it sRGB would be wrong,
        // but `to_rgba8` applies no transfer function, so refuse it rather than mis-shade.
        if matches!(
            decoded.color(),
            image::ColorType::Rgb32F | image::ColorType::Rgba32F
        ) {
            return Err(
                "floating-point (linear) images are not supported as map_Kd; use an 8-bit sRGB PNG"
                    .into(),
            );
        }
        let rgba = decoded.to_rgba8();
        let (width, height) = rgba.dimensions();
        if width == 0 || height == 0 {
            return Err("the image is empty".into());
        }
        Ok(Self {
            width,
            height,
            rgba8_srgb: rgba.into_raw(),
        })
    }

    /// Linear RGB at `uv`, nearest texel, repeat addressing (the GPU sampler must be set up the
    /// same way for the CPU reference to agree). OBJ texture coordinates have v = 0 at the bottom
    /// of the image, image rows start at the top: hence the flip.
    ///
    /// An inconsistent image (size not matching the data) samples black instead of panicking:
    /// the fields are public, so this cannot be ruled out by construction.
    pub fn sample_linear_nearest(&self, uv: [f32; 2]) -> [f32; 3] {
        let (w, h) = (self.width as usize, self.height as usize);
        if w == 0 || h == 0 || self.rgba8_srgb.len() != w * h * 4 {
            return [0.0; 3];
        }
        let wrap = |t: f32| t - t.floor();
        // `as usize` saturates (and maps NaN to 0), so the `min` is all the clamping needed.
        let x = ((wrap(uv[0]) * w as f32) as usize).min(w - 1);
        let y = (((1.0 - wrap(uv[1])) * h as f32) as usize).min(h - 1);
        let i = (y * w + x) * 4;
        [
            srgb_to_linear(self.rgba8_srgb[i]),
            srgb_to_linear(self.rgba8_srgb[i + 1]),
            srgb_to_linear(self.rgba8_srgb[i + 2]),
        ]
    }
}

/// The sRGB electro-optical transfer function (IEC 61966-2-1), the same one an `*Srgb` texture
/// format applies on sampling.
pub fn srgb_to_linear(encoded: u8) -> f32 {
    srgb_decode(f32::from(encoded) / 255.0)
}

/// [`srgb_to_linear`] of an encoded value in 0..1 (clamped there).
pub fn srgb_decode(encoded: f32) -> f32 {
    let c = encoded.clamp(0.0, 1.0);
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// The inverse of [`srgb_decode`] (clamped to 0..1): what shaders/display.wgsl's `srgb_encode`
/// writes for a display.
pub fn srgb_encode(linear: f32) -> f32 {
    let c = linear.clamp(0.0, 1.0);
    if c <= 0.0031308 {
        c * 12.92
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn srgb_decode_endpoints_and_mid_grey() {
        assert_eq!(srgb_to_linear(0), 0.0);
        assert!((srgb_to_linear(255) - 1.0).abs() < 1e-6);
        // sRGB 188 is the classic "50% linear" grey.
        assert!((srgb_to_linear(188) - 0.5).abs() < 0.005);
    }

    fn two_by_two() -> TextureImage {
        // Top row: red, green; bottom row: blue, white.
        TextureImage {
            width: 2,
            height: 2,
            rgba8_srgb: vec![
                255, 0, 0, 255, 0, 255, 0, 255, //
                0, 0, 255, 255, 255, 255, 255, 255,
            ],
        }
    }

    #[test]
    fn v_is_flipped_and_addressing_repeats() {
        let t = two_by_two();
        assert_eq!(t.sample_linear_nearest([0.25, 0.75]), [1.0, 0.0, 0.0]);
        assert_eq!(t.sample_linear_nearest([0.75, 0.75]), [0.0, 1.0, 0.0]);
        assert_eq!(t.sample_linear_nearest([0.25, 0.25]), [0.0, 0.0, 1.0]);
        assert_eq!(t.sample_linear_nearest([1.25, -0.75]), [0.0, 0.0, 1.0]);
        // Edges clamp into the image instead of reading past it.
        assert_eq!(t.sample_linear_nearest([1.0, 0.0]).len(), 3);
    }

    #[test]
    fn nan_and_inconsistent_images_do_not_panic() {
        let t = two_by_two();
        assert!(
            t.sample_linear_nearest([f32::NAN, f32::INFINITY])
                .iter()
                .all(|c| c.is_finite())
        );
        let broken = TextureImage {
            width: 4,
            height: 4,
            rgba8_srgb: vec![0; 3],
        };
        assert_eq!(broken.sample_linear_nearest([0.5, 0.5]), [0.0; 3]);
    }
}
