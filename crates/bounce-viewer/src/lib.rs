//! The interactive viewer of bounce: a winit window with wgpu and egui.
//!
//! - [`controls`]: what the panel and mouse change (parameters, view, light, camera, render scale)
//! - [`object_controls`]: the scene's objects: pick, move, turn, scale; play or pause animations
//! - [`pick`]: the ray through a pixel of the scene view and the nearest object it hits (clicks
//!   select, Ctrl-drags move; `gesture` reads them from egui, `object_drag` acts on them)
//! - [`effects`]: the Effects section: `--effects auto`'s choice applied and explained (the
//!   estimates come from the bounce binary through [`effects::AutoEffects`])
//! - [`panel`]: the control panel, generated from the pipeline's `parameters` and `views`
//! - [`scene_view`]: renders the scene only when something it depends on changed
//! - [`app`]: the event loop; `viewer`: the state and one frame; `surface`, `ui`, `paint`: the
//!   window's surface, the layout, painting; `reload`: hot reload, which swaps pipelines only
//!   when the new one parsed, validated, compiled and rendered; `scripted`: the scripted mode
//! - [`watch`]: debounced file watching for hot reload
//! - [`screenshot`]: the whole window to PNG (scripted mode)
//! - [`script`]: the scripted mode's steps (resize, minimise, restore; move or drag an
//!   object, play)

pub mod app;
pub mod controls;
pub mod effects;
pub mod fonts;
mod gesture;
pub mod light_controls;
pub mod object_controls;
mod object_drag;
mod paint;
pub mod panel;
pub mod pick;
mod reload;
pub mod scene_view;
pub mod screenshot;
pub mod script;
mod scripted;
mod surface;
mod ui;
mod viewer;
pub mod watch;

pub use app::{ViewerOptions, run, run_with};
