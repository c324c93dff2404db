//! `--set NAME=VALUE` arguments, shared by the CLI and the viewer.

use anyhow::{Context, Result};
use bounce_graph::{Graph, ParamValues};

/// The pipeline's parameter defaults with each `--set name=value` argument applied in order.
pub fn parse_sets(graph: &Graph, sets: &[String]) -> Result<ParamValues> {
    let decls = &graph.loaded.pipeline.parameters;
    let mut values = ParamValues::defaults(decls);
    for arg in sets {
        values
            .set_assignment(decls, arg)
            .with_context(|| format!("--set {arg}"))?;
    }
    Ok(values)
}
