//! Which of a frame's later steps the GPU may run while a host step's kernel runs on the CPU.
//!
//! A host step waits for its inputs, then runs for a long while on the CPU (Open Image Denoise:
//! a tenth of a second and more). The steps after it that need nothing it writes can be
//! submitted before the kernel starts, so the GPU works on them meanwhile; the others wait for
//! the upload of its output.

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
