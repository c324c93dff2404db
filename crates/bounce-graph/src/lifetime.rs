//! Phase 6: the first and last step that touches each texture.

use crate::cull::Step;
use crate::graph::{BindTarget, Graph, ResourceId};

/// Inclusive step indices. `last == steps.len()` means "alive after the frame" (read back).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Lifetime {
    pub first: usize,
    pub last: usize,
}

/// Lifetimes of every texture the ordered steps touch (`None` for the others). Resources in
/// `exported` outlive the frame.
pub fn lifetimes(
    graph: &Graph,
    ordered: &[Step],
    alias: &[ResourceId],
    view_resource: ResourceId,
    exported: &[ResourceId],
) -> Vec<Option<Lifetime>> {
    let mut life: Vec<Option<Lifetime>> = vec![None; graph.resources.len()];
    let mut touch = |r: ResourceId, i: usize| {
        let l = life[r].get_or_insert(Lifetime { first: i, last: i });
        l.first = l.first.min(i);
        l.last = l.last.max(i);
    };
    for (i, step) in ordered.iter().enumerate() {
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
            l.last = ordered.len();
        }
    }
    life
}
