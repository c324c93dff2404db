//! Writing frames to files: PNG (display-ready sRGB) or EXR (linear radiance, f32).

use anyhow::{Context, Result, bail};
use bounce_gpu::ImageF32;
use std::path::Path;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OutputKind {
    Png,
    Exr,
}

pub fn output_kind(path: &Path) -> Result<OutputKind> {
    match path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_lowercase)
        .as_deref()
    {
        Some("png") => Ok(OutputKind::Png),
        Some("exr") => Ok(OutputKind::Exr),
        _ => bail!(
            "{}: the output must be a .png (display-ready) or .exr (linear radiance) file",
            path.display()
        ),
    }
}

/// `image` holds display values in 0..1 (the output texture, already sRGB-encoded).
pub fn write_png(path: &Path, image: &ImageF32) -> Result<()> {
    let bytes: Vec<u8> = image
        .data
        .iter()
        .flat_map(|p| {
            let q = |c: f32| (c.clamp(0.0, 1.0) * 255.0).round() as u8;
            [q(p[0]), q(p[1]), q(p[2]), 255]
        })
        .collect();
    let buffer = image::RgbaImage::from_raw(image.width, image.height, bytes)
        .context("internal: image size mismatch")?;
    buffer
        .save(path)
        .with_context(|| format!("{}: cannot write the PNG", path.display()))
}

/// Linear values as 32-bit float RGBA EXR.
pub fn write_exr(path: &Path, image: &ImageF32) -> Result<()> {
    let floats: Vec<f32> = image.data.iter().flatten().copied().collect();
    let buffer = image::Rgba32FImage::from_raw(image.width, image.height, floats)
        .context("internal: image size mismatch")?;
    image::DynamicImage::ImageRgba32F(buffer)
        .save(path)
        .with_context(|| format!("{}: cannot write the EXR", path.display()))
}
