//! `bounce`: render, check, plan and export pipelines of the bounce render graph.

mod commands;
mod load;
mod scene_args;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "bounce",
    version,
    about = "Render-graph engine for one-bounce GI with Reflective Shadow Maps"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Validate pipelines and every shader they name; exit non-zero listing every error.
    Check(commands::check::CheckArgs),
    /// Print the compiled plan of a pipeline: order, culled passes, lifetimes, pooling.
    Plan(commands::plan::PlanArgs),
    /// Print the pipeline's graph (Graphviz DOT with --dot).
    Graph(commands::graph::GraphArgs),
    /// Render a scene through a pipeline to PNG or EXR (no arguments: the default scene).
    Render(commands::render::RenderArgs),
    /// How far one linear image (.exr) is from another: relative RMSE and the ratio of means.
    Compare(commands::compare::CompareArgs),
    /// Measure what accuracy costs in time: a grid of settings, timed and compared with
    /// references; writes CSV, Markdown and a PNG plot with the Pareto front.
    Sweep(commands::sweep::SweepArgs),
    /// Open the interactive viewer: the pipeline's panel, debug views, hot reload.
    View(commands::view::ViewArgs),
}

fn main() -> ExitCode {
    // SAFETY: the first statement of `main`, before this process starts any thread.
    unsafe { bounce_gpu::driver_env::prepare() };
    // Silent unless RUST_LOG asks (`RUST_LOG=wgpu_hal=warn` shows what a driver refused).
    env_logger::Builder::from_env(env_logger::Env::default().default_filter_or("off")).init();
    // Usage errors (an unknown flag or `--stage` value) exit 1 like every other error, not
    // clap's 2; `--help` and `--version` still exit 0.
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            let _ = e.print();
            return if e.use_stderr() {
                ExitCode::FAILURE
            } else {
                ExitCode::SUCCESS
            };
        }
    };
    let result = match cli.command {
        Command::Check(args) => commands::check::run(args),
        Command::Plan(args) => commands::plan::run(args),
        Command::Graph(args) => commands::graph::run(args),
        Command::Render(args) => commands::render::run(args),
        Command::Compare(args) => commands::compare::run(args),
        Command::Sweep(args) => commands::sweep::run(args),
        Command::View(args) => commands::view::run(args),
    };
    match result {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}
