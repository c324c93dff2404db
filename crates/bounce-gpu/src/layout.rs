//! Bind group layouts from naga's reflection and the plan's resources.

use crate::formats::{filterable, texture_format};
use bounce_graph::plan::BoundResource;
use bounce_graph::{Filter, Format};
use bounce_shader::{BindingKind, ReflectedBinding, TextureDim, TextureSample};
use std::num::NonZeroU64;

/// The layout entry of one group-0 binding. `format` is the bound texture's format, if any.
pub fn layout_entry(
    b: &ReflectedBinding,
    bound: &BoundResource,
    format: Option<Format>,
    visibility: wgpu::ShaderStages,
) -> Option<wgpu::BindGroupLayoutEntry> {
    let ty = match (&b.kind, bound) {
        (BindingKind::Uniform { size, .. }, _) => wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Uniform,
            has_dynamic_offset: false,
            min_binding_size: NonZeroU64::new(u64::from(*size)),
        },
        (BindingKind::Texture { sample, dim }, _) => wgpu::BindingType::Texture {
            sample_type: match sample {
                TextureSample::Depth => wgpu::TextureSampleType::Depth,
                TextureSample::Sint => wgpu::TextureSampleType::Sint,
                TextureSample::Uint => wgpu::TextureSampleType::Uint,
                TextureSample::Float => wgpu::TextureSampleType::Float {
                    filterable: format.is_some_and(filterable),
                },
            },
            view_dimension: match dim {
                TextureDim::D2 => wgpu::TextureViewDimension::D2,
                TextureDim::D2Array => wgpu::TextureViewDimension::D2Array,
                TextureDim::Cube => wgpu::TextureViewDimension::Cube,
            },
            multisampled: false,
        },
        // 2D only: the shader checks refuse storage arrays, and a cube is bound a face at a time.
        (BindingKind::StorageTexture { read, write, .. }, _) => wgpu::BindingType::StorageTexture {
            access: match (read, write) {
                (true, true) => wgpu::StorageTextureAccess::ReadWrite,
                (true, false) => wgpu::StorageTextureAccess::ReadOnly,
                _ => wgpu::StorageTextureAccess::WriteOnly,
            },
            format: texture_format(format?),
            view_dimension: wgpu::TextureViewDimension::D2,
        },
        (BindingKind::Sampler { .. }, BoundResource::Sampler(filter)) => {
            wgpu::BindingType::Sampler(match filter {
                Filter::Linear => wgpu::SamplerBindingType::Filtering,
                Filter::Nearest => wgpu::SamplerBindingType::NonFiltering,
                Filter::Compare => wgpu::SamplerBindingType::Comparison,
            })
        }
        (BindingKind::StorageBuffer { .. }, BoundResource::SceneBvh) => wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Storage { read_only: true },
            has_dynamic_offset: false,
            min_binding_size: None,
        },
        _ => return None,
    };
    Some(wgpu::BindGroupLayoutEntry {
        binding: b.binding,
        visibility,
        ty,
        count: None,
    })
}
