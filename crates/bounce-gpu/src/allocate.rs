//! Texture allocation: the one place a plan's physical textures are created on the device (a
//! check of what the device can do with a format belongs here), and their views.

use crate::{Gpu, GpuError, formats};
use bounce_graph::plan::format_bytes;
use bounce_graph::{Graph, Plan, TextureDesc};
use bounce_shader::TextureDim;

/// Refuses a plan with a texture beyond the device's limit before anything is allocated, naming
/// the logical textures that would live in it.
pub fn check_sizes(gpu: &Gpu, graph: &Graph, plan: &Plan) -> Result<(), GpuError> {
    let limit = gpu.max_texture_side();
    for p in &plan.physical {
        if p.desc.width > limit || p.desc.height > limit {
            let names: Vec<&str> = p
                .residents
                .iter()
                .map(|&r| graph.resources[r].name.as_str())
                .collect();
            return Err(GpuError::TooLarge {
                resource: names.join(", "),
                width: p.desc.width,
                height: p.desc.height,
                limit,
            });
        }
    }
    Ok(())
}

/// Creates one texture of `desc` with `usage`, in its own error scope so that a refusal (most
/// often memory: a map the device accepts by size but cannot hold) names it. `names` are the
/// logical textures that will live in it, for labels and errors.
pub fn allocate_texture(
    gpu: &Gpu,
    desc: &TextureDesc,
    usage: wgpu::TextureUsages,
    names: &str,
) -> Result<wgpu::Texture, GpuError> {
    let limit = gpu.max_texture_side();
    if desc.width > limit || desc.height > limit {
        return Err(GpuError::TooLarge {
            resource: names.to_owned(),
            width: desc.width,
            height: desc.height,
            limit,
        });
    }
    let context = format!(
        "allocating texture `{names}` ({}x{} {:?}, {})",
        desc.width,
        desc.height,
        desc.format,
        format_bytes(desc.bytes()),
    );
    gpu.scoped(&context, || {
        gpu.device.create_texture(&wgpu::TextureDescriptor {
            label: Some(names),
            size: wgpu::Extent3d {
                width: desc.width,
                height: desc.height,
                depth_or_array_layers: desc.layers.max(1),
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: formats::texture_format(desc.format),
            usage,
            view_formats: &[],
        })
    })
}

/// The views of one physical texture: the whole of it, and for a cube its cube view and one
/// view per layer (the render targets of the six faces).
#[derive(Clone)]
pub struct TextureViews {
    pub whole: wgpu::TextureView,
    pub cube: Option<wgpu::TextureView>,
    pub layers: Vec<wgpu::TextureView>,
}

impl TextureViews {
    pub fn new(texture: &wgpu::Texture, layers: u32) -> TextureViews {
        let whole = texture.create_view(&Default::default());
        if layers <= 1 {
            return TextureViews {
                whole,
                cube: None,
                layers: Vec::new(),
            };
        }
        let cube = texture.create_view(&wgpu::TextureViewDescriptor {
            dimension: Some(wgpu::TextureViewDimension::Cube),
            ..Default::default()
        });
        let layers = (0..layers)
            .map(|layer| {
                texture.create_view(&wgpu::TextureViewDescriptor {
                    dimension: Some(wgpu::TextureViewDimension::D2),
                    base_array_layer: layer,
                    array_layer_count: Some(1),
                    ..Default::default()
                })
            })
            .collect();
        TextureViews {
            whole,
            cube: Some(cube),
            layers,
        }
    }

    /// Layer `i`'s view; the whole texture if it has no layers.
    pub fn layer(&self, i: usize) -> &wgpu::TextureView {
        self.layers.get(i).unwrap_or(&self.whole)
    }

    /// The view a shader binding of this dimension takes (the checks made sure they match).
    pub fn for_binding(&self, dim: TextureDim) -> &wgpu::TextureView {
        match (dim, &self.cube) {
            (TextureDim::Cube, Some(cube)) => cube,
            _ => &self.whole,
        }
    }
}
