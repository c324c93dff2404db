//! `bounce check`: validate pipelines and their shaders.

use crate::load::check_pipeline;
use anyhow::Result;
use clap::Args;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

#[derive(Args)]
pub struct CheckArgs {
    /// Pipeline files (.ron).
    #[arg(required = true)]
    pipelines: Vec<PathBuf>,
    /// Print how long parsing, shader validation and compiling took.
    #[arg(long)]
    timings: bool,
}

pub fn run(args: CheckArgs) -> Result<ExitCode> {
    let mut failed = 0;
    for path in &args.pipelines {
        let start = Instant::now();
        match check_pipeline(path, &bounce_graph::SceneLight::probe()) {
            Ok(checked) => {
                for note in missing_kernels(&checked.graph) {
                    eprintln!("{}: note: {note}", path.display());
                }
                let compile_start = Instant::now();
                let options = bounce_graph::CompileOptions::new(&checked.graph, (1280, 720));
                let compiled = bounce_graph::compile(&checked.graph, &options);
                let done = Instant::now();
                match compiled {
                    Ok(_) => {
                        print!("{}: ok", path.display());
                        if args.timings {
                            print!(
                                " (load + shaders {:.2} ms, compile {:.2} ms)",
                                (compile_start - start).as_secs_f64() * 1e3,
                                (done - compile_start).as_secs_f64() * 1e3
                            );
                        }
                        println!();
                    }
                    Err(e) => {
                        failed += 1;
                        eprintln!("{e}");
                    }
                }
            }
            Err(errors) => {
                failed += 1;
                for e in errors {
                    eprintln!("{e}");
                }
            }
        }
    }
    Ok(if failed == 0 {
        ExitCode::SUCCESS
    } else {
        eprintln!("{failed} of {} pipeline(s) failed", args.pipelines.len());
        ExitCode::FAILURE
    })
}

/// The host passes whose kernel this build or machine lacks: the pipeline is valid, but a
/// render that runs such a pass is refused (a note, not a failure: the kernels are optional).
fn missing_kernels(graph: &bounce_graph::Graph) -> Vec<String> {
    graph
        .passes
        .iter()
        .filter_map(|p| match &p.kind {
            bounce_graph::graph::PassKind::Host { kernel, .. } => {
                bounce_gpu::host::kernel(&p.name, kernel).err()
            }
            _ => None,
        })
        .map(|e| e.to_string())
        .collect()
}
