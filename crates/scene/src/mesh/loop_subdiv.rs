//! Loop subdivision (to be completed).
use glam::Vec3;

use super::{MeshData, MeshError};

/// Subdivides the control mesh `levels` times and moves it to the limit surface.
pub fn subdivide(
    _positions: &[Vec3],
    _indices: &[u32],
    _levels: u32,
) -> Result<MeshData, MeshError> {
    Err(MeshError::Invalid(
        "loopsubdiv is not implemented yet".into(),
    ))
}
