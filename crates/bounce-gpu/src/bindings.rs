//! Group 0 of a pass: its layout from naga's reflection and the plan, its uniform buffers, and
//! its bind groups (one per cube face for a point light's raster passes).

use crate::allocate::TextureViews;
use crate::cache::Inner;
use crate::frame::LightSlot;
use crate::layout::layout_entry;
use crate::{Gpu, GpuError};
use bounce_graph::graph::{BindTarget, PassKind, PassNode, ResourceKind};
use bounce_graph::plan::{BoundResource, PlannedBinding};
use bounce_graph::{Builtin, Filter, Graph, IdVec, PhysicalId, Plan, ResourceId};
use bounce_shader::{BindingKind, Member, Shader, TextureDim};

/// Where a uniform block's values come from.
pub(crate) enum UniformSource {
    Params(Vec<String>),
    Builtin(Builtin, LightSlot),
}

/// One uniform buffer of a step, written member by member each frame it runs.
pub(crate) struct UniformSlot {
    pub buffer: wgpu::Buffer,
    pub size: u32,
    pub members: Vec<Member>,
    pub source: UniformSource,
}

enum BindingSource {
    View(PhysicalId, TextureDim),
    /// A cube written through a 2D storage binding: face `f`'s bind group takes layer `f`.
    FaceView(PhysicalId),
    /// Looked up by binding in [`Group0::filters`].
    Sampler,
    Uniform {
        size: u32,
        members: Vec<Member>,
        source: UniformSource,
    },
    /// The scene's BVH buffer.
    SceneBvh,
}

/// Group 0 of one pass, before any GPU object exists.
pub(crate) struct Group0 {
    pub entries: Vec<wgpu::BindGroupLayoutEntry>,
    sources: Vec<(u32, BindingSource)>,
    /// The textures it reads, in binding order (what its outputs depend on).
    pub reads: Vec<ResourceId>,
    /// Its samplers by binding (part of what its outputs depend on).
    pub filters: Vec<(u32, Filter)>,
    /// Whether it binds the scene's BVH (its outputs depend on the geometry).
    pub binds_scene: bool,
    /// Whether it writes a cube through a 2D storage binding: it runs once per face.
    pub writes_faces: bool,
}

/// The layout entries and sources of a pass's group 0, in reflection order.
// Whole: one loop turning each of the shader's bindings into its layout entry and source.
pub(crate) fn group0(
    graph: &Graph,
    plan: &Plan,
    node: &PassNode,
    bindings: &[PlannedBinding],
    shader: &Shader,
) -> Result<Group0, GpuError> {
    let visibility = match node.kind {
        PassKind::Compute { .. } => wgpu::ShaderStages::COMPUTE,
        _ => wgpu::ShaderStages::VERTEX_FRAGMENT,
    };
    let texture_format = |r: &BoundResource| match r {
        BoundResource::Texture { resource, .. } => plan.texture(*resource).map(|t| t.desc.format),
        _ => None,
    };
    let mut group = Group0 {
        entries: Vec::new(),
        sources: Vec::new(),
        reads: Vec::new(),
        filters: Vec::new(),
        binds_scene: false,
        writes_faces: false,
    };
    let entries = node.kind.entry_points();
    // What the entry points use: a binding the pipeline makes for another entry of the module
    // is left out of this pass's layout.
    for b in shader
        .bindings
        .iter()
        .filter(|b| b.group == 0 && b.used_by_any(&entries))
    {
        let Some(planned) = bindings.iter().find(|pb| pb.variable == b.name) else {
            return Err(GpuError::Input(format!(
                "pass `{}`: shader variable `{}` has no binding (the shader check should have said so)",
                node.name, b.name
            )));
        };
        let Some(entry) = layout_entry(
            b,
            &planned.resource,
            texture_format(&planned.resource),
            visibility,
        ) else {
            return Err(GpuError::Input(format!(
                "pass `{}`: `{}` cannot be bound to its resource",
                node.name, b.name
            )));
        };
        group.entries.push(entry);
        let source = match (&planned.resource, &b.kind) {
            (
                BoundResource::Texture {
                    physical,
                    resource,
                    written,
                },
                kind,
            ) => {
                if !written {
                    group.reads.push(*resource);
                }
                let cube = plan.physical[*physical].desc.layers > 1;
                match kind {
                    BindingKind::StorageTexture { arrayed: false, .. } if cube => {
                        group.writes_faces = true;
                        BindingSource::FaceView(*physical)
                    }
                    BindingKind::Texture { dim, .. } => BindingSource::View(*physical, *dim),
                    _ => BindingSource::View(*physical, TextureDim::D2),
                }
            }
            (BoundResource::Sampler(f), _) => {
                group.filters.push((b.binding, *f));
                BindingSource::Sampler
            }
            (BoundResource::SceneBvh, _) => {
                group.binds_scene = true;
                BindingSource::SceneBvh
            }
            (resource, BindingKind::Uniform { members, size }) => BindingSource::Uniform {
                size: *size,
                members: members.clone(),
                source: uniform_source(graph, node, &b.name, resource),
            },
            _ => {
                return Err(GpuError::Input(format!(
                    "pass `{}`: `{}` is a uniform bound to a non-uniform resource",
                    node.name, b.name
                )));
            }
        };
        group.sources.push((b.binding, source));
    }
    Ok(group)
}

