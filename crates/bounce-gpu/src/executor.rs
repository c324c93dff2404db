//! Realises a compiled plan on the device and runs it frame after frame.
//!
//! A [`Renderer`] is one plan's textures, bind groups and uniform buffers; its pipelines, shader
//! modules, layouts, samplers, scene buffers and textures come from a [`GpuCache`] that outlives
//! it, so a new plan builds only what the last ones did not have. A frame writes uniforms and
//! encodes, in plan order, the steps whose inputs changed ([`crate::change`]).

use crate::allocate::TextureViews;
use crate::bindings::{UniformSlot, UniformSource};
use crate::builtins::builtin_value;
use crate::cache::{GpuCache, TEXTURE_PLANS};
use crate::change::{ChangeState, StepKey, close_over, forget, own_reasons, record, step_tags};
use crate::culling::Rect;
use crate::encode::{DrawCount, Encoding, step_name};
use crate::frame::{FrameInputs, FrameSizes};
use crate::geometry::SceneBuffers;
use crate::history::{Clock, Histories};
use crate::objects::{Objects, SceneGeometry};
use crate::pipelines::Prepared;
use crate::readback::{ImageF32, read_texture};
use crate::realise::{Realised, light_resolutions, realise};
use crate::scene_bvh::SceneBvh;
use crate::step_geometry::frame_geometry;
use crate::texture_pool::Leased;
use crate::timing::Timestamps;
use crate::uniforms::{fill_block, parameter_value};
use crate::{Gpu, GpuError};
use bounce_graph::{Builtin, Graph, IdVec, PhysicalId, Plan, StepId};
use bounce_scene::Transform;
use bounce_shader::PipelineShaders;
use std::collections::VecDeque;
use std::sync::{Arc, Mutex, MutexGuard};

/// What one frame did.
#[derive(Debug, Clone, PartialEq)]
pub struct FrameReport {
    /// The steps executed, in order (passes, and `clear <resource>` steps).
    pub steps: Vec<String>,
    /// What each executed step drew of the scene (aligned with `steps`; zero for the steps
    /// that draw no objects).
    pub drawn: Vec<DrawCount>,
    /// Per executed step, `Some` for a pass that re-rendered only part of its targets because
    /// objects moved ([`crate::partial`]): per face, the rectangles it redid (none: a face it
    /// left as it was). `None` for a step that ran whole.
    pub partial: Vec<Option<Vec<Vec<Rect>>>>,
    /// The steps of the plan not executed this frame (nothing they depend on changed), in order.
    pub skipped: Vec<String>,
    /// The frame clock the frame ran with (its history's frame index; see [`crate::history`]).
    pub clock: Clock,
    /// GPU milliseconds per executed step (aligned with `steps`), from timestamp queries; `None`
    /// without them, or for a frame that did not wait ([`Renderer::late_timings`] has them).
    pub gpu_ms: Option<Vec<f64>>,
    /// Wall-clock milliseconds from submission to completion of the frame's commands; for a
    /// frame that did not wait, the time to encode and submit them.
    pub wall_ms: f64,
}

/// The GPU times of an earlier frame that did not wait for them.
#[derive(Debug, Clone, PartialEq)]
pub struct LateTimings {
    /// The frame's number ([`Renderer::frames`] after it was submitted).
    pub frame: u64,
    pub steps: Vec<String>,
    pub gpu_ms: Vec<f64>,
}

/// Frames submitted, and the step names of each frame whose timings are not read yet.
type FrameLog = (u64, VecDeque<(u64, Vec<String>)>);

pub struct Renderer {
    graph: Arc<Graph>,
    plan: Plan,
    cache: GpuCache,
    /// The cache generation this renderer was built in.
    generation: u64,
    /// By physical texture.
    textures: IdVec<PhysicalId, Leased>,
    views: IdVec<PhysicalId, TextureViews>,
    /// By step.
    steps: IdVec<StepId, Prepared>,
    uniforms: IdVec<StepId, Vec<UniformSlot>>,
    keys: IdVec<StepId, StepKey>,
    scene: Arc<SceneBuffers>,
    /// The objects and the BVH of their triangles (if a step binds it), behind a lock for the
    /// same reason as `change`.
    objects: Mutex<(Objects, Option<SceneBvh>)>,
    timestamps: Option<Timestamps>,
    sizes: FrameSizes,
    histories: Histories,
    /// What ran with which uniforms, for change-driven frames. Behind a lock so that rendering
    /// stays `&self`: callers hold the renderer by reference while they read textures back.
    change: Mutex<ChangeState>,
    /// Frames submitted, and the step names of those whose timings are not read yet.
    frames: Mutex<FrameLog>,
}

