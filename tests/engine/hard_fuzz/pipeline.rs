//! Fuzzing the pipeline RON: parse, resolve, and compile what resolves.

use super::*;

const PIPELINE_TOKENS: &[&str] = &[
    "(",
    ")",
    "{",
    "}",
    "[",
    "]",
    ",",
    ":",
    "\"",
    "//",
    "/*",
    "*/",
    "\n",
    "Some(",
    "None",
    "Pipeline",
    "Raster",
    "Compute",
    "Fullscreen",
    "Texture",
    "Sampler(Linear)",
    "Uniform",
    "Builtin(Camera)",
    "Builtin(Light)",
    "Builtin(View)",
    "Param(\"rsm.enabled\")",
    "Param(\"rsm.size\")",
    "Not(Param(\"rsm.enabled\"))",
    "All([])",
    "Any([])",
    "Is(\"rsm.sampler\", \"full\")",
    "Feature(\"spot_light\")",
    "Feature(\"bogus\")",
    "Clear(\"indirect\")",
    "Forward(from: \"direct\", to: \"hdr\")",
    "Output(1.0)",
    "Output(0.0)",
    "Output(-1.0)",
    "Output(1e30)",
    "Output(NaN)",
    "Output(inf)",
    "Absolute(0, 0)",
    "Absolute(4294967295, 4294967295)",
    "Absolute(65536, 65536)",
    "Rgba32Float",
    "Rgba16Float",
    "Depth32Float",
    "R32Float",
    "Rgba8Unorm",
    "Bogus",
    "range: (5, 1)",
    "range: (-9223372036854775808, 9223372036854775807)",
    "default: 1e400",
    "default: -1",
    "default: \"nope\"",
    "options: []",
    "0",
    "-1",
    "1e999",
    "NaN",
    "inf",
    "18446744073709551616",
    "\"x\"",
    "\"hdr\"",
    "\"output\"",
    "\"@view\"",
    "\"rsm.flux\"",
    "\"gbuffer.depth\"",
    "writes: []",
    "writes: [\"hdr\", \"hdr\"]",
    "side_effect: true",
    "dispatch: Workgroups(0, 0, 0)",
    "dispatch: Workgroups(4294967295, 4294967295, 4294967295)",
    "dispatch: PerTexel(\"nope\")",
    "view: Light(Directional)",
    "view: Camera",
    "\"../shaders/display.wgsl\"",
    "\"/\"",
    "\"\"",
    "mode: Radiance",
    "mode: Position",
    "output: \"gbuffer.depth\"",
    "r#\"raw\"#",
    "'c'",
    "\\u{0}",
    "\u{feff}",
    "é",
];

fn pipeline_path() -> PathBuf {
    // In the pipelines folder, so that the shader paths of mutated files resolve as usual.
    repo("pipelines/fuzzed.ron")
}

/// Parse, resolve and, if that succeeds, compile at a few output sizes (with and without pooling,
/// for every view) and print the plan: errors must name the file, plans must be consistent.
fn check_pipeline(bytes: &[u8]) -> Result<(), TestCaseError> {
    let path = pipeline_path();
    let source = SourceFile::new(&path, text(bytes));
    let loaded = match bounce_graph::parse(source) {
        Ok(l) => l,
        Err(e) => {
            outcome("pipeline", "parse error");
            names_a_file(&e, &[&path], "parse error")?;
            return Ok(());
        }
    };
    let graph = match bounce_graph::resolve(&loaded, &bounce_graph::SceneLight::probe()) {
        Ok(g) => g,
        Err(errors) => {
            outcome("pipeline", "resolve error");
            prop_assert!(!errors.0.is_empty(), "an empty error list");
            for e in &errors.0 {
                names_a_file(e, &loaded.files(), "resolve error")?;
            }
            return Ok(());
        }
    };
    let views: Vec<Option<String>> = std::iter::once(None)
        .chain(
            graph
                .loaded
                .pipeline
                .views
                .keys()
                .map(|v| Some(v.to_owned())),
        )
        .take(4)
        .collect();
    for size in [(1, 1), (64, 48), (u32::MAX, 1), (u32::MAX, u32::MAX)] {
        for view in &views {
            for pooling in [true, false] {
                let mut options = CompileOptions::new(&graph, size);
                options.view = view.clone();
                options.pooling = pooling;
                match bounce_graph::compile(&graph, &options) {
                    Ok(plan) => {
                        outcome("pipeline", "compiled");
                        let _ = plan.dump(&graph);
                        let _ = bounce_graph::to_dot(&graph, &plan);
                        prop_assert!(plan.bytes_pooled() <= plan.bytes_unpooled());
                    }
                    Err(e) => {
                        outcome("pipeline", "compile error");
                        names_a_file(&e, &loaded.files(), "compile error")?;
                    }
                }
            }
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(config())]

    fn fuzz_pipeline_arbitrary_bytes(bytes in prop::collection::vec(any::<u8>(), 0..4096)) {
        check_pipeline(&bytes)?;
    }

    fn fuzz_pipeline_mutated(edits in edits(PIPELINE_TOKENS.len())) {
        check_pipeline(&apply(&shipped("pipelines/rsm.ron"), &edits, PIPELINE_TOKENS))?;
    }
}

tests!(Cpu: [
    fuzz_pipeline_arbitrary_bytes,
    fuzz_pipeline_mutated,
]);
