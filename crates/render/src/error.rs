//! The renderer's error type.

use std::path::PathBuf;

use nyquist_scene::{ParamError, SourceLoc};

/// Everything that can stop a scene from being built, rendered or written.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    /// A parameter is missing, of the wrong type, out of range or unknown
    /// (the message carries file:line:column).
    #[error("{0}")]
    Param(#[from] ParamError),
    /// The sampler could not be created.
    #[error("{}{message}", loc_prefix(.loc))]
    Sampler {
        /// Where the `Sampler` directive was written.
        loc: Option<SourceLoc>,
        /// The sampler's error.
        message: String,
    },
    /// A resource limit would be exceeded (checked before allocating).
    #[error("{}{message}", loc_prefix(.loc))]
    Limit {
        /// Where the offending directive was written.
        loc: Option<SourceLoc>,
        /// What limit, and how to raise it.
        message: String,
    },
    /// Reading or writing a file failed.
    #[error("{}: {message}", .path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// What went wrong.
        message: String,
    },
    /// Anything else that is wrong with the scene (located where possible).
    #[error("{}{message}", loc_prefix(.loc))]
    Scene {
        /// Where.
        loc: Option<SourceLoc>,
        /// What.
        message: String,
    },
}

fn loc_prefix(loc: &Option<SourceLoc>) -> String {
    loc.as_ref().map(|l| format!("{l}: ")).unwrap_or_default()
}

impl RenderError {
    /// A scene error at `loc`.
    pub fn scene(loc: Option<SourceLoc>, message: impl Into<String>) -> Self {
        RenderError::Scene {
            loc,
            message: message.into(),
        }
    }

    /// An I/O error on `path`.
    pub fn io(path: impl Into<PathBuf>, message: impl std::fmt::Display) -> Self {
        RenderError::Io {
            path: path.into(),
            message: message.to_string(),
        }
    }
}

/// Formats a location as the `file:line:col: ` prefix of warnings.
pub(crate) fn warn_at(loc: &Option<SourceLoc>, message: impl std::fmt::Display) -> String {
    format!("{}{message}", loc_prefix(loc))
}
