//! Screenshots of the whole window (panel and scene): the frame's egui output rendered once more
//! into a texture that can be read back, then written as PNG.

use anyhow::{Context, Result, bail};
use std::path::Path;

/// A texture with the surface's format and size to render a frame into for reading back.
pub fn target(
    device: &wgpu::Device,
    format: wgpu::TextureFormat,
    size: (u32, u32),
) -> wgpu::Texture {
    device.create_texture(&wgpu::TextureDescriptor {
        label: Some("viewer screenshot"),
        size: wgpu::Extent3d {
            width: size.0,
            height: size.1,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        view_formats: &[],
    })
}

/// Reads `texture` (8-bit RGBA or BGRA, non-sRGB: its bytes are the displayed values) and
/// writes it to `path` as PNG.
pub fn save(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    texture: &wgpu::Texture,
    path: &Path,
) -> Result<()> {
    let (width, height) = (texture.width(), texture.height());
    let bgra = match texture.format() {
        wgpu::TextureFormat::Bgra8Unorm | wgpu::TextureFormat::Bgra8UnormSrgb => true,
        wgpu::TextureFormat::Rgba8Unorm | wgpu::TextureFormat::Rgba8UnormSrgb => false,
        other => bail!("cannot write a screenshot of a {other:?} surface"),
    };
    let bytes = bounce_gpu::readback::read_bytes(device, queue, texture, 4, "the screenshot")
        .context("reading the screenshot back")?;
    let mut pixels = Vec::with_capacity(bytes.len());
    for p in bytes.chunks_exact(4) {
        if bgra {
            pixels.extend_from_slice(&[p[2], p[1], p[0], 255]);
        } else {
            pixels.extend_from_slice(&[p[0], p[1], p[2], 255]);
        }
    }
    let image = image::RgbaImage::from_raw(width, height, pixels)
        .context("internal: screenshot size mismatch")?;
    image
        .save(path)
        .with_context(|| format!("{}: cannot write the screenshot", path.display()))
}
