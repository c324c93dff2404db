//! One frame of a [`Renderer`]: decide which steps run, write their uniforms, encode and submit
//! them, and record what ran.
//!
//! The decision comes first and touches no GPU object, so a frame that fails later leaves the
//! change state as if it never ran (the next frame is full).

use crate::bindings::{UniformSlot, UniformSource};
use crate::builtins::builtin_value;
use crate::change::{ChangeState, close_over, forget, own_reasons, record, step_tags};
use crate::culling::Rect;
use crate::encode::{DrawCount, Encoding, step_name};
use crate::executor::{FrameReport, PassTimes, Renderer, TimeSource};
use crate::frame::FrameInputs;
use crate::frame_facts::FrameFacts;
use crate::history::Clock;
use crate::objects::Objects;
use crate::pipelines::Prepared;
use crate::step_geometry::{FrameGeometry, frame_geometry};
use crate::uniforms::{fill_block, parameter_value};
use crate::{Gpu, GpuError};
use bounce_graph::{Builtin, IdVec, PhysicalId, StepId};
use std::sync::atomic::Ordering;
use std::time::Instant;

/// A waited frame's timestamps must account for this share of its wall clock (which adds only
/// the submission, the history copies and the wait), or they missed work.
const ACCOUNTED: f64 = 0.75;
/// Shorter frames are not judged: there the submission's own overhead decides the share.
const MIN_ACCOUNTED_MS: f64 = 4.0;

/// What a frame's report adds to the name of a host pass that copied its input through,
/// waiting for the view to settle (`once_settled`), instead of running its kernel.
pub const WAITING: &str = " (waiting to settle)";

/// A frame's commands while they are encoded and submitted in parts.
struct Submitting {
    encoder: wgpu::CommandEncoder,
    executed: Executed,
    /// When the frame's first commands were submitted.
    submitted: Option<Instant>,
    /// A host step's inputs on their way back, while the steps that overlap its kernel are
    /// encoded.
    pending: Option<crate::host::HostInputs>,
}

/// One thing a frame does, in order.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Action {
    /// Encode a step (a host step that copies or runs alone: run it).
    Step(StepId),
    /// Submit what is encoded with the host step's input copies.
    HostBegin(StepId),
    /// Submit what was encoded since, then run the host step's kernel and upload its output.
    HostFinish(StepId),
}

/// How a frame is submitted.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Submission {
    /// One submission; the frame does not wait for it.
    Async,
    /// One submission, waited for; its steps are timed by timestamps.
    Wait,
    /// One submission per step, each waited for: each step's time is its own wall clock.
    PerStep,
}

/// What a frame decided before touching the GPU.
struct Decision {
    clock: Clock,
    /// Per step, per uniform slot: this frame's bytes.
    blocks: IdVec<StepId, Vec<Vec<u8>>>,
    tags: IdVec<StepId, u64>,
    bases: IdVec<StepId, u64>,
    run: IdVec<StepId, bool>,
    partial: IdVec<StepId, Option<Vec<Vec<Rect>>>>,
    geometry: FrameGeometry,
    /// The view settles in this frame or settled before: its history is full (the pipeline's
    /// `still_frames` frames without a move), or the caller renders no later frame.
    settled: bool,
}

/// What a frame encoded, by executed step.
#[derive(Default)]
struct Executed {
    names: Vec<String>,
    drawn: Vec<DrawCount>,
    regions: Vec<Option<Vec<Vec<Rect>>>>,
    skipped: Vec<String>,
    /// The steps encoded while a host step's kernel waited for them to be submitted.
    overlapped: Vec<String>,
    /// Whether the device's timestamps measure the step's kind of pass.
    stamped: Vec<bool>,
    /// [`Submission::PerStep`]: each step's wall clock, submission to completion.
    wall: Vec<f64>,
}

