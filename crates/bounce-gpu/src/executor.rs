//! Realises a compiled plan on the device and runs it frame after frame.
//!
//! Textures, pipelines, bind groups and uniform buffers are made once per plan; a frame only
//! writes uniforms and encodes, in plan order, the steps whose dependencies changed
//! ([`crate::change`]).

use crate::change::{ChangeState, close_over};
use crate::frame::{FrameInputs, FrameSizes, LightSlot, builtin_value};
use crate::geometry::SceneBuffers;
use crate::layout::layout_entry;
use crate::readback::{ImageF32, read_texture};
use crate::timing::Timestamps;
use crate::uniforms::{fill_block, parameter_value};
use crate::{Gpu, GpuError, formats};
use bounce_graph::graph::{BindTarget, PassKind, ResourceKind};
use bounce_graph::plan::{BoundResource, PlannedDispatch, PlannedStep, Target};
use bounce_graph::{Builtin, Filter, Graph, Plan, RasterView};
use bounce_scene::{Material, Mesh};
use bounce_shader::{BindingKind, FieldType, Member, PipelineShaders, Shader, TextureDim};
use std::collections::BTreeMap;
use std::sync::{Arc, Mutex, MutexGuard};

enum UniformSource {
    Params(Vec<String>),
    Builtin(Builtin, LightSlot),
}

struct UniformSlot {
    buffer: wgpu::Buffer,
    size: u32,
    members: Vec<Member>,
    source: UniformSource,
}

enum Prepared {
    Render {
        pipeline: wgpu::RenderPipeline,
        /// One per face: a point light's raster passes render the six layers of their targets,
        /// each with its own Light block.
        bind_groups: Vec<Option<wgpu::BindGroup>>,
        /// Scene attribute index bound at each vertex buffer slot; `None` for fullscreen passes.
        geometry: Option<Vec<usize>>,
        material: bool,
    },
    Compute {
        pipeline: wgpu::ComputePipeline,
        bind_group: Option<wgpu::BindGroup>,
        workgroups: [u32; 3],
    },
    Clear,
}

/// What one frame did.
#[derive(Debug, Clone, PartialEq)]
pub struct FrameReport {
    /// The steps executed, in order (passes, and `clear <resource>` steps).
    pub steps: Vec<String>,
    /// The steps of the plan not executed this frame (nothing they depend on changed), in order.
    pub skipped: Vec<String>,
    /// GPU milliseconds per executed step (aligned with `steps`), from timestamp queries; `None`
    /// without them.
    pub gpu_ms: Option<Vec<f64>>,
    /// Wall-clock milliseconds from submission to completion of the frame's commands.
    pub wall_ms: f64,
}

pub struct Renderer {
    graph: Arc<Graph>,
    plan: Plan,
    textures: Vec<wgpu::Texture>,
    views: Vec<TextureViews>,
    steps: Vec<Prepared>,
    uniforms: Vec<Vec<UniformSlot>>,
    scene: SceneBuffers,
    timestamps: Option<Timestamps>,
    sizes: FrameSizes,
    /// What ran with which uniforms, for change-driven frames. Behind a lock so that rendering
    /// stays `&self`: callers hold the renderer by reference while they read textures back.
    change: Mutex<ChangeState>,
}

