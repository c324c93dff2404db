//! Parameter values: the defaults a file declares, overridden by `--set name=value` or a widget.

use crate::file::DefaultValue;
use crate::{OrderedMap, Parameter};
use std::collections::BTreeMap;
use std::fmt;
use thiserror::Error;

/// The value of one parameter, typed as its declaration.
#[derive(Debug, Clone, PartialEq)]
pub enum ParamValue {
    Bool(bool),
    Int(i64),
    Float(f64),
    Vec3([f32; 3]),
    /// The chosen option and its index in the declaration (the index is what shaders receive).
    Enum(String, u32),
}

impl fmt::Display for ParamValue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ParamValue::Bool(b) => write!(f, "{b}"),
            ParamValue::Int(i) => write!(f, "{i}"),
            ParamValue::Float(x) => write!(f, "{x}"),
            ParamValue::Vec3([x, y, z]) => write!(f, "{x},{y},{z}"),
            ParamValue::Enum(s, _) => write!(f, "{s}"),
        }
    }
}

/// Why a user-supplied value was refused.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SetError {
    #[error("`{arg}` is not of the form name=value")]
    Syntax { arg: String },
    #[error("`{name}` is not a parameter of this pipeline (parameters: {})", known.join(", "))]
    Unknown { name: String, known: Vec<String> },
    #[error("`{name}`: `{value}` is not a valid {expected}")]
    BadValue {
        name: String,
        value: String,
        expected: String,
    },
    #[error("`{name}`: {value} is outside its range {lo}..={hi}")]
    OutOfRange {
        name: String,
        value: String,
        lo: String,
        hi: String,
    },
}

/// The current value of every parameter of a pipeline, in declaration order.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ParamValues {
    values: BTreeMap<String, ParamValue>,
}

impl ParamValues {
    /// Every parameter at its declared default. Defaults were range-checked by validation.
    pub fn defaults(parameters: &OrderedMap<Parameter>) -> Self {
        let values = parameters
            .iter()
            .map(|(name, p)| (name.to_owned(), default_value(p)))
            .collect();
        ParamValues { values }
    }

    pub fn get(&self, name: &str) -> Option<&ParamValue> {
        self.values.get(name)
    }

    pub fn iter(&self) -> impl Iterator<Item = (&str, &ParamValue)> {
        self.values.iter().map(|(k, v)| (k.as_str(), v))
    }

    pub fn bool(&self, name: &str) -> Option<bool> {
        match self.values.get(name) {
            Some(ParamValue::Bool(b)) => Some(*b),
            _ => None,
        }
    }

    pub fn int(&self, name: &str) -> Option<i64> {
        match self.values.get(name) {
            Some(ParamValue::Int(i)) => Some(*i),
            _ => None,
        }
    }

    pub fn float(&self, name: &str) -> Option<f64> {
        match self.values.get(name) {
            Some(ParamValue::Float(x)) => Some(*x),
            _ => None,
        }
    }

    pub fn enum_value(&self, name: &str) -> Option<&str> {
        match self.values.get(name) {
            Some(ParamValue::Enum(s, _)) => Some(s),
            _ => None,
        }
    }

    /// Parses `name=value` and applies it.
    pub fn set_assignment(
        &mut self,
        parameters: &OrderedMap<Parameter>,
        arg: &str,
    ) -> Result<(), SetError> {
        let (name, value) = arg
            .split_once('=')
            .filter(|(n, _)| !n.trim().is_empty())
            .ok_or_else(|| SetError::Syntax {
                arg: arg.to_owned(),
            })?;
        self.set_text(parameters, name.trim(), value.trim())
    }

    /// Parses `value` as the type `name` was declared with, checks its range and applies it.
    pub fn set_text(
        &mut self,
        parameters: &OrderedMap<Parameter>,
        name: &str,
        value: &str,
    ) -> Result<(), SetError> {
        let declared = parameters.get(name).ok_or_else(|| SetError::Unknown {
            name: name.to_owned(),
            known: parameters.keys().map(str::to_owned).collect(),
        })?;
        let parsed = parse_value(declared, name, value)?;
        self.set(parameters, name, parsed)
    }

