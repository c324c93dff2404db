//! A planned pass made ready to encode: its bind groups and its pipeline, taken from the
//! [`GpuCache`](crate::GpuCache) when an earlier plan made the same one.

use crate::allocate::TextureViews;
use crate::bindings::{UniformSlot, bind_groups, group0};
use crate::cache::{ComputeKey, Inner, RenderKey};
use crate::scene_bvh::SceneBvh;
use crate::{Gpu, GpuError, formats};
use bounce_graph::graph::PassKind;
use bounce_graph::plan::{PlannedDispatch, PlannedStep};
use bounce_graph::{Graph, IdVec, PhysicalId, Plan, RasterView, ResourceId};
use bounce_shader::contract::{INSTANCE_ATTRIBUTES, PREVIOUS_MODEL_ATTRIBUTES};
use bounce_shader::{FieldType, Shader};
use std::collections::hash_map::DefaultHasher;
use std::hash::{Hash, Hasher};
use std::sync::OnceLock;

/// Which vertex buffer slot takes what, for a pass that draws the scene.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct VertexSlots {
    /// The mesh attribute (by location: position, normal, uv) bound at each of the first slots.
    pub mesh: Vec<usize>,
    /// The slot of the instance buffer, after the mesh's, if the shader reads the instance.
    pub instance: Option<u32>,
}

/// What a pass's outputs depend on of the objects.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub(crate) struct GeometryUse {
    /// It draws the objects its view sees (a raster pass).
    pub draws: bool,
    /// Its vertex stage reads the previous frame's model matrices (motion).
    pub previous: bool,
    /// It binds the BVH of every object's triangles.
    pub bvh: bool,
}

impl GeometryUse {
    pub fn any(&self) -> bool {
        self.draws || self.bvh
    }
}

pub(crate) enum Prepared {
    Render {
        pipeline: wgpu::RenderPipeline,
        /// One per face: a point light's raster passes render the six layers of their targets,
        /// each with its own Light block.
        bind_groups: Vec<Option<wgpu::BindGroup>>,
        /// What each vertex buffer slot takes; `None` for fullscreen passes.
        geometry: Option<VertexSlots>,
        /// For a pass that draws the objects into targets it clears: the pipeline that clears a
        /// region of them by drawing ([`crate::partial`]); `None` where that cannot be exact.
        partial_clear: Option<wgpu::RenderPipeline>,
        material: bool,
    },
    Compute {
        pipeline: wgpu::ComputePipeline,
        /// One per face for a pass that writes a cube's faces (see `prepare_pass`), else one.
        bind_groups: Vec<Option<wgpu::BindGroup>>,
        workgroups: [u32; 3],
    },
    Clear,
}

/// A prepared pass and what its outputs depend on besides uniforms and inputs.
pub(crate) struct PreparedPass {
    pub prepared: Prepared,
    pub slots: Vec<UniformSlot>,
    /// Hash of its pipeline, targets, dispatch, samplers and (if it draws) the scene's contents.
    pub fixed: u64,
    pub reads: Vec<ResourceId>,
    /// What its outputs depend on of the objects.
    pub geometry: GeometryUse,
}

