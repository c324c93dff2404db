//! Host passes: kernels the runtime runs on the CPU between GPU passes (`Host(kernel: ..)` in a
//! pipeline). The graph knows a kernel only by its name; this registry turns the name into the
//! code, so a kernel that needs a library (Open Image Denoise) stays out of the graph crate and
//! out of builds without its feature.

mod kernels;
#[cfg(feature = "oidn")]
pub mod oidn;
mod overlap;
mod run;

pub use kernels::{HostImage, HostKernel, HostSettings, kernel, sanitize};
pub(crate) use overlap::{deferrable, overlapping};
pub(crate) use run::{HostInputs, HostStep, begin_host, finish_host, host_slots, prepare_host};

/// Why a host kernel cannot be had or failed.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum HostError {
    #[error("pass `{pass}`: unknown host kernel `{kernel}` (this build has: {known})")]
    Unknown {
        pass: String,
        kernel: String,
        known: String,
    },
    /// The kernel exists but this build or machine lacks what it needs.
    #[error("pass `{pass}`: host kernel `{kernel}` is not available: {reason}")]
    Unavailable {
        pass: String,
        kernel: String,
        reason: String,
    },
    #[error("pass `{pass}`: {reason}")]
    Binding { pass: String, reason: String },
    #[error("host kernel `{kernel}` failed: {reason}")]
    Failed { kernel: String, reason: String },
}
