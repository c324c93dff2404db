//! The parameters of a pipeline, as a user writes them: each is a widget and a `--set name=value`.

use crate::Condition;
use serde::Deserialize;

/// A typed, user-facing knob: the viewer makes a widget of each, `--set name=value` changes it.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum Parameter {
    Bool {
        default: bool,
        label: String,
        #[serde(default)]
        group: String,
        #[serde(default)]
        active_if: Option<Condition>,
    },
    Int {
        default: i64,
        range: (i64, i64),
        label: String,
        #[serde(default)]
        group: String,
        #[serde(default)]
        active_if: Option<Condition>,
    },
    Float {
        default: f64,
        range: (f64, f64),
        label: String,
        #[serde(default)]
        group: String,
        #[serde(default)]
        active_if: Option<Condition>,
        /// Show the slider on a logarithmic scale (exposure, clamp distances).
        #[serde(default)]
        logarithmic: bool,
    },
    Color {
        default: (f32, f32, f32),
        label: String,
        #[serde(default)]
        group: String,
        #[serde(default)]
        active_if: Option<Condition>,
    },
    Vec3 {
        default: (f32, f32, f32),
        label: String,
        #[serde(default)]
        group: String,
        #[serde(default)]
        active_if: Option<Condition>,
    },
    Enum {
        default: String,
        options: Vec<String>,
        label: String,
        #[serde(default)]
        group: String,
        #[serde(default)]
        active_if: Option<Condition>,
    },
}

impl Parameter {
    pub fn label(&self) -> &str {
        match self {
            Parameter::Bool { label, .. }
            | Parameter::Int { label, .. }
            | Parameter::Float { label, .. }
            | Parameter::Color { label, .. }
            | Parameter::Vec3 { label, .. }
            | Parameter::Enum { label, .. } => label,
        }
    }

    pub fn group(&self) -> &str {
        match self {
            Parameter::Bool { group, .. }
            | Parameter::Int { group, .. }
            | Parameter::Float { group, .. }
            | Parameter::Color { group, .. }
            | Parameter::Vec3 { group, .. }
            | Parameter::Enum { group, .. } => group,
        }
    }

    /// When this condition is false the widget is greyed out (and the passes that read the
    /// parameter are culled by their own conditions).
    pub fn active_if(&self) -> Option<&Condition> {
        match self {
            Parameter::Bool { active_if, .. }
            | Parameter::Int { active_if, .. }
            | Parameter::Float { active_if, .. }
            | Parameter::Color { active_if, .. }
            | Parameter::Vec3 { active_if, .. }
            | Parameter::Enum { active_if, .. } => active_if.as_ref(),
        }
    }

    pub fn kind_name(&self) -> &'static str {
        match self {
            Parameter::Bool { .. } => "bool",
            Parameter::Int { .. } => "int",
            Parameter::Float { .. } => "float",
            Parameter::Color { .. } => "color",
            Parameter::Vec3 { .. } => "vec3",
            Parameter::Enum { .. } => "enum",
        }
    }
}
