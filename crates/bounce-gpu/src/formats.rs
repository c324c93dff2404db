//! Pipeline formats and plan usages in wgpu's terms.

use bounce_graph::Format;
use bounce_graph::plan::Usage;

pub fn texture_format(format: Format) -> wgpu::TextureFormat {
    match format {
        Format::Rgba8Unorm => wgpu::TextureFormat::Rgba8Unorm,
        Format::Rgba16Float => wgpu::TextureFormat::Rgba16Float,
        Format::Rgba32Float => wgpu::TextureFormat::Rgba32Float,
        Format::Rg16Float => wgpu::TextureFormat::Rg16Float,
        Format::R16Float => wgpu::TextureFormat::R16Float,
        Format::R32Float => wgpu::TextureFormat::R32Float,
        Format::Depth32Float => wgpu::TextureFormat::Depth32Float,
    }
}

/// Whether a `texture_2d<f32>` of this format may be read through a filtering sampler without
/// optional features (32-bit floats may not).
pub fn filterable(format: Format) -> bool {
    matches!(
        format,
        Format::Rgba8Unorm | Format::Rgba16Float | Format::Rg16Float | Format::R16Float
    )
}

/// Every texture can be copied out and bound, so any resource can be inspected or read back in
/// tests: a device that cannot copy a texture to a buffer (a depth texture or a cube map on
/// OpenGL) reads it back through `shader_copy`, which samples it. Every pipeline format can be
/// sampled.
pub fn texture_usage(usage: Usage) -> wgpu::TextureUsages {
    let mut u = wgpu::TextureUsages::COPY_SRC | wgpu::TextureUsages::TEXTURE_BINDING;
    if usage.render_target || usage.cleared {
        u |= wgpu::TextureUsages::RENDER_ATTACHMENT;
    }
    if usage.storage_write {
        u |= wgpu::TextureUsages::STORAGE_BINDING;
    }
    if usage.history || usage.host_write {
        u |= wgpu::TextureUsages::COPY_DST;
    }
    u
}