impl Renderer {
    /// A renderer with GPU objects of its own: everything is created for this plan (the path
    /// before the cache, kept for comparison and for callers with one plan).
    pub fn new(
        gpu: &Gpu,
        graph: Arc<Graph>,
        shaders: &PipelineShaders,
        plan: Plan,
        geometry: &SceneGeometry<'_>,
    ) -> Result<Renderer, GpuError> {
        Renderer::with_cache(gpu, &GpuCache::new(), graph, shaders, plan, geometry)
    }

    /// A renderer that takes what it can from `cache` and adds what it creates.
    pub fn with_cache(
        gpu: &Gpu,
        cache: &GpuCache,
        graph: Arc<Graph>,
        shaders: &PipelineShaders,
        plan: Plan,
        geometry: &SceneGeometry<'_>,
    ) -> Result<Renderer, GpuError> {
        let Realised {
            generation,
            textures,
            content,
            views,
            scene,
            objects,
            bvh,
            steps,
            uniforms,
            keys,
        } = realise(gpu, cache, &graph, shaders, &plan, geometry)?;
        let sizes = FrameSizes {
            output: plan.output_size,
            lights: light_resolutions(&graph, &plan),
            view_mode: plan.view_mode.index(),
        };
        let timestamps = Timestamps::new(gpu, plan.steps.len());
        let histories = Histories::new(&graph, &plan);
        let change = Mutex::new(ChangeState::new(
            &uniforms.iter().map(Vec::len).collect(),
            content,
        ));
        Ok(Renderer {
            graph,
            plan,
            cache: cache.clone(),
            generation,
            textures,
            views,
            steps,
            uniforms,
            keys,
            scene,
            objects: Mutex::new((objects, bvh)),
            timestamps,
            sizes,
            histories,
            change,
            frames: Mutex::new((0, VecDeque::new())),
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

    fn objects(&self) -> MutexGuard<'_, (Objects, Option<SceneBvh>)> {
        // The objects are plain values, valid whatever a panic interrupted.
        self.objects.lock().unwrap_or_else(|p| p.into_inner())
    }

    /// Moves the objects: one transform per object of the geometry the renderer was built with,
    /// in its order. The next frame reruns the passes that see an object that moved (where it
    /// was or where it is) and those downstream of them, and the passes that read motion see
    /// the transforms of the frame before. Non-finite or zero-scale transforms are refused.
    pub fn set_transforms(&self, transforms: &[Transform]) -> Result<(), GpuError> {
        self.objects().0.set(transforms)
    }

    /// How often the visibility BVH was built and refitted so far (`None`: no pass binds it).
    pub fn bvh_updates(&self) -> Option<(u64, u64)> {
        self.objects().1.as_ref().map(|b| (b.builds, b.refits))
    }

    /// Where the objects stand (one transform per object).
    pub fn transforms(&self) -> Vec<Transform> {
        self.objects().0.current.clone()
    }

    pub fn plan(&self) -> &Plan {
        &self.plan
    }

    pub fn graph(&self) -> &Graph {
        &self.graph
    }

    /// Whether frames rendered with [`Renderer::render_async`] have timings not read yet.
    pub fn timings_pending(&self) -> bool {
        self.frames.lock().is_ok_and(|f| !f.1.is_empty())
    }

    /// Frames submitted so far.
    pub fn frames(&self) -> u64 {
        self.frames.lock().map(|f| f.0).unwrap_or(0)
    }

    /// Runs the frame's steps whose inputs changed since their outputs were written (every step
    /// on the first frame of textures with no record, after [`Renderer::invalidate`], or for a
    /// plan not compiled for change-driven execution): writes their changed uniforms, encodes
    /// them in plan order, submits and waits. The others keep their outputs of an earlier frame.
    pub fn render(&self, gpu: &Gpu, frame: &FrameInputs) -> Result<FrameReport, GpuError> {
        self.run(gpu, frame, true)
    }

    /// Like [`Renderer::render`], but does not wait for the GPU: the report has no GPU times
    /// ([`Renderer::late_timings`] reads them when they are ready) and its `wall_ms` is the time
    /// to encode and submit. Reading a texture back still waits for it.
    pub fn render_async(&self, gpu: &Gpu, frame: &FrameInputs) -> Result<FrameReport, GpuError> {
        self.run(gpu, frame, false)
    }

    /// The GPU times of the oldest frame rendered with [`Renderer::render_async`] whose queries
    /// the GPU has finished, if any. Polls the device without waiting.
    pub fn late_timings(&self, gpu: &Gpu) -> Option<LateTimings> {
        let ts = self.timestamps.as_ref()?;
        let _ = gpu.device.poll(wgpu::PollType::Poll);
        let (frame, gpu_ms) = ts.take(gpu)?;
        let mut frames = self.frames.lock().ok()?;
        frames.1.retain(|(f, _)| *f >= frame);
        let steps = match frames.1.front() {
            Some((f, _)) if *f == frame => frames.1.pop_front().map(|(_, s)| s)?,
            _ => return None,
        };
        Some(LateTimings {
            frame,
            steps,
            gpu_ms,
        })
    }

    /// One uniform slot's bytes this frame, with this clock in a Frame block.
    fn block(&self, slot: &UniformSlot, frame: &FrameInputs, clock: &Clock) -> Vec<u8> {
        let decls = &self.graph.loaded.pipeline.parameters;
        fill_block(slot.size, &slot.members, |member| match &slot.source {
            UniformSource::Params(list) => parameter_value(&frame.params, decls, list, member),
            UniformSource::Builtin(b, light) => {
                builtin_value(*b, member, frame, &self.sizes, *light, clock)
            }
        })
    }

    /// How many frames a still view of this plan renders before a frame runs nothing: the
    /// pipeline's `still_frames` parameter, 1 without one.
    pub fn still_frames(&self, params: &bounce_graph::ParamValues) -> u32 {
        self.histories.still_frames(params)
    }

    /// Whether the plan keeps textures of the previous frame (`NAME@last_frame`).
    pub fn has_history(&self) -> bool {
        !self.histories.is_empty()
    }

    fn run(&self, gpu: &Gpu, frame: &FrameInputs, wait: bool) -> Result<FrameReport, GpuError> {
        let mut state = self.change_state();
        // The blocks the clock does not show decide the clock (Frame blocks are left out of
        // the reset key); then the Frame blocks are filled with it.
        let last = state.history.clock();
        let mut blocks: IdVec<StepId, Vec<Vec<u8>>> = self
            .uniforms
            .iter()
            .map(|slots| slots.iter().map(|s| self.block(s, frame, &last)).collect())
            .collect();
        let key = self
            .histories
            .reset_key(&self.uniforms, &blocks, state.geometry_version);
        let camera = frame.camera.projection * frame.camera.view;
        let still = self.histories.still_frames(&frame.params);
        // Taken before the clock, which says whether they moved.
        let mut objects = self.objects();
        let clock = state.history.next(key, camera, objects.0.moved(), still);
        if clock != last {
            // Only the Frame blocks show the clock.
            for (i, slots) in self.uniforms.enumerate() {
                for (k, slot) in slots.iter().enumerate() {
                    if matches!(slot.source, UniformSource::Builtin(Builtin::Frame, _)) {
                        blocks[i][k] = self.block(slot, frame, &clock);
                    }
                }
            }
        }
        let full = state.force_full || !self.plan.change_driven;
        let (objects, bvh) = &mut *objects;
        let mut geometry = frame_geometry(&self.graph, &self.plan, &self.keys, frame, objects);
        let (tags, bases) = step_tags(
            &self.keys,
            &blocks,
            (state.geometry_version, &geometry.seen),
            self.graph.resources.len(),
            &self.histories.tags(&clock),
        );
        let own = own_reasons(&self.keys, &tags, &state, full);
        let inputs: IdVec<StepId, Vec<bounce_graph::depends::StepInput>> = self
            .steps
            .ids()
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
        let partial = if full {
            IdVec::filled(None, self.keys.len())
        } else {
            crate::partial::plan_frame(
                &self.plan,
                (&self.keys, &bases),
                |i| {
                    matches!(
                        self.steps.get(i),
                        Some(Prepared::Render {
                            partial_clear: Some(_),
                            ..
                        })
                    )
                },
                &run,
                &state,
                objects,
                &mut geometry.draws,
            )
        };
        for (i, slots) in self.uniforms.enumerate() {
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
        }
        objects.upload(gpu);
        if let Some(bvh) = bvh
            && self.keys.enumerate().any(|(i, k)| run[i] && k.geometry.bvh)
        {
            bvh.update(gpu, objects, &self.scene);
        }
        // Until the frame is known to have been accepted, what ran is unknown: a failure below
        // leaves the next frame full.
        state.force_full = true;
        let started = std::time::Instant::now();
        let mut encoder = gpu
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("frame"),
            });
        let encoding = Encoding {
            graph: &self.graph,
            views: &self.views,
            scene: &self.scene,
            objects,
        };
        let ran = run.iter().filter(|&&r| r).count();
        let slot = self
            .timestamps
            .as_ref()
            .filter(|_| ran > 0)
            .and_then(|t| t.free_slot().map(|s| (t, s)));
        let mut names = Vec::with_capacity(ran);
        let mut drawn = Vec::with_capacity(ran);
        let mut regions = Vec::with_capacity(ran);
        let mut skipped = Vec::new();
        for ((i, step), prepared) in self.plan.steps.enumerate().zip(&self.steps) {
            if !run[i] {
                skipped.push(step_name(&self.graph, step));
                continue;
            }
            // Queries are numbered by executed step, so the times line up with `names`.
            let ts = slot.map(|(t, _)| (&t.set, names.len() as u32 * 2));
            drawn.push(encoding.step(&mut encoder, step, prepared, &geometry.draws[i], ts));
            regions.push(partial[i].clone());
            names.push(step_name(&self.graph, step));
        }
        let textures: IdVec<PhysicalId, &wgpu::Texture> =
            self.textures.iter().map(|t| &t.texture).collect();
        self.histories.encode_copies(&mut encoder, &textures, &run);
        if let Some((t, s)) = slot {
            t.resolve(&mut encoder, s, names.len());
        }
        let scope = gpu.device.push_error_scope(wgpu::ErrorFilter::Validation);
        let submitted = std::time::Instant::now();
        gpu.queue.submit([encoder.finish()]);
        let error = pollster::block_on(scope.pop());
        let number = {
            let mut frames = self.frames.lock().unwrap_or_else(|p| p.into_inner());
            frames.0 += 1;
            let number = frames.0;
            if slot.is_some() {
                frames.1.push_back((number, names.clone()));
            }
            number
        };
        if let Some((t, s)) = slot {
            t.map(s, number, names.len());
        }
        let failed = |state: &mut ChangeState, e: GpuError| {
            forget(state, &self.keys, &run);
            state.history.forget();
            Err(e)
        };
        if wait && let Err(e) = gpu.device.poll(wgpu::PollType::wait_indefinitely()) {
            return failed(
                &mut state,
                GpuError::Validation {
                    context: "waiting for the frame".to_owned(),
                    message: e.to_string(),
                },
            );
        }
        let wall_ms = if wait {
            submitted.elapsed().as_secs_f64() * 1e3
        } else {
            started.elapsed().as_secs_f64() * 1e3
        };
        if let Some(e) = error {
            return failed(
                &mut state,
                GpuError::Validation {
                    context: "rendering the frame".to_owned(),
                    message: e.to_string(),
                },
            );
        }
        if let Err(e) = gpu.take_uncaptured("rendering the frame") {
            return failed(&mut state, e);
        }
        record(&mut state, &self.keys, &tags, &run);
        state.record_drawn(&self.keys, &bases, &run, objects);
        state.force_full = false;
        objects.frame_done();
        drop(state);
        let gpu_ms = match (&self.timestamps, wait) {
            (Some(_), _) if names.is_empty() => Some(Vec::new()),
            (None, _) | (_, false) => None,
            (Some(_), true) => self.own_timings(gpu, number),
        };
        Ok(FrameReport {
            clock,
            steps: names,
            drawn,
            partial: regions,
            skipped,
            gpu_ms,
            wall_ms,
        })
    }