impl Renderer {
    pub fn new(
        gpu: &Gpu,
        graph: Arc<Graph>,
        shaders: &PipelineShaders,
        plan: Plan,
        mesh: &Mesh,
        materials: &[Material],
    ) -> Result<Renderer, GpuError> {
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
        crate::support::check_plan(gpu, &graph, &plan)?;
        // One texture at a time, each in its own error scope, so that a refusal (most often
        // memory: a map the device accepts by size but cannot hold) names the texture.
        let mut textures = Vec::with_capacity(plan.physical.len());
        for (i, p) in plan.physical.iter().enumerate() {
            let names: Vec<&str> = p
                .residents
                .iter()
                .map(|&r| graph.resources[r].name.as_str())
                .collect();
            let context = format!(
                "allocating texture `{}` ({}x{} {:?}, {})",
                names.join(", "),
                p.desc.width,
                p.desc.height,
                p.desc.format,
                bounce_graph::plan::format_bytes(p.desc.bytes()),
            );
            let texture = gpu.scoped(&context, || {
                gpu.device.create_texture(&wgpu::TextureDescriptor {
                    label: Some(&format!("t{i} {}", names.join(", "))),
                    size: wgpu::Extent3d {
                        width: p.desc.width,
                        height: p.desc.height,
                        depth_or_array_layers: p.desc.layers.max(1),
                    },
                    mip_level_count: 1,
                    sample_count: 1,
                    dimension: wgpu::TextureDimension::D2,
                    format: formats::texture_format(p.desc.format),
                    usage: formats::texture_usage(p.usage),
                    view_formats: &[],
                })
            })?;
            textures.push(texture);
        }
        let views = gpu.scoped("creating the plan's texture views", || {
            textures
                .iter()
                .zip(&plan.physical)
                .map(|(t, p)| TextureViews::new(t, p.desc.layers))
                .collect::<Vec<TextureViews>>()
        })?;
        let scene = gpu.scoped("uploading the scene", || {
            SceneBuffers::new(gpu, mesh, materials)
        })?;
        let samplers = Samplers::new(gpu);

        let mut steps = Vec::new();
        let mut uniforms = Vec::new();
        for step in &plan.steps {
            match step {
                PlannedStep::Clear { .. } => {
                    steps.push(Prepared::Clear);
                    uniforms.push(Vec::new());
                }
                PlannedStep::Pass { pass, .. } => {
                    let name = &graph.passes[*pass].name;
                    let shader = &shaders.by_pass[*pass];
                    let (prepared, slots) =
                        gpu.scoped(&format!("creating pass `{name}`"), || {
                            prepare_pass(
                                gpu, &graph, &plan, step, shader, &views, &samplers, &scene,
                            )
                        })??;
                    steps.push(prepared);
                    uniforms.push(slots);
                }
            }
        }
        let sizes = FrameSizes {
            output: plan.output_size,
            lights: light_resolutions(&graph, &plan),
            view_mode: plan.view_mode.index(),
        };
        let timestamps = Timestamps::new(gpu, plan.steps.len());
        let change = Mutex::new(ChangeState::new(
            &uniforms.iter().map(Vec::len).collect::<Vec<_>>(),
        ));
        Ok(Renderer {
            graph,
            plan,
            textures,
            views,
            steps,
            uniforms,
            scene,
            timestamps,
            sizes,
            change,
        })
    }

