//! `bounce graph`: export the pipeline graph, marking what the plan runs and culls.

use crate::commands::plan::PlanArgs;
use crate::load::{compile_options, load_pipeline, parse_size};
use anyhow::{Result, bail};
use clap::Args;
use std::process::ExitCode;

#[derive(Args)]
pub struct GraphArgs {
    #[command(flatten)]
    plan: PlanArgs,
    /// Print Graphviz DOT (the only format so far; render it with `dot -Tsvg`).
    #[arg(long)]
    dot: bool,
}

pub fn run(args: GraphArgs) -> Result<ExitCode> {
    if !args.dot {
        bail!("bounce graph: choose an output format (--dot)");
    }
    let a = args.plan;
    let checked = load_pipeline(&a.pipeline)?;
    let size = parse_size(&a.size)?;
    let mut options = compile_options(
        &checked.graph,
        a.view.as_deref(),
        &a.sets,
        size,
        &a.features,
    )?;
    options.pooling = !a.no_pooling;
    let plan = bounce_graph::compile(&checked.graph, &options)?;
    print!("{}", bounce_graph::to_dot(&checked.graph, &plan));
    Ok(ExitCode::SUCCESS)
}
