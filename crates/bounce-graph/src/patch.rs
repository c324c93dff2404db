//! A pass changed field by field: what `patch` and the `with` of a copy do.

use crate::Pass;
use crate::file::PassPatch;

pub(crate) fn set_name(pass: &mut Pass, new: &str) {
    match pass {
        Pass::Raster { name, .. } | Pass::Fullscreen { name, .. } | Pass::Compute { name, .. } => {
            *name = new.to_owned()
        }
    }
}

/// Sets the fields `patch` gives; a field the kind of pass does not have is an error.
pub(crate) fn apply_patch(pass: &mut Pass, patch: &PassPatch) -> Result<(), String> {
    let kind = match pass {
        Pass::Raster { .. } => "raster",
        Pass::Fullscreen { .. } => "fullscreen",
        Pass::Compute { .. } => "compute",
    };
    let not_here = |field: &str| Err(format!("a {kind} pass has no `{field}` to patch"));
    match pass {
        Pass::Raster {
            view,
            vertex,
            fragment,
            depth,
            ..
        } => {
            set(view, &patch.view);
            set(vertex, &patch.vertex);
            set(fragment, &patch.fragment);
            if patch.depth.is_some() {
                *depth = patch.depth.clone();
            }
            if let Some(f) = first_given(&[
                ("entry", patch.entry.is_some()),
                ("dispatch", patch.dispatch.is_some()),
            ]) {
                return not_here(f);
            }
        }
        Pass::Fullscreen {
            vertex, fragment, ..
        } => {
            set(vertex, &patch.vertex);
            set(fragment, &patch.fragment);
            if let Some(f) = first_given(&[
                ("view", patch.view.is_some()),
                ("depth", patch.depth.is_some()),
                ("entry", patch.entry.is_some()),
                ("dispatch", patch.dispatch.is_some()),
            ]) {
                return not_here(f);
            }
        }
        Pass::Compute {
            entry, dispatch, ..
        } => {
            set(entry, &patch.entry);
            set(dispatch, &patch.dispatch);
            if let Some(f) = first_given(&[
                ("view", patch.view.is_some()),
                ("depth", patch.depth.is_some()),
                ("vertex", patch.vertex.is_some()),
                ("fragment", patch.fragment.is_some()),
            ]) {
                return not_here(f);
            }
        }
    }
    match pass {
        Pass::Raster {
            shader,
            writes,
            reads,
            bind,
            enabled_if,
            fallback,
            side_effect,
            depends_on,
            ..
        }
        | Pass::Fullscreen {
            shader,
            writes,
            reads,
            bind,
            enabled_if,
            fallback,
            side_effect,
            depends_on,
            ..
        }
        | Pass::Compute {
            shader,
            writes,
            reads,
            bind,
            enabled_if,
            fallback,
            side_effect,
            depends_on,
            ..
        } => {
            set(shader, &patch.shader);
            set(writes, &patch.writes);
            set(reads, &patch.reads);
            set(side_effect, &patch.side_effect);
            set(depends_on, &patch.depends_on);
            if patch.enabled_if.is_some() {
                *enabled_if = patch.enabled_if.clone();
            }
            if patch.fallback.is_some() {
                *fallback = patch.fallback.clone();
            }
            for (variable, target) in patch.bind.iter() {
                if !bind.contains_key(variable) {
                    return Err(format!(
                        "binds no `{variable}`, so a patch cannot change it (`add_bind` adds a \
                         binding)"
                    ));
                }
                bind.insert(variable.to_owned(), target.clone());
            }
            for (variable, target) in patch.add_bind.iter() {
                if bind.contains_key(variable) {
                    return Err(format!(
                        "already binds `{variable}`: change it with `bind`, not `add_bind`"
                    ));
                }
                bind.insert(variable.to_owned(), target.clone());
            }
        }
    }
    Ok(())
}

fn set<T: Clone>(field: &mut T, value: &Option<T>) {
    if let Some(v) = value {
        *field = v.clone();
    }
}

/// The first of the named fields a patch gives, in this order.
fn first_given<'a>(fields: &[(&'a str, bool)]) -> Option<&'a str> {
    fields.iter().find(|(_, given)| *given).map(|(f, _)| *f)
}
