//! The application layer shared by the CLI and the viewer: a [`session::Session`] ties a checked
//! pipeline, a scene and a device together and renders frames; [`overrides`] applies camera and
//! light arguments to a loaded scene; [`sets`] parses `--set` arguments.

pub mod overrides;
pub mod session;
pub mod sets;
