//! Loads and checks every shader of a pipeline.

use crate::{Shader, ShaderError, check_pass};
use bounce_graph::{Graph, IdVec, PassId};
use naga::valid::Capabilities;
use std::collections::{BTreeMap, BTreeSet};
use std::path::PathBuf;
use std::sync::Arc;

/// The validated shader of every pass, in pass order (passes sharing a file share one module);
/// `None` for a host pass, which has none.
#[derive(Debug, Clone)]
pub struct PipelineShaders {
    pub by_pass: IdVec<PassId, Option<Arc<Shader>>>,
}

impl PipelineShaders {
    /// Every WGSL file the pipeline's shaders were composed from, imported modules included
    /// (what hot reload watches).
    pub fn files(&self) -> BTreeSet<PathBuf> {
        self.by_pass
            .iter()
            .flatten()
            .flat_map(|s| s.files().map(|p| p.to_owned()))
            .collect()
    }
}

/// Where the shader of a pass lives: relative paths are relative to the pipeline file.
pub fn shader_path(graph: &Graph, pass: PassId) -> PathBuf {
    graph.loaded.source.dir().join(&graph.passes[pass].shader)
}

pub fn load_pipeline_shaders(
    graph: &Graph,
    caps: Capabilities,
) -> Result<PipelineShaders, Vec<ShaderError>> {
    let mut cache: BTreeMap<PathBuf, Result<Arc<Shader>, ShaderError>> = BTreeMap::new();
    let mut errors = Vec::new();
    let mut by_pass = IdVec::new();
    for (id, pass) in graph.passes.enumerate() {
        if pass.kind.is_host() {
            by_pass.push(None);
            continue;
        }
        let path = shader_path(graph, id);
        let loaded = cache
            .entry(path.clone())
            .or_insert_with(|| Shader::load(&path, &pass.name, caps).map(Arc::new));
        match loaded {
            Ok(shader) => {
                errors.extend(check_pass(graph, id, shader));
                by_pass.push(Some(shader.clone()));
            }
            Err(e) => {
                // A broken file is reported once, however many passes use it.
                if !errors.contains(e) {
                    errors.push(e.clone());
                }
            }
        }
    }
    if errors.is_empty() {
        Ok(PipelineShaders { by_pass })
    } else {
        Err(errors)
    }
}