    /// This (waited-for) frame's GPU times; older frames' are dropped on the way.
    fn own_timings(&self, gpu: &Gpu, number: u64) -> Option<Vec<f64>> {
        loop {
            let late = self.late_timings(gpu)?;
            if late.frame == number {
                return Some(late.gpu_ms);
            }
        }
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
            &self.textures[texture.physical].texture,
            texture.desc.format,
            resource,
        )
    }

    /// The output texture (display-ready, sRGB-encoded RGBA8).
    pub fn output_texture(&self) -> Option<&wgpu::Texture> {
        self.plan
            .physical_of(self.plan.output)
            .map(|p| &self.textures[p].texture)
    }
}

impl Drop for Renderer {
    /// Gives the textures back to the cache with the record of what they hold; a renderer of a
    /// plan older than the cache keeps frees them instead.
    fn drop(&mut self) {
        let content = std::mem::take(&mut self.change_state().content);
        let mut inner = self.cache.lock();
        let carry = inner.carry_contents;
        let now = inner.generation;
        let textures = std::mem::take(&mut self.textures);
        for (i, t) in textures.ids().zip(textures) {
            let held = content.get(i).copied().flatten().filter(|_| carry);
            inner.textures.give(t, held, self.generation);
        }
        inner.textures.trim(now, TEXTURE_PLANS);
    }
}
