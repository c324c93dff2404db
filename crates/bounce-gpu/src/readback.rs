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
    Ok(decode_image(texture, format, &bytes))
}

/// A texture's texels as read back in bytes (see [`read_bytes`]), decoded.
pub(crate) fn decode_image(texture: &wgpu::Texture, format: Format, bytes: &[u8]) -> ImageF32 {
    let texel = format.bytes_per_texel() as usize;
    ImageF32 {
        width: texture.width(),
        height: texture.height() * texture.depth_or_array_layers().max(1),
        data: bytes
            .chunks_exact(texel)
            .map(|t| decode(format, t))
            .collect(),
    }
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
    let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
        label: Some("readback"),
    });
    let mut pending = PendingRead::encode(device, &mut encoder, texture, texel, name);
    let submission = queue.submit([encoder.finish()]);
    pending.map();
    pending.bytes(device, submission)
}

type MapResult = Result<(), wgpu::BufferAsyncError>;

/// A texture's copy into a buffer, encoded and not yet read, so that the caller can submit the
/// copy with other work and read it when the GPU is done with it.
pub(crate) struct PendingRead {
    buffer: wgpu::Buffer,
    /// A buffer row's bytes (padded), an image row's, and the rows (layers stacked).
    padded: u32,
    row: u32,
    rows: u32,
    name: String,
    mapped: Option<std::sync::mpsc::Receiver<MapResult>>,
}

impl PendingRead {
    /// Encodes the copy of `texture` (texels of `texel` bytes) into a new buffer.
    pub fn encode(
        device: &wgpu::Device,
        encoder: &mut wgpu::CommandEncoder,
        texture: &wgpu::Texture,
        texel: u32,
        name: &str,
    ) -> PendingRead {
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
        PendingRead {
            buffer,
            padded,
            row,
            rows: height * layers,
            name: name.to_owned(),
            mapped: None,
        }
    }

    /// Asks for the buffer to be mapped once the copy is done: call after submitting it.
    pub fn map(&mut self) {
        let (tx, rx) = std::sync::mpsc::channel();
        self.buffer
            .slice(..)
            .map_async(wgpu::MapMode::Read, move |r| {
                let _ = tx.send(r);
            });
        self.mapped = Some(rx);
    }

    /// Waits for `submission` (the one holding the copy; later ones may still run) and returns
    /// the bytes, rows unpadded.
    pub fn bytes(
        mut self,
        device: &wgpu::Device,
        submission: wgpu::SubmissionIndex,
    ) -> Result<Vec<u8>, GpuError> {
        if self.mapped.is_none() {
            self.map();
        }
        let name = self.name.clone();
        let failed = |reason: String| GpuError::Readback {
            resource: name.clone(),
            reason,
        };
        device
            .poll(wgpu::PollType::Wait {
                submission_index: Some(submission),
                timeout: None,
            })
            .map_err(|e| failed(e.to_string()))?;
        self.mapped
            .take()
            .ok_or_else(|| failed("never mapped".to_owned()))?
            .recv()
            .map_err(|e| failed(e.to_string()))?
            .map_err(|e| failed(e.to_string()))?;
        let slice = self.buffer.slice(..);
        let mapped = slice
            .get_mapped_range()
            .map_err(|e| failed(e.to_string()))?;
        let mut bytes = Vec::with_capacity((self.row * self.rows) as usize);
        for y in 0..self.rows {
            let start = (y * self.padded) as usize;
            bytes.extend_from_slice(&mapped[start..start + self.row as usize]);
        }
        drop(mapped);
        self.buffer.unmap();
        Ok(bytes)
    }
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
