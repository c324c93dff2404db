//! The bounce application layer: a [`session::Session`] ties a checked pipeline, a scene and a
//! device together and renders frames. The CLI and the tests both drive it.

pub mod output;
pub mod overrides;
pub mod session;
