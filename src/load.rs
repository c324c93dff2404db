//! Loading a pipeline for a command: parse, resolve, check shaders, apply `--set` values.

use anyhow::{Context, Result, bail};
use bounce_graph::{CompileOptions, Graph, LightKind, SceneLight};
use bounce_shader::PipelineShaders;
use std::path::{Path, PathBuf};

/// A pipeline that passed every check, with its shaders.
pub struct CheckedPipeline {
    pub graph: Graph,
    /// Validated shaders, kept so a caller can inspect their reflection.
    #[allow(dead_code)]
    pub shaders: PipelineShaders,
}

/// Every error of the pipeline and its shaders, one per entry, already rendered. The templates
/// are instantiated for `lights`; [`SceneLight::probe`] checks each of them once.
pub fn check_pipeline(path: &Path, lights: &[SceneLight]) -> Result<CheckedPipeline, Vec<String>> {
    if path.extension().and_then(|e| e.to_str()) != Some("ron") {
        return Err(vec![format!(
            "{}: a pipeline is a .ron file",
            path.display()
        )]);
    }
    let graph = bounce_graph::load_graph(path, lights)
        .map_err(|e| e.0.iter().map(|e| e.to_string()).collect::<Vec<_>>())?;
    let shaders =
        bounce_shader::load_pipeline_shaders(&graph, bounce_shader::baseline_capabilities())
            .map_err(|e| e.iter().map(|e| e.to_string()).collect::<Vec<_>>())?;
    Ok(CheckedPipeline { graph, shaders })
}

/// Like [`check_pipeline`], for commands that stop at the first failing file.
pub fn load_pipeline(path: &Path, lights: &[SceneLight]) -> Result<CheckedPipeline> {
    check_pipeline(path, lights).map_err(|errors| anyhow::anyhow!(errors.join("\n")))
}

/// Parses `WxH`.
pub fn parse_size(text: &str) -> Result<(u32, u32)> {
    let (w, h) = text
        .split_once(['x', 'X'])
        .filter(|(w, h)| !w.trim().is_empty() && !h.trim().is_empty())
        .with_context(|| format!("--size {text}: expected WIDTHxHEIGHT, e.g. 1280x720"))?;
    let w: u32 = w
        .trim()
        .parse()
        .with_context(|| format!("--size {text}: `{w}` is not a width"))?;
    let h: u32 = h
        .trim()
        .parse()
        .with_context(|| format!("--size {text}: `{h}` is not a height"))?;
    if w == 0 || h == 0 {
        bail!("--size {text}: width and height must be at least 1");
    }
    Ok((w, h))
}

/// Compile options from the common command-line arguments.
pub fn compile_options(
    graph: &Graph,
    view: Option<&str>,
    sets: &[String],
    size: (u32, u32),
    features: &[String],
) -> Result<CompileOptions> {
    let mut options = CompileOptions::new(graph, size);
    options.view = view.map(str::to_owned);
    options.params = bounce_session::sets::parse_sets(graph, sets)?;
    for f in features {
        if !bounce_graph::SCENE_FEATURES.contains(&f.as_str()) {
            bail!(
                "--feature {f}: not a scene feature (known: {})",
                bounce_graph::SCENE_FEATURES.join(", ")
            );
        }
        options.features.insert(f.clone());
    }
    Ok(options)
}

/// Paths given relative to the repository keep working when bounce runs from elsewhere.
pub fn existing(path: &Path) -> PathBuf {
    if path.exists() || path.is_absolute() {
        return path.to_owned();
    }
    let in_repo = Path::new(env!("CARGO_MANIFEST_DIR")).join(path);
    if in_repo.exists() {
        in_repo
    } else {
        path.to_owned()
    }
}

/// Parses `--light KIND[:NAME][:noindirect]` (`spot:lamp`, `point:bulb:noindirect`): the lights
/// a plan is compiled for without loading a scene. Unnamed lights are `KIND0`, `KIND1`, ...
pub fn parse_lights(args: &[String]) -> Result<Vec<SceneLight>> {
    let mut lights: Vec<SceneLight> = Vec::new();
    for arg in args {
        let mut parts = arg.split(':');
        let kind = match parts.next().unwrap_or_default() {
            "directional" => LightKind::Directional,
            "spot" => LightKind::Spot,
            "point" => LightKind::Point,
            other => {
                bail!("--light {arg}: `{other}` is not a light kind (directional, spot, point)")
            }
        };
        let mut name = None;
        let mut indirect = true;
        for part in parts {
            match part {
                "noindirect" => indirect = false,
                "" => bail!("--light {arg}: empty field"),
                n => name = Some(n.to_owned()),
            }
        }
        let name = name.unwrap_or_else(|| {
            let n = lights.iter().filter(|l| l.kind == kind).count();
            format!("{}{n}", kind.as_str())
        });
        let parts: &[&str] = if indirect { &["indirect"] } else { &[] };
        lights.push(SceneLight::new(&name, kind, parts));
    }
    Ok(lights)
}