/// `scene_key` names the scene's contents: the outputs of a pass that rasterises the scene or
/// binds its BVH depend on them. `bvh` is created (for `triangles` triangles) by the first pass
/// that binds it.
#[allow(clippy::too_many_arguments)]
pub(crate) fn prepare_pass(
    gpu: &Gpu,
    cache: &mut Inner,
    graph: &Graph,
    plan: &Plan,
    step: &PlannedStep,
    shader: &Shader,
    views: &IdVec<PhysicalId, TextureViews>,
    (scene_key, bvh, triangles): (u64, &OnceLock<SceneBvh>, usize),
) -> Result<PreparedPass, GpuError> {
    let PlannedStep::Pass {
        pass,
        targets,
        depth,
        bindings,
        dispatch,
    } = step
    else {
        return Ok(PreparedPass {
            prepared: Prepared::Clear,
            slots: Vec::new(),
            fixed: 0,
            reads: Vec::new(),
            geometry: GeometryUse::default(),
        });
    };
    let node = &graph.passes[*pass];
    let group = group0(graph, plan, node, bindings, shader)?;
    // A point light's raster passes, and a compute pass that writes a cube through a 2D storage
    // binding (one face per dispatch: OpenGL cannot store to a cube map as a 2D array), run once
    // per face with the face's layer views and Light block.
    let faces = match node.kind {
        PassKind::Raster {
            view: RasterView::Light(kind),
            ..
        } => kind.faces() as usize,
        PassKind::Compute { .. } if group.writes_faces => 6,
        _ => 1,
    };
    let layout0 = cache.bind_group_layout(gpu, &group.entries)?;
    let bvh = group
        .binds_scene
        .then(|| &bvh.get_or_init(|| SceneBvh::new(gpu, triangles)).buffer);
    let (bind_groups, slots) = bind_groups(
        gpu, cache, &node.name, &group, &layout0.1, faces, views, bvh,
    );
    let material = shader
        .bindings
        .iter()
        .any(|b| b.group == bounce_shader::contract::MATERIAL_GROUP);
    let layout = cache.pipeline_layout(gpu, &layout0, material)?;
    let label = shader.path.display().to_string();
    let (module_id, module) = cache.module(gpu, &shader.source, &label)?;

    // What the outputs depend on, beyond uniforms and inputs (module ids are cache-local, so the
    // source itself is hashed: a recreated module of the same source keeps the outputs valid).
    let mut fixed = DefaultHasher::new();
    shader.source.hash(&mut fixed);
    group.entries.hash(&mut fixed);
    group.filters.hash(&mut fixed);
    (faces, material).hash(&mut fixed);
    if group.binds_scene {
        scene_key.hash(&mut fixed);
    }
    for t in targets.iter().chain(depth.iter()) {
        let desc = plan.texture(t.resource).map(|t| t.desc);
        (desc, t.clear).hash(&mut fixed);
        if let bounce_graph::graph::ResourceKind::Texture { clear: Some(c), .. } =
            &graph.resources[t.resource].kind
        {
            c.map(f64::to_bits).hash(&mut fixed);
        }
    }

    // Whether the vertex stage reads last frame's model matrices (set for raster passes below).
    let mut previous = false;
    let prepared = match (&node.kind, dispatch) {
        (PassKind::Compute { entry, .. }, Some(dispatch)) => {
            let size = shader.workgroup_size(entry).unwrap_or([1, 1, 1]);
            let workgroups = match *dispatch {
                // Per face, the faces are the dispatches.
                PlannedDispatch::Texels(w, h, layers) => [
                    w.div_ceil(size[0].max(1)),
                    h.div_ceil(size[1].max(1)),
                    if faces > 1 {
                        1
                    } else {
                        layers.div_ceil(size[2].max(1))
                    },
                ],
                PlannedDispatch::Workgroups(x, y, z) => [x, y, z],
            };
            (entry, workgroups).hash(&mut fixed);
            let key = ComputeKey {
                module: module_id,
                layout: layout.0,
                entry: entry.clone(),
            };
            let pipeline = cache.compute_pipeline(key, || {
                gpu.scoped(&format!("creating pass `{}`", node.name), || {
                    gpu.device
                        .create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                            label: Some(&node.name),
                            layout: Some(&layout.1),
                            module: &module,
                            entry_point: Some(entry),
                            compilation_options: Default::default(),
                            cache: None,
                        })
                })
            })?;
            Prepared::Compute {
                pipeline,
                bind_groups,
                workgroups,
            }
        }
        (
            PassKind::Raster {
                vertex, fragment, ..
            }
            | PassKind::Fullscreen { vertex, fragment },
            _,
        ) => {
            let geometry = matches!(node.kind, PassKind::Raster { .. });
            let inputs = if geometry {
                shader.vertex_inputs(vertex)
            } else {
                Vec::new()
            };
            previous = inputs
                .iter()
                .any(|(l, _)| PREVIOUS_MODEL_ATTRIBUTES.contains(l));
            let colour_formats: Vec<wgpu::TextureFormat> = targets
                .iter()
                .map(|t| {
                    plan.texture(t.resource)
                        .map(|t| formats::texture_format(t.desc.format))
                        .unwrap_or(wgpu::TextureFormat::Rgba8Unorm)
                })
                .collect();
            let fragment = shader.entry_point(fragment).is_some().then_some(fragment);
            let key = RenderKey {
                module: module_id,
                layout: layout.0,
                vertex: vertex.clone(),
                fragment: fragment.cloned(),
                vertex_inputs: inputs
                    .iter()
                    .map(|(location, ty)| (*location, *ty == FieldType::Vec2))
                    .collect(),
                colour_formats,
                depth: depth.is_some(),
            };
            (
                &key.vertex,
                &key.fragment,
                &key.vertex_inputs,
                &key.colour_formats,
                key.depth,
            )
                .hash(&mut fixed);
            if geometry {
                scene_key.hash(&mut fixed);
            }
            let pipeline = cache.render_pipeline(key.clone(), || {
                gpu.scoped(&format!("creating pass `{}`", node.name), || {
                    create_render_pipeline(gpu, &node.name, &key, &layout.1, &module)
                })
            })?;
            let partial_clear = if geometry {
                partial_clear(gpu, cache, graph, plan, targets, *depth, &key)?
            } else {
                None
            };
            Prepared::Render {
                pipeline,
                bind_groups,
                geometry: geometry.then(|| vertex_slots(&key.vertex_inputs)),
                partial_clear,
                material,
            }
        }
        (PassKind::Compute { .. }, None) => {
            return Err(GpuError::Input(format!(
                "compute pass `{}` has no dispatch size",
                node.name
            )));
        }
    };
    let draws = matches!(node.kind, PassKind::Raster { .. });
    Ok(PreparedPass {
        prepared,
        slots,
        fixed: fixed.finish(),
        reads: group.reads,
        geometry: GeometryUse {
            draws,
            previous,
            bvh: group.binds_scene,
        },
    })
}

