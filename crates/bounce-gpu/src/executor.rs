//! Realises a compiled plan on the device and runs it frame after frame.
//!
//! A [`Renderer`] is one plan's textures, bind groups and uniform buffers; its pipelines, shader
//! modules, layouts, samplers, scene buffers and textures come from a [`GpuCache`] that outlives
//! it, so a new plan builds only what the last ones did not have. A frame writes uniforms and
//! encodes, in plan order, the steps whose inputs changed ([`crate::change`]).

use crate::allocate::TextureViews;
use crate::bindings::UniformSlot;
use crate::cache::{GpuCache, TEXTURE_PLANS};
use crate::change::{ChangeState, StepKey};
use crate::culling::Rect;
use crate::encode::DrawCount;
use crate::frame::{FrameInputs, FrameSizes};
use crate::frame_run::Submission;
use crate::geometry::SceneBuffers;
use crate::history::{Clock, Histories};
use crate::objects::{Objects, SceneGeometry};
use crate::pipelines::Prepared;
use crate::readback::{ImageF32, read_texture};
use crate::realise::{Realised, light_resolutions, realise};
use crate::scene_bvh::SceneBvh;
use crate::texture_pool::Leased;
use crate::timer_check::PassTimers;
use crate::timing::Timestamps;
use crate::{Gpu, GpuError};
use bounce_graph::{Graph, IdVec, PhysicalId, Plan, StepId};
use bounce_scene::Transform;
use bounce_shader::PipelineShaders;
use std::collections::VecDeque;
use std::sync::atomic::{AtomicBool, Ordering};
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
    /// The executed steps submitted to the GPU while a host step's kernel ran on the CPU (its
    /// inputs do not come from them and they need nothing it writes;
    /// [`Renderer::set_host_overlap`]), in order.
    pub overlapped: Vec<String>,
    /// The frame clock the frame ran with (its history's frame index; see [`crate::history`]).
    pub clock: Clock,
    /// The executed steps' times: `None` for a frame that did not wait
    /// ([`Renderer::late_timings`] has them) or on a device without timestamp queries.
    pub times: Option<PassTimes>,
    /// Wall-clock milliseconds from submission to completion of the frame's commands; for a
    /// frame that did not wait, the time to encode and submit them.
    pub wall_ms: f64,
}

/// How a frame's step times were taken.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TimeSource {
    /// Timestamp queries around each pass, read only where the device's timestamps measure
    /// that kind of pass ([`crate::timer_check`]).
    Timestamps,
    /// Each step submitted alone and waited for: the wall clock of its submission
    /// ([`Renderer::render_timed`]).
    WallClock,
}

/// The times of a frame's executed steps.
#[derive(Debug, Clone, PartialEq)]
pub struct PassTimes {
    pub source: TimeSource,
    /// Milliseconds per executed step (aligned with the report's `steps`); `None` for a step
    /// whose kind of pass this device's timestamps do not measure: no number is better than a
    /// wrong one.
    pub ms: Vec<Option<f64>>,
}

impl PassTimes {
    /// The sum over the steps, if every step was measured.
    pub fn total(&self) -> Option<f64> {
        self.ms.iter().copied().sum()
    }

    /// Whether every step was measured.
    pub fn complete(&self) -> bool {
        self.ms.iter().all(Option::is_some)
    }
}

/// The timestamp times of an earlier frame that did not wait for them.
#[derive(Debug, Clone, PartialEq)]
pub struct LateTimings {
    /// The frame's number ([`Renderer::frames`] after it was submitted).
    pub frame: u64,
    pub steps: Vec<String>,
    /// As [`PassTimes::ms`].
    pub ms: Vec<Option<f64>>,
}

/// Frames submitted, and of each frame whose timestamps are not read yet its step names and
/// whether the device's timestamps measure each of them.
type FrameLog = (u64, VecDeque<(u64, Vec<String>, Vec<bool>)>);

