//! Phase 1b: compose a pipeline from a chain of files, each changing the one it extends by name.
//!
//! A file without `extends` is the same operation on an empty pipeline: its declarations are
//! additions. Within one file the changes apply in a fixed order, so a file reads the same
//! whatever order it writes its sections in: `remove`, `replace`, `patch`, the additions,
//! `insert`, then `edit_templates` (each edit: the same order inside its templates). A copy made
//! by `insert` is therefore a copy of the pass as patched.

use crate::file::{Insertion, PassPatch, PipelineFile, Removals, Replacements};
use crate::patch::apply_patch;
use crate::provenance::{How, Provenance, Section, spelling};
use crate::{GraphError, Location, OrderedMap, Pass, Pipeline, SourceFile};

/// A pipeline being composed and where each of its declarations is spelled.
#[derive(Debug, Clone)]
pub struct Composed {
    pub pipeline: Pipeline,
    pub provenance: Provenance,
}

impl Composed {
    pub fn empty() -> Composed {
        Composed {
            pipeline: Pipeline {
                description: String::new(),
                parameters: OrderedMap::new(),
                resources: OrderedMap::new(),
                passes: Vec::new(),
                views: OrderedMap::new(),
                output: "output".to_owned(),
                templates: Vec::new(),
                still_frames: None,
                jitter: None,
                effects: crate::EffectsSetting::Manual,
                bind_sets: OrderedMap::new(),
            },
            provenance: Provenance::default(),
        }
    }
}

/// Applies the file `source` (parsed as `file`) to `base`; every problem is reported.
pub fn apply(base: &mut Composed, source: SourceFile, mut file: PipelineFile) -> Vec<GraphError> {
    base.provenance.files.push(source);
    let index = base.provenance.files.len() - 1;
    let mut c = Composer {
        p: &mut base.pipeline,
        prov: &mut base.provenance,
        file: index,
        errors: Vec::new(),
    };
    if let Some(d) = file.description.take() {
        c.p.description = d;
    }
    if let Some(o) = file.output.take() {
        c.p.output = o;
        c.prov.output_file = index;
    }
    if let Some(s) = file.still_frames.take() {
        c.p.still_frames = Some(s);
    }
    if let Some(j) = file.jitter.take() {
        c.p.jitter = Some(j);
    }
    if let Some(e) = file.effects.take() {
        if let Err(problem) = e.validate() {
            c.errors.push(GraphError::Compose {
                location: c.here().locate_field("effects"),
                what: "`effects`:".to_owned(),
                problem,
            });
        }
        c.p.effects = e;
    }
    c.add_bind_sets(&file.bind_sets);
    c.expand_sets(&mut file);
    c.remove(&file.remove);
    c.replace(&file.replace);

    let mut passes = std::mem::take(&mut c.p.passes);
    c.patch(None, &mut passes, &file.patch);
    let mut parameters = std::mem::take(&mut c.p.parameters);
    add_entries(
        &mut parameters,
        &file.parameters,
        &mut c,
        None,
        Section::Parameter,
    );
    c.p.parameters = parameters;
    c.defaults(&file.defaults);
    let mut resources = std::mem::take(&mut c.p.resources);
    add_entries(
        &mut resources,
        &file.resources,
        &mut c,
        None,
        Section::Resource,
    );
    c.p.resources = resources;
    let mut views = std::mem::take(&mut c.p.views);
    add_entries(&mut views, &file.views, &mut c, None, Section::View);
    c.p.views = views;
    c.add_passes(None, &mut passes, &file.passes);
    c.insert(None, &mut passes, &file.insert);
    c.p.passes = passes;
    for t in &file.templates {
        c.add_template(t);
    }
    for edit in &file.edit_templates {
        c.edit_templates(edit);
    }
    c.errors
}

pub(crate) struct Composer<'a> {
    pub(crate) p: &'a mut Pipeline,
    pub(crate) prov: &'a mut Provenance,
    pub(crate) file: usize,
    pub(crate) errors: Vec<GraphError>,
}

