//! Linear correlation between dimensions of a point set.

use crate::error::{Result, invalid};
use crate::pointset::PointSet;

/// Pearson's sample correlation coefficient of coordinates `i` and `j`:
/// `r = Σ (x_i − x̄_i)(x_j − x̄_j) / √(Σ (x_i − x̄_i)² Σ (x_j − x̄_j)²)`,
/// in `[−1, 1]`; two-pass (means first) for accuracy. Independent uniform
/// coordinates give `r ≈ 0` with standard deviation `≈ 1/√N`; the
/// correlated Halton dimensions of the study give `|r|` near 1. Errors when
/// a coordinate is constant.
pub fn pearson(p: &PointSet, i: usize, j: usize) -> Result<f64> {
    if i >= p.dim() || j >= p.dim() {
        return Err(invalid(format!(
            "dimensions {i}, {j} out of range for a point set of dimension {}",
            p.dim()
        )));
    }
    let n = p.len() as f64;
    let mi = p.column(i).sum::<f64>() / n;
    let mj = p.column(j).sum::<f64>() / n;
    let (mut sij, mut sii, mut sjj) = (0.0, 0.0, 0.0);
    for x in p.iter() {
        let (a, b) = (x[i] - mi, x[j] - mj);
        sij += a * b;
        sii += a * a;
        sjj += b * b;
    }
    if sii == 0.0 || sjj == 0.0 {
        return Err(invalid(format!(
            "correlation undefined: dimension {} is constant",
            if sii == 0.0 { i } else { j }
        )));
    }
    Ok(sij / (sii * sjj).sqrt())
}

/// The matrix of [`pearson`] coefficients between all dimensions
/// (`NaN` where a dimension is constant).
pub fn correlation_matrix(p: &PointSet) -> Vec<Vec<f64>> {
    (0..p.dim())
        .map(|i| {
            (0..p.dim())
                .map(|j| pearson(p, i, j).unwrap_or(f64::NAN))
                .collect()
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_linear_relations() {
        let pts: Vec<f64> = (0..10)
            .flat_map(|i| {
                let x = i as f64 / 10.0;
                [x, 0.9 - x, 0.5 * x + 0.1]
            })
            .collect();
        let p = PointSet::new(3, pts).unwrap();
        assert!((pearson(&p, 0, 1).unwrap() + 1.0).abs() < 1e-14);
        assert!((pearson(&p, 0, 2).unwrap() - 1.0).abs() < 1e-14);
        let m = correlation_matrix(&p);
        assert!((m[1][2] + 1.0).abs() < 1e-14 && (m[2][2] - 1.0).abs() < 1e-14);
        let c = PointSet::new(2, vec![0.5, 0.1, 0.5, 0.2]).unwrap();
        assert_eq!(
            pearson(&c, 0, 1).unwrap_err().to_string(),
            "correlation undefined: dimension 0 is constant"
        );
        // Symmetric quadratic relation: zero linear correlation.
        let q: Vec<f64> = (-5..=5)
            .flat_map(|i| {
                let x = 0.5 + i as f64 / 10.0;
                [x, (x - 0.5) * (x - 0.5) * 4.0]
            })
            .collect();
        assert!(pearson(&PointSet::new(2, q).unwrap(), 0, 1).unwrap().abs() < 1e-14);
    }
}
