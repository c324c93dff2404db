//! Graphviz export: passes as boxes, textures as ellipses; culled passes dashed with their reason.

use crate::graph::{BindTarget, Graph, PassId, ResourceKind};
use crate::plan::{Plan, PlannedStep};
use std::fmt::Write;

// Whole: one Graphviz document written statement by statement, in the order it is read.
pub fn to_dot(graph: &Graph, plan: &Plan) -> String {
    let mut out = String::new();
    // Graphviz breaks label lines at the escape `\n`; a raw newline would split the statement.
    let quote = |s: &str| {
        let escaped = s
            .replace('\\', "\\\\")
            .replace('"', "\\\"")
            .replace('\n', "\\n");
        format!("\"{escaped}\"")
    };
    let _ = writeln!(out, "digraph pipeline {{");
    let _ = writeln!(out, "  rankdir=LR;");
    let _ = writeln!(out, "  node [fontname=\"Helvetica\"];");
    let running: Vec<PassId> = plan
        .steps
        .iter()
        .filter_map(|s| match s {
            PlannedStep::Pass { pass, .. } => Some(*pass),
            PlannedStep::Clear { .. } => None,
        })
        .collect();
    for (id, pass) in graph.passes.enumerate() {
        let node = quote(&format!("pass:{}", pass.name));
        match plan.culled.iter().find(|(p, _)| *p == id) {
            Some((_, reason)) => {
                let _ = writeln!(
                    out,
                    "  {node} [shape=box, style=dashed, color=gray50, fontcolor=gray50, label={}, tooltip={}];",
                    quote(&pass.name),
                    quote(reason)
                );
            }
            None => {
                let order = running.iter().position(|&p| p == id).unwrap_or(0);
                let _ = writeln!(
                    out,
                    "  {node} [shape=box, style=\"rounded,filled\", fillcolor=lightblue, label={}];",
                    quote(&format!(
                        "{}. {}\n{}",
                        order,
                        pass.name,
                        pass.kind.describe()
                    ))
                );
            }
        }
    }
    for (id, r) in graph.resources.enumerate() {
        if let ResourceKind::Texture { format, .. } = &r.kind {
            let used = plan.texture(id).is_some() && plan.alias[id] == id;
            let style = if used { "solid" } else { "dashed" };
            let label = match plan.texture(id).filter(|_| used) {
                Some(t) => format!(
                    "{}\n{:?} {}x{} t{}",
                    r.name, format, t.desc.width, t.desc.height, t.physical
                ),
                None => format!("{}\n{:?}", r.name, format),
            };
            let _ = writeln!(
                out,
                "  {} [shape=ellipse, style={style}, label={}];",
                quote(&format!("res:{}", r.name)),
                quote(&label)
            );
        }
    }
    for pass in &graph.passes {
        let p = quote(&format!("pass:{}", pass.name));
        for w in pass.all_writes() {
            let _ = writeln!(
                out,
                "  {p} -> {};",
                quote(&format!("res:{}", graph.resources[w].name))
            );
        }
        for &r in &pass.reads {
            let _ = writeln!(
                out,
                "  {} -> {p};",
                quote(&format!("res:{}", graph.resources[r].name))
            );
        }
        if pass.bindings.iter().any(|b| b.target == BindTarget::View) {
            let v = &graph.resources[plan.view_resource].name;
            let _ = writeln!(
                out,
                "  {} -> {p} [style=bold, label={}];",
                quote(&format!("res:{v}")),
                quote(&format!("view {}", plan.view))
            );
        }
    }
    let _ = writeln!(out, "}}");
    out
}
