//! Frame-to-frame state, the executor's half: the frame clock that `Builtin(Frame)` blocks show,
//! when a history starts again, when a still view stops, and the copies into the history
//! textures (`NAME@last_frame`, see [`bounce_graph::HISTORY_SUFFIX`]).
//!
//! The rules:
//! - A history **resets** (the clock's index goes back to 0, and shaders ignore what they read
//!   of the previous frame) on a renderer's first frame, that is a new plan, a resize or a
//!   reload, and whenever something the history depends on changes other than the camera: the
//!   uniform bytes (lights, parameters) of the steps that read a history or feed one, and the
//!   scene's geometry. The compiler's dependencies say which steps those are; the camera is
//!   left out because reprojection follows it.
//! - A camera move **advances** the clock and tells shaders where the camera was
//!   (`prev_view_proj`, `moved`), so they keep the history reprojection validates.
//! - A frame in which objects moved ([`crate::objects::Objects::moved`]) advances it too and
//!   says so (`objects_moved`): the G-buffer tells shaders where each point was, and they
//!   shorten the history while the lighting moves with the objects. Like a camera move it
//!   starts a still view's count again, so the histories grow back to their cap after the
//!   objects stop.
//! - A still view advances the clock for `still_frames` frames (the pipeline's
//!   [`bounce_graph::Pipeline::still_frames`] parameter, 1 without it), then **stands still**:
//!   the Frame blocks and the history tags repeat the last frame's, so change-driven execution
//!   ([`crate::change`]) runs nothing.
//! - After a frame, each texture with a history that a step wrote is copied into its history
//!   texture. A copy rather than swapping the two textures' roles: a swap would need two sets of
//!   bind groups for every pass touching either texture, and the copy is one transfer.

use crate::bindings::{UniformSlot, UniformSource};
use crate::change::hash_of;
use bounce_graph::plan::{BoundResource, HistoryCopy, PlannedStep};
use bounce_graph::{Builtin, Graph, IdVec, ParamValues, PhysicalId, Plan, ResourceId, StepId};
use glam::{Mat4, Vec2};
use std::hash::{Hash, Hasher};

/// What the Frame block shows this frame.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Clock {
    /// Frames since the history was reset (0: nothing to reuse).
    pub index: u32,
    /// The camera's view-projection of the previous frame (the current one at index 0).
    pub prev_view_proj: Mat4,
    pub moved: bool,
    /// Whether an object moved since the previous frame.
    pub objects_moved: bool,
    /// How many times the history was reset: two histories never share a tag.
    pub epoch: u64,
    /// This frame's sub-pixel offset of the camera's projection, in pixels ([`crate::jitter`];
    /// zero unless the pipeline's `jitter` parameter is on).
    pub jitter: Vec2,
    /// Frames since the camera or an object last moved, or since the reset (0 in the frame that
    /// moved or reset): how many frames of a still view a history has seen.
    pub steady: u32,
}

impl Clock {
    /// A different number each frame of a history, the same for the same index: a render of N
    /// frames is reproducible. (PCG, as shaders/lib/sampling.wgsl.)
    pub fn seed(&self) -> u32 {
        let state = self
            .index
            .wrapping_add(1)
            .wrapping_mul(747796405)
            .wrapping_add(2891336453);
        let word = ((state >> ((state >> 28) + 4)) ^ state).wrapping_mul(277803737);
        (word >> 22) ^ word
    }
}

/// The clock's state between frames.
#[derive(Debug, Default)]
pub(crate) struct FrameHistory {
    clock: Clock,
    key: Option<u64>,
    camera: Option<Mat4>,
    /// Frames rendered since the last reset or camera move.
    still: u32,
}

impl FrameHistory {
    /// This frame's clock, from the reset `key` (see [`Histories::reset_key`]), the camera's
    /// view-projection, whether objects moved since the last frame, how many frames a still
    /// view renders and whether the frames are jittered.
    pub fn next(
        &mut self,
        key: u64,
        camera: Mat4,
        objects_moved: bool,
        still_frames: u32,
        jitter: bool,
    ) -> Clock {
        let jitter_at = |index| match jitter {
            true => crate::jitter::offset(index),
            false => Vec2::ZERO,
        };
        let epoch = self.clock.epoch;
        let index = self.clock.index.saturating_add(1);
        match self.camera {
            _ if self.key != Some(key) => {
                self.clock = Clock {
                    index: 0,
                    prev_view_proj: camera,
                    moved: false,
                    objects_moved: false,
                    epoch: epoch + 1,
                    jitter: jitter_at(0),
                    steady: 0,
                };
                self.still = 1;
            }
            Some(last) if last != camera || objects_moved => {
                self.clock = Clock {
                    index,
                    prev_view_proj: last,
                    moved: last != camera,
                    objects_moved,
                    epoch,
                    jitter: jitter_at(index),
                    steady: 0,
                };
                self.still = 1;
            }
            // The frame after a motion always advances: its passes rerun (the instances' last
            // transforms changed), and must not see this frame's `objects_moved` again.
            _ if self.still < still_frames.max(1) || self.clock.objects_moved => {
                self.clock = Clock {
                    index,
                    prev_view_proj: camera,
                    moved: false,
                    objects_moved: false,
                    epoch,
                    jitter: jitter_at(index),
                    steady: self.clock.steady.saturating_add(1),
                };
                self.still += 1;
            }
            // Full: the clock stands still, so this frame's blocks are the last frame's.
            _ => {}
        }
        self.key = Some(key);
        self.camera = Some(camera);
        self.clock
    }

