//! The lab's error type.

use nyquist_sampling::SamplerError;

/// Everything that can go wrong in the lab: bad requests from the user, a
/// sampler that cannot be created, or a file that cannot be written.
#[derive(Debug, thiserror::Error)]
pub enum LabError {
    /// The sampler registry refused the request.
    #[error(transparent)]
    Sampler(#[from] SamplerError),
    /// An argument is out of range or inconsistent (the message says which).
    #[error("{0}")]
    InvalidArgument(String),
    /// A point lies outside the unit cube a metric is defined on.
    #[error("point {index} has coordinate {value} in dimension {dim}, outside [0, 1]")]
    OutsideUnitCube {
        /// Index of the point.
        index: usize,
        /// Dimension of the offending coordinate.
        dim: usize,
        /// The coordinate.
        value: f64,
    },
    /// Writing a file failed.
    #[error("cannot write {path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The cause.
        source: std::io::Error,
    },
    /// Encoding an image failed.
    #[error("cannot encode {path}: {message}")]
    Image {
        /// The file.
        path: String,
        /// The encoder's message.
        message: String,
    },
}

/// Shorthand for results of the lab.
pub type Result<T> = std::result::Result<T, LabError>;

/// Builds an [`LabError::InvalidArgument`].
pub(crate) fn invalid(msg: impl Into<String>) -> LabError {
    LabError::InvalidArgument(msg.into())
}
