//! Change-driven execution, the executor's half: which steps of a frame run.
//!
//! Every frame each step gets a **tag**, a hash of everything its outputs are computed from:
//! what defines its pipeline and targets (fixed when the renderer is built: the shader source,
//! formats, sizes, load operations, dispatch, the scene's contents for a rasterising step), the
//! bytes of its uniform blocks this frame (camera, light, parameters and view settings are
//! exactly these bytes), for a step that draws the objects or binds their BVH what it sees of
//! them this frame ([`crate::step_geometry`]: the objects in its view and where they stand) and
//! the geometry version, and the tags of the
//! textures it reads. Output `k` of a step is tagged `hash(step tag, k)`. A physical texture
//! records the tag of what it holds.
//!
//! A step runs iff
//! - a full frame was asked for (or the plan was not compiled for change-driven execution),
//! - it declares `depends_on: [Always]`,
//! - one of its *tracked* outputs (kept, not discarded, in a physical texture of its own) does
//!   not hold its tag this frame: it never ran, a uniform or an input changed, or the texture
//!   came from another plan with other contents (or none),
//! - it has no tracked output and its tag differs from the one it last ran with in this
//!   renderer,
//! - a producer of one of its inputs runs this frame,
//! - or it produces a texture whose physical texture is shared with other residents (a transient
//!   texture) and a reader of that texture runs: the contents are not guaranteed to be there.
//!
//! Because tags describe contents, not renderers, a texture that a renderer of another plan
//! gives back to the [`crate::GpuCache`] keeps its record: a view switch or a toggle that leaves
//! a pass's inputs alone does not rerun it. Skipped steps leave their outputs as they were; the
//! plan ([`bounce_graph::depends`]) keeps every texture a skipped producer's reader may need in a
//! physical texture of its own.

use bounce_graph::depends::StepInput;
use bounce_graph::{IdVec, PhysicalId, ResourceId, StepId};
use std::collections::hash_map::DefaultHasher;
use std::hash::{Hash, Hasher};

/// What the renderer remembers between frames.
#[derive(Debug, Default)]
pub(crate) struct ChangeState {
    /// Per physical texture: the tag of what it holds (`None`: unknown).
    pub content: IdVec<PhysicalId, Option<u64>>,
    /// Per step: the tag it last ran with.
    pub last_tag: IdVec<StepId, Option<u64>>,
    /// Per step, per uniform slot: the bytes last written to it.
    pub bytes: IdVec<StepId, Vec<Option<Vec<u8>>>>,
    /// Per step that draws the objects: what its last run drew with.
    pub drawn_with: IdVec<StepId, Option<crate::partial::DrawnWith>>,
    pub geometry_version: u64,
    /// The next frame runs every step.
    pub force_full: bool,
    /// The frame clock of the plan's histories.
    pub history: crate::history::FrameHistory,
}

impl ChangeState {
    pub fn new(
        slots_per_step: &IdVec<StepId, usize>,
        content: IdVec<PhysicalId, Option<u64>>,
    ) -> ChangeState {
        ChangeState {
            content,
            last_tag: IdVec::filled(None, slots_per_step.len()),
            bytes: slots_per_step.iter().map(|&n| vec![None; n]).collect(),
            drawn_with: IdVec::filled(None, slots_per_step.len()),
            geometry_version: 0,
            force_full: false,
            history: Default::default(),
        }
    }
}

/// One output of a step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Output {
    pub resource: ResourceId,
    pub physical: PhysicalId,
    /// Kept (not discarded) in a physical texture of its own: whether it holds its tag decides
    /// whether the step runs.
    pub tracked: bool,
}

/// What a step's tag is made of, fixed for the renderer's life.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct StepKey {
    /// Pipeline, targets, dispatch, samplers, the scene's contents.
    pub fixed: u64,
    /// The textures it reads, in binding order (as readers see them, after fallbacks).
    pub reads: Vec<ResourceId>,
    pub outputs: Vec<Output>,
    /// What its outputs depend on of the objects: it draws them or binds their BVH.
    pub geometry: crate::pipelines::GeometryUse,
    pub always: bool,
}

pub(crate) fn hash_of(value: impl Hash) -> u64 {
    let mut h = DefaultHasher::new();
    value.hash(&mut h);
    h.finish()
}

/// The tag of output `k` of a step tagged `step`.
pub(crate) fn output_tag(step: u64, k: usize) -> u64 {
    hash_of((step, k))
}

