pub mod check;
pub mod graph;
pub mod plan;
