//! Phase 2, continued: the checks of declarations (parameters, conditions) and those over the whole
//! graph once every pass is resolved: attachments, duplicate names and writers, producers,
//! fallbacks, cycles, views.

use crate::graph::*;
use crate::handles::IdVec;
use crate::provenance::Section;
use crate::resolve::{Owner, Resolver, pass_name};
use crate::{Condition, DeclaredKind, GraphError, Parameter, Pass, SCENE_FEATURES};
use petgraph::graph::DiGraph;

impl Resolver<'_> {
    pub(crate) fn check_parameters(&mut self) {
        let mut errors = Vec::new();
        for (name, p) in self.loaded.pipeline.parameters.iter() {
            let problem = match p {
                Parameter::Int { default, range, .. } => {
                    (range.0 > range.1 || !(range.0..=range.1).contains(default)).then(|| {
                        format!(
                            "default {default} is outside its range {}..={}",
                            range.0, range.1
                        )
                    })
                }
                Parameter::Float { default, range, .. } => {
                    let finite = default.is_finite() && range.0.is_finite() && range.1.is_finite();
                    (!finite || range.0 > range.1 || !(range.0..=range.1).contains(default)).then(
                        || {
                            format!(
                                "default {default} is outside its range {}..={}",
                                range.0, range.1
                            )
                        },
                    )
                }
                Parameter::Enum {
                    default, options, ..
                } => (!options.contains(default)).then(|| {
                    format!(
                        "default `{default}` is not one of its options ({})",
                        options.join(", ")
                    )
                }),
                _ => None,
            };
            if let Some(problem) = problem {
                errors.push(GraphError::BadParameter {
                    location: self
                        .loaded
                        .provenance
                        .locate_key(None, Section::Parameter, name),
                    name: name.to_owned(),
                    problem,
                });
            }
            if let Some(c) = p.active_if() {
                self.condition_errors(c, Owner::Parameter(name), &mut errors);
            }
        }
        self.errors.extend(errors);
    }

    /// Checks a condition's names and types. `owner` locates the error (a pass or parameter).
    pub(crate) fn condition_errors(
        &self,
        c: &Condition,
        owner: Owner<'_>,
        out: &mut Vec<GraphError>,
    ) {
        match c {
            Condition::Param(name) => match self.param(name) {
                None => out.push(self.unknown_param(name, owner, "in a condition")),
                Some(Parameter::Bool { .. }) => {}
                Some(p) => out.push(GraphError::BadParameter {
                    location: self.at(name, owner),
                    name: name.clone(),
                    problem: format!("is a {}, but `Param(..)` needs a bool", p.kind_name()),
                }),
            },
            Condition::Is(name, value) => match self.param(name) {
                None => out.push(self.unknown_param(name, owner, "in a condition")),
                Some(Parameter::Enum { options, .. }) if options.contains(value) => {}
                Some(Parameter::Enum { options, .. }) => out.push(GraphError::BadParameter {
                    location: self.at(value, owner),
                    name: name.clone(),
                    problem: format!("has no option `{value}` (options: {})", options.join(", ")),
                }),
                Some(p) => out.push(GraphError::BadParameter {
                    location: self.at(name, owner),
                    name: name.clone(),
                    problem: format!("is a {}, but `Is(..)` needs an enum", p.kind_name()),
                }),
            },
            Condition::Feature(f) => {
                if !SCENE_FEATURES.contains(&f.as_str()) {
                    out.push(GraphError::UnknownFeature {
                        location: self.at(f, owner),
                        feature: f.clone(),
                    });
                }
            }
            Condition::LightHas(_) => {}
            Condition::Not(inner) => self.condition_errors(inner, owner, out),
            Condition::All(list) | Condition::Any(list) => {
                for c in list {
                    self.condition_errors(c, owner, out);
                }
            }
        }
    }

    /// A host pass's `once_settled` names a Bool parameter.
    pub(crate) fn check_once_settled(&mut self, pass: &str, param: &str) {
        match self.param(param) {
            None => {
                let e = self.unknown_param(param, Owner::Pass(pass), "`once_settled`");
                self.errors.push(e);
            }
            Some(Parameter::Bool { .. }) => {}
            Some(_) => self.errors.push(GraphError::BadParameter {
                location: self.at(param, Owner::Pass(pass)),
                name: param.to_owned(),
                problem: format!("is `once_settled` of `{pass}`, so it must be a Bool"),
            }),
        }
    }

    pub(crate) fn unknown_param(&self, name: &str, owner: Owner<'_>, context: &str) -> GraphError {
        GraphError::UnknownParameter {
            location: self.at(name, owner),
            name: name.to_owned(),
            context: format!(" ({context} of `{}`)", owner.name()),
        }
    }

    /// Attachments of one pass must agree in size; depth goes in `depth`, colour in `writes`.
    pub(crate) fn check_targets(
        &mut self,
        pass: &str,
        decl: &Pass,
        writes: &[ResourceId],
        depth: Option<ResourceId>,
        resources: &IdVec<ResourceId, ResourceNode>,
    ) {
        let texture = |id: ResourceId| match &resources[id].kind {
            ResourceKind::Texture { format, size, .. } => Some((format, size)),
            _ => None,
        };
        for &w in writes {
            if let Some((format, _)) = texture(w)
                && format.is_depth()
            {
                self.errors.push(GraphError::BadPass {
                    location: self.in_field(&resources[w].name, pass, "writes"),
                    pass: pass.to_owned(),
                    problem: format!(
                        "writes the depth texture `{}` as a colour target (use `depth:`)",
                        resources[w].name
                    ),
                });
            }
        }
        if let Some(d) = depth
            && let Some((format, _)) = texture(d)
            && !format.is_depth()
        {
            self.errors.push(GraphError::BadPass {
                location: self.in_field(&resources[d].name, pass, "depth"),
                pass: pass.to_owned(),
                problem: format!(
                    "its depth target `{}` has the colour format {format:?}",
                    resources[d].name
                ),
            });
        }
        if matches!(decl.kind, DeclaredKind::Compute { .. }) {
            return;
        }
        let attachments: Vec<ResourceId> = writes.iter().copied().chain(depth).collect();
        if let Some((&first, rest)) = attachments.split_first() {
            for &other in rest {
                let (a, b) = (texture(first), texture(other));
                if let (Some((_, sa)), Some((_, sb))) = (a, b)
                    && sa != sb
                {
                    let field = if Some(other) == depth {
                        "depth"
                    } else {
                        "writes"
                    };
                    self.errors.push(GraphError::Mismatch {
                        location: self.in_field(&resources[other].name, pass, field),
                        what: format!("the targets of pass `{pass}` differ in size"),
                        a: resources[first].name.clone(),
                        a_desc: format!("{sa:?}"),
                        b: resources[other].name.clone(),
                        b_desc: format!("{sb:?}"),
                    });
                }
            }
        }
    }

    pub(crate) fn check_duplicate_pass_names(&mut self) {
        let passes = &self.loaded.pipeline.passes;
        for (i, p) in passes.iter().enumerate() {
            let earlier = passes[..i]
                .iter()
                .filter(|q| pass_name(q) == pass_name(p))
                .count();
            if earlier > 0 {
                // Both are declared in one file: composition refuses a name a base declares.
                let name = self.spelled(pass_name(p));
                let prov = &self.loaded.provenance;
                let steps = prov.origin(self.template(pass_name(p)), Section::Pass, name);
                let file = steps.last().map_or(prov.top(), |s| &prov.files[s.file]);
                let offset = file.pass_offset(name, earlier);
                self.errors.push(GraphError::BadPass {
                    location: file.location(offset.map(|o| file.line_col(o))),
                    pass: pass_name(p).to_owned(),
                    problem: "is declared twice".to_owned(),
                });
            }
        }
    }

    pub(crate) fn writers(
        &mut self,
        passes: &IdVec<PassId, PassNode>,
        resources: &IdVec<ResourceId, ResourceNode>,
    ) -> IdVec<ResourceId, Option<PassId>> {
        let mut writer = IdVec::filled(None, resources.len());
        for (id, pass) in passes.enumerate() {
            for w in pass.all_writes() {
                match writer[w] {
                    Some(first) if first != id => self.errors.push(GraphError::DuplicateWriter {
                        location: self.in_field(
                            &resources[w].name,
                            &pass.name,
                            if Some(w) == pass.depth {
                                "depth"
                            } else {
                                "writes"
                            },
                        ),
                        resource: resources[w].name.clone(),
                        first: passes[first].name.clone(),
                        second: pass.name.clone(),
                    }),
                    _ => writer[w] = Some(id),
                }
            }
        }
        writer
    }

    pub(crate) fn check_reads_have_producers(
        &mut self,
        passes: &IdVec<PassId, PassNode>,
        resources: &IdVec<ResourceId, ResourceNode>,
        writer: &IdVec<ResourceId, Option<PassId>>,
    ) {
        for pass in passes {
            for &r in &pass.reads {
                let provided = resources[r].cleared.is_some() || resources[r].history_of.is_some();
                if writer[r].is_none() && !provided {
                    self.errors.push(GraphError::NoProducer {
                        location: self.at(&resources[r].name, Owner::Pass(&pass.name)),
                        pass: pass.name.clone(),
                        resource: resources[r].name.clone(),
                    });
                }
            }
        }
    }

    /// A fallback clears what its pass writes, or forwards to what it writes a texture of the
    /// same kind that the pass reads or another pass produces: a pass whose output, when on,
    /// replaces an image the frame would otherwise make (converge.ron's `antialias` adds the
    /// direct and indirect light itself; off, its readers get `composite`'s sum), so that the
    /// image's pass runs only when the pass is off. The cycle check counts the forward as a read.
    pub(crate) fn check_fallbacks(
        &mut self,
        passes: &IdVec<PassId, PassNode>,
        resources: &IdVec<ResourceId, ResourceNode>,
        writer: &IdVec<ResourceId, Option<PassId>>,
    ) {
        for pass in passes {
            let mut problems = Vec::new();
            if let Some(ResolvedFallback::Clear(r)) = &pass.fallback
                && !pass.writes.contains(r)
            {
                problems.push(format!(
                    "its fallback clears `{}`, which it does not write",
                    resources[*r].name
                ));
            }
            let pairs = pass.fallback.as_ref().map_or(&[][..], |f| f.forwards());
            for &(from, to) in pairs {
                if !pass.writes.contains(&to) {
                    problems.push(format!(
                        "its fallback forwards to `{}`, which it does not write",
                        resources[to].name
                    ));
                } else if !pass.reads.contains(&from)
                    && writer[from].is_none()
                    && resources[from].cleared.is_none()
                {
                    problems.push(format!(
                        "its fallback forwards `{}`, which it does not read and no pass writes",
                        resources[from].name
                    ));
                } else if resources[from].kind != resources[to].kind {
                    let desc = |r: ResourceId| match &resources[r].kind {
                        ResourceKind::Texture { format, size, .. } => {
                            format!("{format:?} {size:?}")
                        }
                        other => format!("{other:?}"),
                    };
                    self.errors.push(GraphError::Mismatch {
                        location: self.in_field(&resources[from].name, &pass.name, "fallback"),
                        what: format!(
                            "the fallback of `{}` forwards a texture its readers cannot take",
                            pass.name
                        ),
                        a: resources[from].name.clone(),
                        a_desc: desc(from),
                        b: resources[to].name.clone(),
                        b_desc: desc(to),
                    });
                }
            }
            for problem in problems {
                self.errors.push(GraphError::BadPass {
                    location: self.pass_at(&pass.name),
                    pass: pass.name.clone(),
                    problem,
                });
            }
        }
    }

    /// A cycle is an error whatever the conditions: it is a property of the file, not the frame.
    pub(crate) fn check_cycles(
        &mut self,
        passes: &IdVec<PassId, PassNode>,
        writer: &IdVec<ResourceId, Option<PassId>>,
    ) {
        let mut g = DiGraph::<PassId, ()>::new();
        let nodes: IdVec<PassId, _> = passes.ids().map(|i| g.add_node(i)).collect();
        for (id, pass) in passes.enumerate() {
            // A disabled pass's readers read what its fallback forwards: an edge of its own.
            let forwarded = pass
                .fallback
                .iter()
                .flat_map(|f| f.forwards().iter().map(|p| p.0));
            for r in pass.reads.iter().copied().chain(forwarded) {
                if let Some(w) = writer[r] {
                    g.add_edge(nodes[w], nodes[id], ());
                }
            }
        }
        for scc in petgraph::algo::tarjan_scc(&g) {
            let self_loop = scc.len() == 1 && g.contains_edge(scc[0], scc[0]);
            if scc.len() > 1 || self_loop {
                let mut ids: Vec<PassId> = scc.iter().map(|n| g[*n]).collect();
                ids.sort_unstable();
                let mut names: Vec<String> = ids.iter().map(|&i| passes[i].name.clone()).collect();
                names.push(names[0].clone());
                self.errors.push(GraphError::Cycle {
                    location: self.pass_at(&passes[ids[0]].name),
                    passes: names,
                });
            }
        }
    }

    pub(crate) fn check_views_and_output(
        &mut self,
        resources: &IdVec<ResourceId, ResourceNode>,
        writer: &IdVec<ResourceId, Option<PassId>>,
    ) -> Option<ResourceId> {
        let pipeline = &self.loaded.pipeline;
        if pipeline.views.is_empty() {
            self.errors.push(GraphError::BadResource {
                location: self.loaded.source.location(None),
                resource: pipeline.output.clone(),
                problem: "the pipeline declares no views, so nothing can be shown".to_owned(),
            });
        }
        for (view, decl) in pipeline.views.iter() {
            match resources.position(|r| r.name == decl.resource) {
                Some(id)
                    if resources[id].kind.is_texture()
                        && (writer[id].is_some() || resources[id].cleared.is_some()) => {}
                Some(id) if resources[id].kind.is_texture() => {
                    self.errors.push(GraphError::NoProducer {
                        location: self.at(&decl.resource, Owner::View(view)),
                        pass: format!("view {view}"),
                        resource: decl.resource.clone(),
                    })
                }
                _ => self.errors.push(GraphError::BadResource {
                    location: self.at(&decl.resource, Owner::View(view)),
                    resource: decl.resource.clone(),
                    problem: format!("view `{view}` shows it, but it is not a declared texture"),
                }),
            }
        }
        let output = resources.position(|r| r.name == pipeline.output && r.kind.is_texture());
        match output {
            Some(id) if writer[id].is_some() || resources[id].cleared.is_some() => Some(id),
            _ => {
                self.errors.push(GraphError::BadResource {
                    location: self.loaded.provenance.locate_output(&pipeline.output),
                    resource: pipeline.output.clone(),
                    problem: "is the pipeline's output, but it is not a texture some pass writes"
                        .to_owned(),
                });
                None
            }
        }
    }
}