/// Each step's tag this frame, in plan order, from its key, its uniform bytes and the tags of
/// what it reads (the outputs of earlier steps, or the `provided` tags of textures no step
/// writes: the histories). A read with no producer in the plan and no provided tag cannot be
/// vouched for: it gets a tag no texture holds, so its reader runs.
///
/// Also each step's *base*: its tag without what it sees of the objects, the same from frame to
/// frame when only objects moved (what a partial re-render needs to know, [`crate::partial`]).
pub(crate) fn step_tags(
    keys: &IdVec<StepId, StepKey>,
    uniform_bytes: &IdVec<StepId, Vec<Vec<u8>>>,
    geometry: (u64, &IdVec<StepId, u64>),
    resources: usize,
    provided: &[(ResourceId, u64)],
) -> (IdVec<StepId, u64>, IdVec<StepId, u64>) {
    let mut produced: IdVec<ResourceId, Option<u64>> = IdVec::filled(None, resources);
    for &(r, tag) in provided {
        if let Some(slot) = produced.get_mut(r) {
            *slot = Some(tag);
        }
    }
    let mut tags = IdVec::with_capacity(keys.len());
    let mut bases = IdVec::with_capacity(keys.len());
    for (i, key) in keys.enumerate() {
        let mut h = DefaultHasher::new();
        key.fixed.hash(&mut h);
        uniform_bytes.get(i).hash(&mut h);
        for r in &key.reads {
            match produced.get(*r).copied().flatten() {
                Some(t) => t.hash(&mut h),
                None => (u64::MAX, i.index(), r.index()).hash(&mut h),
            }
        }
        let base = h.finish();
        let tag = if key.geometry.any() {
            hash_of((base, geometry.0, geometry.1.get(i)))
        } else {
            base
        };
        for (k, o) in key.outputs.iter().enumerate() {
            if let Some(slot) = produced.get_mut(o.resource) {
                *slot = Some(output_tag(tag, k));
            }
        }
        tags.push(tag);
        bases.push(base);
    }
    (tags, bases)
}

/// The steps that must run for their own reasons (the first four rules of the module comment),
/// before [`close_over`] adds the input rules.
pub(crate) fn own_reasons(
    keys: &IdVec<StepId, StepKey>,
    tags: &IdVec<StepId, u64>,
    state: &ChangeState,
    full: bool,
) -> IdVec<StepId, bool> {
    keys.enumerate()
        .zip(tags)
        .map(|((i, key), &tag)| {
            let tracked: Vec<(usize, &Output)> = key
                .outputs
                .iter()
                .enumerate()
                .filter(|(_, o)| o.tracked)
                .collect();
            let stale = if tracked.is_empty() {
                state.last_tag.get(i).copied().flatten() != Some(tag)
            } else {
                tracked.iter().any(|(k, o)| {
                    state.content.get(o.physical).copied().flatten() != Some(output_tag(tag, *k))
                })
            };
            full || key.always || stale
        })
        .collect()
}

/// Extends the steps that must run for their own reasons (`own`) by the input rules above:
/// forward (a producer runs, so its readers do) and backward (a reader of a shared texture runs,
/// so its producer does), to a fixed point. `shared(resource)` says whether the resource's
/// physical texture has other residents.
pub(crate) fn close_over(
    own: &IdVec<StepId, bool>,
    inputs: &IdVec<StepId, Vec<StepInput>>,
    shared: impl Fn(ResourceId) -> bool,
) -> IdVec<StepId, bool> {
    let mut run = own.clone();
    loop {
        let mut changed = false;
        // Producers precede their readers, so one pass in order settles the forward rule.
        for i in run.ids() {
            let Some(reads) = inputs.get(i) else { continue };
            if !run[i] && reads.iter().any(|r| run.get(r.producer) == Some(&true)) {
                run[i] = true;
                changed = true;
            }
        }
        for i in run.ids() {
            if !run[i] {
                continue;
            }
            for r in inputs.get(i).into_iter().flatten() {
                if shared(r.resource) && run.get(r.producer) == Some(&false) {
                    run[r.producer] = true;
                    changed = true;
                }
            }
        }
        if !changed {
            return run;
        }
    }
}

/// After a frame ran the steps in `run`: each physical texture a step wrote holds that output's
/// tag (the last writer's, for a shared one), and each step remembers its tag.
pub(crate) fn record(
    state: &mut ChangeState,
    keys: &IdVec<StepId, StepKey>,
    tags: &IdVec<StepId, u64>,
    run: &IdVec<StepId, bool>,
) {
    for (i, key) in keys.enumerate() {
        if !run.get(i).copied().unwrap_or(false) {
            continue;
        }
        state.last_tag[i] = Some(tags[i]);
        for (k, o) in key.outputs.iter().enumerate() {
            if let Some(slot) = state.content.get_mut(o.physical) {
                // A discarded or shared output is not kept: nothing may count on it later.
                *slot = o.tracked.then(|| output_tag(tags[i], k));
            }
        }
    }
}

