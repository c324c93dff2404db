//! Where each declaration of a composed pipeline is spelled.
//!
//! A pipeline that extends another is made of several files; an error about a name must point at
//! the file and line that spell it, and `bounce plan` says where each pass came from. Composition
//! ([`crate::compose`]) records, for every parameter, resource, pass, template and view (and the
//! resources and passes inside templates), the chain of files that declared, copied or patched
//! it; the locating functions here search the name in those files, newest first.

use crate::{Location, SourceFile};
use std::collections::BTreeMap;
use std::path::Path;

/// The kind of a named declaration.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Section {
    Parameter,
    Resource,
    Pass,
    Template,
    View,
}

impl Section {
    /// The field of the file that holds declarations of this kind.
    pub fn field(self) -> &'static str {
        match self {
            Section::Parameter => "parameters",
            Section::Resource => "resources",
            Section::Pass => "passes",
            Section::Template => "templates",
            Section::View => "views",
        }
    }

    /// How an error message names the kind.
    pub fn noun(self) -> &'static str {
        match self {
            Section::Parameter => "parameter",
            Section::Resource => "resource",
            Section::Pass => "pass",
            Section::Template => "template",
            Section::View => "view",
        }
    }
}

/// How one file took part in a declaration.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum How {
    /// Declared (or replaced) whole.
    Declared,
    /// Some fields changed under `patch`.
    Patched,
    /// Declared as a copy of another pass (`copy:` with `with:`), the steps before it.
    Copied,
}

/// One file's part in a declaration: the file (an index into [`Provenance::files`]), the name it
/// spells the declaration by there, and how.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Spelling {
    pub file: usize,
    /// The template it is spelled in there (a template made `like` another inherits the other's
    /// spellings).
    pub template: Option<String>,
    pub name: String,
    pub how: How,
}

/// Every file a pipeline was composed from, and where each declaration is spelled.
#[derive(Debug, Clone, Default)]
pub struct Provenance {
    /// The files, the base of the chain first and the loaded file last.
    pub files: Vec<SourceFile>,
    /// For each declaration (inside a template: with the template's name), its spellings,
    /// oldest first.
    origins: BTreeMap<(Option<String>, Section, String), Vec<Spelling>>,
    /// The file that set `output` last.
    pub output_file: usize,
}

impl Provenance {
    /// The file a declaration is spelled in now, with the name it has there; nothing for a name
    /// composition did not make (an instance's or the compiler's).
    pub fn origin(&self, template: Option<&str>, section: Section, name: &str) -> &[Spelling] {
        self.origins
            .get(&(template.map(str::to_owned), section, name.to_owned()))
            .map_or(&[], Vec::as_slice)
    }

    pub(crate) fn declare(
        &mut self,
        template: Option<&str>,
        section: Section,
        name: &str,
        file: usize,
    ) {
        self.set(
            template,
            section,
            name,
            vec![spelling(file, template, name, How::Declared)],
        );
    }

    pub(crate) fn set(
        &mut self,
        template: Option<&str>,
        section: Section,
        name: &str,
        steps: Vec<Spelling>,
    ) {
        self.origins.insert(
            (template.map(str::to_owned), section, name.to_owned()),
            steps,
        );
    }

    pub(crate) fn push(
        &mut self,
        template: Option<&str>,
        section: Section,
        name: &str,
        step: Spelling,
    ) {
        self.origins
            .entry((template.map(str::to_owned), section, name.to_owned()))
            .or_default()
            .push(step);
    }

    pub(crate) fn forget(&mut self, template: Option<&str>, section: Section, name: &str) {
        self.origins
            .remove(&(template.map(str::to_owned), section, name.to_owned()));
    }

    /// `to` (a template made `like` `from`) has the spellings of `from`'s declarations.
    pub(crate) fn copy_template(&mut self, from: &str, to: &str) {
        let copies: Vec<_> = self
            .origins
            .iter()
            .filter(|((t, _, _), _)| t.as_deref() == Some(from))
            .map(|((_, s, n), steps)| ((Some(to.to_owned()), *s, n.clone()), steps.clone()))
            .collect();
        self.origins.extend(copies);
    }

    /// Forgets a template and everything declared inside it.
    pub(crate) fn forget_template(&mut self, template: &str) {
        self.origins.retain(|(t, s, n), _| {
            t.as_deref() != Some(template) && !(*s == Section::Template && n == template)
        });
    }

    /// The file of the declaration, or the loaded file for a name of no declaration.
    fn file_of(&self, steps: &[Spelling]) -> &SourceFile {
        let i = steps
            .last()
            .map_or(self.files.len().saturating_sub(1), |s| s.file);
        &self.files[i.min(self.files.len().saturating_sub(1))]
    }

    /// The loaded file (the last of the chain).
    pub fn top(&self) -> &SourceFile {
        &self.files[self.files.len().saturating_sub(1)]
    }

    /// Where the template's own declaration starts in `file`, so that searches inside a template
    /// do not stop at another template's pass of the same name.
    fn template_anchor(&self, file: &SourceFile, template: Option<&str>) -> usize {
        // Where the template is declared in this file.
        template
            .and_then(|t| file.pass_offset_after(t, 0))
            .unwrap_or(0)
    }

