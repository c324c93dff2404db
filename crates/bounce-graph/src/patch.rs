//! A pass changed field by field: what `patch` and the `with` of a copy do.

use crate::file::PassPatch;
use crate::{DeclaredKind, Pass};

/// Sets the fields `patch` gives; a field the kind of pass does not have is an error.
pub(crate) fn apply_patch(pass: &mut Pass, patch: &PassPatch) -> Result<(), String> {
    patch_kind(&mut pass.kind, patch)?;
    set(&mut pass.shader, &patch.shader);
    set(&mut pass.writes, &patch.writes);
    set(&mut pass.reads, &patch.reads);
    set(&mut pass.side_effect, &patch.side_effect);
    set(&mut pass.depends_on, &patch.depends_on);
    if patch.enabled_if.is_some() {
        pass.enabled_if = patch.enabled_if.clone();
    }
    if patch.fallback.is_some() {
        pass.fallback = patch.fallback.clone();
    }
    for (variable, target) in patch.bind.iter() {
        if !pass.bind.contains_key(variable) {
            return Err(format!(
                "binds no `{variable}`, so a patch cannot change it (`add_bind` adds a binding)"
            ));
        }
        pass.bind.insert(variable.to_owned(), target.clone());
    }
    for (variable, target) in patch.add_bind.iter() {
        if pass.bind.contains_key(variable) {
            return Err(format!(
                "already binds `{variable}`: change it with `bind`, not `add_bind`"
            ));
        }
        pass.bind.insert(variable.to_owned(), target.clone());
    }
    Ok(())
}

/// The fields only some kinds have.
fn patch_kind(kind: &mut DeclaredKind, patch: &PassPatch) -> Result<(), String> {
    let noun = kind.noun();
    let foreign: Vec<(&str, bool)> = match kind {
        DeclaredKind::Raster {
            view,
            vertex,
            fragment,
            depth,
        } => {
            set(view, &patch.view);
            set(vertex, &patch.vertex);
            set(fragment, &patch.fragment);
            if patch.depth.is_some() {
                *depth = patch.depth.clone();
            }
            vec![
                ("entry", patch.entry.is_some()),
                ("dispatch", patch.dispatch.is_some()),
            ]
        }
        DeclaredKind::Fullscreen { vertex, fragment } => {
            set(vertex, &patch.vertex);
            set(fragment, &patch.fragment);
            vec![
                ("view", patch.view.is_some()),
                ("depth", patch.depth.is_some()),
                ("entry", patch.entry.is_some()),
                ("dispatch", patch.dispatch.is_some()),
            ]
        }
        DeclaredKind::Compute { entry, dispatch } => {
            set(entry, &patch.entry);
            set(dispatch, &patch.dispatch);
            vec![
                ("view", patch.view.is_some()),
                ("depth", patch.depth.is_some()),
                ("vertex", patch.vertex.is_some()),
                ("fragment", patch.fragment.is_some()),
            ]
        }
    };
    match foreign.iter().find(|(_, given)| *given) {
        Some((field, _)) => Err(format!("a {noun} pass has no `{field}` to patch")),
        None => Ok(()),
    }
}

fn set<T: Clone>(field: &mut T, value: &Option<T>) {
    if let Some(v) = value {
        *field = v.clone();
    }
}