pub struct Renderer {
    pub(crate) graph: Arc<Graph>,
    pub(crate) plan: Plan,
    pub(crate) cache: GpuCache,
    /// The cache generation this renderer was built in.
    pub(crate) generation: u64,
    /// By physical texture.
    pub(crate) textures: IdVec<PhysicalId, Leased>,
    pub(crate) views: IdVec<PhysicalId, TextureViews>,
    /// By step.
    pub(crate) steps: IdVec<StepId, Prepared>,
    pub(crate) uniforms: IdVec<StepId, Vec<UniformSlot>>,
    pub(crate) keys: IdVec<StepId, StepKey>,
    pub(crate) scene: Arc<SceneBuffers>,
    /// The objects and the BVH of their triangles (if a step binds it), behind a lock for the
    /// same reason as `change`.
    pub(crate) objects: Mutex<(Objects, Option<SceneBvh>)>,
    pub(crate) timestamps: Option<Timestamps>,
    /// Whether the device's timestamps measure compute and render passes (with `timestamps`).
    pub(crate) timers: Option<PassTimers>,
    pub(crate) sizes: FrameSizes,
    pub(crate) histories: Histories,
    /// What ran with which uniforms, for change-driven frames. Behind a lock so that rendering
    /// stays `&self`: callers hold the renderer by reference while they read textures back.
    pub(crate) change: Mutex<ChangeState>,
    /// Frames submitted, and the step names of those whose timings are not read yet.
    pub(crate) frames: Mutex<FrameLog>,
    /// Whether frames encode the compute variants their clock selects
    /// ([`crate::frame_facts`]); off, every frame runs the unspecialised ones.
    pub(crate) specialised: AtomicBool,
    /// Whether the steps a host step's inputs do not come from and that need nothing it writes
    /// are submitted before its kernel runs, so the GPU works while the CPU does (on by default;
    /// off to measure it).
    pub(crate) host_overlap: AtomicBool,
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
        let timers = timestamps.as_ref().map(|_| gpu.pass_timers());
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
            timers,
            sizes,
            histories,
            change,
            frames: Mutex::new((0, VecDeque::new())),
            specialised: AtomicBool::new(true),
            host_overlap: AtomicBool::new(true),
        })
    }

    /// Whether frames run the compute pipelines specialised on their frame facts (the default)
    /// or the unspecialised ones, which must give the same images ([`crate::frame_facts`]).
    pub fn set_specialised(&self, on: bool) {
        self.specialised.store(on, Ordering::Relaxed);
    }

    /// The change state; a panic while it was held leaves it unknown, so the next frame is full.
    pub(crate) fn change_state(&self) -> MutexGuard<'_, ChangeState> {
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

    /// Whether a host step's kernel overlaps the GPU steps its inputs do not come from and that
    /// need nothing it writes (on by default). Off, the steps run in plan order, the GPU idle
    /// during the kernel.
    pub fn set_host_overlap(&self, on: bool) {
        self.host_overlap
            .store(on, std::sync::atomic::Ordering::Relaxed);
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

    pub(crate) fn objects(&self) -> MutexGuard<'_, (Objects, Option<SceneBvh>)> {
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
    /// them in plan order (a host step's kernel runs while the GPU runs the later steps that
    /// need nothing it writes), submits and waits. The others keep their outputs of an earlier frame.
    pub fn render(&self, gpu: &Gpu, frame: &FrameInputs) -> Result<FrameReport, GpuError> {
        self.run(gpu, frame, Submission::Wait)
    }

    /// Like [`Renderer::render`], but submits each step alone and waits for it, so that each
    /// step's time is the wall clock of its own submission: a measurement on any device, for
    /// those whose timestamps do not measure some kind of pass ([`Gpu::pass_timers`]), at the
    /// cost of the overlap between passes a GPU would otherwise have.
    pub fn render_timed(&self, gpu: &Gpu, frame: &FrameInputs) -> Result<FrameReport, GpuError> {
        self.run(gpu, frame, Submission::PerStep)
    }

    /// Whether this device's timestamps leave some kind of pass unmeasured, so that measuring
    /// every step takes [`Renderer::render_timed`].
    pub fn needs_wall_clock(&self) -> bool {
        self.timers.as_ref().is_some_and(|t| !t.all_trusted())
    }

    /// A waited frame whose every step is measured: by timestamps where this device's measure
    /// its passes, else each step alone by the wall clock ([`Renderer::render_timed`]).
    pub fn render_measured(&self, gpu: &Gpu, frame: &FrameInputs) -> Result<FrameReport, GpuError> {
        if self.needs_wall_clock() {
            self.render_timed(gpu, frame)
        } else {
            self.render(gpu, frame)
        }
    }

    /// What the check of this device's timestamps found (`None`: it has no timestamp queries).
    pub fn pass_timers(&self) -> Option<&PassTimers> {
        self.timers.as_ref()
    }

    /// Like [`Renderer::render`], but does not wait for the GPU: the report has no GPU times
    /// ([`Renderer::late_timings`] reads them when they are ready) and its `wall_ms` is the time
    /// to encode and submit. Reading a texture back still waits for it.
    pub fn render_async(&self, gpu: &Gpu, frame: &FrameInputs) -> Result<FrameReport, GpuError> {
        self.run(gpu, frame, Submission::Async)
    }

    /// The timestamp times of the oldest frame rendered with [`Renderer::render_async`] whose
    /// queries the GPU has finished, if any. Polls the device without waiting.
    pub fn late_timings(&self, gpu: &Gpu) -> Option<LateTimings> {
        let ts = self.timestamps.as_ref()?;
        let _ = gpu.device.poll(wgpu::PollType::Poll);
        let (frame, stamped_ms) = ts.take(gpu)?;
        let mut frames = self.frames.lock().ok()?;
        frames.1.retain(|(f, _, _)| *f >= frame);
        let (steps, trusted) = match frames.1.front() {
            Some((f, _, _)) if *f == frame => frames.1.pop_front().map(|(_, s, t)| (s, t))?,
            _ => return None,
        };
        let ms = stamped_ms
            .into_iter()
            .zip(trusted)
            .map(|(ms, trusted)| trusted.then_some(ms))
            .collect();
        Some(LateTimings { frame, steps, ms })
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
