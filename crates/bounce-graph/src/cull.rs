//! Phase 4: walk back from the output and keep only the passes the requested view needs.
//!
//! A disabled pass is replaced by its fallback (a clear, or its input forwarded to its output);
//! a pass nobody reads is dropped. Each dropped pass gets the reason, for the plan dump.

use crate::GraphError;
use crate::graph::{BindTarget, Graph, PassId, ResolvedFallback, ResourceId};
use crate::handles::IdVec;

/// A node of the frame: a pass, or the clear that stands in for a disabled pass's output.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Step {
    Pass(PassId),
    /// Clears `resource` in place of the disabled pass `instead_of`, or, with `None`, because no
    /// pass writes it (an accumulation before its first light, or one no light contributes to).
    Clear {
        resource: ResourceId,
        instead_of: Option<PassId>,
    },
}

impl Step {
    /// The declaration index this step sorts by when the order leaves a choice (clears that
    /// stand in for no pass go first).
    pub fn declaration_index(self) -> PassId {
        match self {
            Step::Pass(p)
            | Step::Clear {
                instead_of: Some(p),
                ..
            } => p,
            Step::Clear {
                instead_of: None, ..
            } => PassId::new(0),
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct CullResult {
    /// The steps the frame runs, unordered.
    pub steps: Vec<Step>,
    /// `alias[r]` is the resource readers of `r` actually get (differs when a fallback forwards).
    pub alias: IdVec<ResourceId, ResourceId>,
    /// For every pass that does not run, why not.
    pub reasons: IdVec<PassId, Option<String>>,
}

/// `view_resource` is the texture bound to `@view` bindings.
// Whole: one walk back from the output; the stack, `visited` and `needed_by` are its state.
pub fn cull(
    graph: &Graph,
    enabled: &IdVec<PassId, bool>,
    view_name: &str,
    view_resource: ResourceId,
) -> Result<CullResult, GraphError> {
    let alias = forward_aliases(graph, enabled);
    let mut steps: Vec<Step> = Vec::new();
    let mut visited = IdVec::filled(false, graph.passes.len());
    let mut stack: Vec<ResourceId> = vec![graph.output];
    for (id, pass) in graph.passes.enumerate() {
        if pass.side_effect && enabled[id] {
            stack.extend(pass.all_writes());
        }
    }
    // Whoever needed a resource, for the error message when its producer is disabled.
    let mut needed_by = IdVec::filled(None, graph.resources.len());

    while let Some(resource) = stack.pop() {
        let resource = alias[resource];
        let Some(writer) = graph.writer[resource] else {
            // A frame that reads a texture's history must write the texture, for the next.
            if let Some(base) = graph.resources[resource].history_of {
                stack.push(base);
                continue;
            }
            if graph.resources[resource].cleared.is_some() {
                push_once(
                    &mut steps,
                    Step::Clear {
                        resource,
                        instead_of: None,
                    },
                );
            }
            continue; // builtins, uniforms, samplers: provided by the engine
        };
        if visited[writer] {
            continue;
        }
        if !enabled[writer] {
            match &graph.passes[writer].fallback {
                Some(ResolvedFallback::Clear(r)) if *r == resource => {
                    push_once(
                        &mut steps,
                        Step::Clear {
                            resource,
                            instead_of: Some(writer),
                        },
                    );
                    continue;
                }
                _ => {
                    let reader = needed_by[resource]
                        .map(|p| format!("pass `{}`", graph.passes[p].name))
                        .unwrap_or_else(|| format!("view `{view_name}`"));
                    return Err(no_fallback(graph, writer, resource, &reader));
                }
            }
        }
        visited[writer] = true;
        steps.push(Step::Pass(writer));
        let pass = &graph.passes[writer];
        let reads = pass.reads.iter().copied().chain(
            pass.bindings
                .iter()
                .filter(|b| b.target == BindTarget::View)
                .map(|_| view_resource),
        );
        for r in reads {
            needed_by[alias[r]].get_or_insert(writer);
            stack.push(r);
        }
    }

    let reasons = graph
        .passes
        .enumerate()
        .map(|(id, _)| {
            if visited[id] {
                None
            } else if !enabled[id] {
                Some(disabled_reason(graph, id, &steps))
            } else {
                Some(unneeded_reason(graph, id, view_name))
            }
        })
        .collect();

    Ok(CullResult {
        steps,
        alias,
        reasons,
    })
}

fn push_once(steps: &mut Vec<Step>, step: Step) {
    if !steps.contains(&step) {
        steps.push(step);
    }
}

/// The error for a disabled pass whose output `resource`, which `reader` needs, has no fallback.
fn no_fallback(graph: &Graph, writer: PassId, resource: ResourceId, reader: &str) -> GraphError {
    let pass = &graph.passes[writer];
    GraphError::BadPass {
        location: graph.locate_pass(&pass.name),
        pass: pass.name.clone(),
        problem: format!(
            "is disabled ({} is false) and has no fallback for `{}`, which {reader} needs",
            pass.condition
                .as_ref()
                .map(|c| c.to_string())
                .unwrap_or_default(),
            graph.resources[resource].name
        ),
    }
}

/// Why a disabled pass does not run, and what stands in for it.
fn disabled_reason(graph: &Graph, id: PassId, steps: &[Step]) -> String {
    let pass = &graph.passes[id];
    let cond = pass
        .condition
        .as_ref()
        .map(|c| c.to_string())
        .unwrap_or_default();
    let instead = match &pass.fallback {
        Some(ResolvedFallback::Clear(r))
            if steps
                .iter()
                .any(|s| matches!(s, Step::Clear { resource, .. } if resource == r)) =>
        {
            format!("; `{}` is cleared instead", graph.resources[*r].name)
        }
        Some(ResolvedFallback::Forward(pairs)) => pairs
            .iter()
            .map(|(from, to)| {
                format!(
                    "; readers of `{}` read `{}`",
                    graph.resources[*to].name, graph.resources[*from].name
                )
            })
            .collect(),
        _ => String::new(),
    };
    let light = graph
        .pass_light(id)
        .map(|l| format!(" for light `{}`", l.name))
        .unwrap_or_default();
    format!("disabled{light}: {cond} is false{instead}")
}

/// Why an enabled pass does not run: nothing on the way to the output reads what it writes.
fn unneeded_reason(graph: &Graph, id: PassId, view_name: &str) -> String {
    let outputs: Vec<String> = graph.passes[id]
        .all_writes()
        .map(|r| format!("`{}`", graph.resources[r].name))
        .collect();
    format!(
        "not needed for view `{view_name}`: no pass on the way to `{}` reads {}",
        graph.resources[graph.output].name,
        outputs.join(", ")
    )
}

/// Follows `Forward` fallbacks of disabled passes to the resource readers really get.
fn forward_aliases(graph: &Graph, enabled: &IdVec<PassId, bool>) -> IdVec<ResourceId, ResourceId> {
    let mut alias: IdVec<ResourceId, ResourceId> = graph.resources.ids().collect();
    for (id, pass) in graph.passes.enumerate() {
        if let (false, Some(fallback)) = (enabled[id], &pass.fallback) {
            for &(from, to) in fallback.forwards() {
                alias[to] = from;
            }
        }
    }
    // Chains (a forwarded input that is itself forwarded) are short; cycles were rejected by
    // validation, so this settles in at most one round per resource.
    for _ in 0..alias.len() {
        let next: IdVec<ResourceId, ResourceId> = alias.iter().map(|&a| alias[a]).collect();
        if next == alias {
            break;
        }
        alias = next;
    }
    alias
}
