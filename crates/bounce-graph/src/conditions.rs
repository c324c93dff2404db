//! Phase 3: evaluate `enabled_if` against parameter values and the scene's features.

use crate::{Condition, Graph, IdVec, ParamValues, PassId, SceneLight};
use std::collections::BTreeSet;
use std::fmt;

/// What the scene offers to conditions: the names in [`crate::SCENE_FEATURES`] it has.
pub type Features = BTreeSet<String>;

/// `light` is the light of the template instance the condition belongs to, if any.
pub fn evaluate(
    c: &Condition,
    params: &ParamValues,
    features: &Features,
    light: Option<&SceneLight>,
) -> bool {
    let eval = |c: &Condition| evaluate(c, params, features, light);
    match c {
        Condition::Param(p) => params.bool(p).unwrap_or(false),
        Condition::Is(p, v) => params.enum_value(p) == Some(v.as_str()),
        Condition::Feature(f) => features.contains(f),
        Condition::LightHas(part) => light.is_some_and(|l| l.has(part)),
        Condition::Not(inner) => !eval(inner),
        Condition::All(list) => list.iter().all(eval),
        Condition::Any(list) => list.iter().any(eval),
    }
}

/// The light parts (`LightHas`) `c` tests, added to `out`.
pub fn light_parts(c: &Condition, out: &mut BTreeSet<String>) {
    match c {
        Condition::LightHas(part) => {
            out.insert(part.clone());
        }
        Condition::Not(inner) => light_parts(inner, out),
        Condition::All(list) | Condition::Any(list) => {
            for c in list {
                light_parts(c, out);
            }
        }
        Condition::Param(_) | Condition::Is(..) | Condition::Feature(_) => {}
    }
}

/// Whether each pass of the graph is enabled for this frame.
pub fn enabled_passes(
    graph: &Graph,
    params: &ParamValues,
    features: &Features,
) -> IdVec<PassId, bool> {
    graph
        .passes
        .enumerate()
        .map(|(id, pass)| {
            pass.condition
                .as_ref()
                .is_none_or(|c| evaluate(c, params, features, graph.pass_light(id)))
        })
        .collect()
}

impl fmt::Display for Condition {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let join = |f: &mut fmt::Formatter<'_>, list: &[Condition], op: &str| {
            write!(f, "(")?;
            for (i, c) in list.iter().enumerate() {
                if i > 0 {
                    write!(f, " {op} ")?;
                }
                write!(f, "{c}")?;
            }
            write!(f, ")")
        };
        match self {
            Condition::Param(p) => write!(f, "`{p}`"),
            Condition::Is(p, v) => write!(f, "`{p}` is `{v}`"),
            Condition::Feature(x) => write!(f, "the scene has a {}", x.replace('_', " ")),
            Condition::LightHas(part) => write!(f, "the light's `{part}`"),
            Condition::Not(inner) => write!(f, "not {inner}"),
            Condition::All(list) => join(f, list, "and"),
            Condition::Any(list) => join(f, list, "or"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{OrderedMap, Parameter};

    #[test]
    fn conditions_combine_params_and_features() {
        let decls: OrderedMap<Parameter> = ron::from_str(
            r#"{"on": Bool(default: true, label: ""), "s": Enum(default: "a", options: ["a", "b"], label: "")}"#,
        )
        .expect("parameters parse");
        let params = ParamValues::defaults(&decls);
        let features: Features = ["spot_light".to_owned()].into();
        let c: Condition =
            ron::from_str(r#"All([Param("on"), Is("s", "a"), Not(Feature("point_light"))])"#)
                .expect("condition parses");
        assert!(evaluate(&c, &params, &features, None));
        let c: Condition = ron::from_str(r#"Any([Is("s", "b"), Feature("point_light")])"#)
            .expect("condition parses");
        assert!(!evaluate(&c, &params, &features, None));
        assert_eq!(c.to_string(), "(`s` is `b` or the scene has a point light)");
    }
}
