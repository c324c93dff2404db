//! Shader loading for bounce: naga parses and validates every WGSL file a pipeline names, with
//! the capabilities wgpu would grant, and the reflection is checked against the pipeline's
//! bindings. A mistake is one message with file:line:col and the source line, before any GPU work.
//! A shader may `#import "path.wgsl"` shared modules (`import`); every location still names the
//! original file, line and column.

pub mod check;
mod check_resource;
pub mod contract;
mod diagnostic;
pub mod error;
pub mod import;
#[cfg(test)]
mod lib_bindings;
pub mod pipeline;
pub mod reflect;

pub use check::{check_pass, storage_format};
pub use error::{BindingError, ShaderError};
pub use import::{Composed, ImportError, ImportErrorKind, Origin, ShaderFile};
pub use pipeline::{PipelineShaders, load_pipeline_shaders};
pub use reflect::{
    BindingKind, FieldType, Member, ReflectedBinding, ReflectedOverride, Shader, TextureDim,
    TextureSample, baseline_capabilities, capabilities,
};
