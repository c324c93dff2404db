//! Phase 2a, continued: what a template must declare to be instantiated, and the view of a pass
//! made for a light of one kind.

use crate::provenance::Section;
use crate::{
    DeclaredKind, DeclaredView, GraphError, LIGHT_PLACEHOLDER, LightKind, LoadedPipeline, Pass,
    RasterView,
};

/// Every name a template declares must carry the light, or two instances would collide; a
/// raster pass's explicit light kind must be the one kind the template serves.
pub(crate) fn check_template(
    loaded: &LoadedPipeline,
    template: &crate::Template,
) -> Vec<GraphError> {
    let mut errors = Vec::new();
    let prov = &loaded.provenance;
    let t = Some(template.name.as_str());
    if template.passes.is_empty() {
        errors.push(GraphError::BadResource {
            location: prov.locate_pass(None, &template.name),
            resource: format!("template `{}`", template.name),
            problem: "declares no passes".to_owned(),
        });
    }
    if template.for_each.is_empty() {
        errors.push(GraphError::BadResource {
            location: prov.locate_pass(None, &template.name),
            resource: format!("template `{}`", template.name),
            problem: "has an empty `for_each`: name the light kinds it serves".to_owned(),
        });
    }
    for (i, kind) in template.for_each.iter().enumerate() {
        if template.for_each[..i].contains(kind) {
            errors.push(GraphError::BadResource {
                location: prov.locate_pass(None, &template.name),
                resource: format!("template `{}`", template.name),
                problem: format!("names {kind:?} twice in `for_each`"),
            });
        }
    }
    for name in template.resources.keys() {
        if !name.contains(LIGHT_PLACEHOLDER) {
            errors.push(GraphError::BadResource {
                location: prov.locate_key(t, Section::Resource, name),
                resource: name.to_owned(),
                problem: format!(
                    "is declared in template `{}`, so it needs `{LIGHT_PLACEHOLDER}` in its name \
                     (one per light)",
                    template.name
                ),
            });
        }
    }
    for pass in &template.passes {
        let name = &pass.name;
        if !name.contains(LIGHT_PLACEHOLDER) {
            errors.push(GraphError::BadPass {
                location: prov.locate_pass(t, name),
                pass: name.clone(),
                problem: format!(
                    "is a pass of template `{}`, so it needs `{LIGHT_PLACEHOLDER}` in its name \
                     (one per light)",
                    template.name
                ),
            });
        }
        if let Some(e) = view_error(loaded, template, pass) {
            errors.push(e);
        }
    }
    errors
}

/// A raster pass's explicit light kind must be the one kind its template serves.
fn view_error(
    loaded: &LoadedPipeline,
    template: &crate::Template,
    pass: &Pass,
) -> Option<GraphError> {
    let DeclaredKind::Raster {
        view: DeclaredView::Explicit(RasterView::Light(kind)),
        ..
    } = &pass.kind
    else {
        return None;
    };
    if template.for_each == [*kind] {
        return None;
    }
    let problem = if template.for_each.contains(kind) {
        format!(
            "renders from `Light({kind:?})`, but template `{}` serves {}: write `view: \
             Light` to render each light from its own kind",
            template.name,
            kinds(&template.for_each)
        )
    } else {
        format!(
            "renders from `Light({kind:?})`, but template `{}` is instantiated for {} \
             (`for_each`); write `view: Light` to take the instance's kind",
            template.name,
            kinds(&template.for_each)
        )
    };
    Some(GraphError::BadPass {
        location: view_location(loaded, Some(template.name.as_str()), &pass.name),
        pass: pass.name.clone(),
        problem,
    })
}

fn kinds(list: &[LightKind]) -> String {
    let names: Vec<String> = list.iter().map(|k| format!("{k:?}")).collect();
    names.join(" and ")
}

/// Where the `view:` of a template's pass is written, in whichever file declares it.
fn view_location(loaded: &LoadedPipeline, template: Option<&str>, pass: &str) -> crate::Location {
    let prov = &loaded.provenance;
    let steps = prov.origin(template, Section::Pass, pass);
    match steps.last() {
        Some(s) => {
            let file = &prov.files[s.file];
            let from = s
                .template
                .as_deref()
                .and_then(|t| file.pass_offset_after(t, 0))
                .unwrap_or(0);
            file.locate_field_of_pass("view", &s.name, from)
        }
        None => prov.locate_pass(template, pass),
    }
}

/// `view: Light` in a template's pass is the light of the instance.
pub(crate) fn set_instance_view(pass: &mut Pass, kind: LightKind) {
    if let DeclaredKind::Raster { view, .. } = &mut pass.kind
        && let DeclaredView::InstanceLight(_) = view
    {
        *view = DeclaredView::Explicit(RasterView::Light(kind));
    }
}
