//! The generator's modules, for the asset tests (`#[path]` includes this file as a module).
#![allow(dead_code)] // the generator's helpers that the tests do not call

#[path = "long_room.rs"]
pub mod long_room;
#[path = "occluders.rs"]
pub mod occluders;
#[path = "shapes.rs"]
pub mod shapes;
#[path = "skylight.rs"]
pub mod skylight;
