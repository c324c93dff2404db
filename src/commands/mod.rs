pub mod check;
pub mod compare;
pub mod effects;
pub mod frame_report;
pub mod graph;
pub mod plan;
pub mod render;
mod render_tiled;
// The sweep keys its caches by tuples of settings; naming each tuple type would not make it clearer.
#[allow(clippy::type_complexity, clippy::map_entry)]
pub mod sweep;
pub mod view;
mod view_effects;
