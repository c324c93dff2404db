//! GPU errors: each says what the engine was doing when the device refused.

use thiserror::Error;

#[derive(Debug, Clone, Error)]
pub enum GpuError {
    #[error(
        "no GPU adapter found ({reason}); on a machine without a GPU install a software one: \
         Mesa's lavapipe for Vulkan (Debian: mesa-vulkan-drivers) or llvmpipe for OpenGL \
         (Debian: libgl1-mesa-dri and libegl-mesa0)"
    )]
    NoAdapter { reason: String },
    #[error("cannot open the device on {adapter}: {reason}")]
    Device { adapter: String, reason: String },
    /// The backend could not do what validation allowed: most often a shader it cannot translate.
    #[error("the {device} backend failed while {context}: {message}")]
    Internal {
        context: String,
        message: String,
        device: String,
    },
    #[error("GPU validation error while {context}: {message}")]
    Validation { context: String, message: String },
    #[error(
        "texture `{resource}` is {width}x{height}, beyond this device's limit of {limit} texels per side"
    )]
    TooLarge {
        resource: String,
        width: u32,
        height: u32,
        limit: u32,
    },
    /// The device could not allocate memory (a texture of a size the device accepts, but too
    /// large for the memory it has).
    #[error("out of GPU memory while {context}: {message}")]
    OutOfMemory { context: String, message: String },
    /// A texture's format cannot serve a usage the plan gives it on this device; found before
    /// anything is allocated.
    #[error("texture `{resource}` is {format}, which {device} cannot use as a {usage}; {way_out}")]
    UnsupportedFormat {
        resource: String,
        format: String,
        usage: String,
        device: String,
        way_out: String,
    },
    #[error("cannot read back `{resource}`: {reason}")]
    Readback { resource: String, reason: String },
    #[error("the frame's input is not usable: {0}")]
    Input(String),
    #[error(transparent)]
    Host(#[from] crate::host::HostError),
}