pub(crate) fn add_entries<V: Clone>(
    map: &mut OrderedMap<V>,
    added: &OrderedMap<V>,
    c: &mut Composer<'_>,
    template: Option<&str>,
    section: Section,
) {
    for (name, decl) in added.iter() {
        if map.contains_key(name) && c.is_inherited(section, template, name) {
            c.exists(section, template, name);
            continue;
        }
        // A name declared twice in one file is the parser's error, not ours.
        map.insert(name.to_owned(), decl.clone());
        c.prov.declare(template, section, name, c.file);
    }
}

pub(crate) fn replace_in<V>(
    map: &mut OrderedMap<V>,
    name: &str,
    decl: V,
    c: &mut Composer<'_>,
    template: Option<&str>,
    section: Section,
) {
    if map.contains_key(name) {
        map.insert(name.to_owned(), decl);
        c.prov.declare(template, section, name, c.file);
    } else {
        c.missing(section, template, name, "replace");
    }
}

impl Composer<'_> {
    pub(crate) fn here(&self) -> &SourceFile {
        &self.prov.files[self.file]
    }

    /// True when an earlier file of the chain declared this name (a name this file declares
    /// twice is left to the later checks, which say "declared twice").
    pub(crate) fn is_inherited(
        &self,
        section: Section,
        template: Option<&str>,
        name: &str,
    ) -> bool {
        self.prov
            .origin(template, section, name)
            .iter()
            .any(|s| s.file != self.file)
    }

    fn what(section: Section, template: Option<&str>, name: &str) -> String {
        match template {
            Some(t) => format!("{} `{name}` of template `{t}`", section.noun()),
            None => format!("{} `{name}`", section.noun()),
        }
    }

    /// Where this file spells `name` as the subject of `field` (`replace`, `remove`, ...).
    fn spelled_at(&self, field: &str, name: &str) -> Location {
        self.here().locate_after_field(field, name)
    }

    pub(crate) fn exists(&mut self, section: Section, template: Option<&str>, name: &str) {
        let declared = match section {
            Section::Pass => self.prov.locate_pass(template, name),
            Section::Template => {
                let steps = self.prov.origin(None, Section::Template, name);
                let file = steps
                    .last()
                    .map_or(self.here(), |s| &self.prov.files[s.file]);
                file.location(file.pass_offset_after(name, 0).map(|o| file.line_col(o)))
            }
            _ => self.prov.locate_key(template, section, name),
        };
        let here = match section {
            Section::Pass | Section::Template => {
                let f = self.here();
                f.location(f.pass_offset_after(name, 0).map(|o| f.line_col(o)))
            }
            _ => self.here().locate_key(section.field(), name),
        };
        self.errors.push(GraphError::Compose {
            location: here,
            what: Self::what(section, template, name),
            problem: format!(
                "is already declared (at {declared}); to change it, put it under `replace` (or \
                 `patch` a pass)"
            ),
        });
    }

    /// `field` (`replace`, `remove`, `patch`, `insert`, `copy`, `edit_templates`) names
    /// something that is not there.
    pub(crate) fn missing(
        &mut self,
        section: Section,
        template: Option<&str>,
        name: &str,
        field: &str,
    ) {
        let add = match field {
            "replace" | "patch" => format!("; to add it, declare it in `{}`", section.field()),
            _ => String::new(),
        };
        self.errors.push(GraphError::Compose {
            location: self.spelled_at(field, name),
            what: Self::what(section, template, name),
            problem: format!("is not declared, so `{field}` cannot name it{add}"),
        });
    }

    /// What the file's `remove` names.
    fn remove(&mut self, r: &Removals) {
        self.remove_keys(Section::Parameter, &r.parameters);
        self.remove_keys(Section::Resource, &r.resources);
        self.remove_keys(Section::View, &r.views);
        for name in &r.templates {
            match self.p.templates.iter().position(|t| t.name == *name) {
                Some(i) => {
                    self.p.templates.remove(i);
                    self.prov.forget_template(name);
                }
                None => self.missing(Section::Template, None, name, "remove"),
            }
        }
        let mut passes = std::mem::take(&mut self.p.passes);
        self.passes(None, &mut passes, &r.passes, &[]);
        self.p.passes = passes;
    }

    /// What the file's `replace` declares anew.
    fn replace(&mut self, r: &Replacements) {
        let mut passes = std::mem::take(&mut self.p.passes);
        self.passes(None, &mut passes, &[], &r.passes);
        self.p.passes = passes;
        let mut parameters = std::mem::take(&mut self.p.parameters);
        for (name, decl) in r.parameters.iter() {
            replace_in(
                &mut parameters,
                name,
                decl.clone(),
                self,
                None,
                Section::Parameter,
            );
        }
        self.p.parameters = parameters;
        let mut resources = std::mem::take(&mut self.p.resources);
        for (name, decl) in r.resources.iter() {
            replace_in(
                &mut resources,
                name,
                decl.clone(),
                self,
                None,
                Section::Resource,
            );
        }
        self.p.resources = resources;
        let mut views = std::mem::take(&mut self.p.views);
        for (name, decl) in r.views.iter() {
            replace_in(&mut views, name, decl.clone(), self, None, Section::View);
        }
        self.p.views = views;
        for t in &r.templates {
            match self.p.templates.iter().position(|old| old.name == t.name) {
                Some(i) => {
                    self.prov.forget_template(&t.name);
                    self.declare_template(t);
                    self.p.templates[i] = t.clone();
                }
                None => self.missing(Section::Template, None, &t.name, "replace"),
            }
        }
    }

    fn remove_keys(&mut self, section: Section, names: &[String]) {
        for name in names {
            let removed = match section {
                Section::Parameter => self.p.parameters.remove(name).is_some(),
                Section::Resource => self.p.resources.remove(name).is_some(),
                Section::View => self.p.views.remove(name).is_some(),
                Section::Pass | Section::Template => false,
            };
            if removed {
                self.prov.forget(None, section, name);
            } else {
                self.missing(section, None, name, "remove");
            }
        }
    }

    /// Removes and replaces passes of the pipeline or of a template.
    pub(crate) fn passes(
        &mut self,
        t: Option<&str>,
        passes: &mut Vec<Pass>,
        remove: &[String],
        replace: &[Pass],
    ) {
        for name in remove {
            match passes.iter().position(|p| p.name == *name) {
                Some(i) => {
                    passes.remove(i);
                    self.prov.forget(t, Section::Pass, name);
                }
                None => self.missing(Section::Pass, t, name, "remove"),
            }
        }
        for pass in replace {
            let name = pass.name.clone();
            match passes.iter().position(|p| *p.name == name) {
                Some(i) => {
                    passes[i] = pass.clone();
                    self.prov.declare(t, Section::Pass, &name, self.file);
                }
                None => self.missing(Section::Pass, t, &name, "replace"),
            }
        }
    }

    pub(crate) fn patch(
        &mut self,
        t: Option<&str>,
        passes: &mut [Pass],
        patches: &OrderedMap<PassPatch>,
    ) {
        for (name, patch) in patches.iter() {
            let Some(pass) = passes.iter_mut().find(|p| p.name == name) else {
                self.missing(Section::Pass, t, name, "patch");
                continue;
            };
            let result = if patch.name.is_some() {
                Err("a patch cannot rename a pass (a copy under `insert` can)".to_owned())
            } else {
                apply_patch(pass, patch)
            };
            match result {
                Ok(()) => self.prov.push(
                    t,
                    Section::Pass,
                    name,
                    spelling(self.file, t, name, How::Patched),
                ),
                Err(problem) => self.bad_pass(name, problem, "patch"),
            }
        }
    }

    fn bad_pass(&mut self, name: &str, problem: String, field: &str) {
        let location = match self.here().entry_region(field, name) {
            Some((at, _)) => self.here().location(Some(self.here().line_col(at))),
            None => self.spelled_at(field, name),
        };
        self.errors.push(GraphError::BadPass {
            location,
            pass: name.to_owned(),
            problem,
        });
    }

    pub(crate) fn add_passes(&mut self, t: Option<&str>, passes: &mut Vec<Pass>, added: &[Pass]) {
        for pass in added {
            let name = pass.name.clone();
            if passes.iter().any(|p| *p.name == name) && self.is_inherited(Section::Pass, t, &name)
            {
                self.exists(Section::Pass, t, &name);
                continue;
            }
            passes.push(pass.clone());
            self.prov.declare(t, Section::Pass, &name, self.file);
        }
    }

    pub(crate) fn insert(
        &mut self,
        t: Option<&str>,
        passes: &mut Vec<Pass>,
        insertions: &[Insertion],
    ) {
        for ins in insertions {
            let (anchor, after) = match (&ins.before, &ins.after) {
                (Some(b), None) => (b, false),
                (None, Some(a)) => (a, true),
                _ => {
                    self.errors.push(GraphError::Compose {
                        location: self
                            .here()
                            .locate_after_field("insert", ins.copy.as_deref().unwrap_or("insert")),
                        what: "an insertion".to_owned(),
                        problem: "needs exactly one of `before: \"pass\"` and `after: \"pass\"`"
                            .to_owned(),
                    });
                    continue;
                }
            };
            let Some(at) = passes.iter().position(|p| p.name == *anchor) else {
                self.missing(Section::Pass, t, anchor, "insert");
                continue;
            };
            let new = match self.inserted(t, passes, ins, anchor) {
                Some(new) => new,
                None => continue,
            };
            let mut at = if after { at + 1 } else { at };
            for (pass, steps) in new {
                let name = pass.name.clone();
                if passes.iter().any(|p| *p.name == name) {
                    self.exists(Section::Pass, t, &name);
                    continue;
                }
                passes.insert(at, pass);
                at += 1;
                self.prov.set(t, Section::Pass, &name, steps);
            }
        }
    }

    /// The passes an insertion adds, with their spellings.
    fn inserted(
        &mut self,
        t: Option<&str>,
        passes: &[Pass],
        ins: &Insertion,
        anchor: &str,
    ) -> Option<Vec<(Pass, Vec<crate::provenance::Spelling>)>> {
        match (&ins.copy, &ins.with, ins.passes.is_empty()) {
            (None, None, false) => Some(
                ins.passes
                    .iter()
                    .map(|p| {
                        (
                            p.clone(),
                            vec![spelling(self.file, t, &p.name, How::Declared)],
                        )
                    })
                    .collect(),
            ),
            (Some(source), Some(with), true) => {
                let Some(original) = passes.iter().find(|p| p.name == *source) else {
                    self.missing(Section::Pass, t, source, "copy");
                    return None;
                };
                let Some(name) = &with.name else {
                    self.bad_pass(
                        source,
                        "its copy needs a `name` in `with`".to_owned(),
                        "copy",
                    );
                    return None;
                };
                let mut copy = original.clone();
                let patch = PassPatch {
                    name: None,
                    ..with.clone()
                };
                if let Err(problem) = apply_patch(&mut copy, &patch) {
                    self.bad_pass(source, problem, "copy");
                    return None;
                }
                copy.name = name.clone();
                let mut steps = self.prov.origin(t, Section::Pass, source).to_vec();
                steps.push(spelling(self.file, t, name, How::Copied));
                Some(vec![(copy, steps)])
            }
            _ => {
                self.errors.push(GraphError::Compose {
                    location: self.spelled_at("insert", anchor),
                    what: format!("the insertion at `{anchor}`"),
                    problem:
                        "needs either `passes: [...]` or `copy: \"pass\"` with `with: (name: ..)`"
                            .to_owned(),
                });
                None
            }
        }
    }
}
