//! `bounce graph`: export the pipeline graph, marking what the plan runs and culls.

use crate::commands::plan::PlanArgs;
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
    // The plan's options for `--effects auto` would be ignored here: refuse them.
    let p = &args.plan;
    if p.effects.effects.is_some() || p.explain || p.report.is_some() {
        bail!("bounce graph: --effects, --explain and --report are for bounce plan");
    }
    if p.effects.budget_x.is_some() || p.effects.budget_ms.is_some() {
        bail!("bounce graph: --budget-x and --budget-ms are for bounce plan");
    }
    let (checked, plan) = args.plan.compile()?;
    print!("{}", bounce_graph::to_dot(&checked.graph, &plan));
    Ok(ExitCode::SUCCESS)
}
