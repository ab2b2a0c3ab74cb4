//! OBJ reader (to be completed).
use std::path::Path;

use super::{MeshData, MeshError};

/// Reads an OBJ file into a triangle mesh.
pub fn read_obj(path: &Path) -> Result<MeshData, MeshError> {
    Err(MeshError::format(
        path,
        "OBJ reading is not implemented yet",
    ))
}
