//! Phase 1b, continued: composition inside templates: new templates (made `like` another one or
//! not) and the changes of `edit_templates`.

use crate::compose::{Composer, add_entries, replace_in};
use crate::file::{TemplateDecl, TemplateEdit};
use crate::provenance::Section;
use crate::{GraphError, OrderedMap, Template};

impl Composer<'_> {
    pub(crate) fn declare_template(&mut self, t: &Template) {
        self.prov
            .declare(None, Section::Template, &t.name, self.file);
        for name in t.resources.keys() {
            self.prov
                .declare(Some(&t.name), Section::Resource, name, self.file);
        }
        for p in &t.passes {
            self.prov
                .declare(Some(&t.name), Section::Pass, &p.name, self.file);
        }
    }

    /// A new template: empty, or a copy of the one it is `like`, then changed by its own
    /// sections as [`TemplateEdit`] changes a template.
    pub(crate) fn add_template(&mut self, t: &TemplateDecl) {
        if self.p.templates.iter().any(|old| old.name == t.name) {
            if self.is_inherited(Section::Template, None, &t.name) {
                self.exists(Section::Template, None, &t.name);
            }
            // Declared twice in this file: the later checks say so for passes; here the first
            // wins, and the second is reported.
            else {
                self.errors.push(GraphError::Compose {
                    location: self.here().locate(&t.name, None),
                    what: format!("template `{}`", t.name),
                    problem: "is declared twice".to_owned(),
                });
            }
            return;
        }
        let mut template = Template {
            name: t.name.clone(),
            for_each: t.for_each.clone(),
            resources: OrderedMap::new(),
            passes: Vec::new(),
        };
        if let Some(like) = &t.like {
            match self.p.templates.iter().find(|old| old.name == *like) {
                Some(model) => {
                    template.resources = model.resources.clone();
                    template.passes = model.passes.clone();
                    self.prov.copy_template(like, &t.name);
                }
                None => {
                    self.missing(Section::Template, None, like, "like");
                    return;
                }
            }
        }
        self.prov
            .declare(None, Section::Template, &t.name, self.file);
        self.p.templates.push(template);
        self.edit_templates(&TemplateEdit {
            templates: vec![t.name.clone()],
            resources: t.resources.clone(),
            passes: t.passes.clone(),
            replace: t.replace.clone(),
            remove: t.remove.clone(),
            insert: t.insert.clone(),
            patch: t.patch.clone(),
        });
    }

    pub(crate) fn edit_templates(&mut self, edit: &TemplateEdit) {
        for name in &edit.templates {
            let Some(i) = self.p.templates.iter().position(|t| t.name == *name) else {
                self.missing(Section::Template, None, name, "edit_templates");
                continue;
            };
            let mut t = std::mem::take(&mut self.p.templates[i].passes);
            let mut resources = std::mem::take(&mut self.p.templates[i].resources);
            let tn = Some(name.as_str());
            for r in &edit.remove.resources {
                if resources.remove(r).is_some() {
                    self.prov.forget(tn, Section::Resource, r);
                } else {
                    self.missing(Section::Resource, tn, r, "remove");
                }
            }
            self.passes(tn, &mut t, &edit.remove.passes, &edit.replace.passes);
            for (r, decl) in edit.replace.resources.iter() {
                replace_in(&mut resources, r, decl.clone(), self, tn, Section::Resource);
            }
            self.patch(tn, &mut t, &edit.patch);
            add_entries(&mut resources, &edit.resources, self, tn, Section::Resource);
            self.add_passes(tn, &mut t, &edit.passes);
            self.insert(tn, &mut t, &edit.insert);
            self.p.templates[i].passes = t;
            self.p.templates[i].resources = resources;
        }
    }
}
