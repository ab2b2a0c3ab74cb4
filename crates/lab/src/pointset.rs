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

    /// Reads the named `columns` of a CSV text with a header line (such as
    /// [`crate::points::PointTable::to_csv`] writes: `d7`, `d8`, `d5[3]`, …)
    /// as a point set of dimension `columns.len()`. Fields are split at
    /// commas (no quoting); blank lines are skipped. Values are parsed as
    /// `f64`; for a table of `f32` samples, casting a coordinate back to
    /// `f32` recovers the sampler's exact value.
    pub fn from_csv(text: &str, columns: &[&str]) -> Result<Self> {
        let mut lines = text.lines().filter(|l| !l.trim().is_empty());
        let header: Vec<&str> = lines
            .next()
            .ok_or_else(|| invalid("CSV: no header line"))?
            .split(',')
            .map(str::trim)
            .collect();
        let idx: Vec<usize> = columns
            .iter()
            .map(|c| {
                header.iter().position(|h| h == c).ok_or_else(|| {
                    invalid(format!(
                        "CSV: no column \"{c}\" (columns: {})",
                        header.join(", ")
                    ))
                })
            })
            .collect::<Result<_>>()?;
        let mut coords = Vec::new();
        for (n, line) in lines.enumerate() {
            let f: Vec<&str> = line.split(',').map(str::trim).collect();
            for &k in &idx {
                let v = f.get(k).ok_or_else(|| {
                    invalid(format!("CSV line {}: only {} fields", n + 2, f.len()))
                })?;
                coords.push(v.parse::<f64>().map_err(|_| {
                    invalid(format!(
                        "CSV line {}: \"{v}\" in column {} is not a number",
                        n + 2,
                        header[k]
                    ))
                })?);
            }
        }
        PointSet::new(columns.len().max(1), coords)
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_columns_are_read_by_name() {
        let csv = "pixel_x,pixel_y,sample,d0,d1\n0,0,0,0.25,0.5\n\n0,0,1,0.75,0.125\n";
        let p = PointSet::from_csv(csv, &["d1", "d0"]).unwrap();
        assert_eq!(p.to_2d().unwrap(), vec![[0.5, 0.25], [0.125, 0.75]]);
        assert!(
            PointSet::from_csv(csv, &["d2"])
                .unwrap_err()
                .to_string()
                .contains("no column \"d2\"")
        );
        assert_eq!(
            PointSet::from_csv("a\nx\n", &["a"])
                .unwrap_err()
                .to_string(),
            "CSV line 2: \"x\" in column a is not a number"
        );
        // Raster coordinates are outside the unit cube.
        assert!(matches!(
            PointSet::from_csv("a\n3.5\n", &["a"]),
            Err(LabError::OutsideUnitCube {
                index: 0,
                dim: 0,
                ..
            })
        ));
    }
}
