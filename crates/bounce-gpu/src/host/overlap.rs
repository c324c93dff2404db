//! Which of a frame's steps the GPU may run while a host step's kernel runs on the CPU.
//!
//! A host step waits for its inputs, then runs for a long while on the CPU (Open Image Denoise:
//! a tenth of a second and more). The steps before it that its inputs do not come from can wait
//! until its inputs are submitted, and the steps after it that need nothing it writes can be
//! submitted before the kernel starts: the GPU works on both meanwhile. The others wait for the
//! upload of its output.

use bounce_graph::plan::{BoundResource, PlannedStep};
use bounce_graph::{IdVec, PhysicalId, Plan, StepId};
use std::collections::BTreeSet;

/// The steps after `host` that run this frame and may be submitted before its kernel runs, in
/// plan order: those that read nothing it writes, directly or through a step that does, and
/// whose textures no step left waiting (the host step, the steps that read what it writes,
/// another host step: `is_host`) reads or writes before them in the plan: a pooled texture
/// may be shared with a resource of a waiting step, and moving a step ahead of that step must
/// not change what either sees.
pub(crate) fn overlapping(
    plan: &Plan,
    run: &IdVec<StepId, bool>,
    host: StepId,
    is_host: impl Fn(StepId) -> bool,
) -> Vec<StepId> {
    let mut waiting: BTreeSet<StepId> = BTreeSet::from([host]);
    let (mut waiting_reads, mut waiting_writes) = touches(&plan.steps[host]);
    let mut moved = Vec::new();
    for step in plan.steps.ids().skip(host.index() + 1) {
        if !run.get(step).copied().unwrap_or(false) {
            continue;
        }
        let (reads, writes) = touches(&plan.steps[step]);
        let needs_waiting = plan
            .dependencies
            .get(step)
            .is_some_and(|d| d.inputs.iter().any(|i| waiting.contains(&i.producer)));
        let conflicts = writes
            .iter()
            .any(|w| waiting_reads.contains(w) || waiting_writes.contains(w))
            || reads.iter().any(|r| waiting_writes.contains(r));
        if is_host(step) || needs_waiting || conflicts {
            waiting.insert(step);
            waiting_reads.extend(reads);
            waiting_writes.extend(writes);
        } else {
            moved.push(step);
        }
    }
    moved
}

/// The steps before `host` (after `since`, the previous host step) that run this frame and may
/// wait until its inputs are submitted, in plan order: those its inputs do not come from,
/// directly or through other steps, and whose textures no step that stays before it (those its
/// inputs come from, and the host step) reads or writes after them in the plan (a pooled
/// texture shared with a resource of a step that stays). A step that a staying step needs stays.
pub(crate) fn deferrable(
    plan: &Plan,
    run: &IdVec<StepId, bool>,
    (since, host): (Option<StepId>, StepId),
    is_host: impl Fn(StepId) -> bool,
) -> Vec<StepId> {
    let runs = |s: StepId| run.get(s).copied().unwrap_or(false);
    let first = since.map_or(0, |s| s.index() + 1);
    let steps: Vec<StepId> = plan
        .steps
        .ids()
        .skip(first)
        .take(host.index() - first)
        .filter(|&s| runs(s))
        .collect();
    let producers = |s: StepId| -> Vec<StepId> {
        plan.dependencies
            .get(s)
            .map(|d| d.inputs.iter().map(|i| i.producer).collect())
            .unwrap_or_default()
    };
    let mut stays: BTreeSet<StepId> = BTreeSet::from([host]);
    loop {
        let before = stays.len();
        // Producers precede consumers: one sweep from the back finds what the staying need.
        for &s in steps.iter().rev() {
            let needed = stays.iter().any(|&t| producers(t).contains(&s));
            if needed || is_host(s) || conflicts(plan, s, stays.range(s..)) {
                stays.insert(s);
            }
        }
        if stays.len() == before {
            break;
        }
    }
    steps.into_iter().filter(|s| !stays.contains(s)).collect()
}

/// Whether moving `step` after `later` (the steps that stay, after it in the plan) would change
/// what one of them sees: it writes a texture they touch, or reads one they write.
fn conflicts<'a>(plan: &Plan, step: StepId, later: impl Iterator<Item = &'a StepId>) -> bool {
    let (reads, writes) = touches(&plan.steps[step]);
    later.filter(|&&t| t != step).any(|&t| {
        let (r, w) = touches(&plan.steps[t]);
        writes.iter().any(|x| r.contains(x) || w.contains(x)) || reads.iter().any(|x| w.contains(x))
    })
}

/// The physical textures a step reads and those it writes.
fn touches(step: &PlannedStep) -> (BTreeSet<PhysicalId>, BTreeSet<PhysicalId>) {
    let (mut reads, mut writes) = (BTreeSet::new(), BTreeSet::new());
    match step {
        PlannedStep::Pass {
            targets,
            depth,
            bindings,
            ..
        } => {
            writes.extend(targets.iter().chain(depth).map(|t| t.physical));
            for b in bindings {
                if let BoundResource::Texture {
                    physical, written, ..
                } = b.resource
                {
                    if written {
                        writes.insert(physical);
                    } else {
                        reads.insert(physical);
                    }
                }
            }
        }
        PlannedStep::Clear { physical, .. } => {
            writes.insert(*physical);
        }
    }
    (reads, writes)
}