    /// After a failed frame nothing is known of the histories: the next frame resets them.
    pub fn forget(&mut self) {
        self.key = None;
    }

    pub fn clock(&self) -> Clock {
        self.clock
    }
}

/// What a renderer knows of its plan's histories, fixed for its life.
#[derive(Debug, Default)]
pub(crate) struct Histories {
    /// Per step: it reads a history, or feeds a step that does.
    upstream: IdVec<StepId, bool>,
    /// Per [`Plan::history`] entry: the step that writes its texture.
    writers: Vec<Option<StepId>>,
    copies: Vec<HistoryCopy>,
    /// The pipeline's `still_frames` parameter.
    still_frames: Option<String>,
    /// The pipeline's `jitter` parameter.
    jitter: Option<String>,
}

impl Histories {
    pub fn new(graph: &Graph, plan: &Plan) -> Histories {
        let reads_history = |step: &PlannedStep| match step {
            PlannedStep::Pass { bindings, .. } => bindings.iter().any(|b| {
                matches!(b.resource, BoundResource::Texture { resource, written: false, .. }
                    if graph.resources[resource].history_of.is_some())
            }),
            PlannedStep::Clear { .. } => false,
        };
        let mut upstream: IdVec<StepId, bool> = plan.steps.iter().map(reads_history).collect();
        // Producers precede readers: one sweep from the back settles it.
        for i in plan.steps.ids().rev() {
            if upstream[i] {
                for input in plan.dependencies.get(i).into_iter().flat_map(|d| &d.inputs) {
                    if let Some(u) = upstream.get_mut(input.producer) {
                        *u = true;
                    }
                }
            }
        }
        let writes = |step: &PlannedStep, r: ResourceId| match step {
            PlannedStep::Pass { targets, depth, .. } => {
                targets.iter().chain(depth.iter()).any(|t| t.resource == r)
            }
            PlannedStep::Clear { resource, .. } => *resource == r,
        };
        let writers = plan
            .history
            .iter()
            .map(|h| plan.steps.position(|s| writes(s, h.source)))
            .collect();
        Histories {
            upstream,
            writers,
            copies: plan.history.clone(),
            still_frames: graph.loaded.pipeline.still_frames.clone(),
            jitter: graph.loaded.pipeline.jitter.clone(),
        }
    }

    pub fn is_empty(&self) -> bool {
        self.copies.is_empty()
    }

    /// How many frames a still view renders.
    pub fn still_frames(&self, params: &ParamValues) -> u32 {
        self.still_frames
            .as_deref()
            .and_then(|p| params.int(p))
            .and_then(|n| u32::try_from(n).ok())
            .unwrap_or(1)
            .max(1)
    }

    /// Whether this frame's projection is jittered: the pipeline has a history and its `jitter`
    /// parameter is on.
    pub fn jitter(&self, params: &ParamValues) -> bool {
        !self.copies.is_empty()
            && self
                .jitter
                .as_deref()
                .and_then(|p| params.bool(p))
                .unwrap_or(false)
    }

    /// A hash of what the histories depend on besides the camera: the uniform bytes of the
    /// steps upstream of a history other than Camera, View and Frame blocks, and the geometry.
    pub fn reset_key(
        &self,
        uniforms: &IdVec<StepId, Vec<UniformSlot>>,
        blocks: &IdVec<StepId, Vec<Vec<u8>>>,
        geometry_version: u64,
    ) -> u64 {
        let mut h = std::collections::hash_map::DefaultHasher::new();
        geometry_version.hash(&mut h);
        for (i, slots) in uniforms.enumerate() {
            if !self.upstream.get(i).copied().unwrap_or(false) {
                continue;
            }
            for (k, slot) in slots.iter().enumerate() {
                let followed = matches!(
                    slot.source,
                    UniformSource::Builtin(Builtin::Camera | Builtin::View | Builtin::Frame, _)
                );
                if !followed {
                    (i, k, blocks.get(i).and_then(|b| b.get(k))).hash(&mut h);
                }
            }
        }
        h.finish()
    }

    /// The tags the history textures hold this frame: what their readers' tags are made of
    /// ([`crate::change::step_tags`]). They change with the clock, and only with it.
    pub fn tags(&self, clock: &Clock) -> Vec<(ResourceId, u64)> {
        self.copies
            .iter()
            .map(|c| {
                (
                    c.history,
                    hash_of(("history", c.history, clock.epoch, clock.index)),
                )
            })
            .collect()
    }

