//! Mesh sources: plain object-space triangle data ([`MeshData`]) read from
//! PLY and OBJ files, made by Loop subdivision or by tessellating NURBS.

pub mod loop_subdiv;
pub mod nurbs;
pub mod obj;
pub mod ply;

use std::path::{Path, PathBuf};

use glam::Vec3;

/// An indexed triangle mesh in object space, as read or generated.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MeshData {
    /// Vertex positions.
    pub positions: Vec<Vec3>,
    /// Optional per-vertex shading normals.
    pub normals: Option<Vec<Vec3>>,
    /// Optional per-vertex tangents (pbrt's `S`).
    pub tangents: Option<Vec<Vec3>>,
    /// Optional per-vertex (u, v).
    pub uvs: Option<Vec<[f32; 2]>>,
    /// Three vertex indices per triangle.
    pub indices: Vec<u32>,
}

impl MeshData {
    /// Number of triangles.
    pub fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }

    /// Checks that the arrays are consistent: indices a multiple of three
    /// and in range, per-vertex arrays as long as `positions`, finite values.
    pub fn validate(&self) -> Result<(), MeshError> {
        if self.indices.len() % 3 != 0 {
            return Err(MeshError::Invalid(format!(
                "{} vertex indices is not a multiple of 3",
                self.indices.len()
            )));
        }
        let n = self.positions.len();
        if let Some((i, &v)) = self
            .indices
            .iter()
            .enumerate()
            .find(|&(_, &v)| v as usize >= n)
        {
            return Err(MeshError::Invalid(format!(
                "vertex index {v} (entry {i}) is out of range: the mesh has {n} vertices"
            )));
        }
        for (what, len) in [
            ("normals", self.normals.as_ref().map(|v| v.len())),
            ("tangents", self.tangents.as_ref().map(|v| v.len())),
            ("uvs", self.uvs.as_ref().map(|v| v.len())),
        ] {
            if let Some(len) = len
                && len != n
            {
                return Err(MeshError::Invalid(format!(
                    "{len} {what} for {n} vertices (need one per vertex)"
                )));
            }
        }
        if let Some(i) = self.positions.iter().position(|p| !p.is_finite()) {
            return Err(MeshError::Invalid(format!(
                "vertex {i} has a non-finite position"
            )));
        }
        Ok(())
    }
}

/// Why a mesh could not be read or built.
#[derive(Debug, thiserror::Error)]
pub enum MeshError {
    /// The file could not be opened or read.
    #[error("cannot read {}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The system error.
        source: std::io::Error,
    },
    /// The file's content is malformed.
    #[error("{}: {message}", path.display())]
    Format {
        /// The file.
        path: PathBuf,
        /// What is wrong, and where.
        message: String,
    },
    /// The mesh data are inconsistent.
    #[error("{0}")]
    Invalid(String),
    /// A limit would be exceeded.
    #[error("{0}")]
    TooLarge(String),
}

impl MeshError {
    pub(crate) fn format(path: &Path, message: impl Into<String>) -> Self {
        MeshError::Format {
            path: path.to_path_buf(),
            message: message.into(),
        }
    }
}