    /// The change state; a panic while it was held leaves it unknown, so the next frame is full.
    fn change_state(&self) -> MutexGuard<'_, ChangeState> {
        self.change.lock().unwrap_or_else(|poisoned| {
            let mut state = poisoned.into_inner();
            state.force_full = true;
            state
        })
    }

    /// The next [`Renderer::render`] runs every step, whatever changed (timings that must measure
    /// the whole frame).
    pub fn invalidate(&self) {
        self.change_state().force_full = true;
    }

    /// Renders a frame running every step: [`Renderer::invalidate`], then [`Renderer::render`].
    pub fn render_full(&self, gpu: &Gpu, frame: &FrameInputs) -> Result<FrameReport, GpuError> {
        self.invalidate();
        self.render(gpu, frame)
    }

    /// Says that the scene's geometry or materials changed: every pass that rasterises the scene
    /// runs on the next frame. Whoever replaces the scene's buffers calls it.
    pub fn geometry_changed(&self) {
        self.change_state().geometry_version += 1;
    }

    pub fn plan(&self) -> &Plan {
        &self.plan
    }

    pub fn graph(&self) -> &Graph {
        &self.graph
    }

    /// Runs the frame's steps whose dependencies changed since they last ran on this renderer
    /// (every step on the first frame, after [`Renderer::invalidate`], or for a plan not compiled
    /// for change-driven execution): writes their changed uniforms, encodes them in plan order,
    /// submits and waits. The others keep their outputs of an earlier frame.
    pub fn render(&self, gpu: &Gpu, frame: &FrameInputs) -> Result<FrameReport, GpuError> {
        let decls = &self.graph.loaded.pipeline.parameters;
        let blocks: Vec<Vec<Vec<u8>>> = self
            .uniforms
            .iter()
            .map(|slots| {
                slots
                    .iter()
                    .map(|slot| {
                        fill_block(slot.size, &slot.members, |member| match &slot.source {
                            UniformSource::Params(list) => {
                                parameter_value(&frame.params, decls, list, member)
                            }
                            UniformSource::Builtin(b, light) => {
                                builtin_value(*b, member, frame, &self.sizes, *light)
                            }
                        })
                    })
                    .collect()
            })
            .collect();
        let mut state = self.change_state();
        let full = state.force_full || !self.plan.change_driven;
        let version = state.geometry_version;
        let own: Vec<bool> = (0..self.steps.len())
            .map(|i| {
                let draws = matches!(
                    self.steps[i],
                    Prepared::Render {
                        geometry: Some(_),
                        ..
                    }
                );
                full || !state.ran[i]
                    || blocks[i]
                        .iter()
                        .zip(&state.bytes[i])
                        .any(|(now, last)| last.as_deref() != Some(now.as_slice()))
                    || (draws && state.geometry_seen[i] != version)
                    || self.plan.dependencies.get(i).is_some_and(|d| d.always())
            })
            .collect();
        let inputs: Vec<Vec<bounce_graph::depends::StepInput>> = (0..self.steps.len())
            .map(|i| {
                self.plan
                    .dependencies
                    .get(i)
                    .map(|d| d.inputs.clone())
                    .unwrap_or_default()
            })
            .collect();
        let run = close_over(&own, &inputs, |r| {
            self.plan
                .physical_of(r)
                .is_some_and(|p| self.plan.physical[p].residents.len() > 1)
        });
        for (i, slots) in self.uniforms.iter().enumerate() {
            if !run[i] {
                continue;
            }
            for (k, slot) in slots.iter().enumerate() {
                let data = &blocks[i][k];
                if state.bytes[i][k].as_deref() != Some(data.as_slice()) {
                    gpu.queue.write_buffer(&slot.buffer, 0, data);
                    state.bytes[i][k] = Some(data.clone());
                }
            }
            state.ran[i] = true;
            state.geometry_seen[i] = version;
        }
        // Until the frame is known to have completed, what ran is unknown: a failure below
        // leaves the next frame full.
        state.force_full = true;
        let mut encoder = gpu
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("frame"),
            });
        let mut names = Vec::with_capacity(self.steps.len());
        let mut skipped = Vec::new();
        for (i, (step, prepared)) in self.plan.steps.iter().zip(&self.steps).enumerate() {
            if !run[i] {
                skipped.push(self.step_name(step));
                continue;
            }
            // Queries are numbered by executed step, so the times line up with `names`.
            let ts = self
                .timestamps
                .as_ref()
                .map(|t| (&t.set, names.len() as u32 * 2));
            names.push(self.encode_step(&mut encoder, step, prepared, ts));
        }
        if let Some(t) = &self.timestamps {
            t.resolve(&mut encoder, names.len());
        }
        let scope = gpu.device.push_error_scope(wgpu::ErrorFilter::Validation);
        let submitted = std::time::Instant::now();
        gpu.queue.submit([encoder.finish()]);
        let error = pollster::block_on(scope.pop());
        gpu.device
            .poll(wgpu::PollType::wait_indefinitely())
            .map_err(|e| GpuError::Validation {
                context: "waiting for the frame".to_owned(),
                message: e.to_string(),
            })?;
        let wall_ms = submitted.elapsed().as_secs_f64() * 1e3;
        if let Some(e) = error {
            return Err(GpuError::Validation {
                context: "rendering the frame".to_owned(),
                message: e.to_string(),
            });
        }
        gpu.take_uncaptured("rendering the frame")?;
        state.force_full = false;
        drop(state);
        let gpu_ms = self
            .timestamps
            .as_ref()
            .and_then(|t| t.read(gpu, names.len()));
        Ok(FrameReport {
            steps: names,
            skipped,
            gpu_ms,
            wall_ms,
        })
    }

    fn step_name(&self, step: &PlannedStep) -> String {
        match step {
            PlannedStep::Clear { resource, .. } => {
                format!("clear {}", self.graph.resources[*resource].name)
            }
            PlannedStep::Pass { pass, .. } => self.graph.passes[*pass].name.clone(),
        }
    }

    fn encode_step(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        step: &PlannedStep,
        prepared: &Prepared,
        ts: Option<(&wgpu::QuerySet, u32)>,
    ) -> String {
        match (step, prepared) {
            (
                PlannedStep::Clear {
                    resource, physical, ..
                },
                _,
            ) => {
                let name = format!("clear {}", self.graph.resources[*resource].name);
                let views = &self.views[*physical];
                let layers: Vec<&wgpu::TextureView> = if views.layers.is_empty() {
                    vec![&views.whole]
                } else {
                    views.layers.iter().collect()
                };
                let count = layers.len();
                for (i, view) in layers.into_iter().enumerate() {
                    let _pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                        label: Some(&name),
                        color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                            view,
                            depth_slice: None,
                            resolve_target: None,
                            ops: wgpu::Operations {
                                load: wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT),
                                store: wgpu::StoreOp::Store,
                            },
                        })],
                        depth_stencil_attachment: None,
                        timestamp_writes: ts.map(|(set, q)| wgpu::RenderPassTimestampWrites {
                            query_set: set,
                            beginning_of_pass_write_index: (i == 0).then_some(q),
                            end_of_pass_write_index: (i + 1 == count).then_some(q + 1),
                        }),
                        occlusion_query_set: None,
                        multiview_mask: None,
                    });
                }
                name
            }
            (
                PlannedStep::Pass {
                    pass,
                    targets,
                    depth,
                    ..
                },
                Prepared::Render {
                    pipeline,
                    bind_groups,
                    geometry,
                    material,
                },
            ) => {
                let name = self.graph.passes[*pass].name.clone();
                let faces = bind_groups.len();
                for (face, bind_group) in bind_groups.iter().enumerate() {
                    // A pass over six faces renders each into its layer of every target.
                    let view = |p: usize| {
                        if faces > 1 {
                            self.views[p].layer(face)
                        } else {
                            &self.views[p].whole
                        }
                    };
                    let colour: Vec<Option<wgpu::RenderPassColorAttachment>> = targets
                        .iter()
                        .map(|t| {
                            Some(wgpu::RenderPassColorAttachment {
                                view: view(t.physical),
                                depth_slice: None,
                                resolve_target: None,
                                ops: wgpu::Operations {
                                    load: self.colour_load(t),
                                    store: store_op(t),
                                },
                            })
                        })
                        .collect();
                    let depth = depth.map(|d| wgpu::RenderPassDepthStencilAttachment {
                        view: view(d.physical),
                        depth_ops: Some(wgpu::Operations {
                            load: if d.clear {
                                wgpu::LoadOp::Clear(1.0)
                            } else {
                                wgpu::LoadOp::Load
                            },
                            store: store_op(&d),
                        }),
                        stencil_ops: None,
                    });
                    // The timestamps bracket all faces: the first begins, the last ends. The
                    // faces between write none (wgpu rejects timestamp writes with neither index).
                    let bracket = face == 0 || face + 1 == faces;
                    let timestamp_writes =
                        ts.filter(|_| bracket)
                            .map(|(set, i)| wgpu::RenderPassTimestampWrites {
                                query_set: set,
                                beginning_of_pass_write_index: (face == 0).then_some(i),
                                end_of_pass_write_index: (face + 1 == faces).then_some(i + 1),
                            });
                    let mut rp = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                        label: Some(&name),
                        color_attachments: &colour,
                        depth_stencil_attachment: depth,
                        timestamp_writes,
                        occlusion_query_set: None,
                        multiview_mask: None,
                    });
                    rp.set_pipeline(pipeline);
                    if let Some(bg) = bind_group {
                        rp.set_bind_group(0, bg, &[]);
                    }
                    self.draw(&mut rp, geometry.as_deref(), *material);
                }
                name
            }
            (
                PlannedStep::Pass { pass, .. },
                Prepared::Compute {
                    pipeline,
                    bind_group,
                    workgroups,
                },
            ) => {
                let name = self.graph.passes[*pass].name.clone();
                let mut cp = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                    label: Some(&name),
                    timestamp_writes: ts.map(|(set, i)| wgpu::ComputePassTimestampWrites {
                        query_set: set,
                        beginning_of_pass_write_index: Some(i),
                        end_of_pass_write_index: Some(i + 1),
                    }),
                });
                cp.set_pipeline(pipeline);
                if let Some(bg) = bind_group {
                    cp.set_bind_group(0, bg, &[]);
                }
                cp.dispatch_workgroups(workgroups[0], workgroups[1], workgroups[2]);
                name
            }
            (PlannedStep::Pass { pass, .. }, Prepared::Clear) => {
                // prepare_pass never makes a Clear for a pass; keep the frame going regardless.
                self.graph.passes[*pass].name.clone()
            }
        }
    }

    /// The scene's meshes (`slots`: the attribute bound at each vertex buffer slot), or the
    /// full-screen triangle.
    fn draw(&self, rp: &mut wgpu::RenderPass<'_>, slots: Option<&[usize]>, material: bool) {
        let Some(slots) = slots else {
            rp.draw(0..3, 0..1);
            return;
        };
        for (slot, &attribute) in slots.iter().enumerate() {
            rp.set_vertex_buffer(slot as u32, self.scene.attributes[attribute].slice(..));
        }
        rp.set_index_buffer(self.scene.indices.slice(..), wgpu::IndexFormat::Uint32);
        for (range, m) in &self.scene.draws {
            if material {
                let Some(group) = self.scene.materials.get(*m) else {
                    continue;
                };
                rp.set_bind_group(1, group, &[]);
            }
            rp.draw_indexed(range.clone(), 0, 0..1);
        }
    }

    fn colour_load(&self, t: &Target) -> wgpu::LoadOp<wgpu::Color> {
        if !t.clear {
            return wgpu::LoadOp::Load;
        }
        let value = match &self.graph.resources[t.resource].kind {
            ResourceKind::Texture { clear: Some(c), .. } => wgpu::Color {
                r: c[0],
                g: c[1],
                b: c[2],
                a: c[3],
            },
            _ => wgpu::Color::TRANSPARENT,
        };
        wgpu::LoadOp::Clear(value)
    }

    /// Reads back a resource by name, as readers of it see it (after fallbacks).
    pub fn read(&self, gpu: &Gpu, resource: &str) -> Result<ImageF32, GpuError> {
        let failed = |reason: &str| GpuError::Readback {
            resource: resource.to_owned(),
            reason: reason.to_owned(),
        };
        let id = self
            .graph
            .resource_id(resource)
            .ok_or_else(|| failed("no such resource"))?;
        let texture = self
            .plan
            .texture(id)
            .ok_or_else(|| failed("it is not part of this frame's plan"))?;
        read_texture(
            gpu,
            &self.textures[texture.physical],
            texture.desc.format,
            resource,
        )
    }

    /// The output texture (display-ready, sRGB-encoded RGBA8).
    pub fn output_texture(&self) -> Option<&wgpu::Texture> {
        self.plan
            .physical_of(self.plan.output)
            .map(|p| &self.textures[p])
    }
}

