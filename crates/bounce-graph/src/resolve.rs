//! Phase 2: resolve every name, check every declaration, and find cycles.
//!
//! All problems are collected, so `bounce check` can list them at once.

use crate::graph::*;
use crate::handles::IdVec;
use crate::instantiate::{Instantiated, instantiate};
use crate::provenance::Section;
use crate::{
    DeclaredKind, Dispatch, Fallback, GraphError, GraphErrors, LoadedPipeline, Location, Parameter,
    Pass, Resource, Size, VIEW_BINDING,
};

/// Resolves `loaded` for a scene with these lights: the templates are instantiated once per light
/// of their kind first (pass [`SceneLight::probe`] to check every template without a scene).
pub fn resolve(loaded: &LoadedPipeline, lights: &[SceneLight]) -> Result<Graph, GraphErrors> {
    let Instantiated {
        pipeline,
        pass_light,
        resource_light,
        cleared,
        origin,
        template_of,
        absent,
    } = instantiate(loaded, lights).map_err(GraphErrors)?;
    let expanded = LoadedPipeline {
        source: loaded.source.clone(),
        pipeline,
        provenance: loaded.provenance.clone(),
    };
    let loaded = &expanded;
    let mut r = Resolver {
        loaded,
        origin: &origin,
        template_of: &template_of,
        errors: Vec::new(),
    };
    r.check_parameters();
    let mut resources = r.resources();
    for node in &mut resources {
        node.light = resource_light.get(&node.name).copied();
        node.cleared = cleared.get(&node.name).cloned();
    }
    r.history_resources(&mut resources);
    let passes: IdVec<PassId, PassNode> = loaded
        .pipeline
        .passes
        .iter()
        .zip(&pass_light)
        .filter_map(|(p, light)| {
            let mut node = r.pass(p, &resources)?;
            node.light = *light;
            Some(node)
        })
        .collect();
    r.check_duplicate_pass_names();
    if !r.errors.is_empty() {
        return Err(GraphErrors(r.errors));
    }
    let writer = r.writers(&passes, &resources);
    r.check_reads_have_producers(&passes, &resources, &writer);
    r.check_history(&passes, &resources, &writer);
    r.check_fallbacks(&passes, &resources, &writer);
    r.check_cycles(&passes, &writer);
    let output = r.check_views_and_output(&resources, &writer);
    match output {
        Some(output) if r.errors.is_empty() => Ok(Graph {
            loaded: loaded.clone(),
            passes,
            resources,
            writer,
            output,
            lights: lights.to_vec(),
            absent,
            origin,
            template_of,
        }),
        _ => Err(GraphErrors(r.errors)),
    }
}

pub(crate) struct Resolver<'a> {
    pub(crate) loaded: &'a LoadedPipeline,
    /// How names made by template instances are spelled in the file, to locate them.
    origin: &'a std::collections::BTreeMap<String, String>,
    /// The template that made each name an instance made.
    template_of: &'a std::collections::BTreeMap<String, String>,
    pub(crate) errors: Vec<GraphError>,
}