impl Renderer {
    pub(crate) fn run(
        &self,
        gpu: &Gpu,
        frame: &FrameInputs,
        how: Submission,
    ) -> Result<FrameReport, GpuError> {
        let mut state = self.change_state();
        let mut objects = self.objects();
        let (objects, bvh) = &mut *objects;
        let mut decision = self.decide(&mut state, objects, frame);
        self.write_uniforms(gpu, &mut state, &decision);
        objects.upload(gpu);
        if let Some(bvh) = bvh
            && self
                .keys
                .enumerate()
                .any(|(i, k)| decision.run[i] && k.geometry.bvh)
        {
            bvh.update(gpu, objects, &self.scene);
        }
        // Until the frame is known to have been accepted, what ran is unknown: a failure below
        // leaves the next frame full.
        state.force_full = true;
        let submitted = self.submit(gpu, &mut decision, (objects, &frame.params), how);
        let (executed, number, wall_ms) = match submitted {
            Ok(done) => done,
            Err(e) => {
                forget(&mut state, &self.keys, &decision.run);
                state.history.forget();
                return Err(e);
            }
        };
        record(&mut state, &self.keys, &decision.tags, &decision.run);
        state.record_drawn(&self.keys, &decision.bases, &decision.run, objects);
        state.force_full = false;
        objects.frame_done();
        drop(state);
        let times = self.frame_times(gpu, how, (number, wall_ms), &executed);
        Ok(FrameReport {
            clock: decision.clock,
            steps: executed.names,
            drawn: executed.drawn,
            partial: executed.regions,
            skipped: executed.skipped,
            overlapped: executed.overlapped,
            times,
            wall_ms,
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

    /// The frame's clock and uniform bytes. The blocks the clock does not show decide the clock
    /// (Frame blocks are left out of the reset key); then the Frame blocks are filled with it.
    fn clock_and_blocks(
        &self,
        state: &mut ChangeState,
        objects: &Objects,
        frame: &FrameInputs,
    ) -> (Clock, IdVec<StepId, Vec<Vec<u8>>>) {
        let last = state.history.clock();
        let mut blocks: IdVec<StepId, Vec<Vec<u8>>> = self
            .uniforms
            .iter()
            .map(|slots| slots.iter().map(|s| self.block(s, frame, &last)).collect())
            .collect();
        let key = self
            .histories
            .reset_key(&self.uniforms, &blocks, state.geometry_version);
        let lights = self.histories.light_key(&self.uniforms, &blocks);
        let camera = frame.camera.projection * frame.camera.view;
        let still = self.histories.still_frames(&frame.params);
        let jitter = self.histories.jitter(&frame.params);
        let clock = state
            .history
            .next(key, lights, camera, objects.moved(), still, jitter);
        if clock != last {
            // The Camera blocks too: the clock's jitter offsets the projection.
            for (i, slots) in self.uniforms.enumerate() {
                for (k, slot) in slots.iter().enumerate() {
                    if matches!(
                        slot.source,
                        UniformSource::Builtin(Builtin::Frame | Builtin::Camera, _)
                    ) {
                        blocks[i][k] = self.block(slot, frame, &clock);
                    }
                }
            }
        }
        (clock, blocks)
    }

    /// Which steps run this frame (those whose inputs changed, and what depends on them), and
    /// which of the raster passes among them redo only part of their targets.
    fn decide(&self, state: &mut ChangeState, objects: &Objects, frame: &FrameInputs) -> Decision {
        let (clock, blocks) = self.clock_and_blocks(state, objects, frame);
        let full = state.force_full || !self.plan.change_driven;
        let mut geometry = frame_geometry(&self.graph, &self.plan, &self.keys, frame, objects);
        let (tags, bases) = step_tags(
            &self.keys,
            &blocks,
            (state.geometry_version, &geometry.seen),
            self.graph.resources.len(),
            &self.histories.tags(&clock),
        );
        let own = own_reasons(&self.keys, &tags, state, full);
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
            let clearable = |i| {
                matches!(
                    self.steps.get(i),
                    Some(Prepared::Render {
                        partial_clear: Some(_),
                        ..
                    })
                )
            };
            crate::partial::plan_frame(
                &self.plan,
                (&self.keys, &bases),
                clearable,
                &run,
                state,
                objects,
                &mut geometry.draws,
            )
        };
        let still = self.histories.still_frames(&frame.params);
        Decision {
            settled: frame.last || clock.steady.saturating_add(1) >= still,
            clock,
            blocks,
            tags,
            bases,
            run,
            partial,
            geometry,
        }
    }

    /// Writes the uniform blocks of the steps that run whose bytes changed.
    fn write_uniforms(&self, gpu: &Gpu, state: &mut ChangeState, decision: &Decision) {
        for (i, slots) in self.uniforms.enumerate() {
            if !decision.run[i] {
                continue;
            }
            for (k, slot) in slots.iter().enumerate() {
                let data = &decision.blocks[i][k];
                if state.bytes[i][k].as_deref() != Some(data.as_slice()) {
                    gpu.queue.write_buffer(&slot.buffer, 0, data);
                    state.bytes[i][k] = Some(data.clone());
                }
            }
        }
    }

    /// Encodes the steps that run and submits them as `how` says. Returns what ran, the
    /// frame's number and its wall clock.
    fn submit(
        &self,
        gpu: &Gpu,
        decision: &mut Decision,
        (objects, params): (&Objects, &bounce_graph::ParamValues),
        how: Submission,
    ) -> Result<(Executed, u64, f64), GpuError> {
        let started = Instant::now();
        let scope = gpu.device.push_error_scope(wgpu::ErrorFilter::Validation);
        let ran = decision.run.iter().filter(|&&r| r).count();
        let slot = self
            .timestamps
            .as_ref()
            .filter(|_| ran > 0 && how != Submission::PerStep)
            .and_then(|t| t.free_slot().map(|s| (t, s)));
        let Submitting {
            mut encoder,
            executed,
            mut submitted,
            ..
        } = self.encode_frame(gpu, decision, (objects, params), how, slot)?;
        let textures: IdVec<PhysicalId, &wgpu::Texture> =
            self.textures.iter().map(|t| &t.texture).collect();
        self.histories
            .encode_copies(&mut encoder, &textures, &decision.run);
        if let Some((t, s)) = slot {
            t.resolve(&mut encoder, s, executed.names.len());
        }
        let submitted = *submitted.get_or_insert_with(Instant::now);
        gpu.queue.submit([encoder.finish()]);
        let error = pollster::block_on(scope.pop());
        let number = self.log_frame(slot.is_some(), &executed);
        if let Some((t, s)) = slot {
            t.map(s, number, executed.names.len());
        }
        if how != Submission::Async {
            wait(gpu)?;
        }
        let wall_ms = match how {
            Submission::Async => started.elapsed(),
            Submission::Wait | Submission::PerStep => submitted.elapsed(),
        }
        .as_secs_f64()
            * 1e3;
        if let Some(e) = error {
            return Err(GpuError::Validation {
                context: "rendering the frame".to_owned(),
                message: e.to_string(),
            });
        }
        gpu.take_uncaptured("rendering the frame")?;
        Ok((executed, number, wall_ms))
    }

    /// Encodes the steps that run in [`Renderer::order`], submitting where a host step needs
    /// what came before it (and each step alone with `PerStep`). Returns what is left to submit.
    fn encode_frame(
        &self,
        gpu: &Gpu,
        decision: &mut Decision,
        (objects, params): (&Objects, &bounce_graph::ParamValues),
        how: Submission,
        slot: Option<(&crate::timing::Timestamps, usize)>,
    ) -> Result<Submitting, GpuError> {
        let mut s = Submitting {
            encoder: new_encoder(gpu),
            executed: Executed::default(),
            submitted: None,
            pending: None,
        };
        let facts = if self.specialised.load(Ordering::Relaxed) {
            FrameFacts::of(&decision.clock)
        } else {
            FrameFacts::NONE
        };
        for (i, step) in self.plan.steps.enumerate() {
            if !decision.run[i] {
                s.executed.skipped.push(step_name(&self.graph, step));
            }
        }
        for action in self.order(decision, params, how) {
            let i = match action {
                Action::Step(i) => i,
                Action::HostBegin(i) => {
                    self.begin_overlapped(gpu, &mut s, decision, i)?;
                    continue;
                }
                Action::HostFinish(i) => {
                    self.finish_overlapped(gpu, &mut s, params, i)?;
                    continue;
                }
            };
            let (step, prepared) = (&self.plan.steps[i], &self.steps[i]);
            if let Prepared::Host(host) = prepared {
                self.host_in_place(gpu, &mut s, (decision, params, how), (i, host))?;
                continue;
            }
            // Queries are numbered by executed step, so the times line up with the names.
            let ts = slot.map(|(t, _)| (&t.set, s.executed.names.len() as u32 * 2));
            let encoding = Encoding {
                graph: &self.graph,
                views: &self.views,
                scene: &self.scene,
                objects,
                facts,
            };
            let draws = &decision.geometry.draws[i];
            let drawn = encoding.step(&mut s.encoder, step, prepared, draws, ts);
            let executed = &mut s.executed;
            executed.drawn.push(drawn);
            executed.regions.push(decision.partial[i].take());
            executed.names.push(step_name(&self.graph, step));
            if s.pending.is_some() {
                executed.overlapped.push(step_name(&self.graph, step));
            }
            executed.stamped.push(self.stamped(prepared));
            if how == Submission::PerStep {
                s.submitted.get_or_insert_with(Instant::now);
                let done = std::mem::replace(&mut s.encoder, new_encoder(gpu));
                s.executed.wall.push(submit_and_wait(gpu, done)?);
            }
        }
        Ok(s)
    }

    /// A host step whose kernel overlaps later steps: submits what is encoded with the copies
    /// of its inputs.
    fn begin_overlapped(
        &self,
        gpu: &Gpu,
        s: &mut Submitting,
        decision: &mut Decision,
        i: StepId,
    ) -> Result<(), GpuError> {
        let Prepared::Host(host) = &self.steps[i] else {
            return Ok(());
        };
        let before = std::mem::replace(&mut s.encoder, new_encoder(gpu));
        s.submitted.get_or_insert_with(Instant::now);
        s.pending = Some(crate::host::begin_host(gpu, host, &self.textures, before)?);
        self.executed_host(&mut s.executed, decision, i, String::new());
        Ok(())
    }

    /// Submits the steps that overlap the host step's kernel, then runs it and uploads.
    fn finish_overlapped(
        &self,
        gpu: &Gpu,
        s: &mut Submitting,
        params: &bounce_graph::ParamValues,
        i: StepId,
    ) -> Result<(), GpuError> {
        let (Prepared::Host(host), Some(inputs)) = (&self.steps[i], s.pending.take()) else {
            return Ok(());
        };
        let during = std::mem::replace(&mut s.encoder, new_encoder(gpu));
        gpu.queue.submit([during.finish()]);
        crate::host::finish_host(gpu, host, inputs, &self.textures, params)
    }

    /// A host step with nothing overlapping it: a copy while it waits for the view to settle,
    /// else its kernel run where it stands.
    fn host_in_place(
        &self,
        gpu: &Gpu,
        s: &mut Submitting,
        (decision, params, how): (&mut Decision, &bounce_graph::ParamValues, Submission),
        (i, host): (StepId, &crate::host::HostStep),
    ) -> Result<(), GpuError> {
        let mut suffix = String::new();
        if let Some(color) = host.forwards(params, decision.settled) {
            // Waiting for the view to settle: the input passes through, as the pass's
            // fallback would.
            self.forward_host(&mut s.encoder, color, host.output.0);
            suffix.push_str(WAITING);
            if how == Submission::PerStep {
                s.submitted.get_or_insert_with(Instant::now);
                let done = std::mem::replace(&mut s.encoder, new_encoder(gpu));
                s.executed.wall.push(submit_and_wait(gpu, done)?);
            }
        } else {
            let before = std::mem::replace(&mut s.encoder, new_encoder(gpu));
            let started = self.host_step(gpu, host, before, params, how, &mut s.executed)?;
            s.submitted.get_or_insert(started);
        }
        self.executed_host(&mut s.executed, decision, i, suffix);
        Ok(())
    }

    /// What the frame runs, in the order it runs it: the plan's steps that run, except that a
    /// host step running its kernel is split in two around the earlier steps its inputs do not
    /// come from and the later steps that need nothing it writes ([`crate::host::deferrable`],
    /// [`crate::host::overlapping`]), unless each step is timed alone.
    fn order(
        &self,
        decision: &Decision,
        params: &bounce_graph::ParamValues,
        how: Submission,
    ) -> Vec<Action> {
        let overlap = how != Submission::PerStep
            && self.host_overlap.load(std::sync::atomic::Ordering::Relaxed);
        let is_host = |i: StepId| matches!(self.steps.get(i), Some(Prepared::Host(_)));
        let kernel = |i: StepId| match &self.steps[i] {
            Prepared::Host(host) => overlap && host.forwards(params, decision.settled).is_none(),
            _ => false,
        };
        let run = &decision.run;
        // Per overlapping host step: the earlier steps that wait for its inputs' submission and
        // the later ones submitted before its kernel, each step in at most one.
        let mut placed: IdVec<StepId, bool> = IdVec::filled(false, self.plan.steps.len());
        let mut during: Vec<(StepId, Vec<StepId>)> = Vec::new();
        let mut since = None;
        for h in self.plan.steps.ids().filter(|&h| run[h] && is_host(h)) {
            if kernel(h) && !placed[h] {
                let earlier = crate::host::deferrable(&self.plan, run, (since, h), is_host);
                let later = crate::host::overlapping(&self.plan, run, h, is_host);
                let steps: Vec<StepId> = earlier
                    .into_iter()
                    .chain(later)
                    .filter(|&s| !placed[s])
                    .collect();
                steps.iter().for_each(|&s| placed[s] = true);
                during.push((h, steps));
            }
            since = Some(h);
        }
        let mut order = Vec::new();
        for i in self.plan.steps.ids().filter(|&i| run[i] && !placed[i]) {
            match during.iter().find(|(h, _)| *h == i) {
                None => order.push(Action::Step(i)),
                Some((_, steps)) => {
                    order.push(Action::HostBegin(i));
                    order.extend(steps.iter().map(|&s| Action::Step(s)));
                    order.push(Action::HostFinish(i));
                }
            }
        }
        order
    }

    /// Records an executed host step (`suffix` after its name).
    fn executed_host(
        &self,
        executed: &mut Executed,
        decision: &mut Decision,
        i: StepId,
        suffix: String,
    ) {
        executed.drawn.push(DrawCount::default());
        executed.regions.push(decision.partial[i].take());
        executed
            .names
            .push(step_name(&self.graph, &self.plan.steps[i]) + &suffix);
        executed.stamped.push(false);
    }

    /// Runs a host step: submits `before` (what the frame encoded so far, which its inputs
    /// come from), reads the inputs back, runs the kernel and uploads its output; timed alone
    /// when each step is. Returns when `before` was submitted.
    fn host_step(
        &self,
        gpu: &Gpu,
        host: &crate::host::HostStep,
        before: wgpu::CommandEncoder,
        params: &bounce_graph::ParamValues,
        how: Submission,
        executed: &mut Executed,
    ) -> Result<Instant, GpuError> {
        let started = Instant::now();
        let inputs = crate::host::begin_host(gpu, host, &self.textures, before)?;
        crate::host::finish_host(gpu, host, inputs, &self.textures, params)?;
        if how == Submission::PerStep {
            wait(gpu)?;
            executed.wall.push(started.elapsed().as_secs_f64() * 1e3);
        }
        Ok(started)
    }

    /// Copies a waiting host pass's `color` input to its output.
    fn forward_host(&self, encoder: &mut wgpu::CommandEncoder, from: PhysicalId, to: PhysicalId) {
        let (from, to) = (&self.textures[from].texture, &self.textures[to].texture);
        encoder.copy_texture_to_texture(from.as_image_copy(), to.as_image_copy(), from.size());
    }

    /// Whether this device's timestamps measure a step of this kind.
    fn stamped(&self, prepared: &Prepared) -> bool {
        self.timers.as_ref().is_some_and(|t| match prepared {
            Prepared::Compute { .. } => t.compute.trusted,
            Prepared::Render { .. } | Prepared::Clear => t.render.trusted,
            Prepared::Host(_) => false,
        })
    }

    /// Counts the frame and, if its queries were resolved, remembers its steps for
    /// [`Renderer::late_timings`]. Returns its number.
    fn log_frame(&self, queried: bool, executed: &Executed) -> u64 {
        let mut frames = self.frames.lock().unwrap_or_else(|p| p.into_inner());
        frames.0 += 1;
        let number = frames.0;
        if queried {
            frames
                .1
                .push_back((number, executed.names.clone(), executed.stamped.clone()));
        }
        number
    }

    /// The frame's step times, where it has them. A waited frame whose timestamps account for
    /// too little of its wall clock missed work: its times are marked, not given.
    fn frame_times(
        &self,
        gpu: &Gpu,
        how: Submission,
        (number, wall_ms): (u64, f64),
        executed: &Executed,
    ) -> Option<PassTimes> {
        match how {
            Submission::PerStep => Some(PassTimes {
                source: TimeSource::WallClock,
                ms: executed.wall.iter().copied().map(Some).collect(),
            }),
            Submission::Async => None,
            Submission::Wait => {
                self.timestamps.as_ref()?;
                if executed.names.is_empty() {
                    return Some(PassTimes {
                        source: TimeSource::Timestamps,
                        ms: Vec::new(),
                    });
                }
                let mut times = PassTimes {
                    source: TimeSource::Timestamps,
                    ms: self.own_timings(gpu, number)?,
                };
                let missed = times
                    .total()
                    .is_some_and(|t| wall_ms >= MIN_ACCOUNTED_MS && t < ACCOUNTED * wall_ms);
                if missed {
                    times.ms.iter_mut().for_each(|ms| *ms = None);
                }
                Some(times)
            }
        }
    }

    /// This (waited-for) frame's timestamp times; older frames' are dropped on the way.
    fn own_timings(&self, gpu: &Gpu, number: u64) -> Option<Vec<Option<f64>>> {
        loop {
            let late = self.late_timings(gpu)?;
            if late.frame == number {
                return Some(late.ms);
            }
        }
    }
}

fn new_encoder(gpu: &Gpu) -> wgpu::CommandEncoder {
    gpu.device
        .create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("frame"),
        })
}

fn wait(gpu: &Gpu) -> Result<(), GpuError> {
    gpu.device
        .poll(wgpu::PollType::wait_indefinitely())
        .map(|_| ())
        .map_err(|e| GpuError::Validation {
            context: "waiting for the frame".to_owned(),
            message: e.to_string(),
        })
}

/// Submits one step's commands alone and waits for them: their wall clock in milliseconds.
fn submit_and_wait(gpu: &Gpu, encoder: wgpu::CommandEncoder) -> Result<f64, GpuError> {
    let started = Instant::now();
    gpu.queue.submit([encoder.finish()]);
    wait(gpu)?;
    Ok(started.elapsed().as_secs_f64() * 1e3)
}
