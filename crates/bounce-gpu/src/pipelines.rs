//! A planned pass made ready to encode: its bind groups and its pipeline, taken from the
//! [`GpuCache`](crate::GpuCache) when an earlier plan made the same one.

use crate::allocate::TextureViews;
use crate::bindings::{Group0, UniformSlot, bind_groups, group0};
use crate::cache::{ComputeKey, Inner, RenderKey};
use crate::frame_facts::{FrameFacts, Specialised};
use crate::render_pipeline::{create_render_pipeline, partial_clear, vertex_slots};
use crate::scene_bvh::SceneBvh;
use crate::{Gpu, GpuError, formats};
use bounce_graph::graph::{PassKind, PassNode, ResourceKind};
use bounce_graph::plan::{PlannedDispatch, PlannedStep, Target};
use bounce_graph::{Graph, IdVec, PhysicalId, Plan, RasterView, ResourceId};
use bounce_shader::contract::PREVIOUS_MODEL_ATTRIBUTES;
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
        /// One per combination of the frame facts its shader declares ([`crate::frame_facts`]).
        pipelines: Specialised,
        /// One per face for a pass that writes a cube's faces (see `prepare_pass`), else one.
        bind_groups: Vec<Option<wgpu::BindGroup>>,
        workgroups: [u32; 3],
    },
    Clear,
    /// Runs on the CPU between GPU passes ([`crate::host`]).
    Host(Box<crate::host::HostStep>),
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
/// that binds it. `masked`: the scene has a masked material, so a depth-only raster pass runs
/// its fragment stage (else it is left out: the stage only cuts out masks).
// Whole: the pass's group, layouts and module, each made from the last, then its pipeline.
#[allow(clippy::too_many_arguments)]
pub(crate) fn prepare_pass(
    gpu: &Gpu,
    cache: &mut Inner,
    graph: &Graph,
    plan: &Plan,
    step: &PlannedStep,
    shader: &Shader,
    views: &IdVec<PhysicalId, TextureViews>,
    (scene_key, bvh, triangles, masked): (u64, &OnceLock<SceneBvh>, usize, bool),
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
    let faces = pass_faces(node, &group);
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
    let cx = PassContext {
        gpu,
        graph,
        plan,
        node,
        shader,
        module_id,
        module,
        layout,
        material,
        scene_key,
        masked,
    };
    let mut fixed = fixed_hash(&cx, &group, faces, targets, depth.as_ref());
    // Whether the vertex stage reads last frame's model matrices (raster passes only).
    let (prepared, previous) = match (&node.kind, dispatch) {
        (PassKind::Compute { entry, .. }, Some(dispatch)) => {
            let workgroups = workgroups(shader, entry, *dispatch, faces);
            let prepared = prepare_compute(&cx, cache, entry, workgroups, bind_groups, &mut fixed)?;
            (prepared, false)
        }
        (
            PassKind::Raster {
                vertex, fragment, ..
            }
            | PassKind::Fullscreen { vertex, fragment },
            _,
        ) => prepare_raster(
            &cx,
            cache,
            (vertex, fragment),
            targets,
            *depth,
            bind_groups,
            &mut fixed,
        )?,
        (PassKind::Host { .. }, _) => {
            return Err(GpuError::Input(format!(
                "host pass `{}` has no shader to prepare",
                node.name
            )));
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

/// What a pass's pipeline is made from, shared by its compute and raster preparations.
struct PassContext<'a> {
    gpu: &'a Gpu,
    graph: &'a Graph,
    plan: &'a Plan,
    node: &'a PassNode,
    shader: &'a Shader,
    module_id: u64,
    module: wgpu::ShaderModule,
    layout: (u64, wgpu::PipelineLayout),
    /// It binds the material group (group 1).
    material: bool,
    scene_key: u64,
    /// The scene has a masked material (see [`prepare_pass`]).
    masked: bool,
}

/// How many times the pass runs per frame: a point light's raster passes, and a compute pass
/// that writes a cube through a 2D storage binding (one face per dispatch: OpenGL cannot store
/// to a cube map as a 2D array), run once per face with the face's layer views and Light block.
fn pass_faces(node: &PassNode, group: &Group0) -> usize {
    match node.kind {
        PassKind::Raster {
            view: RasterView::Light(kind),
            ..
        } => kind.faces() as usize,
        PassKind::Compute { .. } if group.writes_faces => 6,
        _ => 1,
    }
}

/// What the outputs depend on, beyond uniforms and inputs: the shader's source (module ids are
/// cache-local, so a recreated module of the same source keeps the outputs valid), the group's
/// layout and samplers, the faces, the material, the scene where the pass binds it, and the
/// targets.
fn fixed_hash(
    cx: &PassContext,
    group: &Group0,
    faces: usize,
    targets: &[Target],
    depth: Option<&Target>,
) -> DefaultHasher {
    let mut fixed = DefaultHasher::new();
    cx.shader.source.hash(&mut fixed);
    group.entries.hash(&mut fixed);
    group.filters.hash(&mut fixed);
    (faces, cx.material).hash(&mut fixed);
    if group.binds_scene {
        cx.scene_key.hash(&mut fixed);
    }
    hash_targets(cx, targets, depth, &mut fixed);
    fixed
}

/// Hashes the size, format and clear of each target (the outputs depend on them).
fn hash_targets(
    cx: &PassContext,
    targets: &[Target],
    depth: Option<&Target>,
    fixed: &mut DefaultHasher,
) {
    for t in targets.iter().chain(depth) {
        let desc = cx.plan.texture(t.resource).map(|t| t.desc);
        (desc, t.clear).hash(fixed);
        if let ResourceKind::Texture { clear: Some(c), .. } = &cx.graph.resources[t.resource].kind {
            c.map(f64::to_bits).hash(fixed);
        }
    }
}

/// The workgroups of a compute dispatch; per face, the faces are the dispatches.
fn workgroups(shader: &Shader, entry: &str, dispatch: PlannedDispatch, faces: usize) -> [u32; 3] {
    let size = shader.workgroup_size(entry).unwrap_or([1, 1, 1]);
    match dispatch {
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
    }
}

fn prepare_compute(
    cx: &PassContext,
    cache: &mut Inner,
    entry: &String,
    workgroups: [u32; 3],
    bind_groups: Vec<Option<wgpu::BindGroup>>,
    fixed: &mut DefaultHasher,
) -> Result<Prepared, GpuError> {
    (entry, workgroups).hash(fixed);
    let mut variants = Vec::new();
    for facts in FrameFacts::variants(cx.shader, entry) {
        let pipeline = compute_variant(cx, cache, entry, facts)?;
        variants.push((facts, pipeline));
    }
    Ok(Prepared::Compute {
        pipelines: Specialised {
            declared: FrameFacts::declared_by(cx.shader, entry),
            variants,
        },
        bind_groups,
        workgroups,
    })
}

/// The pass's pipeline with the frame facts `facts` compiled in.
fn compute_variant(
    cx: &PassContext,
    cache: &mut Inner,
    entry: &str,
    facts: FrameFacts,
) -> Result<wgpu::ComputePipeline, GpuError> {
    let key = ComputeKey {
        module: cx.module_id,
        layout: cx.layout.0,
        entry: entry.to_owned(),
        facts,
    };
    let name = &cx.node.name;
    let constants = facts.constants(cx.shader);
    cache.compute_pipeline(key, || {
        cx.gpu.scoped(&format!("creating pass `{name}`"), || {
            cx.gpu
                .device
                .create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                    label: Some(name),
                    layout: Some(&cx.layout.1),
                    module: &cx.module,
                    entry_point: Some(entry),
                    compilation_options: wgpu::PipelineCompilationOptions {
                        constants: &constants,
                        ..Default::default()
                    },
                    cache: None,
                })
        })
    })
}