    /// Where pass `pass` is declared: in the file that declared or copied it last.
    pub fn locate_pass(&self, template: Option<&str>, pass: &str) -> Location {
        let steps = self.origin(template, Section::Pass, pass);
        match steps.iter().rev().find(|s| s.how != How::Patched) {
            Some(s) => {
                let file = &self.files[s.file];
                let from = self.template_anchor(file, s.template.as_deref());
                file.location(
                    file.pass_offset_after(&s.name, from)
                        .map(|o| file.line_col(o)),
                )
            }
            None => self.top().locate_pass(pass),
        }
    }

    /// Where `name` is spelled inside the declaration of pass `pass` (preferably in `field`):
    /// in the newest patch or copy that spells it, else in the declaration.
    pub fn locate_in_pass(
        &self,
        template: Option<&str>,
        pass: &str,
        name: &str,
        field: Option<&str>,
    ) -> Location {
        let steps = self.origin(template, Section::Pass, pass);
        if let [only] = steps {
            let file = &self.files[only.file];
            let from = self.template_anchor(file, only.template.as_deref());
            return file.locate_in_pass_after(name, &only.name, field, from);
        }
        for s in steps.iter().rev() {
            let file = &self.files[s.file];
            let region = match s.how {
                How::Patched => file.entry_region("patch", &s.name),
                How::Declared | How::Copied => {
                    let from = self.template_anchor(file, s.template.as_deref());
                    file.pass_offset_after(&s.name, from)
                        .map(|at| (at, file.enclosing_end(at)))
                }
            };
            if let Some(o) = region.and_then(|(a, b)| file.find_in_region(name, a, b, field)) {
                return file.location(Some(file.line_col(o)));
            }
        }
        if steps.is_empty() {
            return self.top().locate_in_pass(name, pass, field);
        }
        self.locate_pass(template, pass)
    }

    /// Where the declaration `key` of a map (parameters, resources, views) is spelled.
    pub fn locate_key(&self, template: Option<&str>, section: Section, key: &str) -> Location {
        let steps = self.origin(template, section, key);
        let file = self.file_of(steps);
        let spelled = steps.last().map_or(key, |s| s.name.as_str());
        match template {
            Some(_) => {
                let from = steps
                    .last()
                    .map_or(0, |s| self.template_anchor(file, s.template.as_deref()));
                let offset = file
                    .any_key_offset(section.field(), spelled, from)
                    .or_else(|| file.find_quoted_from(spelled, 0));
                file.location(offset.map(|o| file.line_col(o)))
            }
            None => file.locate_key(section.field(), spelled),
        }
    }

    /// Where `name` is spelled in the declaration `key` of a map.
    pub fn locate_in_key(
        &self,
        template: Option<&str>,
        section: Section,
        key: &str,
        name: &str,
    ) -> Location {
        let steps = self.origin(template, section, key);
        self.file_of(steps)
            .locate_in_key(section.field(), key, name)
    }

    /// Where the pipeline's `output` is named.
    pub fn locate_output(&self, output: &str) -> Location {
        let file = &self.files[self.output_file.min(self.files.len().saturating_sub(1))];
        file.locate(output, None)
    }

    /// One line for the plan dump: the file and line a pass came from, and the files that
    /// copied or patched it (`pipelines/rsm.ron:66`, `x.ron:12 (a copy of rsm.ron:100); patched
    /// at y.ron:40`).
    pub fn describe_pass(&self, template: Option<&str>, pass: &str) -> String {
        let steps = self.origin(template, Section::Pass, pass);
        let line_of = |s: &Spelling| {
            let file = &self.files[s.file];
            let at = match s.how {
                How::Patched => file.entry_region("patch", &s.name).map(|(a, _)| a),
                How::Declared | How::Copied => file
                    .pass_offset_after(&s.name, self.template_anchor(file, s.template.as_deref())),
            };
            match at {
                Some(o) => format!("{}:{}", file.path.display(), file.line_col(o).line),
                None => file.path.display().to_string(),
            }
        };
        let Some(decl) = steps.iter().rposition(|s| s.how != How::Patched) else {
            return self.top().path.display().to_string();
        };
        let mut text = line_of(&steps[decl]);
        let source = steps[..decl].iter().rposition(|s| s.how != How::Patched);
        if let (How::Copied, Some(source)) = (steps[decl].how, source) {
            text += &format!(" (a copy of {})", line_of(&steps[source]));
        }
        let patches: Vec<String> = steps[decl + 1..].iter().map(line_of).collect();
        if !patches.is_empty() {
            text += &format!("; patched at {}", patches.join(", "));
        }
        text
    }

    /// The paths of every file of the pipeline, the loaded one last.
    pub fn paths(&self) -> Vec<&Path> {
        self.files.iter().map(|f| f.path.as_path()).collect()
    }
}

pub(crate) fn spelling(file: usize, template: Option<&str>, name: &str, how: How) -> Spelling {
    Spelling {
        file,
        template: template.map(str::to_owned),
        name: name.to_owned(),
        how,
    }
}
