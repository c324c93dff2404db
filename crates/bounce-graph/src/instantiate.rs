//! Phase 2a: instantiate the pipeline's templates for the scene's lights.
//!
//! The result is an ordinary pipeline (no templates left) plus what the later phases need to know
//! of where its pieces came from: which light each instanced pass and resource belongs to, which
//! textures are cleared instead of written, and how each generated name was spelled in the file
//! (so errors inside a template still point at its line).
//!
//! Accumulation is what lets one template serve any number of lights without a variable number of
//! shader bindings: instance `k` reads the sum of instances `0..k` and writes the sum of `0..=k`.
//! Every partial sum is its own resource (`direct@direct.sun`), so the graph stays single-writer,
//! the order follows from the reads, and pooling is free to ping-pong the partial sums.

use crate::LightKind;
use crate::graph::{AbsentTemplate, SceneLight};
use crate::provenance::Section;
use crate::template_checks::{check_template, set_instance_view};
use crate::{
    DeclaredKind, Dispatch, Fallback, GraphError, KIND_PLACEHOLDER, LIGHT_PLACEHOLDER,
    LoadedPipeline, OrderedMap, PREVIOUS_SUFFIX, Pass, Pipeline, Resource, Size,
};
use std::collections::{BTreeMap, BTreeSet};

/// A pipeline with its templates instantiated.
#[derive(Debug, Clone)]
pub struct Instantiated {
    /// Every instance's passes and resources spelled out, after the pipeline's own.
    pub pipeline: Pipeline,
    /// For each pass of `pipeline`, the index of the light its instance was made for.
    pub pass_light: Vec<Option<usize>>,
    /// Resources made for a light (the template's own resources), by name.
    pub resource_light: BTreeMap<String, usize>,
    /// Textures no pass writes that the frame clears, with the reason.
    pub cleared: BTreeMap<String, String>,
    /// How a generated name is spelled in the file (`rsm.sun` -> `rsm.{light}`).
    pub origin: BTreeMap<String, String>,
    /// The template that made a generated pass or resource (`rsm.sun` -> `directional_spot`).
    pub template_of: BTreeMap<String, String>,
    pub absent: Vec<AbsentTemplate>,
}

/// One template pass made for one light, before the accumulation chains are linked.
struct Instance {
    pass: Pass,
    light: usize,
    template: usize,
    /// The pipeline textures this pass accumulates into.
    accumulates: Vec<String>,
}

pub fn instantiate(
    loaded: &LoadedPipeline,
    lights: &[SceneLight],
) -> Result<Instantiated, Vec<GraphError>> {
    let pipeline = &loaded.pipeline;
    let mut x = Expansion {
        loaded,
        lights,
        errors: check_lights(loaded, lights),
        resources: pipeline.resources.clone(),
        resource_light: BTreeMap::new(),
        origin: BTreeMap::new(),
        template_of: BTreeMap::new(),
        cleared: BTreeMap::new(),
        absent: Vec::new(),
        instances: Vec::new(),
    };
    for (t, template) in pipeline.templates.iter().enumerate() {
        x.errors.extend(check_template(loaded, template));
        x.template(t, template);
    }
    let (renames, reads) = x.chains();
    let (passes, pass_light) = x.passes(&renames, &reads);
    let views = instance_views(pipeline, lights);

    if !x.errors.is_empty() {
        return Err(x.errors);
    }
    Ok(Instantiated {
        // The templates stay, as the declarations the instances came from (the plan dump lists
        // them); resolving this pipeline again would instantiate them twice.
        pipeline: Pipeline {
            resources: x.resources,
            passes,
            views,
            ..pipeline.clone()
        },
        pass_light,
        resource_light: x.resource_light,
        cleared: x.cleared,
        origin: x.origin,
        template_of: x.template_of,
        absent: x.absent,
    })
}

/// The pieces of [`Instantiated`] while the templates are expanded.
struct Expansion<'a> {
    loaded: &'a LoadedPipeline,
    lights: &'a [SceneLight],
    errors: Vec<GraphError>,
    resources: OrderedMap<Resource>,
    resource_light: BTreeMap<String, usize>,
    origin: BTreeMap<String, String>,
    template_of: BTreeMap<String, String>,
    cleared: BTreeMap<String, String>,
    absent: Vec<AbsentTemplate>,
    instances: Vec<Instance>,
}

