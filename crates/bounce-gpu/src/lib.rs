//! The GPU runtime of bounce: realises a compiled [`bounce_graph::Plan`] with wgpu.
//!
//! It knows passes, textures, pipelines and the scene's geometry, not RSM: what a pass computes is
//! in its WGSL, what it binds is in the pipeline file.

pub mod allocate;
mod bindings;
pub mod builtins;
pub mod cache;
pub mod change;
pub mod context;
pub mod culling;
pub mod driver_env;
mod encode;
pub mod error;
pub mod executor;
pub mod formats;
pub mod frame;
pub mod frame_facts;
mod frame_run;
pub mod geometry;
pub mod history;
pub mod host;
pub mod jitter;
pub mod layout;
pub mod objects;
pub mod partial;
mod pipelines;
pub mod readback;
mod realise;
mod render_pipeline;
mod scene_bvh;
pub mod shader_copy;
mod step_geometry;
pub mod support;
pub mod texture_pool;
pub mod timer_check;
pub mod timing;
pub mod uniforms;

pub use cache::{CacheStats, GpuCache};
pub use context::{Gpu, GpuOptions};
pub use encode::DrawCount;
pub use error::GpuError;
pub use executor::{FrameReport, LateTimings, PassTimes, Renderer, TimeSource};
pub use frame::{CameraInput, FrameInputs, LightInput};
pub use frame_facts::FrameFacts;
pub use frame_run::WAITING as HOST_WAITING;
pub use history::Clock;
pub use objects::{GeometryMesh, Placement, SceneGeometry};
pub use readback::ImageF32;
pub use timer_check::{PassTimers, TimerCheck};
