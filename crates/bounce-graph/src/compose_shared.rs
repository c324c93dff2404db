//! Phase 1b, continued: what lets files share declarations instead of restating them: named
//! binding sets a pass takes whole (`use: ["gbuffer"]`) and new defaults for parameters declared
//! elsewhere (`defaults: {"rsm.vpl_count": 64}`).

use crate::compose::Composer;
use crate::file::{DefaultValue, PipelineFile};
use crate::params::with_default;
use crate::patch::expand_sets;
use crate::{GraphError, OrderedMap, Pass};

impl Composer<'_> {
    /// Declares the file's binding sets; a name an earlier file declared is an error.
    pub(crate) fn add_bind_sets(&mut self, sets: &OrderedMap<OrderedMap<String>>) {
        for (name, set) in sets.iter() {
            if self.p.bind_sets.contains_key(name) {
                self.errors.push(GraphError::Compose {
                    location: self.here().locate_key("bind_sets", name),
                    what: format!("binding set `{name}`"),
                    problem: "is already declared (by a file this one extends or includes)"
                        .to_owned(),
                });
                continue;
            }
            self.p.bind_sets.insert(name.to_owned(), set.clone());
        }
    }

    /// Replaces every `use` of the file's passes by the bindings of the sets it names.
    pub(crate) fn expand_sets(&mut self, file: &mut PipelineFile) {
        let sets = self.p.bind_sets.clone();
        let mut problems = Vec::new();
        let mut visit = |template: Option<&str>, pass: &mut Pass| {
            for (set, problem) in expand_sets(pass, &sets) {
                problems.push((template.map(str::to_owned), pass.name.clone(), set, problem));
            }
        };
        file.for_each_pass(&mut visit);
        for (template, pass, set, problem) in problems {
            let f = self.here();
            let from = template
                .and_then(|t| f.pass_offset_after(&t, 0))
                .unwrap_or(0);
            self.errors.push(GraphError::BadPass {
                location: f.locate_in_pass_after(&set, &pass, Some("use"), from),
                pass,
                problem,
            });
        }
    }

    /// Sets the defaults the file gives, each checked against its parameter's declaration.
    pub(crate) fn defaults(&mut self, defaults: &OrderedMap<DefaultValue>) {
        for (name, value) in defaults.iter() {
            let location = self.here().locate_key("defaults", name);
            let Some(declared) = self.p.parameters.get(name) else {
                self.errors.push(GraphError::UnknownParameter {
                    location,
                    name: name.to_owned(),
                    context: " (its default is set under `defaults`)".to_owned(),
                });
                continue;
            };
            match with_default(declared, name, value) {
                // The declaration stays where errors about the parameter point.
                Ok(changed) => {
                    self.p.parameters.insert(name.to_owned(), changed);
                }
                Err(problem) => self.errors.push(GraphError::BadParameter {
                    location,
                    name: name.to_owned(),
                    problem,
                }),
            }
        }
    }
}