/// After a failed frame: what the written textures hold is unknown.
pub(crate) fn forget(
    state: &mut ChangeState,
    keys: &IdVec<StepId, StepKey>,
    run: &IdVec<StepId, bool>,
) {
    for (i, key) in keys.enumerate() {
        if run.get(i).copied().unwrap_or(false) {
            state.last_tag[i] = None;
            for o in &key.outputs {
                if let Some(slot) = state.content.get_mut(o.physical) {
                    *slot = None;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pipelines::GeometryUse;

    fn input(resource: usize, producer: usize) -> StepInput {
        StepInput {
            resource: ResourceId::new(resource),
            producer: StepId::new(producer),
        }
    }

    /// Per-step flags from a literal.
    fn steps(flags: &[bool]) -> IdVec<StepId, bool> {
        IdVec::from(flags.to_vec())
    }

    /// The state of a new renderer: one uniform slot per step, textures holding `content`.
    fn new_state(content: Vec<Option<u64>>) -> ChangeState {
        ChangeState::new(&IdVec::filled(1, content.len()), IdVec::from(content))
    }

    /// What physical texture `i` holds.
    fn held(state: &ChangeState, i: usize) -> Option<u64> {
        state.content[PhysicalId::new(i)]
    }

    // 0 writes r0; 1 reads r0 writes r1; 2 reads r1 writes r2; 3 reads r2 and r0.
    fn inputs() -> IdVec<StepId, Vec<StepInput>> {
        IdVec::from(vec![
            vec![],
            vec![input(0, 0)],
            vec![input(1, 1)],
            vec![input(2, 2), input(0, 0)],
        ])
    }

    #[test]
    fn a_running_producer_runs_its_readers() {
        let run = close_over(&steps(&[false, true, false, false]), &inputs(), |_| false);
        assert_eq!(run.as_slice(), [false, true, true, true]);
        let run = close_over(&steps(&[false; 4]), &inputs(), |_| false);
        assert_eq!(run.as_slice(), [false; 4]);
    }

    #[test]
    fn a_reader_of_a_shared_texture_reruns_its_producer_and_what_follows() {
        // Only 3 has changed; r2 shares its texture: 2 must rewrite it, and 2 reads r1, which is
        // not shared, so 1 stays skipped. 0 produces r0, not shared: skipped.
        let own = steps(&[false, false, false, true]);
        let run = close_over(&own, &inputs(), |r| r.index() == 2);
        assert_eq!(run.as_slice(), [false, false, true, true]);
        // With r0 shared too, 0 reruns, and then so does 1 (forward from 0).
        let run = close_over(&own, &inputs(), |r| r.index() == 2 || r.index() == 0);
        assert_eq!(run.as_slice(), [true, true, true, true]);
    }

    /// Three steps in a chain, each writing resource i into physical i (tracked), reading the
    /// previous one; one uniform slot each.
    fn chain() -> IdVec<StepId, StepKey> {
        (0..3)
            .map(|i| StepKey {
                fixed: 100 + i as u64,
                reads: if i == 0 {
                    vec![]
                } else {
                    vec![ResourceId::new(i - 1)]
                },
                outputs: vec![Output {
                    resource: ResourceId::new(i),
                    physical: PhysicalId::new(i),
                    tracked: true,
                }],
                geometry: GeometryUse {
                    draws: i == 0,
                    ..GeometryUse::default()
                },
                always: false,
            })
            .collect()
    }

    fn bytes(values: [u8; 3]) -> IdVec<StepId, Vec<Vec<u8>>> {
        values.iter().map(|&v| vec![vec![v]]).collect()
    }

    /// Decides a frame and records it as if it ran.
    fn frame(
        keys: &IdVec<StepId, StepKey>,
        state: &mut ChangeState,
        uniforms: [u8; 3],
    ) -> Vec<bool> {
        let seen = IdVec::filled(0, keys.len());
        let (tags, _) = step_tags(
            keys,
            &bytes(uniforms),
            (state.geometry_version, &seen),
            3,
            &[],
        );
        let own = own_reasons(keys, &tags, state, false);
        let inputs: IdVec<StepId, Vec<StepInput>> = keys
            .enumerate()
            .map(|(i, k)| {
                k.reads
                    .iter()
                    .map(|&r| input(r.index(), i.index() - 1))
                    .collect()
            })
            .collect();
        let run = close_over(&own, &inputs, |_| false);
        record(state, keys, &tags, &run);
        run.into_vec()
    }

    #[test]
    fn a_new_renderer_runs_everything_then_only_what_changed() {
        let keys = chain();
        let mut state = new_state(vec![None; 3]);
        assert_eq!(frame(&keys, &mut state, [1, 1, 1]), [true; 3]);
        assert_eq!(frame(&keys, &mut state, [1, 1, 1]), [false; 3]);
        // The middle step's uniform changes: it and its reader run.
        assert_eq!(frame(&keys, &mut state, [1, 2, 1]), [false, true, true]);
        // Only the last one's.
        assert_eq!(frame(&keys, &mut state, [1, 2, 3]), [false, false, true]);
        // Geometry: the rasterising first step, and so everything after it.
        state.geometry_version += 1;
        assert_eq!(frame(&keys, &mut state, [1, 2, 3]), [true; 3]);
    }

    #[test]
    fn contents_carried_from_another_renderer_skip_the_steps_that_wrote_them() {
        let keys = chain();
        let mut old = new_state(vec![None; 3]);
        frame(&keys, &mut old, [1, 1, 1]);
        // A new renderer of a plan whose last step differs (a view switch, say), with the
        // first two textures given back and taken again.
        let mut keys2 = chain();
        keys2[StepId::new(2)].fixed = 999;
        let mut new = new_state(vec![held(&old, 0), held(&old, 1), None]);
        assert_eq!(frame(&keys2, &mut new, [1, 1, 1]), [false, false, true]);
        // Taken in swapped places, the records do not match: those steps run.
        let mut swapped = new_state(vec![held(&old, 1), held(&old, 0), None]);
        assert_eq!(frame(&keys, &mut swapped, [1, 1, 1]), [true; 3]);
        // A texture that holds what its step would write, but from other uniforms, is stale.
        let mut other = new_state(old.content.clone().into_vec());
        assert_eq!(frame(&keys, &mut other, [7, 1, 1]), [true; 3]);
    }

    #[test]
    fn untracked_steps_compare_their_own_tag() {
        // One step, its only output discarded: it runs when its tag changes.
        let keys = IdVec::from(vec![StepKey {
            fixed: 1,
            reads: vec![],
            outputs: vec![Output {
                resource: ResourceId::new(0),
                physical: PhysicalId::new(0),
                tracked: false,
            }],
            geometry: GeometryUse::default(),
            always: false,
        }]);
        let mut state = new_state(vec![None]);
        let run = |state: &mut ChangeState, b: u8| {
            let seen = IdVec::from(vec![0]);
            let (tags, _) = step_tags(&keys, &IdVec::from(vec![vec![vec![b]]]), (0, &seen), 1, &[]);
            let own = own_reasons(&keys, &tags, state, false);
            record(state, &keys, &tags, &own);
            own.into_vec()
        };
        assert_eq!(run(&mut state, 1), [true]);
        assert_eq!(run(&mut state, 1), [false]);
        assert_eq!(run(&mut state, 2), [true]);
        assert_eq!(held(&state, 0), None, "a discarded output is not recorded");
    }

    #[test]
    fn a_failed_frame_forgets_what_it_wrote() {
        let keys = chain();
        let mut state = new_state(vec![None; 3]);
        frame(&keys, &mut state, [1, 1, 1]);
        forget(&mut state, &keys, &steps(&[false, true, false]));
        assert_eq!(held(&state, 1), None);
        assert!(held(&state, 0).is_some() && held(&state, 2).is_some());
        // Step 1 reruns; its reader's inputs are unchanged, but it follows its producer.
        assert_eq!(frame(&keys, &mut state, [1, 1, 1]), [false, true, true]);
    }

    #[test]
    fn always_and_full_run_regardless() {
        let mut keys = chain();
        keys[StepId::new(1)].always = true;
        let mut state = new_state(vec![None; 3]);
        frame(&keys, &mut state, [1, 1, 1]);
        assert_eq!(frame(&keys, &mut state, [1, 1, 1]), [false, true, true]);
        let seen = IdVec::filled(0, keys.len());
        let (tags, _) = step_tags(&keys, &bytes([1, 1, 1]), (0, &seen), 3, &[]);
        assert_eq!(
            own_reasons(&keys, &tags, &state, true).as_slice(),
            [true; 3]
        );
    }
}
