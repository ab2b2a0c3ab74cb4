//! PLY reader (to be completed).
use std::path::Path;

use super::{MeshData, MeshError};

/// Reads a PLY file into a triangle mesh.
pub fn read_ply(path: &Path) -> Result<MeshData, MeshError> {
    Err(MeshError::format(
        path,
        "PLY reading is not implemented yet",
    ))
}
