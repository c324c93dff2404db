//! The option order of `rsm.sampler` is written three times: the `SAMPLER_*` constants of
//! shaders/lib/samplers.wgsl (the only place the shaders take them from), the `options` of every
//! shipped pipeline that has the parameter, and `bounce_reference::Sampler::ALL`. They agree.

use bounce_graph::{Parameter, SceneLight, load_graph};
use bounce_reference::Sampler;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .canonicalize()
        .expect("the repository root exists")
}

/// `SAMPLER_NAME` -> its value, parsed by naga from the module's own text.
fn wgsl_constants(path: &Path) -> BTreeMap<String, u32> {
    let text = std::fs::read_to_string(path).expect("samplers.wgsl");
    let module = naga::front::wgsl::parse_str(&text).unwrap_or_else(|e| panic!("{e}"));
    module
        .constants
        .iter()
        .filter_map(|(_, c)| {
            let name = c.name.as_deref()?.strip_prefix("SAMPLER_")?;
            match module.global_expressions[c.init] {
                naga::Expression::Literal(naga::Literal::U32(v)) => Some((name.to_lowercase(), v)),
                ref other => panic!("SAMPLER_{name} is {other:?}, not a u32 literal"),
            }
        })
        .collect()
}

/// The option names in WGSL index order.
fn wgsl_order() -> Vec<String> {
    let constants = wgsl_constants(&root().join("shaders/lib/samplers.wgsl"));
    let mut order = vec![String::new(); constants.len()];
    for (name, value) in &constants {
        let slot = order.get_mut(*value as usize).unwrap_or_else(|| {
            panic!(
                "SAMPLER_{name} = {value}: indices must be 0..{}",
                constants.len()
            )
        });
        assert!(slot.is_empty(), "two SAMPLER_ constants are {value}");
        *slot = name.clone();
    }
    order
}

#[test]
fn the_wgsl_constants_are_sampler_all() {
    let all: Vec<&str> = Sampler::ALL.iter().map(|s| s.name()).collect();
    assert_eq!(wgsl_order(), all);
}

#[test]
fn the_wgsl_constants_are_the_option_order_of_every_shipped_pipeline() {
    let order = wgsl_order();
    let mut checked = Vec::new();
    let mut pipelines: Vec<PathBuf> = std::fs::read_dir(root().join("pipelines"))
        .expect("pipelines/")
        .map(|e| e.expect("an entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "ron"))
        .collect();
    pipelines.sort();
    for path in pipelines {
        let graph = load_graph(&path, &SceneLight::probe())
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let Some(parameter) = graph.loaded.pipeline.parameters.get("rsm.sampler") else {
            continue;
        };
        let Parameter::Enum { options, .. } = parameter else {
            panic!("{}: rsm.sampler is not an Enum", path.display());
        };
        assert_eq!(options, &order, "{}", path.display());
        checked.push(path);
    }
    assert!(
        checked.len() >= 2,
        "rsm.ron and rsm_interpolated.ron have rsm.sampler: {checked:?}"
    );
}

#[test]
fn no_other_shader_declares_sampler_constants() {
    let mut stack = vec![root().join("shaders")];
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).expect("a directory") {
            let path = entry.expect("an entry").path();
            if path.is_dir() {
                stack.push(path);
            } else if path.extension().is_some_and(|e| e == "wgsl")
                && !path.ends_with("lib/samplers.wgsl")
            {
                let text = std::fs::read_to_string(&path).expect("a shader");
                assert!(
                    !text.contains("const SAMPLER_"),
                    "{} declares its own SAMPLER_ constants: import lib/samplers.wgsl",
                    path.display()
                );
            }
        }
    }
}