impl Expansion<'_> {
    /// The resources and passes of template `t` for each light of its kinds.
    fn template(&mut self, t: usize, template: &crate::Template) {
        let lights = self.lights;
        let members: Vec<usize> = (0..lights.len())
            .filter(|&l| template.for_each.contains(&lights[l].kind))
            .collect();
        for &kind in &template.for_each {
            if !members.iter().any(|&l| lights[l].kind == kind) {
                self.absent.push(AbsentTemplate {
                    template: template.name.clone(),
                    kind,
                    serves: template.for_each.clone(),
                    passes: template.passes.iter().map(|p| p.name.clone()).collect(),
                });
            }
        }
        let tname = Some(template.name.as_str());
        for &l in &members {
            let spell = |s: &str| s.replace(LIGHT_PLACEHOLDER, &lights[l].name);
            for (name, decl) in template.resources.iter() {
                let instanced = spell(name);
                let decl = with_kind(decl, lights[l].kind);
                if self.resources.insert(instanced.clone(), decl).is_some() {
                    self.errors.push(GraphError::BadResource {
                        location: self
                            .loaded
                            .provenance
                            .locate_key(tname, Section::Resource, name),
                        resource: instanced.clone(),
                        problem: format!(
                            "template `{}` declares it for light `{}`, but the pipeline already \
                             has a resource of that name",
                            template.name, lights[l].name
                        ),
                    });
                }
                self.resource_light.insert(instanced.clone(), l);
                self.template_of
                    .insert(instanced.clone(), template.name.clone());
                self.origin.insert(instanced, name.to_owned());
            }
            for pass in &template.passes {
                self.instance(t, template, pass, l, &spell);
            }
        }
    }

    fn instance(
        &mut self,
        t: usize,
        template: &crate::Template,
        pass: &Pass,
        light: usize,
        spell: &dyn Fn(&str) -> String,
    ) {
        let mut instanced = rename(pass, spell);
        set_instance_view(&mut instanced, self.lights[light].kind);
        self.origin
            .insert(instanced.name.clone(), pass.name.clone());
        self.template_of
            .insert(instanced.name.clone(), template.name.clone());
        let accumulates: Vec<String> = instanced
            .writes
            .iter()
            .filter(|w| self.loaded.pipeline.resources.contains_key(w))
            .cloned()
            .collect();
        self.instances.push(Instance {
            pass: instanced,
            light,
            template: t,
            accumulates,
        });
    }

    /// Links each accumulated texture's instances into a chain of partial sums: for each
    /// instance, what its names of the sum (`NAME`, `NAME@previous`) stand for, and what its
    /// bindings and reads (not its fallback) read instead (the first instance of a chain that may
    /// forward its start reads the one-texel `NAME@zero`).
    fn chains(&mut self) -> (Vec<Renames>, Vec<Renames>) {
        let pipeline = &self.loaded.pipeline;
        // The passes of each chain in instance order; the last writes the pipeline's own texture.
        let mut chains: BTreeMap<&str, Vec<usize>> = BTreeMap::new();
        for (i, inst) in self.instances.iter().enumerate() {
            for acc in &inst.accumulates {
                chains.entry(acc.as_str()).or_default().push(i);
            }
        }
        for acc in &accumulators(pipeline) {
            if !chains.contains_key(acc.as_str()) {
                self.cleared.insert(
                    acc.clone(),
                    "no light of the scene contributes to it".to_owned(),
                );
            }
        }
        let mut renames: Vec<Renames> = vec![BTreeMap::new(); self.instances.len()];
        let mut reads: Vec<Renames> = vec![BTreeMap::new(); self.instances.len()];
        for (acc, chain) in &chains {
            let Some(decl) = pipeline.resources.get(acc) else {
                continue;
            };
            let start = format!("{acc}@start");
            // A disabled instance that forwards its sum so far hands the start on to the
            // sum's readers, which read it at full size: then it keeps the sum's size.
            let forwarded = chain
                .iter()
                .any(|&i| forwards_previous(&self.instances[i].pass, acc));
            let start_decl = if forwarded {
                decl.clone()
            } else {
                start_of(decl)
            };
            self.resources.insert(start.clone(), start_decl);
            self.cleared.insert(
                start.clone(),
                format!("`{acc}` before its first light: the accumulation starts from zero"),
            );
            // Forwarded, the start is full size for the sum's readers when no instance runs;
            // the first instance itself reads its zero from one texel (lib/image.wgsl's
            // `load_sum` clamps the load), so that a frame whose first instance runs neither
            // clears nor holds a full-size zero.
            if forwarded && let Some(&first) = chain.first() {
                let zero = format!("{acc}@zero");
                self.resources.insert(zero.clone(), start_of(decl));
                self.cleared.insert(
                    zero.clone(),
                    format!("`{acc}` before its first light, as its first light reads it"),
                );
                reads[first].insert(start.clone(), zero);
            }
            let mut previous = start;
            for (k, &i) in chain.iter().enumerate() {
                let version = if k + 1 == chain.len() {
                    (*acc).to_owned()
                } else {
                    let v = format!("{acc}@{}", self.instances[i].pass.name);
                    self.resources.insert(v.clone(), decl.clone());
                    self.origin.insert(v.clone(), (*acc).to_owned());
                    v
                };
                renames[i].insert(format!("{acc}{PREVIOUS_SUFFIX}"), previous.clone());
                renames[i].insert((*acc).to_owned(), version.clone());
                previous = version;
            }
        }
        (renames, reads)
    }

    /// The pipeline's own passes, then every instance's with its sums renamed, and the light of
    /// each.
    fn passes(
        &mut self,
        renames: &[Renames],
        reads: &[Renames],
    ) -> (Vec<Pass>, Vec<Option<usize>>) {
        let pipeline = &self.loaded.pipeline;
        // Instances go after the pipeline's own passes; the order phase sorts by dependencies and
        // only breaks ties by this order.
        let mut passes = pipeline.passes.clone();
        let mut pass_light = vec![None; passes.len()];
        for (i, inst) in self.instances.iter().enumerate() {
            let map = &renames[i];
            let mut pass = rename(&inst.pass, &|s: &str| {
                map.get(s).cloned().unwrap_or_else(|| s.to_owned())
            });
            let template = &pipeline.templates[inst.template];
            for acc in &inst.accumulates {
                let previous = format!("{acc}{PREVIOUS_SUFFIX}");
                let reads_previous = inst.pass.bind.values().any(|v| *v == previous)
                    || inst.pass.reads.contains(&previous);
                if !reads_previous {
                    self.errors.push(GraphError::BadPass {
                        location: self.loaded.provenance.locate_pass(
                            Some(&template.name),
                            &origin_of(&self.origin, &inst.pass.name),
                        ),
                        pass: inst.pass.name.clone(),
                        problem: format!(
                            "writes `{acc}`, a texture of the pipeline, so it adds to it for \
                             each light of template `{}`; it must read the sum so far as \
                             `{previous}`",
                            template.name
                        ),
                    });
                }
            }
            // Off for this light: the sums pass through unchanged.
            if !inst.accumulates.is_empty() && passes_sums_through(&inst.pass) {
                let forwards = inst
                    .accumulates
                    .iter()
                    .map(|acc| crate::schema::ForwardPair {
                        from: map[&format!("{acc}{PREVIOUS_SUFFIX}")].clone(),
                        to: map[acc].clone(),
                    })
                    .collect();
                pass.fallback = Some(Fallback::Forwards(forwards));
            }
            read_instead(&mut pass, &reads[i]);
            passes.push(pass);
            pass_light.push(Some(inst.light));
        }
        (passes, pass_light)
    }
}