    /// Applies a typed value after checking that it has the declared type and lies in range.
    pub fn set(
        &mut self,
        parameters: &OrderedMap<Parameter>,
        name: &str,
        value: ParamValue,
    ) -> Result<(), SetError> {
        let declared = parameters.get(name).ok_or_else(|| SetError::Unknown {
            name: name.to_owned(),
            known: parameters.keys().map(str::to_owned).collect(),
        })?;
        check_value(declared, name, &value)?;
        self.values.insert(name.to_owned(), value);
        Ok(())
    }
}

pub(crate) fn default_value(p: &Parameter) -> ParamValue {
    match p {
        Parameter::Bool { default, .. } => ParamValue::Bool(*default),
        Parameter::Int { default, .. } => ParamValue::Int(*default),
        Parameter::Float { default, .. } => ParamValue::Float(*default),
        Parameter::Color { default, .. } | Parameter::Vec3 { default, .. } => {
            ParamValue::Vec3([default.0, default.1, default.2])
        }
        Parameter::Enum {
            default, options, ..
        } => {
            let index = options.iter().position(|o| o == default).unwrap_or(0);
            ParamValue::Enum(default.clone(), index as u32)
        }
    }
}

/// `declared` with its default set to `value`, which must have the declared type and lie in its
/// range (what a file's `defaults` does); otherwise why not.
pub(crate) fn with_default(
    declared: &Parameter,
    name: &str,
    value: &DefaultValue,
) -> Result<Parameter, String> {
    let typed = match (declared, value) {
        (Parameter::Bool { .. }, DefaultValue::Bool(b)) => Some(ParamValue::Bool(*b)),
        (Parameter::Int { .. }, DefaultValue::Int(i)) => Some(ParamValue::Int(*i)),
        (Parameter::Float { .. }, DefaultValue::Float(x)) => Some(ParamValue::Float(*x)),
        (Parameter::Float { .. }, DefaultValue::Int(i)) => Some(ParamValue::Float(*i as f64)),
        (Parameter::Color { .. } | Parameter::Vec3 { .. }, DefaultValue::Vec3((x, y, z))) => {
            Some(ParamValue::Vec3([*x, *y, *z]))
        }
        (Parameter::Enum { options, .. }, DefaultValue::Text(t)) => {
            let index = options.iter().position(|o| o == t).unwrap_or(options.len());
            Some(ParamValue::Enum(t.clone(), index as u32))
        }
        _ => None,
    };
    let Some(typed) = typed else {
        return Err(format!(
            "is declared {}, so its default cannot be {value:?}",
            declared.kind_name()
        ));
    };
    check_value(declared, name, &typed).map_err(|e| format!("cannot default to it: {e}"))?;
    let mut changed = declared.clone();
    match (&mut changed, typed) {
        (Parameter::Bool { default, .. }, ParamValue::Bool(b)) => *default = b,
        (Parameter::Int { default, .. }, ParamValue::Int(i)) => *default = i,
        (Parameter::Float { default, .. }, ParamValue::Float(x)) => *default = x,
        (
            Parameter::Color { default, .. } | Parameter::Vec3 { default, .. },
            ParamValue::Vec3([x, y, z]),
        ) => *default = (x, y, z),
        (Parameter::Enum { default, .. }, ParamValue::Enum(t, _)) => *default = t,
        _ => {}
    }
    Ok(changed)
}

fn bad(name: &str, value: &str, expected: &str) -> SetError {
    SetError::BadValue {
        name: name.to_owned(),
        value: value.to_owned(),
        expected: expected.to_owned(),
    }
}

fn parse_value(p: &Parameter, name: &str, value: &str) -> Result<ParamValue, SetError> {
    match p {
        Parameter::Bool { .. } => match value {
            "true" | "on" | "1" => Ok(ParamValue::Bool(true)),
            "false" | "off" | "0" => Ok(ParamValue::Bool(false)),
            _ => Err(bad(name, value, "bool (true/false)")),
        },
        Parameter::Int { .. } => value
            .parse()
            .map(ParamValue::Int)
            .map_err(|_| bad(name, value, "integer")),
        Parameter::Float { .. } => value
            .parse::<f64>()
            .ok()
            .filter(|x| x.is_finite())
            .map(ParamValue::Float)
            .ok_or_else(|| bad(name, value, "finite number")),
        Parameter::Color { .. } | Parameter::Vec3 { .. } => {
            let parts: Vec<f32> = value
                .split(',')
                .map(|s| s.trim().parse::<f32>())
                .collect::<Result<_, _>>()
                .map_err(|_| bad(name, value, "vector x,y,z"))?;
            match parts[..] {
                [x, y, z] if x.is_finite() && y.is_finite() && z.is_finite() => {
                    Ok(ParamValue::Vec3([x, y, z]))
                }
                _ => Err(bad(name, value, "vector of three finite numbers x,y,z")),
            }
        }
        Parameter::Enum { options, .. } => options
            .iter()
            .position(|o| o == value)
            .map(|i| ParamValue::Enum(value.to_owned(), i as u32))
            .ok_or_else(|| bad(name, value, &format!("choice of {}", options.join("/")))),
    }
}

