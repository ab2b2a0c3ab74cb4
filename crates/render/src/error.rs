//! The renderer's error type.

use std::path::PathBuf;

use nyquist_scene::{ParamError, SourceLoc};

use crate::film::FilmLimit;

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
    #[error("{}{message}{}", loc_prefix(.loc), limit.map(|l| format!(" (raise {})", l.field())).unwrap_or_default())]
    Limit {
        /// Where the offending directive was written.
        loc: Option<SourceLoc>,
        /// What limit is exceeded (without how to raise it).
        message: String,
        /// Which film limit, if it is one (its field is named by `Display`).
        limit: Option<FilmLimit>,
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

    /// Where in a scene file the error is, if it is located there.
    pub fn location(&self) -> Option<&SourceLoc> {
        match self {
            RenderError::Param(e) => e.loc.as_ref(),
            RenderError::Sampler { loc, .. }
            | RenderError::Limit { loc, .. }
            | RenderError::Scene { loc, .. } => loc.as_ref(),
            RenderError::Io { .. } => None,
        }
    }

    /// What is wrong, without the location prefix (and, for a limit,
    /// without how to raise it): for a front end that shows the location
    /// its own way.
    pub fn message(&self) -> String {
        match self {
            RenderError::Param(e) => e.message.clone(),
            RenderError::Sampler { message, .. }
            | RenderError::Limit { message, .. }
            | RenderError::Scene { message, .. } => message.clone(),
            RenderError::Io { .. } => self.to_string(),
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