/// Where a uniform block bound to `resource` takes its values: a builtin (of the light the
/// block's resource belongs to) or a parameter block.
fn uniform_source(
    graph: &Graph,
    node: &PassNode,
    variable: &str,
    resource: &BoundResource,
) -> UniformSource {
    match resource {
        BoundResource::Builtin(builtin) => {
            // The block's resource tells whose light it is.
            let light = node.bindings.iter().find_map(|nb| match nb.target {
                BindTarget::Resource(r) if nb.variable == variable => graph.resources[r].light,
                _ => None,
            });
            UniformSource::Builtin(*builtin, LightSlot { light, face: None })
        }
        BoundResource::Uniform(r) => match &graph.resources[*r].kind {
            ResourceKind::Uniform { params } => UniformSource::Params(params.clone()),
            _ => UniformSource::Params(Vec::new()),
        },
        _ => UniformSource::Params(Vec::new()),
    }
}

/// The pass's uniform buffers and bind groups: `faces` of each (one per cube face, each face
/// with its own Light blocks), or none for an empty group.
// Whole: one loop per face that fills that face's uniform buffers and entries together.
#[allow(clippy::too_many_arguments)]
pub(crate) fn bind_groups(
    gpu: &Gpu,
    cache: &mut Inner,
    name: &str,
    group: &Group0,
    layout: &wgpu::BindGroupLayout,
    faces: usize,
    views: &IdVec<PhysicalId, TextureViews>,
    bvh: Option<&wgpu::Buffer>,
) -> (Vec<Option<wgpu::BindGroup>>, Vec<UniformSlot>) {
    let mut slots: Vec<UniformSlot> = Vec::new();
    let mut bind_groups = Vec::with_capacity(faces);
    for face in 0..faces {
        let mut entries: Vec<wgpu::BindGroupEntry> = Vec::with_capacity(group.sources.len());
        let mut buffers: Vec<(u32, usize)> = Vec::new();
        for (binding, source) in &group.sources {
            let BindingSource::Uniform {
                size,
                members,
                source,
            } = source
            else {
                continue;
            };
            let source = match source {
                UniformSource::Builtin(b, light) => UniformSource::Builtin(
                    *b,
                    LightSlot {
                        face: (faces > 1).then_some(face),
                        ..*light
                    },
                ),
                UniformSource::Params(p) => UniformSource::Params(p.clone()),
            };
            let buffer = gpu.device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(&format!("{name}.{binding} face {face}")),
                size: u64::from(*size).max(16),
                usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            });
            buffers.push((*binding, slots.len()));
            slots.push(UniformSlot {
                buffer,
                size: *size,
                members: members.clone(),
                source,
            });
        }
        let samplers: Vec<(u32, wgpu::Sampler)> = group
            .filters
            .iter()
            .map(|&(binding, f)| (binding, cache.sampler(gpu, f)))
            .collect();
        if group.entries.is_empty() {
            bind_groups.push(None);
            continue;
        }
        for (binding, source) in &group.sources {
            let resource = match source {
                BindingSource::View(p, dim) => match views.get(*p) {
                    Some(v) => wgpu::BindingResource::TextureView(v.for_binding(*dim)),
                    None => continue,
                },
                BindingSource::FaceView(p) => match views.get(*p) {
                    Some(v) => wgpu::BindingResource::TextureView(v.layer(face)),
                    None => continue,
                },
                BindingSource::Sampler => match samplers.iter().find(|(b, _)| b == binding) {
                    Some((_, s)) => wgpu::BindingResource::Sampler(s),
                    None => continue,
                },
                BindingSource::Uniform { .. } => match buffers.iter().find(|(b, _)| b == binding) {
                    Some(&(_, i)) => slots[i].buffer.as_entire_binding(),
                    None => continue,
                },
                // Given whenever the group binds it (prepare_pass).
                BindingSource::SceneBvh => match bvh {
                    Some(b) => b.as_entire_binding(),
                    None => continue,
                },
            };
            entries.push(wgpu::BindGroupEntry {
                binding: *binding,
                resource,
            });
        }
        bind_groups.push(Some(gpu.device.create_bind_group(
            &wgpu::BindGroupDescriptor {
                label: Some(name),
                layout,
                entries: &entries,
            },
        )));
    }
    (bind_groups, slots)
}
