//! The bounce application layer: a [`session::Session`] ties a checked pipeline, a scene and a
//! device together and renders frames. The CLI and the tests both drive it. `session` and
//! `overrides` live in the `bounce-session` crate (the viewer uses them too) and are re-exported
//! here under their old paths.

pub mod output;
pub mod supersample;
pub mod tiles;
pub use bounce_session::{overrides, session};
pub mod effects;
