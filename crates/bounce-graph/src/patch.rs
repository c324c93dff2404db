//! A pass changed field by field: what `patch` and the `with` of a copy do.

use crate::file::PassPatch;
use crate::{DeclaredKind, OrderedMap, Pass};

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
        DeclaredKind::Host { .. } => vec![
            ("view", patch.view.is_some()),
            ("depth", patch.depth.is_some()),
            ("vertex", patch.vertex.is_some()),
            ("fragment", patch.fragment.is_some()),
            ("entry", patch.entry.is_some()),
            ("dispatch", patch.dispatch.is_some()),
            ("shader", patch.shader.is_some()),
        ],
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

/// Puts the bindings of the sets `pass` uses (in the order it names them) before its own, and
/// empties its `use`. Each problem comes with the set it concerns.
pub(crate) fn expand_sets(
    pass: &mut Pass,
    sets: &OrderedMap<OrderedMap<String>>,
) -> Vec<(String, String)> {
    if pass.sets.is_empty() {
        return Vec::new();
    }
    let mut problems = Vec::new();
    let mut bind = OrderedMap::new();
    let mut from_set: Vec<(String, String)> = Vec::new();
    for name in std::mem::take(&mut pass.sets) {
        let Some(set) = sets.get(&name) else {
            let known: Vec<&str> = sets.keys().collect();
            problems.push((
                name.clone(),
                format!(
                    "uses binding set `{name}`, which is not declared (bind_sets: {})",
                    if known.is_empty() {
                        "none".to_owned()
                    } else {
                        known.join(", ")
                    }
                ),
            ));
            continue;
        };
        for (variable, target) in set.iter() {
            if let Some((_, first)) = from_set.iter().find(|(v, _)| v == variable) {
                problems.push((
                    name.clone(),
                    format!("binds `{variable}` in two of its sets, `{first}` and `{name}`"),
                ));
                continue;
            }
            from_set.push((variable.to_owned(), name.clone()));
            bind.insert(variable.to_owned(), target.clone());
        }
    }
    for (variable, target) in pass.bind.iter() {
        if let Some((_, set)) = from_set.iter().find(|(v, _)| v == variable) {
            problems.push((
                set.clone(),
                format!(
                    "binds `{variable}` both in `bind` and in binding set `{set}`: drop one \
                     (`patch` changes a binding a set made)"
                ),
            ));
            continue;
        }
        bind.insert(variable.to_owned(), target.clone());
    }
    pass.bind = bind;
    problems
}
