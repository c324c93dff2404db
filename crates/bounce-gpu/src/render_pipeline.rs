//! The render pipelines of raster passes and of their partial clears (split from
//! `pipelines.rs`, which prepares each pass).

use crate::cache::{Inner, RenderKey};
use crate::pipelines::VertexSlots;
use crate::{Gpu, GpuError};
use bounce_graph::graph::ResourceKind;
use bounce_graph::plan::Target;
use bounce_graph::{Graph, Plan};
use bounce_shader::contract::INSTANCE_ATTRIBUTES;

/// The partial clear of a raster pass's targets: `None` unless it clears every target (and
/// its depth) on load, to values a shader writes exactly as the clear does, in formats a
/// float-writing fragment stage can fill.
pub(crate) fn partial_clear(
    gpu: &Gpu,
    cache: &mut Inner,
    graph: &Graph,
    plan: &Plan,
    targets: &[Target],
    depth: Option<Target>,
    pass: &RenderKey,
) -> Result<Option<wgpu::RenderPipeline>, GpuError> {
    if !targets.iter().chain(depth.iter()).all(|t| t.clear) {
        return Ok(None);
    }
    let mut values = Vec::with_capacity(targets.len());
    for (t, format) in targets.iter().zip(&pass.colour_formats) {
        let float = matches!(
            format.sample_type(None, None),
            Some(wgpu::TextureSampleType::Float { .. })
        );
        if !float || plan.texture(t.resource).is_none() {
            return Ok(None);
        }
        let clear = match &graph.resources[t.resource].kind {
            ResourceKind::Texture { clear: Some(c), .. } => *c,
            _ => [0.0; 4],
        };
        let normalised = !matches!(
            format,
            wgpu::TextureFormat::R16Float
                | wgpu::TextureFormat::Rg16Float
                | wgpu::TextureFormat::Rgba16Float
                | wgpu::TextureFormat::R32Float
                | wgpu::TextureFormat::Rg32Float
                | wgpu::TextureFormat::Rgba32Float
                | wgpu::TextureFormat::Rg11b10Ufloat
        );
        values.push((clear, normalised));
    }
    let Some(source) = crate::partial::clear_source(&values) else {
        return Ok(None);
    };
    let (module_id, module) = cache.module(gpu, &source, "partial clear")?;
    let layout = cache.empty_pipeline_layout(gpu);
    let key = RenderKey {
        module: module_id,
        layout: layout.0,
        vertex: "partial_clear_vs".into(),
        fragment: (!targets.is_empty()).then(|| "partial_clear_fs".into()),
        vertex_inputs: Vec::new(),
        colour_formats: pass.colour_formats.clone(),
        depth: pass.depth,
    };
    let pipeline = cache.render_pipeline(key.clone(), || {
        gpu.scoped("creating a partial clear", || {
            create_pipeline(gpu, "partial clear", &key, &layout.1, &module, true)
        })
    })?;
    Ok(Some(pipeline))
}

/// The mesh's attributes one buffer each, in location order, then the instance buffer.
pub(crate) fn vertex_slots(inputs: &[(u32, bool)]) -> VertexSlots {
    let mesh: Vec<usize> = inputs
        .iter()
        .filter(|(l, _)| *l < INSTANCE_ATTRIBUTES.start)
        .map(|(l, _)| *l as usize)
        .collect();
    let instance = inputs
        .iter()
        .any(|(l, _)| INSTANCE_ATTRIBUTES.contains(l))
        .then_some(mesh.len() as u32);
    VertexSlots { mesh, instance }
}

pub(crate) fn create_render_pipeline(
    gpu: &Gpu,
    name: &str,
    key: &RenderKey,
    layout: &wgpu::PipelineLayout,
    module: &wgpu::ShaderModule,
) -> wgpu::RenderPipeline {
    create_pipeline(gpu, name, key, layout, module, false)
}

