//! One pipeline file as written, before composition: the declarations of a pipeline plus, in a
//! file that `extends` another, the changes it makes to it by name.
//!
//! Adding and changing are different words on purpose: the plain sections (`parameters`,
//! `resources`, `passes`, `templates`, `views`) only add, so a typo in a name meant to replace
//! something is an error ("already declared"), not a silent second entry; `replace`, `remove` and
//! `patch` only change what exists, so a typo there is an error too ("declares no ...").

use crate::depends::DeclaredDependency;
use crate::{
    Condition, DeclaredView, Dispatch, Fallback, LightKind, OrderedMap, Parameter, Pass, Resource,
    Template, View,
};
use serde::Deserialize;

/// A whole pipeline file.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields, rename = "Pipeline")]
pub struct PipelineFile {
    /// The pipeline this file changes, relative to this file.
    #[serde(default)]
    pub extends: Option<String>,
    /// Files of shared declarations, relative to this file, applied in this order after the
    /// base (`extends`) and before this file's own sections. An included file may include
    /// others; it does not extend one.
    #[serde(default)]
    pub include: Vec<String>,
    #[serde(default)]
    pub description: Option<String>,
    #[serde(default)]
    pub parameters: OrderedMap<Parameter>,
    #[serde(default)]
    pub resources: OrderedMap<Resource>,
    /// Added after the passes of the base; `insert` places passes elsewhere.
    #[serde(default)]
    pub passes: Vec<Pass>,
    #[serde(default)]
    pub templates: Vec<TemplateDecl>,
    #[serde(default)]
    pub views: OrderedMap<View>,
    #[serde(default)]
    pub output: Option<String>,
    /// See [`crate::Pipeline::still_frames`].
    #[serde(default)]
    pub still_frames: Option<String>,
    /// See [`crate::Pipeline::jitter`].
    #[serde(default)]
    pub jitter: Option<String>,
    /// See [`crate::Pipeline::effects`]; a file that extends another keeps its setting unless it
    /// writes its own.
    #[serde(default)]
    pub effects: Option<crate::EffectsSetting>,
    /// New defaults for parameters declared here or in the files before this one, by name:
    /// `{"rsm.vpl_count": 64}`, checked against the declaration's type and range.
    #[serde(default)]
    pub defaults: OrderedMap<DefaultValue>,
    /// Named sets of bindings, `{"gbuffer": {"g_albedo": "gbuffer.albedo", ...}}`, that a pass
    /// takes whole with `use: ["gbuffer"]`.
    #[serde(default)]
    pub bind_sets: OrderedMap<OrderedMap<String>>,
    #[serde(default)]
    pub replace: Replacements,
    #[serde(default)]
    pub remove: Removals,
    #[serde(default)]
    pub insert: Vec<Insertion>,
    /// Changes to some fields of passes of the base, by pass name.
    #[serde(default)]
    pub patch: OrderedMap<PassPatch>,
    /// Changes inside templates of the base.
    #[serde(default)]
    pub edit_templates: Vec<TemplateEdit>,
}

/// A parameter's new default as a file writes it; its declaration says which it must be.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(
    untagged,
    expecting = "a default: `true`, a number, a string (an enum's option) or `(x, y, z)`"
)]
pub enum DefaultValue {
    Bool(bool),
    Int(i64),
    Float(f64),
    Text(String),
    Vec3((f32, f32, f32)),
}

/// Declarations that take the place of the base's of the same name, where those stood.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Replacements {
    #[serde(default)]
    pub parameters: OrderedMap<Parameter>,
    #[serde(default)]
    pub resources: OrderedMap<Resource>,
    #[serde(default)]
    pub passes: Vec<Pass>,
    #[serde(default)]
    pub templates: Vec<Template>,
    #[serde(default)]
    pub views: OrderedMap<View>,
}

/// Names of the base's declarations to drop.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Removals {
    #[serde(default)]
    pub parameters: Vec<String>,
    #[serde(default)]
    pub resources: Vec<String>,
    #[serde(default)]
    pub passes: Vec<String>,
    #[serde(default)]
    pub templates: Vec<String>,
    #[serde(default)]
    pub views: Vec<String>,
}

/// New passes placed next to a named one: `(after: "gbuffer", passes: [...])`, or a copy of a
/// pass with some fields changed: `(before: "x", copy: "x", with: (name: "y", ...))`.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Insertion {
    #[serde(default)]
    pub before: Option<String>,
    #[serde(default)]
    pub after: Option<String>,
    #[serde(default)]
    pub passes: Vec<Pass>,
    #[serde(default)]
    pub copy: Option<String>,
    #[serde(default)]
    pub with: Option<PassPatch>,
}