fn check_value(p: &Parameter, name: &str, value: &ParamValue) -> Result<(), SetError> {
    let out_of_range = |lo: String, hi: String| SetError::OutOfRange {
        name: name.to_owned(),
        value: value.to_string(),
        lo,
        hi,
    };
    match (p, value) {
        (Parameter::Bool { .. }, ParamValue::Bool(_)) => Ok(()),
        (Parameter::Int { range, .. }, ParamValue::Int(v)) => {
            if (range.0..=range.1).contains(v) {
                Ok(())
            } else {
                Err(out_of_range(range.0.to_string(), range.1.to_string()))
            }
        }
        (Parameter::Float { range, .. }, ParamValue::Float(v)) => {
            if v.is_finite() && (range.0..=range.1).contains(v) {
                Ok(())
            } else {
                Err(out_of_range(range.0.to_string(), range.1.to_string()))
            }
        }
        (Parameter::Color { .. } | Parameter::Vec3 { .. }, ParamValue::Vec3(v)) => {
            if v.iter().all(|c| c.is_finite()) {
                Ok(())
            } else {
                Err(bad(name, &value.to_string(), "finite vector"))
            }
        }
        (Parameter::Enum { options, .. }, ParamValue::Enum(s, i)) => {
            if options.get(*i as usize) == Some(s) {
                Ok(())
            } else {
                Err(bad(name, s, &format!("choice of {}", options.join("/"))))
            }
        }
        _ => Err(bad(name, &value.to_string(), p.kind_name())),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn params() -> OrderedMap<Parameter> {
        let text = r#"{
            "on": Bool(default: true, label: "On"),
            "n": Int(default: 32, range: (1, 1024), label: "N"),
            "x": Float(default: 1.0, range: (0.1, 20.0), label: "X"),
            "c": Color(default: (1.0, 1.0, 1.0), label: "C"),
            "s": Enum(default: "paper", options: ["paper", "full"], label: "S"),
        }"#;
        ron::from_str(text).expect("test parameters parse")
    }

    #[test]
    fn set_parses_each_type_and_checks_ranges() {
        let p = params();
        let mut v = ParamValues::defaults(&p);
        v.set_assignment(&p, "n=64").expect("in range");
        assert_eq!(v.int("n"), Some(64));
        v.set_assignment(&p, "s=full").expect("an option");
        assert_eq!(v.get("s"), Some(&ParamValue::Enum("full".into(), 1)));
        v.set_assignment(&p, "c=0.5, 0.25,1").expect("a colour");
        assert_eq!(v.get("c"), Some(&ParamValue::Vec3([0.5, 0.25, 1.0])));
        v.set_assignment(&p, "on=off").expect("a bool");
        assert_eq!(v.bool("on"), Some(false));

        assert!(matches!(
            v.set_assignment(&p, "n"),
            Err(SetError::Syntax { .. })
        ));
        assert!(matches!(
            v.set_assignment(&p, "=3"),
            Err(SetError::Syntax { .. })
        ));
        assert!(matches!(
            v.set_assignment(&p, "m=3"),
            Err(SetError::Unknown { .. })
        ));
        assert!(matches!(
            v.set_assignment(&p, "n=0"),
            Err(SetError::OutOfRange { .. })
        ));
        assert!(matches!(
            v.set_assignment(&p, "x=25"),
            Err(SetError::OutOfRange { .. })
        ));
        assert!(matches!(
            v.set_assignment(&p, "x=nan"),
            Err(SetError::BadValue { .. })
        ));
        assert!(matches!(
            v.set_assignment(&p, "s=whole"),
            Err(SetError::BadValue { .. })
        ));
        assert!(matches!(
            v.set_assignment(&p, "c=1,2"),
            Err(SetError::BadValue { .. })
        ));
        // A refused value leaves the previous one in place.
        assert_eq!(v.int("n"), Some(64));
    }
}
