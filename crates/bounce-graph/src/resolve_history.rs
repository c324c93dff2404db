//! Phase 2, frame-to-frame state: the `NAME@last_frame` textures a pass reads.
//!
//! Each distinct `NAME@last_frame` a pass binds or reads becomes a resource of its own, a
//! texture like `NAME` whose [`ResourceNode::history_of`] is `NAME`. It has no writer in the
//! frame: the executor fills it from `NAME` after each frame that wrote `NAME`, so a pass may
//! read its own output of the previous frame without a cycle.

use crate::graph::{PassId, PassNode, ResourceId, ResourceNode};
use crate::handles::IdVec;
use crate::resolve::{Owner, Resolver};
use crate::{GraphError, HISTORY_SUFFIX, Parameter};

impl Resolver<'_> {
    /// Appends a history resource for every `NAME@last_frame` the passes name, after checking
    /// that `NAME` is a texture.
    pub(crate) fn history_resources(&mut self, resources: &mut IdVec<ResourceId, ResourceNode>) {
        let mut named: Vec<(String, String)> = Vec::new();
        for pass in &self.loaded.pipeline.passes {
            for name in pass.bind.values().chain(&pass.reads) {
                if name.ends_with(HISTORY_SUFFIX) && !named.iter().any(|(n, _)| n == name) {
                    named.push((name.clone(), pass.name.clone()));
                }
            }
        }
        for (name, pass) in named {
            let base = &name[..name.len() - HISTORY_SUFFIX.len()];
            match resources.position(|r| r.name == base) {
                Some(id) if resources[id].kind.is_texture() => {
                    let node = ResourceNode {
                        name: name.clone(),
                        kind: resources[id].kind.clone(),
                        light: resources[id].light,
                        cleared: None,
                        history_of: Some(id),
                    };
                    resources.push(node);
                }
                Some(_) => self.errors.push(GraphError::BadPass {
                    location: self.at(&name, Owner::Pass(&pass)),
                    pass,
                    problem: format!(
                        "reads `{name}`, the history of `{base}`, but `{base}` is not a texture"
                    ),
                }),
                None => self.errors.push(GraphError::UnknownResource {
                    location: self.at(&name, Owner::Pass(&pass)),
                    pass,
                    resource: base.to_owned(),
                }),
            }
        }
    }

    /// A history is the frame's value of a texture some pass writes or the frame clears; nobody
    /// writes a history.
    pub(crate) fn check_history(
        &mut self,
        passes: &IdVec<PassId, PassNode>,
        resources: &IdVec<ResourceId, ResourceNode>,
        writer: &IdVec<ResourceId, Option<PassId>>,
    ) {
        for pass in passes {
            for w in pass.all_writes() {
                if resources[w].history_of.is_some() {
                    self.errors.push(GraphError::BadPass {
                        location: self.at(&resources[w].name, Owner::Pass(&pass.name)),
                        pass: pass.name.clone(),
                        problem: format!(
                            "writes `{}`, a previous frame's texture: only the executor fills it",
                            resources[w].name
                        ),
                    });
                }
            }
            for &r in &pass.reads {
                let Some(base) = resources[r].history_of else {
                    continue;
                };
                // A texture the frame clears (an accumulation no light of the scene reaches)
                // has a history too: last frame's zeros.
                if writer[base].is_none() && resources[base].cleared.is_none() {
                    self.errors.push(GraphError::BadPass {
                        location: self.at(&resources[r].name, Owner::Pass(&pass.name)),
                        pass: pass.name.clone(),
                        problem: format!(
                            "reads `{}`, the history of `{}`, which no pass writes",
                            resources[r].name, resources[base].name
                        ),
                    });
                }
            }
        }
        let pipeline = &self.loaded.pipeline;
        let named = [
            ("still_frames", pipeline.still_frames.clone(), "an Int"),
            ("jitter", pipeline.jitter.clone(), "a Bool"),
        ];
        for (key, name, kind) in named {
            if let Some(name) = name {
                self.check_named_parameter(key, name, kind);
            }
        }
    }

    /// The pipeline key `key` (`still_frames`, `jitter`) names a parameter of the kind `kind`.
    fn check_named_parameter(&mut self, key: &str, name: String, kind: &str) {
        // The file that composes the pipeline is the last of its chain.
        let location = match self.loaded.provenance.files.last() {
            Some(file) => file.locate(&name, None),
            None => self.loaded.source.location(None),
        };
        let fits = match self.param(&name) {
            None => {
                self.errors.push(GraphError::UnknownParameter {
                    location,
                    name,
                    context: format!(" (`{key}`)"),
                });
                return;
            }
            Some(Parameter::Int { .. }) => kind == "an Int",
            Some(Parameter::Bool { .. }) => kind == "a Bool",
            Some(_) => false,
        };
        if !fits {
            self.errors.push(GraphError::BadParameter {
                location,
                name,
                problem: format!("is `{key}`, so it must be {kind}"),
            });
        }
    }
}