/// A template as a file declares it: its resources and passes, or, with `like`, those of an
/// earlier template (of this file or the base) changed as an edit of [`TemplateEdit`] changes
/// them. `Template(name: "point", for_each: Point, like: "directional_spot", patch: {..})`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, rename = "Template")]
pub struct TemplateDecl {
    pub name: String,
    #[serde(deserialize_with = "crate::schema::one_or_more_kinds")]
    pub for_each: Vec<LightKind>,
    #[serde(default)]
    pub like: Option<String>,
    #[serde(default)]
    pub resources: OrderedMap<Resource>,
    #[serde(default)]
    pub passes: Vec<Pass>,
    #[serde(default)]
    pub replace: TemplateReplacements,
    #[serde(default)]
    pub remove: TemplateRemovals,
    #[serde(default)]
    pub insert: Vec<Insertion>,
    #[serde(default)]
    pub patch: OrderedMap<PassPatch>,
}

/// Changes inside one or several templates of the base (the same changes to each).
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TemplateEdit {
    pub templates: Vec<String>,
    #[serde(default)]
    pub resources: OrderedMap<Resource>,
    #[serde(default)]
    pub passes: Vec<Pass>,
    #[serde(default)]
    pub replace: TemplateReplacements,
    #[serde(default)]
    pub remove: TemplateRemovals,
    #[serde(default)]
    pub insert: Vec<Insertion>,
    #[serde(default)]
    pub patch: OrderedMap<PassPatch>,
}

#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TemplateReplacements {
    #[serde(default)]
    pub resources: OrderedMap<Resource>,
    #[serde(default)]
    pub passes: Vec<Pass>,
}

#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TemplateRemovals {
    #[serde(default)]
    pub resources: Vec<String>,
    #[serde(default)]
    pub passes: Vec<String>,
}

/// Some fields of a pass; the others keep their values. `bind` entries change the binding of
/// that shader variable, which the pass must already bind (a new binding is a new pass: replace
/// it). `name` is only for the copy an insertion makes.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PassPatch {
    #[serde(default)]
    pub name: Option<String>,
    #[serde(default)]
    pub view: Option<DeclaredView>,
    #[serde(default)]
    pub shader: Option<String>,
    #[serde(default)]
    pub vertex: Option<String>,
    #[serde(default)]
    pub fragment: Option<String>,
    #[serde(default)]
    pub entry: Option<String>,
    #[serde(default)]
    pub dispatch: Option<Dispatch>,
    #[serde(default)]
    pub writes: Option<Vec<String>>,
    #[serde(default)]
    pub depth: Option<String>,
    #[serde(default)]
    pub reads: Option<Vec<String>>,
    /// Changes bindings the pass has (a name it does not bind is an error: a typo).
    #[serde(default)]
    pub bind: OrderedMap<String>,
    /// Bindings the pass does not have yet (for a shader that binds more than the one it
    /// replaces).
    #[serde(default)]
    pub add_bind: OrderedMap<String>,
    #[serde(default)]
    pub enabled_if: Option<Condition>,
    #[serde(default)]
    pub fallback: Option<Fallback>,
    #[serde(default)]
    pub side_effect: Option<bool>,
    #[serde(default)]
    pub depends_on: Option<Vec<DeclaredDependency>>,
}

impl PipelineFile {
    /// Calls `f` with every pass the file declares anywhere, and the template it is in.
    pub(crate) fn for_each_pass(&mut self, f: &mut dyn FnMut(Option<&str>, &mut Pass)) {
        for pass in self.passes.iter_mut().chain(&mut self.replace.passes) {
            f(None, pass);
        }
        for pass in self.insert.iter_mut().flat_map(|i| &mut i.passes) {
            f(None, pass);
        }
        for t in &mut self.replace.templates {
            for pass in &mut t.passes {
                f(Some(&t.name), pass);
            }
        }
        for t in &mut self.templates {
            let passes = t.passes.iter_mut().chain(&mut t.replace.passes);
            for pass in passes.chain(t.insert.iter_mut().flat_map(|i| &mut i.passes)) {
                f(Some(&t.name), pass);
            }
        }
        for e in &mut self.edit_templates {
            let passes = e.passes.iter_mut().chain(&mut e.replace.passes);
            for pass in passes.chain(e.insert.iter_mut().flat_map(|i| &mut i.passes)) {
                f(e.templates.first().map(String::as_str), pass);
            }
        }
    }

    /// Calls `f` with every patch of a pass the file gives (`patch`, and the `with` of copies).
    pub(crate) fn for_each_patch(&mut self, f: &mut dyn FnMut(&mut PassPatch)) {
        for p in self.patch.values_mut() {
            f(p);
        }
        for i in self.insert.iter_mut().filter_map(|i| i.with.as_mut()) {
            f(i);
        }
        for t in &mut self.templates {
            for p in t.patch.values_mut() {
                f(p);
            }
            for i in t.insert.iter_mut().filter_map(|i| i.with.as_mut()) {
                f(i);
            }
        }
        for e in &mut self.edit_templates {
            for p in e.patch.values_mut() {
                f(p);
            }
            for i in e.insert.iter_mut().filter_map(|i| i.with.as_mut()) {
                f(i);
            }
        }
    }
}
