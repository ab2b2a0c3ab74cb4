//! NURBS patches (to be completed).
use super::{MeshData, MeshError};

/// A NURBS patch as read from the scene.
#[derive(Clone, Debug, PartialEq)]
pub struct NurbsPatch {
    /// Control points in u.
    pub nu: usize,
    /// Control points in v.
    pub nv: usize,
    /// Order in u.
    pub uorder: usize,
    /// Order in v.
    pub vorder: usize,
    /// Knots in u (`nu + uorder`).
    pub uknots: Vec<f64>,
    /// Knots in v (`nv + vorder`).
    pub vknots: Vec<f64>,
    /// Parameter range in u.
    pub u_range: [f64; 2],
    /// Parameter range in v.
    pub v_range: [f64; 2],
    /// Homogeneous control points (x, y, z, w), u fastest.
    pub points: Vec<[f64; 4]>,
}

/// Tessellates the patch into triangles.
pub fn tessellate(_patch: &NurbsPatch) -> Result<MeshData, MeshError> {
    Err(MeshError::Invalid("nurbs is not implemented yet".into()))
}