/// A view may show a template's texture (`rsm.{light}.flux`): it shows the first light's that has
/// one. A cube (a point light's six faces) is not shown: the display pass samples a 2D texture.
/// With no such light the view does not exist for this scene.
fn instance_views(pipeline: &Pipeline, lights: &[SceneLight]) -> OrderedMap<crate::View> {
    let mut views = OrderedMap::new();
    for (name, view) in pipeline.views.iter() {
        if !view.resource.contains(LIGHT_PLACEHOLDER) {
            views.insert(name.to_owned(), view.clone());
            continue;
        }
        let light = pipeline
            .templates
            .iter()
            .filter(|t| {
                matches!(
                    t.resources.get(&view.resource),
                    Some(crate::Resource::Texture { cube: false, .. })
                )
            })
            .find_map(|t| lights.iter().find(|l| t.for_each.contains(&l.kind)));
        if let Some(light) = light {
            let mut view = view.clone();
            view.resource = view.resource.replace(LIGHT_PLACEHOLDER, &light.name);
            views.insert(name.to_owned(), view);
        }
    }
    views
}

/// The pipeline textures some template pass writes.
fn accumulators(pipeline: &Pipeline) -> BTreeSet<String> {
    pipeline
        .templates
        .iter()
        .flat_map(|t| &t.passes)
        .flat_map(|p| &p.writes)
        .filter(|w| pipeline.resources.contains_key(w))
        .cloned()
        .collect()
}

fn origin_of(origin: &BTreeMap<String, String>, name: &str) -> String {
    origin.get(name).cloned().unwrap_or_else(|| name.to_owned())
}

/// Light names become parts of pass and texture names, and must tell instances apart.
fn check_lights(loaded: &LoadedPipeline, lights: &[SceneLight]) -> Vec<GraphError> {
    let mut errors = Vec::new();
    let mut seen = BTreeSet::new();
    for light in lights {
        let valid = !light.name.is_empty()
            && light
                .name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '_');
        let problem = if !valid {
            Some("a light's name must be letters, digits and `_`")
        } else if !seen.insert(light.name.as_str()) {
            Some("two lights of the scene have this name")
        } else {
            None
        };
        if let Some(problem) = problem {
            errors.push(GraphError::BadResource {
                location: loaded.source.location(None),
                resource: format!("light `{}`", light.name),
                problem: problem.to_owned(),
            });
        }
    }
    errors
}