fn store_op(t: &Target) -> wgpu::StoreOp {
    if t.discard {
        wgpu::StoreOp::Discard
    } else {
        wgpu::StoreOp::Store
    }
}

struct Samplers {
    linear: wgpu::Sampler,
    nearest: wgpu::Sampler,
    compare: wgpu::Sampler,
}

impl Samplers {
    fn new(gpu: &Gpu) -> Samplers {
        let make = |filter: wgpu::FilterMode, compare: Option<wgpu::CompareFunction>| {
            gpu.device.create_sampler(&wgpu::SamplerDescriptor {
                mag_filter: filter,
                min_filter: filter,
                compare,
                ..Default::default()
            })
        };
        Samplers {
            linear: make(wgpu::FilterMode::Linear, None),
            nearest: make(wgpu::FilterMode::Nearest, None),
            compare: make(
                wgpu::FilterMode::Linear,
                Some(wgpu::CompareFunction::LessEqual),
            ),
        }
    }

    fn get(&self, filter: Filter) -> &wgpu::Sampler {
        match filter {
            Filter::Linear => &self.linear,
            Filter::Nearest => &self.nearest,
            Filter::Compare => &self.compare,
        }
    }
}

/// The resolution of each light's maps: the targets of its light-view raster passes, keyed like
/// the Light blocks (`None` for passes outside templates).
///
/// A light's shadow map may have a size of its own: a pass with colour targets (the RSM, whose
/// `texel_flux`, `texel_area` and `resolution` the gather and the RSM pass read) wins over a
/// depth-only one (the shadow map, which the shadow tests measure with `textureDimensions`).
/// Without an RSM (RSM off, `indirect: false`, a direct-only pipeline) the shadow map's size
/// is used, which nothing reads for radiometry.
fn light_resolutions(graph: &Graph, plan: &Plan) -> BTreeMap<Option<usize>, (u32, u32)> {
    let mut out = BTreeMap::new();
    let mut from_colour = std::collections::BTreeSet::new();
    for step in &plan.steps {
        let PlannedStep::Pass {
            pass,
            targets,
            depth,
            ..
        } = step
        else {
            continue;
        };
        let node = &graph.passes[*pass];
        if !matches!(
            node.kind,
            PassKind::Raster {
                view: RasterView::Light(_),
                ..
            }
        ) {
            continue;
        }
        let size = depth
            .or_else(|| targets.first().copied())
            .and_then(|t| plan.texture(t.resource))
            .map(|t| (t.desc.width, t.desc.height));
        let Some(size) = size else { continue };
        if !targets.is_empty() {
            if from_colour.insert(node.light) {
                out.insert(node.light, size);
            }
        } else {
            out.entry(node.light).or_insert(size);
        }
    }
    out
}