    /// Copies each texture a step of this frame wrote into its history.
    pub fn encode_copies(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        textures: &IdVec<PhysicalId, &wgpu::Texture>,
        ran: &IdVec<StepId, bool>,
    ) {
        for (copy, writer) in self.copies.iter().zip(&self.writers) {
            let wrote = writer.is_some_and(|w| ran.get(w).copied().unwrap_or(false));
            let (Some(from), Some(to)) = (textures.get(copy.from), textures.get(copy.to)) else {
                continue;
            };
            if wrote {
                encoder.copy_texture_to_texture(
                    from.as_image_copy(),
                    to.as_image_copy(),
                    from.size(),
                );
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn camera(x: f32) -> Mat4 {
        Mat4::from_translation(glam::Vec3::new(x, 0.0, 0.0))
    }

    #[test]
    fn a_still_view_advances_for_its_frames_then_stands_still() {
        let mut h = FrameHistory::default();
        let indices: Vec<u32> = (0..6)
            .map(|_| h.next(7, camera(0.0), false, 4, false).index)
            .collect();
        assert_eq!(indices, [0, 1, 2, 3, 3, 3]);
    }

    #[test]
    fn a_camera_move_advances_and_remembers_the_last_camera() {
        let mut h = FrameHistory::default();
        h.next(7, camera(0.0), false, 2, false);
        h.next(7, camera(0.0), false, 2, false);
        let moved = h.next(7, camera(1.0), false, 2, false);
        assert_eq!(moved.index, 2);
        assert!(moved.moved);
        assert_eq!(moved.prev_view_proj, camera(0.0));
        // A still camera after the move accumulates again, up to the cap.
        let still = h.next(7, camera(1.0), false, 2, false);
        assert_eq!((still.index, still.moved), (3, false));
        assert_eq!(still.prev_view_proj, camera(1.0));
        assert_eq!(h.next(7, camera(1.0), false, 2, false).index, 3);
    }

    #[test]
    fn moved_objects_advance_the_clock_and_start_the_still_count_again() {
        let mut h = FrameHistory::default();
        for _ in 0..3 {
            h.next(7, camera(0.0), false, 2, false);
        }
        // Standing still (two frames of a still view), until an object moves.
        assert_eq!(h.clock().index, 1);
        let moved = h.next(7, camera(0.0), true, 2, false);
        assert_eq!(
            (moved.index, moved.moved, moved.objects_moved),
            (2, false, true)
        );
        assert_eq!(moved.prev_view_proj, camera(0.0));
        // Stopped: a still view's frames again, then the clock stands still.
        let indices: Vec<(u32, bool)> = (0..3)
            .map(|_| {
                let c = h.next(7, camera(0.0), false, 2, false);
                (c.index, c.objects_moved)
            })
            .collect();
        assert_eq!(indices, [(3, false), (3, false), (3, false)]);
    }

    #[test]
    fn another_key_resets_the_history() {
        let mut h = FrameHistory::default();
        let first = h.next(7, camera(0.0), false, 8, false);
        h.next(7, camera(0.0), false, 8, false);
        let reset = h.next(8, camera(0.0), false, 8, false);
        assert_eq!(reset.index, 0);
        assert!(reset.epoch > first.epoch);
        h.forget();
        assert_eq!(h.next(8, camera(0.0), false, 8, false).index, 0);
    }

    #[test]
    fn a_jittered_history_moves_each_frame_and_keeps_its_offset_once_still() {
        let mut h = FrameHistory::default();
        let offsets: Vec<Vec2> = (0..3)
            .map(|_| h.next(7, camera(0.0), false, 3, true).jitter)
            .collect();
        assert_eq!(offsets[0], crate::jitter::offset(0));
        assert_ne!(offsets[1], offsets[0]);
        assert_ne!(offsets[2], offsets[1]);
        // Full: the clock stands still, and so does the projection.
        let full = h.next(7, camera(0.0), false, 3, true);
        assert_eq!((full.jitter, full.steady), (offsets[2], 2));
        let moved = h.next(7, camera(1.0), false, 3, true);
        assert_eq!(
            (moved.steady, h.next(7, camera(1.0), false, 3, true).steady),
            (0, 1)
        );
        let mut plain = FrameHistory::default();
        assert_eq!(
            plain.next(7, camera(0.0), false, 3, false).jitter,
            Vec2::ZERO
        );
    }

    #[test]
    fn seeds_differ_per_frame_and_repeat_per_index() {
        let seeds: Vec<u32> = (0..64)
            .map(|index| {
                Clock {
                    index,
                    ..Clock::default()
                }
                .seed()
            })
            .collect();
        let mut unique = seeds.clone();
        unique.sort_unstable();
        unique.dedup();
        assert_eq!(unique.len(), seeds.len());
        let again = Clock {
            index: 5,
            epoch: 9,
            ..Clock::default()
        };
        assert_eq!(again.seed(), seeds[5]);
    }
}
