//! Copies a texture to the CPU as f32 RGBA, whatever its format.

use crate::{Gpu, GpuError};
use bounce_graph::Format;

/// A read-back image: row-major, top row first, RGBA (single channels in r, the rest 0/1). A
/// texture of several layers (a cube's six faces, +X -X +Y -Y +Z -Z) is read whole, its layers
/// stacked top to bottom: layer `l` is rows `l * layer_height .. (l + 1) * layer_height`.
#[derive(Debug, Clone, PartialEq)]
pub struct ImageF32 {
    pub width: u32,
    pub height: u32,
    pub data: Vec<[f32; 4]>,
}

impl ImageF32 {
    pub fn get(&self, x: u32, y: u32) -> Option<[f32; 4]> {
        (x < self.width && y < self.height)
            .then(|| self.data.get((y * self.width + x) as usize).copied())
            .flatten()
    }

    /// The first texel holding a NaN or infinity, if any.
    pub fn first_non_finite(&self) -> Option<(u32, u32)> {
        let i = self
            .data
            .iter()
            .position(|p| p.iter().any(|c| !c.is_finite()))?;
        Some((i as u32 % self.width, i as u32 / self.width))
    }
}

pub fn read_texture(
    gpu: &Gpu,
    texture: &wgpu::Texture,
    format: Format,
    name: &str,
) -> Result<ImageF32, GpuError> {
    if crate::shader_copy::needed(gpu, texture) {
        let (copy, depth) = crate::shader_copy::copy(gpu, texture, name)?;
        let copied = if depth {
            Format::R32Float
        } else {
            Format::Rgba32Float
        };
        let mut image = read_texture(gpu, &copy, copied, name)?;
        // The copy stacks the layers already; keep the depth texture's own width.
        image.width = texture.width();
        return Ok(image);
    }
    let texel = format.bytes_per_texel() as u32;
    let bytes = read_bytes(&gpu.device, &gpu.queue, texture, texel, name)?;
    let data = bytes
        .chunks_exact(texel as usize)
        .map(|t| decode(format, t))
        .collect();
    Ok(ImageF32 {
        width: texture.width(),
        height: texture.height() * texture.depth_or_array_layers().max(1),
        data,
    })
}

/// The bytes of every texel of `texture` (of `texel` bytes each), its layers stacked, top row
/// first, rows unpadded. The copy goes through a buffer whose rows are padded to wgpu's
/// `COPY_BYTES_PER_ROW_ALIGNMENT`; `name` names the texture in the error.
pub fn read_bytes(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    texture: &wgpu::Texture,
    texel: u32,
    name: &str,
) -> Result<Vec<u8>, GpuError> {
    let (width, height) = (texture.width(), texture.height());
    let layers = texture.depth_or_array_layers().max(1);
    let row = width * texel;
    let padded =
        row.div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT) * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
    let buffer = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("readback"),
        size: u64::from(padded) * u64::from(height) * u64::from(layers),
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
        label: Some("readback"),
    });
    encoder.copy_texture_to_buffer(
        wgpu::TexelCopyTextureInfo {
            texture,
            mip_level: 0,
            origin: wgpu::Origin3d::ZERO,
            aspect: wgpu::TextureAspect::All,
        },
        wgpu::TexelCopyBufferInfo {
            buffer: &buffer,
            layout: wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(padded),
                rows_per_image: Some(height),
            },
        },
        wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: layers,
        },
    );
    queue.submit([encoder.finish()]);
    let failed = |reason: String| GpuError::Readback {
        resource: name.to_owned(),
        reason,
    };
    let slice = buffer.slice(..);
    let (tx, rx) = std::sync::mpsc::channel();
    slice.map_async(wgpu::MapMode::Read, move |r| {
        let _ = tx.send(r);
    });
    device
        .poll(wgpu::PollType::wait_indefinitely())
        .map_err(|e| failed(e.to_string()))?;
    rx.recv()
        .map_err(|e| failed(e.to_string()))?
        .map_err(|e| failed(e.to_string()))?;
    let mapped = slice
        .get_mapped_range()
        .map_err(|e| failed(e.to_string()))?;
    let rows = height * layers;
    let mut bytes = Vec::with_capacity((row * rows) as usize);
    for y in 0..rows {
        let start = (y * padded) as usize;
        bytes.extend_from_slice(&mapped[start..start + row as usize]);
    }
    drop(mapped);
    buffer.unmap();
    Ok(bytes)
}

fn decode(format: Format, t: &[u8]) -> [f32; 4] {
    let f32_at = |i: usize| f32::from_le_bytes([t[i], t[i + 1], t[i + 2], t[i + 3]]);
    let f16_at = |i: usize| half::f16::from_le_bytes([t[i], t[i + 1]]).to_f32();
    match format {
        Format::Rgba8Unorm => [0, 1, 2, 3].map(|i| f32::from(t[i]) / 255.0),
        Format::Rgba16Float => [0, 2, 4, 6].map(f16_at),
        Format::Rgba32Float => [0, 4, 8, 12].map(f32_at),
        Format::Rg16Float => [f16_at(0), f16_at(2), 0.0, 1.0],
        Format::R16Float => [f16_at(0), 0.0, 0.0, 1.0],
        Format::R32Float | Format::Depth32Float => [f32_at(0), 0.0, 0.0, 1.0],
    }
}
