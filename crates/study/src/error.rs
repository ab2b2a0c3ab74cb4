//! The one error type of the study runner.

use std::path::PathBuf;

/// Everything that can go wrong while loading, running or reporting a study.
#[derive(Debug, thiserror::Error)]
pub enum StudyError {
    /// The study file could not be read.
    #[error("{}: cannot read study file: {source}", path.display())]
    ReadStudy {
        /// The study file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The study file is not valid TOML for the study format (syntax, an
    /// unknown key, a missing key, a wrong type).
    #[error("{}: {message}", path.display())]
    Parse {
        /// The study file.
        path: PathBuf,
        /// The parser's message, which names the offending key and line.
        message: String,
    },
    /// The study file parsed but is inconsistent (e.g. an experiment names a
    /// scene or a sampler label that is not defined).
    #[error("{}: {message}", path.display())]
    Invalid {
        /// The study file.
        path: PathBuf,
        /// What is wrong, naming the key.
        message: String,
    },
    /// A file or folder could not be read or written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file or folder.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// An image file could not be encoded or decoded.
    #[error("{}: {message}", path.display())]
    Image {
        /// The image file.
        path: PathBuf,
        /// What went wrong.
        message: String,
    },
    /// The render backend failed.
    #[error("render of {job} failed: {message}")]
    Render {
        /// A short description of the job.
        job: String,
        /// The backend's message.
        message: String,
    },
    /// A report from the cache alone found jobs missing.
    #[error("{}: {} of the study's {total} render(s) are not in the cache (render the missing shards first):\n  {}", cache.display(), missing.len(), missing.join("\n  "))]
    Incomplete {
        /// The cache folder.
        cache: PathBuf,
        /// How many jobs the study has.
        total: usize,
        /// Each missing job: plan index, key and description.
        missing: Vec<String>,
    },
    /// Two images that must have the same size do not.
    #[error("image size mismatch: {what}: {a:?} vs {b:?}")]
    SizeMismatch {
        /// Which images.
        what: String,
        /// First size (width, height).
        a: (u32, u32),
        /// Second size (width, height).
        b: (u32, u32),
    },
}

impl StudyError {
    /// Wraps an I/O error with the path it concerns.
    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        StudyError::Io {
            path: path.into(),
            source,
        }
    }
}