/// What names of a pass stand for (`NAME@previous` -> `NAME@start`).
type Renames = BTreeMap<String, String>;

/// `pass` reading `map`'s resources instead in its bindings and reads; its fallback and writes
/// keep their names.
fn read_instead(pass: &mut Pass, map: &Renames) {
    if map.is_empty() {
        return;
    }
    let instead = |s: &String| map.get(s).cloned().unwrap_or_else(|| s.clone());
    let mut bind = OrderedMap::new();
    for (k, v) in pass.bind.iter() {
        bind.insert(k.to_owned(), instead(v));
    }
    pass.bind = bind;
    pass.reads = pass.reads.iter().map(instead).collect();
}

/// A copy of `pass` with every resource name (and its own name) passed through `f`.
fn rename(pass: &Pass, f: &dyn Fn(&str) -> String) -> Pass {
    let list = |v: &[String]| v.iter().map(|s| f(s)).collect::<Vec<_>>();
    let map = |m: &OrderedMap<String>| {
        let mut out = OrderedMap::new();
        for (k, v) in m.iter() {
            out.insert(k.to_owned(), f(v));
        }
        out
    };
    let fallback = |fb: &Option<Fallback>| {
        fb.as_ref().map(|fb| match fb {
            Fallback::Clear(r) => Fallback::Clear(f(r)),
            Fallback::Forward { from, to } => Fallback::Forward {
                from: f(from),
                to: f(to),
            },
            Fallback::Forwards(pairs) => Fallback::Forwards(
                pairs
                    .iter()
                    .map(|p| crate::schema::ForwardPair {
                        from: f(&p.from),
                        to: f(&p.to),
                    })
                    .collect(),
            ),
        })
    };
    let mut out = pass.clone();
    out.name = f(&out.name);
    out.writes = list(&out.writes);
    out.reads = list(&out.reads);
    out.bind = map(&out.bind);
    out.fallback = fallback(&out.fallback);
    match &mut out.kind {
        DeclaredKind::Raster { depth, .. } => *depth = depth.as_deref().map(f),
        DeclaredKind::Compute {
            dispatch: Dispatch::PerTexel(r),
            ..
        } => *r = f(r),
        DeclaredKind::Compute { .. }
        | DeclaredKind::Fullscreen { .. }
        | DeclaredKind::Host { .. } => {}
    }
    out
}

/// `decl` with [`KIND_PLACEHOLDER`] in its size parameter spelled as `kind`.
fn with_kind(decl: &Resource, kind: LightKind) -> Resource {
    let mut decl = decl.clone();
    if let Resource::Texture {
        size: Size::Param(p) | Size::OutputDiv(p),
        ..
    } = &mut decl
    {
        *p = p.replace(KIND_PLACEHOLDER, kind.as_str());
    }
    decl
}

/// The zero an accumulated texture's chain starts from (`NAME@start`) where no instance forwards
/// it: one texel of its format, cleared. A full-size cleared texture would hold the same zeros
/// in the plan's largest textures; readers of `NAME@previous` load it clamped to its size
/// (shaders/lib/image.wgsl's `load_sum`), so every pixel reads the one zero.
fn start_of(decl: &Resource) -> Resource {
    match decl {
        Resource::Texture {
            format,
            clear,
            cube,
            ..
        } => Resource::Texture {
            format: *format,
            size: Size::Absolute(1, 1),
            clear: *clear,
            cube: *cube,
        },
        other => other.clone(),
    }
}

/// Whether `pass`, disabled, may forward the sum `acc` so far (`acc@previous`) to its readers:
/// its fallback says so, or it has none and a condition (then [`Instantiation::passes`] makes it
/// forward every sum it adds to).
fn forwards_previous(pass: &Pass, acc: &str) -> bool {
    let previous = format!("{acc}{PREVIOUS_SUFFIX}");
    match &pass.fallback {
        Some(Fallback::Forward { from, .. }) => *from == previous,
        Some(Fallback::Forwards(pairs)) => pairs.iter().any(|p| p.from == previous),
        Some(Fallback::Clear(_)) => false,
        None => passes_sums_through(pass),
    }
}

/// Whether an accumulating template pass, disabled, passes its sums through unchanged without
/// a fallback of its own: it has a condition and no fallback, and the compiler gives it one.
fn passes_sums_through(pass: &Pass) -> bool {
    pass.enabled_if.is_some() && pass.fallback.is_none()
}