/// `overwrite`: depth is written whatever is there (the partial clear), not tested.
fn create_pipeline(
    gpu: &Gpu,
    name: &str,
    key: &RenderKey,
    layout: &wgpu::PipelineLayout,
    module: &wgpu::ShaderModule,
    overwrite: bool,
) -> wgpu::RenderPipeline {
    let (mesh_attributes, instance_attributes) = vertex_attributes(&key.vertex_inputs);
    let buffers = vertex_buffers(key, &mesh_attributes, &instance_attributes);
    let colour_targets: Vec<Option<wgpu::ColorTargetState>> = key
        .colour_formats
        .iter()
        .map(|&format| {
            Some(wgpu::ColorTargetState {
                format,
                blend: None,
                write_mask: wgpu::ColorWrites::ALL,
            })
        })
        .collect();
    gpu.device
        .create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some(name),
            layout: Some(layout),
            vertex: wgpu::VertexState {
                module,
                entry_point: Some(&key.vertex),
                compilation_options: Default::default(),
                buffers: &buffers,
            },
            primitive: wgpu::PrimitiveState {
                topology: wgpu::PrimitiveTopology::TriangleList,
                // Two-sided: shaders face normals towards the viewer or the light.
                cull_mode: None,
                ..Default::default()
            },
            depth_stencil: key.depth.then(|| wgpu::DepthStencilState {
                format: wgpu::TextureFormat::Depth32Float,
                depth_write_enabled: Some(true),
                depth_compare: Some(if overwrite {
                    wgpu::CompareFunction::Always
                } else {
                    wgpu::CompareFunction::Less
                }),
                stencil: Default::default(),
                bias: Default::default(),
            }),
            multisample: Default::default(),
            fragment: key.fragment.as_ref().map(|entry| wgpu::FragmentState {
                module,
                entry_point: Some(entry),
                compilation_options: Default::default(),
                targets: &colour_targets,
            }),
            multiview_mask: None,
            cache: None,
        })
}

/// The mesh's attributes, one buffer each (they are separate arrays in the mesh), then every
/// instance location the shader reads from the one instance buffer, at its column's offset.
fn vertex_attributes(
    inputs: &[(u32, bool)],
) -> (Vec<[wgpu::VertexAttribute; 1]>, Vec<wgpu::VertexAttribute>) {
    let mesh = inputs
        .iter()
        .filter(|(l, _)| *l < INSTANCE_ATTRIBUTES.start)
        .map(|&(location, two)| {
            [wgpu::VertexAttribute {
                format: if two {
                    wgpu::VertexFormat::Float32x2
                } else {
                    wgpu::VertexFormat::Float32x3
                },
                offset: 0,
                shader_location: location,
            }]
        })
        .collect();
    let instance = inputs
        .iter()
        .filter(|(l, _)| INSTANCE_ATTRIBUTES.contains(l))
        .map(|&(location, _)| wgpu::VertexAttribute {
            format: wgpu::VertexFormat::Float32x4,
            offset: u64::from(location - INSTANCE_ATTRIBUTES.start) * 16,
            shader_location: location,
        })
        .collect();
    (mesh, instance)
}

/// The vertex buffer layouts of `vertex_attributes`: one per mesh attribute, then the instance
/// buffer if the shader reads it.
fn vertex_buffers<'a>(
    key: &RenderKey,
    mesh_attributes: &'a [[wgpu::VertexAttribute; 1]],
    instance_attributes: &'a [wgpu::VertexAttribute],
) -> Vec<Option<wgpu::VertexBufferLayout<'a>>> {
    let mut buffers: Vec<Option<wgpu::VertexBufferLayout>> = key
        .vertex_inputs
        .iter()
        .filter(|(l, _)| *l < INSTANCE_ATTRIBUTES.start)
        .zip(mesh_attributes)
        .map(|(&(_, two), attrs)| {
            Some(wgpu::VertexBufferLayout {
                array_stride: if two { 8 } else { 12 },
                step_mode: wgpu::VertexStepMode::Vertex,
                attributes: attrs,
            })
        })
        .collect();
    if vertex_slots(&key.vertex_inputs).instance.is_some() {
        buffers.push(Some(wgpu::VertexBufferLayout {
            array_stride: crate::objects::INSTANCE_STRIDE,
            step_mode: wgpu::VertexStepMode::Instance,
            attributes: instance_attributes,
        }));
    }
    buffers
}
