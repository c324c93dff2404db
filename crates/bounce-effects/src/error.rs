//! Why an estimate refused its inputs.

use thiserror::Error;

#[derive(Debug, Clone, PartialEq, Error)]
pub enum EffectsError {
    /// A map or the G-buffer is malformed (sizes, parameters).
    #[error(transparent)]
    Reference(#[from] bounce_reference::ReferenceError),
    /// A sample count of 0 estimates nothing.
    #[error("{what}: at least one sample is needed")]
    NoSamples { what: &'static str },
}
