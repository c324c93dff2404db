pub mod check;
pub mod graph;
pub mod plan;
pub mod render;
