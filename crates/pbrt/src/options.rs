//! Reader options and the result type.

use std::path::PathBuf;

use nyquist_scene::SceneDescription;

use crate::error::Warning;
use crate::version::{PbrtVersion, VersionReason};

/// How to read a scene file, with the limits that bound the memory a hostile
/// file can make the reader use.
#[derive(Clone, Debug)]
pub struct ParseOptions {
    /// Read the file as this pbrt version; `None` = decide from the path and
    /// syntax (see [`crate::version`]).
    pub version: Option<PbrtVersion>,
    /// Longest single token (string, number or word) in bytes.
    pub max_token_bytes: usize,
    /// Largest scene file (each file, main or included) in bytes.
    pub max_file_bytes: u64,
    /// Deepest chain of `Include`s.
    pub max_include_depth: usize,
    /// Deepest nesting of `AttributeBegin`/`TransformBegin`/`ObjectBegin`.
    pub max_nesting: usize,
}

impl Default for ParseOptions {
    fn default() -> Self {
        ParseOptions {
            version: None,
            max_token_bytes: 1 << 20,
            max_file_bytes: 1 << 30,
            max_include_depth: 64,
            max_nesting: 10_000,
        }
    }
}

/// A scene read from pbrt files.
#[derive(Clone, Debug)]
pub struct ParsedScene {
    /// The scene, with the version's defaults filled in where the file was
    /// silent. `scene.warnings` holds the rendered warnings.
    pub scene: SceneDescription,
    /// The pbrt version the file was read as.
    pub version: PbrtVersion,
    /// Why that version was chosen.
    pub version_reason: VersionReason,
    /// The warnings, with their locations.
    pub warnings: Vec<Warning>,
    /// Every file read, main file first.
    pub files: Vec<PathBuf>,
}

impl ParsedScene {
    /// One line saying which version was used and why, e.g.
    /// `read as pbrt-v1: the file is under a folder named pbrt-v1`.
    pub fn version_note(&self) -> String {
        format!("read as {}: {}", self.version, self.version_reason)
    }
}
