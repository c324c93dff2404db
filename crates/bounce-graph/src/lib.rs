//! The render graph of bounce: the pipeline format, its validation and its compiler.
//!
//! Pure CPU: nothing here knows wgpu or RSM. A pipeline file is parsed ([`load`]), resolved and
//! checked ([`resolve`]), then compiled for one frame's request ([`compile`]) into a [`Plan`]:
//! the passes to run in order, the reasons the others are culled, texture lifetimes, and the
//! physical textures they share.

// Errors carry the file location and the names involved; they are built once, on the cold path of a
// failed load, so their size does not matter and boxing them would only obscure matching on them.
#![allow(clippy::result_large_err)]

pub mod compile;
pub mod compose;
pub mod compose_shared;
pub mod compose_templates;
pub mod conditions;
pub mod cull;
pub mod depends;
pub mod dot;
pub mod effects;
pub mod error;
pub mod file;
pub mod graph;
pub mod handles;
pub mod instantiate;
pub mod lifetime;
pub mod load;
pub mod order;
pub mod ordered_map;
pub mod parameter;
pub mod params;
pub mod patch;
pub mod paths;
pub mod plan;
mod plan_dump;
pub mod pool;
pub mod provenance;
pub mod resolve;
pub mod resolve_checks;
mod resolve_history;
pub mod schema;
pub mod schema_resource;
pub mod source;
pub mod template_checks;

pub use compile::{CompileOptions, compile};
pub use conditions::Features;
pub use depends::{DeclaredDependency, Dependency, Signature, StepDependencies};
pub use dot::to_dot;
pub use effects::EffectsSetting;
pub use error::{GraphError, GraphErrors};
pub use file::{DefaultValue, PipelineFile};
pub use graph::{AbsentTemplate, Graph, SceneLight};
pub use handles::{Handle, IdVec, PassId, PhysicalId, ResourceId, StepId};
pub use load::{LoadedPipeline, load, load_with, parse, parse_with};
pub use ordered_map::OrderedMap;
pub use params::{ParamValue, ParamValues, SetError};
pub use plan::Plan;
pub use pool::TextureDesc;
pub use provenance::{Provenance, Section};
pub use resolve::resolve;
pub use schema::*;
pub use source::{LineCol, Location, SourceFile};

/// The scene features a condition may test (`Feature("...")`).
pub const SCENE_FEATURES: &[&str] = &[
    "directional_light",
    "spot_light",
    "point_light",
    "textured_materials",
];

/// Loads and resolves a pipeline file for a scene with these lights: every error of the file, or
/// a graph ready to compile.
pub fn load_graph(path: &std::path::Path, lights: &[SceneLight]) -> Result<Graph, GraphErrors> {
    let loaded = load(path)?;
    resolve(&loaded, lights)
}
