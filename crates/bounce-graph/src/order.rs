//! Phase 5: a topological order of the steps, ties broken by declaration order.
//!
//! Breaking ties by declaration keeps the order what a reader of the file expects and makes the
//! plan dump stable.

use crate::GraphError;
use crate::cull::Step;
use crate::graph::{BindTarget, Graph, PassId, ResourceId};
use crate::handles::{IdVec, StepId};
use petgraph::Direction;
use petgraph::graph::{DiGraph, NodeIndex};
use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// Orders `steps` so every step runs after the producers of what it reads.
// Whole: one dependency graph built and sorted; the edges and the sort share its node indices.
pub fn order(
    graph: &Graph,
    steps: &[Step],
    alias: &IdVec<ResourceId, ResourceId>,
    view_resource: ResourceId,
) -> Result<IdVec<StepId, Step>, GraphError> {
    let mut g = DiGraph::<Step, ()>::new();
    let nodes: Vec<NodeIndex> = steps.iter().map(|&s| g.add_node(s)).collect();
    let producer = |r: ResourceId| {
        steps.iter().position(|s| match *s {
            Step::Pass(p) => graph.passes[p].all_writes().any(|w| w == r),
            Step::Clear { resource, .. } => resource == r,
        })
    };
    for (i, step) in steps.iter().enumerate() {
        let Step::Pass(p) = *step else { continue };
        let pass = &graph.passes[p];
        let view_reads = pass
            .bindings
            .iter()
            .filter(|b| b.target == BindTarget::View)
            .map(|_| view_resource);
        for r in pass.reads.iter().copied().chain(view_reads) {
            if let Some(j) = producer(alias[r])
                && j != i
                && !g.contains_edge(nodes[j], nodes[i])
            {
                g.add_edge(nodes[j], nodes[i], ());
            }
        }
    }

    // Ties go by declaration order; a clear that stands in for no pass goes just before its first
    // reader, so its texture lives no longer than it must.
    let key = |step: Step| -> usize {
        match step {
            Step::Clear {
                resource,
                instead_of: None,
            } => {
                let first_reader = steps
                    .iter()
                    .filter_map(|s| match *s {
                        Step::Pass(p)
                            if graph.passes[p].reads.iter().any(|&r| alias[r] == resource) =>
                        {
                            Some(p)
                        }
                        _ => None,
                    })
                    .min()
                    .map_or(0, PassId::index);
                2 * first_reader
            }
            other => 2 * other.declaration_index().index() + 1,
        }
    };
    // Kahn's algorithm with a min-heap on the declaration index.
    let mut indegree: Vec<usize> = g
        .node_indices()
        .map(|n| g.neighbors_directed(n, Direction::Incoming).count())
        .collect();
    let mut ready: BinaryHeap<Reverse<(usize, usize)>> = g
        .node_indices()
        .filter(|n| indegree[n.index()] == 0)
        .map(|n| Reverse((key(g[n]), n.index())))
        .collect();
    let mut ordered = IdVec::with_capacity(steps.len());
    while let Some(Reverse((_, n))) = ready.pop() {
        let n = NodeIndex::new(n);
        ordered.push(g[n]);
        for next in g.neighbors_directed(n, Direction::Outgoing) {
            indegree[next.index()] -= 1;
            if indegree[next.index()] == 0 {
                ready.push(Reverse((key(g[next]), next.index())));
            }
        }
    }
    if ordered.len() < steps.len() {
        // Validation rejects cycles in the file; one here would be an engine bug, still reported.
        let stuck: Vec<String> = g
            .node_indices()
            .filter(|n| indegree[n.index()] > 0)
            .map(|n| match g[n] {
                Step::Pass(p) => graph.passes[p].name.clone(),
                Step::Clear { resource, .. } => format!("clear {}", graph.resources[resource].name),
            })
            .collect();
        return Err(GraphError::Cycle {
            location: graph.loaded.source.location(None),
            passes: stuck,
        });
    }
    Ok(ordered)
}