/// A raster or fullscreen pass's pipeline (and its partial clear), and whether its vertex stage
/// reads last frame's model matrices.
fn prepare_raster(
    cx: &PassContext,
    cache: &mut Inner,
    (vertex, fragment): (&String, &String),
    targets: &[Target],
    depth: Option<Target>,
    bind_groups: Vec<Option<wgpu::BindGroup>>,
    fixed: &mut DefaultHasher,
) -> Result<(Prepared, bool), GpuError> {
    let geometry = matches!(cx.node.kind, PassKind::Raster { .. });
    let inputs = if geometry {
        cx.shader.vertex_inputs(vertex)
    } else {
        Vec::new()
    };
    let previous = inputs
        .iter()
        .any(|(l, _)| PREVIOUS_MODEL_ATTRIBUTES.contains(l));
    let colour_formats: Vec<wgpu::TextureFormat> = targets
        .iter()
        .map(|t| {
            cx.plan
                .texture(t.resource)
                .map(|t| formats::texture_format(t.desc.format))
                .unwrap_or(wgpu::TextureFormat::Rgba8Unorm)
        })
        .collect();
    let fragment = cx
        .shader
        .entry_point(fragment)
        .is_some_and(|_| !targets.is_empty() || depth.is_none() || cx.masked)
        .then_some(fragment);
    let key = RenderKey {
        module: cx.module_id,
        layout: cx.layout.0,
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
        .hash(fixed);
    if geometry {
        cx.scene_key.hash(fixed);
    }
    let name = &cx.node.name;
    let pipeline = cache.render_pipeline(key.clone(), || {
        cx.gpu.scoped(&format!("creating pass `{name}`"), || {
            create_render_pipeline(cx.gpu, name, &key, &cx.layout.1, &cx.module)
        })
    })?;
    let partial_clear = if geometry {
        partial_clear(cx.gpu, cache, cx.graph, cx.plan, targets, depth, &key)?
    } else {
        None
    };
    let prepared = Prepared::Render {
        pipeline,
        bind_groups,
        geometry: geometry.then(|| vertex_slots(&key.vertex_inputs)),
        partial_clear,
        material: cx.material,
    };
    Ok((prepared, previous))
}
