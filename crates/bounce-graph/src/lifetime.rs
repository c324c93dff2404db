//! Phase 6: the first and last step that touches each texture.

use crate::cull::Step;
use crate::graph::{BindTarget, Graph, ResourceId};
use crate::handles::{IdVec, StepId};

/// Inclusive steps. `last == steps.len()` means "alive after the frame" (read back).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Lifetime {
    pub first: StepId,
    pub last: StepId,
}

/// Lifetimes of every texture the ordered steps touch (`None` for the others). Resources in
/// `exported` outlive the frame.
pub fn lifetimes(
    graph: &Graph,
    ordered: &IdVec<StepId, Step>,
    alias: &IdVec<ResourceId, ResourceId>,
    view_resource: ResourceId,
    exported: &[ResourceId],
) -> IdVec<ResourceId, Option<Lifetime>> {
    let mut life: IdVec<ResourceId, Option<Lifetime>> = IdVec::filled(None, graph.resources.len());
    let mut touch = |r: ResourceId, i: StepId| {
        let l = life[r].get_or_insert(Lifetime { first: i, last: i });
        l.first = l.first.min(i);
        l.last = l.last.max(i);
    };
    for (i, step) in ordered.enumerate() {
        match *step {
            Step::Clear { resource, .. } => touch(resource, i),
            Step::Pass(p) => {
                let pass = &graph.passes[p];
                for w in pass.all_writes() {
                    touch(w, i);
                }
                for &r in &pass.reads {
                    touch(alias[r], i);
                }
                for b in &pass.bindings {
                    if b.target == BindTarget::View {
                        touch(alias[view_resource], i);
                    }
                }
            }
        }
    }
    for &r in exported {
        if let Some(l) = life[alias[r]].as_mut() {
            l.last = ordered.end();
        }
    }
    life
}