#[allow(clippy::too_many_arguments)]
fn prepare_pass(
    gpu: &Gpu,
    graph: &Graph,
    plan: &Plan,
    step: &PlannedStep,
    shader: &Shader,
    views: &[TextureViews],
    samplers: &Samplers,
    scene: &SceneBuffers,
) -> Result<(Prepared, Vec<UniformSlot>), GpuError> {
    let PlannedStep::Pass {
        pass,
        targets,
        depth,
        bindings,
        dispatch,
    } = step
    else {
        return Ok((Prepared::Clear, Vec::new()));
    };
    let node = &graph.passes[*pass];
    let visibility = match node.kind {
        PassKind::Compute { .. } => wgpu::ShaderStages::COMPUTE,
        _ => wgpu::ShaderStages::VERTEX_FRAGMENT,
    };
    let texture_format = |r: &BoundResource| match r {
        BoundResource::Texture { resource, .. } => plan.texture(*resource).map(|t| t.desc.format),
        _ => None,
    };

    // Group 0: the pass's own bindings, in reflection order. A point light's raster passes get
    // one bind group per cube face, each with its own uniform buffers (the face's view_proj).
    let faces = match node.kind {
        PassKind::Raster {
            view: RasterView::Light(kind),
            ..
        } => kind.faces() as usize,
        _ => 1,
    };
    let mut entries = Vec::new();
    let mut sources: Vec<(u32, BindingSource)> = Vec::new();
    for b in shader.bindings.iter().filter(|b| b.group == 0) {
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
        entries.push(entry);
        let source = match (&planned.resource, &b.kind) {
            (BoundResource::Texture { physical, .. }, kind) => {
                let dim = match kind {
                    BindingKind::Texture { dim, .. } => *dim,
                    _ => TextureDim::D2,
                };
                BindingSource::View(*physical, dim)
            }
            (BoundResource::Sampler(f), _) => BindingSource::Sampler(*f),
            (resource, BindingKind::Uniform { members, size }) => {
                let source = match resource {
                    BoundResource::Builtin(builtin) => {
                        // The block's resource tells whose light it is.
                        let light = node.bindings.iter().find_map(|nb| match nb.target {
                            BindTarget::Resource(r) if nb.variable == b.name => {
                                graph.resources[r].light
                            }
                            _ => None,
                        });
                        UniformSource::Builtin(*builtin, LightSlot { light, face: None })
                    }
                    BoundResource::Uniform(r) => match &graph.resources[*r].kind {
                        ResourceKind::Uniform { params } => UniformSource::Params(params.clone()),
                        _ => UniformSource::Params(Vec::new()),
                    },
                    _ => UniformSource::Params(Vec::new()),
                };
                BindingSource::Uniform {
                    size: *size,
                    members: members.clone(),
                    source,
                }
            }
            _ => {
                return Err(GpuError::Input(format!(
                    "pass `{}`: `{}` is a uniform bound to a non-uniform resource",
                    node.name, b.name
                )));
            }
        };
        sources.push((b.binding, source));
    }
    let layout0 = gpu
        .device
        .create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some(&node.name),
            entries: &entries,
        });
    let mut slots = Vec::new();
    let mut bind_groups = Vec::with_capacity(faces);
    for face in 0..faces {
        let mut buffers: Vec<Option<usize>> = Vec::with_capacity(sources.len());
        for (binding, source) in &sources {
            let BindingSource::Uniform {
                size,
                members,
                source,
            } = source
            else {
                buffers.push(None);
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
                label: Some(&format!("{}.{binding} face {face}", node.name)),
                size: u64::from(*size).max(16),
                usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            });
            buffers.push(Some(slots.len()));
            slots.push(UniformSlot {
                buffer,
                size: *size,
                members: members.clone(),
                source,
            });
        }
        let bind_group = (!entries.is_empty()).then(|| {
            let group_entries: Vec<wgpu::BindGroupEntry> = sources
                .iter()
                .zip(&buffers)
                .map(|((binding, source), buffer)| wgpu::BindGroupEntry {
                    binding: *binding,
                    resource: match (source, buffer) {
                        (BindingSource::View(p, dim), _) => {
                            wgpu::BindingResource::TextureView(views[*p].for_binding(*dim))
                        }
                        (BindingSource::Sampler(f), _) => {
                            wgpu::BindingResource::Sampler(samplers.get(*f))
                        }
                        (BindingSource::Uniform { .. }, Some(i)) => {
                            slots[*i].buffer.as_entire_binding()
                        }
                        // Every uniform source got a buffer just above.
                        (BindingSource::Uniform { .. }, None) => unreachable!(),
                    },
                })
                .collect();
            gpu.device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some(&node.name),
                layout: &layout0,
                entries: &group_entries,
            })
        });
        bind_groups.push(bind_group);
    }
    let material = shader
        .bindings
        .iter()
        .any(|b| b.group == bounce_shader::contract::MATERIAL_GROUP);
    let mut layouts: Vec<Option<&wgpu::BindGroupLayout>> = vec![Some(&layout0)];
    if material {
        layouts.push(Some(&scene.material_layout));
    }
    let pipeline_layout = gpu
        .device
        .create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some(&node.name),
            bind_group_layouts: &layouts,
            immediate_size: 0,
        });
    let module = gpu
        .device
        .create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some(&shader.path.display().to_string()),
            source: wgpu::ShaderSource::Wgsl(shader.source.as_str().into()),
        });

    let prepared = match (&node.kind, dispatch) {
        (PassKind::Compute { entry, .. }, Some(dispatch)) => {
            let size = shader.workgroup_size(entry).unwrap_or([1, 1, 1]);
            let workgroups = match *dispatch {
                PlannedDispatch::Texels(w, h) => {
                    [w.div_ceil(size[0].max(1)), h.div_ceil(size[1].max(1)), 1]
                }
                PlannedDispatch::Workgroups(x, y, z) => [x, y, z],
            };
            let pipeline = gpu
                .device
                .create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                    label: Some(&node.name),
                    layout: Some(&pipeline_layout),
                    module: &module,
                    entry_point: Some(entry),
                    compilation_options: Default::default(),
                    cache: None,
                });
            Prepared::Compute {
                pipeline,
                bind_group: bind_groups.into_iter().next().flatten(),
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
            let attributes: Vec<[wgpu::VertexAttribute; 1]> = inputs
                .iter()
                .map(|(location, ty)| {
                    [wgpu::VertexAttribute {
                        format: if *ty == FieldType::Vec2 {
                            wgpu::VertexFormat::Float32x2
                        } else {
                            wgpu::VertexFormat::Float32x3
                        },
                        offset: 0,
                        shader_location: *location,
                    }]
                })
                .collect();
            let buffers: Vec<Option<wgpu::VertexBufferLayout>> = inputs
                .iter()
                .zip(&attributes)
                .map(|((_, ty), attrs)| {
                    Some(wgpu::VertexBufferLayout {
                        array_stride: if *ty == FieldType::Vec2 { 8 } else { 12 },
                        step_mode: wgpu::VertexStepMode::Vertex,
                        attributes: attrs,
                    })
                })
                .collect();
            let colour_targets: Vec<Option<wgpu::ColorTargetState>> = targets
                .iter()
                .map(|t| {
                    let format = plan
                        .texture(t.resource)
                        .map(|t| formats::texture_format(t.desc.format))
                        .unwrap_or(wgpu::TextureFormat::Rgba8Unorm);
                    Some(wgpu::ColorTargetState {
                        format,
                        blend: None,
                        write_mask: wgpu::ColorWrites::ALL,
                    })
                })
                .collect();
            let has_fragment = shader.entry_point(fragment).is_some();
            let pipeline = gpu
                .device
                .create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                    label: Some(&node.name),
                    layout: Some(&pipeline_layout),
                    vertex: wgpu::VertexState {
                        module: &module,
                        entry_point: Some(vertex),
                        compilation_options: Default::default(),
                        buffers: &buffers,
                    },
                    primitive: wgpu::PrimitiveState {
                        topology: wgpu::PrimitiveTopology::TriangleList,
                        // Two-sided: shaders face normals towards the viewer or the light.
                        cull_mode: None,
                        ..Default::default()
                    },
                    depth_stencil: depth.map(|_| wgpu::DepthStencilState {
                        format: wgpu::TextureFormat::Depth32Float,
                        depth_write_enabled: Some(true),
                        depth_compare: Some(wgpu::CompareFunction::Less),
                        stencil: Default::default(),
                        bias: Default::default(),
                    }),
                    multisample: Default::default(),
                    fragment: has_fragment.then(|| wgpu::FragmentState {
                        module: &module,
                        entry_point: Some(fragment),
                        compilation_options: Default::default(),
                        targets: &colour_targets,
                    }),
                    multiview_mask: None,
                    cache: None,
                });
            let slots_of_attributes = geometry.then(|| {
                inputs
                    .iter()
                    .map(|(location, _)| *location as usize)
                    .collect()
            });
            Prepared::Render {
                pipeline,
                bind_groups,
                geometry: slots_of_attributes,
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
    Ok((prepared, slots))
}

enum BindingSource {
    View(usize, TextureDim),
    Sampler(Filter),
    Uniform {
        size: u32,
        members: Vec<Member>,
        source: UniformSource,
    },
}

/// The views of one physical texture: the whole of it, and for a cube its cube view and one
/// view per layer (the render targets of the six faces).
struct TextureViews {
    whole: wgpu::TextureView,
    cube: Option<wgpu::TextureView>,
    layers: Vec<wgpu::TextureView>,
}

impl TextureViews {
    fn new(texture: &wgpu::Texture, layers: u32) -> TextureViews {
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
    fn layer(&self, i: usize) -> &wgpu::TextureView {
        self.layers.get(i).unwrap_or(&self.whole)
    }

    /// The view a shader binding of this dimension takes (the checks made sure they match).
    fn for_binding(&self, dim: TextureDim) -> &wgpu::TextureView {
        match (dim, &self.cube) {
            (TextureDim::Cube, Some(cube)) => cube,
            _ => &self.whole,
        }
    }
}