/// The partial clear of a raster pass's targets: `None` unless it clears every target (and
/// its depth) on load, to values a shader writes exactly as the clear does, in formats a
/// float-writing fragment stage can fill.
fn partial_clear(
    gpu: &Gpu,
    cache: &mut Inner,
    graph: &Graph,
    plan: &Plan,
    targets: &[bounce_graph::plan::Target],
    depth: Option<bounce_graph::plan::Target>,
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
            bounce_graph::graph::ResourceKind::Texture { clear: Some(c), .. } => *c,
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
fn vertex_slots(inputs: &[(u32, bool)]) -> VertexSlots {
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

fn create_render_pipeline(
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
    // The mesh's attributes, one buffer each (they are separate arrays in the mesh), then every
    // instance location the shader reads from the one instance buffer, at its column's offset.
    let slots = vertex_slots(&key.vertex_inputs);
    let mesh_attributes: Vec<[wgpu::VertexAttribute; 1]> = key
        .vertex_inputs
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
    let instance_attributes: Vec<wgpu::VertexAttribute> = key
        .vertex_inputs
        .iter()
        .filter(|(l, _)| INSTANCE_ATTRIBUTES.contains(l))
        .map(|&(location, _)| wgpu::VertexAttribute {
            format: wgpu::VertexFormat::Float32x4,
            offset: u64::from(location - INSTANCE_ATTRIBUTES.start) * 16,
            shader_location: location,
        })
        .collect();
    let mut buffers: Vec<Option<wgpu::VertexBufferLayout>> = key
        .vertex_inputs
        .iter()
        .filter(|(l, _)| *l < INSTANCE_ATTRIBUTES.start)
        .zip(&mesh_attributes)
        .map(|(&(_, two), attrs)| {
            Some(wgpu::VertexBufferLayout {
                array_stride: if two { 8 } else { 12 },
                step_mode: wgpu::VertexStepMode::Vertex,
                attributes: attrs,
            })
        })
        .collect();
    if slots.instance.is_some() {
        buffers.push(Some(wgpu::VertexBufferLayout {
            array_stride: crate::objects::INSTANCE_STRIDE,
            step_mode: wgpu::VertexStepMode::Instance,
            attributes: &instance_attributes,
        }));
    }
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
