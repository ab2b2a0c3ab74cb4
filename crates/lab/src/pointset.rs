//! A plain point set in the unit cube, the input of every metric.

use crate::error::{LabError, Result, invalid};

/// `n` points of dimension `dim`, stored point after point in `f64`.
///
/// Metrics are defined on `[0, 1]^dim`; [`PointSet::new`] and
/// [`PointSet::from_2d`] check that every coordinate lies there.
#[derive(Clone, Debug, PartialEq)]
pub struct PointSet {
    dim: usize,
    coords: Vec<f64>,
}

impl PointSet {
    /// A point set from flat coordinates (`coords.len()` must be a multiple
    /// of `dim`, every coordinate in `[0, 1]`).
    pub fn new(dim: usize, coords: Vec<f64>) -> Result<Self> {
        if dim == 0 {
            return Err(invalid("a point set needs at least one dimension"));
        }
        if coords.len() % dim != 0 {
            return Err(invalid(format!(
                "{} coordinates do not form points of dimension {dim}",
                coords.len()
            )));
        }
        for (k, &v) in coords.iter().enumerate() {
            if !(0.0..=1.0).contains(&v) {
                return Err(LabError::OutsideUnitCube {
                    index: k / dim,
                    dim: k % dim,
                    value: v,
                });
            }
        }
        Ok(PointSet { dim, coords })
    }

    /// A two-dimensional point set (every coordinate in `[0, 1]`).
    pub fn from_2d(points: &[[f64; 2]]) -> Result<Self> {
        PointSet::new(2, points.iter().flatten().copied().collect())
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.coords.len() / self.dim
    }

    /// True when there are no points.
    pub fn is_empty(&self) -> bool {
        self.coords.is_empty()
    }

    /// Dimension of every point.
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// The coordinates of point `i`.
    pub fn point(&self, i: usize) -> &[f64] {
        &self.coords[i * self.dim..(i + 1) * self.dim]
    }

    /// Iterates over the points.
    pub fn iter(&self) -> impl Iterator<Item = &[f64]> {
        self.coords.chunks_exact(self.dim)
    }

    /// Coordinate `k` of every point.
    pub fn column(&self, k: usize) -> impl Iterator<Item = f64> + '_ {
        self.iter().map(move |p| p[k])
    }

    /// The points as 2D pairs; an error unless `dim == 2`.
    pub fn to_2d(&self) -> Result<Vec<[f64; 2]>> {
        if self.dim != 2 {
            return Err(invalid(format!(
                "expected a 2D point set, got dimension {}",
                self.dim
            )));
        }
        Ok(self.iter().map(|p| [p[0], p[1]]).collect())
    }
}
