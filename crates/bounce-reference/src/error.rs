//! The one error type of the crate: every failure is a malformed input, named precisely enough that
//! the caller can see which image or parameter to fix.

use thiserror::Error;

/// Why the reference refused its inputs.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ReferenceError {
    /// An image's `data` does not hold `width * height` texels.
    #[error("{image}: {width}x{height} needs {expected} texels, but its data holds {actual}")]
    DataLength {
        image: &'static str,
        width: u32,
        height: u32,
        expected: usize,
        actual: usize,
    },
    /// Two images that must cover the same texels have different sizes.
    #[error("{image} is {width}x{height}, but {other} is {other_width}x{other_height}")]
    SizeMismatch {
        image: &'static str,
        width: u32,
        height: u32,
        other: &'static str,
        other_width: u32,
        other_height: u32,
    },
    /// A pixel mask whose length is not the image's pixel count.
    #[error("the mask has {actual} entries, but the image has {expected} pixels")]
    MaskLength { expected: usize, actual: usize },
    /// A mean over a mask that selects nothing is undefined.
    #[error("the mask selects no pixel")]
    EmptyMask,
    /// A sampler name that [`crate::Sampler::from_name`] does not know.
    #[error("unknown sampler {name:?}; known samplers: {known}")]
    UnknownSampler { name: String, known: String },
    /// A vector input (a position, a normal, an extent) that is unusable.
    #[error("invalid {name}: {reason}")]
    InvalidVector {
        name: &'static str,
        reason: &'static str,
    },
    /// An integrand that produced NaN or infinity somewhere.
    #[error("the integral is not finite (the integrand is NaN or infinite somewhere)")]
    NonFiniteIntegral,
    /// Adaptive quadrature ran out of its evaluation budget before reaching its tolerance.
    #[error(
        "the quadrature did not converge: error estimate {error_estimate:e} above the tolerance \
         {tolerance:e} after {evaluations} evaluations"
    )]
    NotConverged {
        evaluations: usize,
        error_estimate: f64,
        tolerance: f64,
    },
    /// A parameter outside the range where the computation means anything.
    #[error("invalid {name} = {value}: {reason}")]
    InvalidParameter {
        name: &'static str,
        value: f64,
        reason: &'static str,
    },
    /// An index list whose length is not a multiple of 3 (whole triangles).
    #[error("a triangle list needs a multiple of 3 indices, but has {count}")]
    IndexCount { count: usize },
    /// A triangle corner that names a vertex past the end of the vertex list.
    #[error("index {index} (corner {corner}) is past the {vertex_count} vertices")]
    IndexOutOfRange {
        corner: usize,
        index: u32,
        vertex_count: usize,
    },
}
