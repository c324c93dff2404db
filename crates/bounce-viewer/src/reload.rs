//! Hot reload: a changed pipeline or shader file is re-parsed, re-validated, re-compiled and
//! rendered; only then does it replace the running pipeline.

use crate::controls::render_size;
use crate::viewer::Viewer;
use anyhow::Result;
use bounce_graph::Graph;
use bounce_session::session::{FrameRequest, load_pipeline, scene_lights};
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Instant;

impl Viewer {
    /// Re-parses, re-validates and re-compiles the pipeline, builds its GPU objects and renders
    /// one frame with them; only if all of that succeeded does it replace the running pipeline.
    pub(crate) fn reload(&mut self, paths: &[PathBuf]) {
        let names: Vec<String> = paths.iter().map(|p| p.display().to_string()).collect();
        eprintln!("reload: changed {}", names.join(", "));
        let started = Instant::now();
        match self.try_reload() {
            Ok(()) => {
                let probe = match self.options.frames.and_then(|_| self.probe()) {
                    Some([r, g, b]) => format!(" centre rgb {r:.3} {g:.3} {b:.3}"),
                    None => String::new(),
                };
                eprintln!(
                    "reload: ok, swapped in the new pipeline ({:.0} ms){probe}",
                    started.elapsed().as_secs_f64() * 1e3
                );
                self.reload_error = None;
            }
            Err(e) => {
                eprintln!("reload failed; still rendering the last good pipeline:\n{e:#}");
                self.reload_error = Some(format!("{e:#}"));
            }
        }
    }

    pub(crate) fn try_reload(&mut self) -> Result<()> {
        let (graph, shaders) = load_pipeline(
            &self.options.pipeline,
            &self.session.gpu,
            &scene_lights(&self.session.scene),
        )?;
        let graph = Arc::new(graph);
        let mut controls = self.controls.clone();
        controls.adopt(&graph);
        let old_graph = std::mem::replace(&mut self.session.graph, graph);
        let old_shaders = std::mem::replace(&mut self.session.shaders, shaders);
        let request = FrameRequest {
            view: Some(controls.view.clone()),
            size: render_size(self.scene_area, controls.render_scale),
            params: controls.params.clone(),
            keep_all: false,
        };
        match self
            .scene_view
            .try_fresh(&self.session, &request, &mut self.egui_renderer)
        {
            Ok(()) => {
                self.controls = controls;
                if let Some(w) = &mut self.watch {
                    w.set_dirs(watched_dirs(
                        &self.options.pipeline,
                        &self.session.graph,
                        &self.session.shaders,
                    ));
                }
                Ok(())
            }
            Err(e) => {
                self.session.graph = old_graph;
                self.session.shaders = old_shaders;
                Err(e)
            }
        }
    }
}

/// The directories of the pipeline file and of every file it extends, of its shaders and of every
/// module they import.
pub(crate) fn watched_dirs(
    pipeline: &Path,
    graph: &Graph,
    shaders: &bounce_shader::PipelineShaders,
) -> BTreeSet<PathBuf> {
    let mut files = vec![pipeline.to_owned()];
    files.extend(graph.loaded.files().into_iter().map(Path::to_owned));
    files.extend(shaders.files());
    files
        .iter()
        .filter_map(|f| f.parent())
        .map(|d| {
            let d = if d.as_os_str().is_empty() {
                Path::new(".")
            } else {
                d
            };
            std::fs::canonicalize(d).unwrap_or_else(|_| d.to_owned())
        })
        .collect()
}