/// The declaration an error is about: a name is searched for inside it, since one name may be a
/// resource, a pass and a view at once (`direct` in rsm.ron).
#[derive(Debug, Clone, Copy)]
pub(crate) enum Owner<'a> {
    Pass(&'a str),
    Parameter(&'a str),
    Resource(&'a str),
    View(&'a str),
}

impl Owner<'_> {
    pub(crate) fn name(&self) -> &str {
        match self {
            Owner::Pass(n) | Owner::Parameter(n) | Owner::Resource(n) | Owner::View(n) => n,
        }
    }
}

impl Resolver<'_> {
    /// Where `name` is written inside `owner`'s declaration, in whichever file spells it.
    pub(crate) fn at(&self, name: &str, owner: Owner<'_>) -> Location {
        let prov = &self.loaded.provenance;
        let name = self.spelled(name);
        match owner {
            Owner::Pass(p) => prov.locate_in_pass(self.template(p), self.spelled(p), name, None),
            Owner::Parameter(p) => prov.locate_in_key(None, Section::Parameter, p, name),
            Owner::Resource(r) => {
                prov.locate_in_key(self.template(r), Section::Resource, self.spelled(r), name)
            }
            Owner::View(v) => prov.locate_in_key(None, Section::View, v, name),
        }
    }

    /// Where `name` is written in the field `field` of pass `pass` (`writes`, `fallback`).
    pub(crate) fn in_field(&self, name: &str, pass: &str, field: &str) -> Location {
        self.loaded.provenance.locate_in_pass(
            self.template(pass),
            self.spelled(pass),
            self.spelled(name),
            Some(field),
        )
    }

    pub(crate) fn pass_at(&self, pass: &str) -> Location {
        self.loaded
            .provenance
            .locate_pass(self.template(pass), self.spelled(pass))
    }

    /// The template an instance's pass or resource came from.
    pub(crate) fn template(&self, name: &str) -> Option<&str> {
        self.template_of.get(name).map(String::as_str)
    }

    /// The spelling of `name` in the file: its template form for a name an instance made.
    pub(crate) fn spelled<'n>(&'n self, name: &'n str) -> &'n str {
        self.origin.get(name).map_or(name, String::as_str)
    }

    pub(crate) fn param(&self, name: &str) -> Option<&Parameter> {
        self.loaded.pipeline.parameters.get(name)
    }

    fn resources(&mut self) -> IdVec<ResourceId, ResourceNode> {
        let mut nodes = IdVec::new();
        for (name, decl) in self.loaded.pipeline.resources.iter() {
            let kind = match decl {
                Resource::Texture {
                    format,
                    size,
                    clear,
                    cube,
                } => {
                    self.check_size(name, size);
                    ResourceKind::Texture {
                        format: *format,
                        size: size.clone(),
                        clear: clear.map(|c| [c.0, c.1, c.2, c.3]),
                        cube: *cube,
                    }
                }
                Resource::Uniform { params } => {
                    for p in params {
                        if self.param(p).is_none() {
                            let e = self.unknown_param(
                                p,
                                Owner::Resource(name),
                                "in the uniform block",
                            );
                            self.errors.push(e);
                        }
                    }
                    ResourceKind::Uniform {
                        params: params.clone(),
                    }
                }
                Resource::Builtin(b) => ResourceKind::Builtin(*b),
                Resource::Sampler(f) => ResourceKind::Sampler(*f),
                Resource::SceneBvh => ResourceKind::SceneBvh,
            };
            nodes.push(ResourceNode {
                name: name.to_owned(),
                kind,
                light: None,
                cleared: None,
                history_of: None,
            });
        }
        nodes
    }

    fn check_size(&mut self, name: &str, size: &Size) {
        let problem = match size {
            Size::Output(f) if !(f.is_finite() && *f > 0.0) => {
                Some(format!("size Output({f}) must be a positive fraction"))
            }
            Size::Absolute(w, h) if *w == 0 || *h == 0 => {
                Some(format!("size Absolute({w}, {h}) must not be zero"))
            }
            Size::Param(p) | Size::OutputDiv(p) => match self.param(p) {
                None => {
                    let e = self.unknown_param(p, Owner::Resource(name), "as the size");
                    self.errors.push(e);
                    None
                }
                Some(Parameter::Int { range, .. }) if range.0 < 1 => Some(match size {
                    Size::OutputDiv(_) => format!(
                        "its size divisor `{p}` may be {}, but it must be at least 1",
                        range.0
                    ),
                    _ => format!(
                        "its size parameter `{p}` may be {}, but a texture needs at least 1 texel",
                        range.0
                    ),
                }),
                Some(Parameter::Int { .. }) => None,
                Some(other) => Some(format!(
                    "its size parameter `{p}` is a {}, not an int",
                    other.kind_name()
                )),
            },
            _ => None,
        };
        if let Some(problem) = problem {
            self.errors.push(GraphError::BadResource {
                location: self.loaded.provenance.locate_key(
                    self.template(name),
                    Section::Resource,
                    self.spelled(name),
                ),
                resource: name.to_owned(),
                problem,
            });
        }
    }

    fn pass(
        &mut self,
        decl: &Pass,
        resources: &IdVec<ResourceId, ResourceNode>,
    ) -> Option<PassNode> {
        let name = &decl.name;
        let (kind, depth) = self.kind(decl, resources);
        let errors_before = self.errors.len();

        let writes: Vec<ResourceId> = decl
            .writes
            .iter()
            .filter_map(|w| self.texture(name, w, resources))
            .collect();
        let depth = depth.and_then(|d| self.texture(name, d, resources));
        let mut reads: Vec<ResourceId> = decl
            .reads
            .iter()
            .filter_map(|r| self.texture(name, r, resources))
            .collect();
        let bindings = self.bindings(decl, &writes, &mut reads, resources);

        self.check_targets(name, decl, &writes, depth, resources);
        if let Some(c) = &decl.enabled_if {
            let mut errs = Vec::new();
            self.condition_errors(c, Owner::Pass(name), &mut errs);
            self.errors.extend(errs);
        }
        let fallback = decl
            .fallback
            .as_ref()
            .and_then(|f| self.fallback(name, f, resources));
        if fallback.is_some() && decl.enabled_if.is_none() {
            self.errors.push(GraphError::BadPass {
                location: self.pass_at(name),
                pass: name.clone(),
                problem: "has a fallback but no `enabled_if`, so the fallback can never apply"
                    .to_owned(),
            });
        }

        if self.errors.len() > errors_before {
            return None;
        }
        Some(PassNode {
            name: name.clone(),
            kind: kind?,
            shader: decl.shader.clone(),
            writes,
            depth,
            reads,
            bindings,
            condition: decl.enabled_if.clone(),
            fallback,
            side_effect: decl.side_effect,
            light: None,
        })
    }

    /// The resolved kind of a pass (`None` after an error) and the name of its depth target.
    fn kind<'d>(
        &mut self,
        decl: &'d Pass,
        resources: &IdVec<ResourceId, ResourceNode>,
    ) -> (Option<PassKind>, Option<&'d String>) {
        let name = &decl.name;
        match &decl.kind {
            DeclaredKind::Raster {
                view,
                vertex,
                fragment,
                depth,
            } => {
                let view = view.for_light(None);
                if view.is_none() {
                    self.errors.push(GraphError::BadPass {
                        location: self.pass_at(name),
                        pass: name.clone(),
                        problem: "renders from `Light`, the kind of a template's light, but it \
                                  is not in a template: write `Light(Directional)`, say"
                            .to_owned(),
                    });
                }
                let kind = view.map(|view| PassKind::Raster {
                    view,
                    vertex: vertex.clone(),
                    fragment: fragment.clone(),
                });
                (kind, depth.as_ref())
            }
            DeclaredKind::Fullscreen { vertex, fragment } => (
                Some(PassKind::Fullscreen {
                    vertex: vertex.clone(),
                    fragment: fragment.clone(),
                }),
                None,
            ),
            DeclaredKind::Compute { entry, dispatch } => {
                let dispatch = match dispatch {
                    Dispatch::PerTexel(r) => self
                        .texture(name, r, resources)
                        .map(ResolvedDispatch::PerTexel),
                    Dispatch::Workgroups(x, y, z) => Some(ResolvedDispatch::Workgroups(*x, *y, *z)),
                };
                let kind = dispatch.map(|dispatch| PassKind::Compute {
                    entry: entry.clone(),
                    dispatch,
                });
                (kind, None)
            }
            DeclaredKind::Host {
                kernel,
                params,
                once_settled,
            } => {
                let mut resolved = Vec::new();
                for (setting, param) in params.iter() {
                    if self.param(param).is_none() {
                        let e = self.unknown_param(param, Owner::Pass(name), "in `params`");
                        self.errors.push(e);
                    }
                    resolved.push((setting.to_owned(), param.clone()));
                }
                if let Some(param) = once_settled {
                    self.check_once_settled(name, param);
                }
                let kind = PassKind::Host {
                    kernel: kernel.clone(),
                    params: resolved,
                    once_settled: once_settled.clone(),
                };
                (Some(kind), None)
            }
        }
    }

    /// The pass's bindings; a texture it binds and does not write is one more read.
    fn bindings(
        &mut self,
        decl: &Pass,
        writes: &[ResourceId],
        reads: &mut Vec<ResourceId>,
        resources: &IdVec<ResourceId, ResourceNode>,
    ) -> Vec<Binding> {
        let name = &decl.name;
        let mut bindings = Vec::new();
        for (variable, target) in decl.bind.iter() {
            let target = if target == VIEW_BINDING {
                BindTarget::View
            } else {
                match resources.position(|r| r.name == *target) {
                    Some(id) => {
                        if resources[id].kind.is_texture() && !writes.contains(&id) {
                            push_unique(reads, id);
                        }
                        BindTarget::Resource(id)
                    }
                    None => {
                        self.errors.push(GraphError::UnknownResource {
                            location: self.at(target, Owner::Pass(name)),
                            pass: name.clone(),
                            resource: target.clone(),
                        });
                        continue;
                    }
                }
            };
            bindings.push(Binding {
                variable: variable.to_owned(),
                target,
            });
        }
        bindings
    }

    fn fallback(
        &mut self,
        name: &str,
        fallback: &Fallback,
        resources: &IdVec<ResourceId, ResourceNode>,
    ) -> Option<ResolvedFallback> {
        let mut resolve = |r: &String| self.texture(name, r, resources);
        match fallback {
            Fallback::Clear(r) => resolve(r).map(ResolvedFallback::Clear),
            Fallback::Forward { from, to } => {
                let from = resolve(from)?;
                let to = resolve(to)?;
                Some(ResolvedFallback::Forward(vec![(from, to)]))
            }
            Fallback::Forwards(pairs) => {
                let mut resolved = Vec::with_capacity(pairs.len());
                for p in pairs {
                    let from = resolve(&p.from);
                    let to = resolve(&p.to);
                    resolved.push((from?, to?));
                }
                Some(ResolvedFallback::Forward(resolved))
            }
        }
    }

    /// Resolves a name a pass uses as a texture.
    fn texture(
        &mut self,
        pass: &str,
        name: &str,
        resources: &IdVec<ResourceId, ResourceNode>,
    ) -> Option<ResourceId> {
        match resources.position(|r| r.name == name) {
            Some(id) if resources[id].kind.is_texture() => Some(id),
            Some(_) => {
                self.errors.push(GraphError::BadPass {
                    location: self.at(name, Owner::Pass(pass)),
                    pass: pass.to_owned(),
                    problem: format!("`{name}` is used as a texture, but it is not one"),
                });
                None
            }
            None => {
                self.errors.push(GraphError::UnknownResource {
                    location: self.at(name, Owner::Pass(pass)),
                    pass: pass.to_owned(),
                    resource: name.to_owned(),
                });
                None
            }
        }
    }
}

pub(crate) fn push_unique<T: PartialEq>(v: &mut Vec<T>, x: T) {
    if !v.contains(&x) {
        v.push(x);
    }
}

pub(crate) fn pass_name(p: &Pass) -> &str {
    &p.name
}
