//! Minimum distance between points, in the cube and on the torus.

use crate::pointset::PointSet;

/// Smallest Euclidean distance `min_{i≠j} ‖x_i − x_j‖₂` (`f64::INFINITY`
/// for fewer than two points). Brute force over all pairs, `O(N² s)`.
pub fn min_distance(p: &PointSet) -> f64 {
    min_pair(p, |d| d)
}

/// Smallest distance on the unit torus, where coordinate differences wrap:
/// `min_{i≠j} ( Σ_k min(|x_ik − x_jk|, 1 − |x_ik − x_jk|)² )^{1/2}`. This is
/// the distance that matters for point sets tiled over the image plane and
/// the one unchanged by Cranley–Patterson rotation.
pub fn min_distance_toroidal(p: &PointSet) -> f64 {
    min_pair(p, |d| d.min(1.0 - d))
}

fn min_pair(p: &PointSet, wrap: impl Fn(f64) -> f64) -> f64 {
    let mut best = f64::INFINITY;
    for i in 0..p.len() {
        let a = p.point(i);
        for j in i + 1..p.len() {
            let b = p.point(j);
            let mut d2 = 0.0;
            for k in 0..a.len() {
                let d = wrap((a[k] - b[k]).abs());
                d2 += d * d;
            }
            best = best.min(d2);
        }
    }
    best.sqrt()
}

/// The largest possible minimum distance of `n` points on the 2D unit
/// torus, approached by the hexagonal lattice: `√(2 / (√3 n))`. Dividing a
/// measured toroidal minimum distance by it gives the "relative radius" of
/// Lagae & Dutré ("A comparison of methods for generating Poisson disk
/// distributions", *Computer Graphics Forum* 27 (2008)).
pub fn max_min_distance_2d(n: usize) -> f64 {
    (2.0 / (3f64.sqrt() * n as f64)).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reference::regular_grid;

    #[test]
    fn grid_distances() {
        let g = PointSet::from_2d(&regular_grid(8, 4)).unwrap();
        assert!((min_distance(&g) - 0.125).abs() < 1e-15);
        assert!((min_distance_toroidal(&g) - 0.125).abs() < 1e-15);
        // Two points near opposite edges: far in the cube, close on the torus.
        let p = PointSet::from_2d(&[[0.01, 0.5], [0.99, 0.5]]).unwrap();
        assert!((min_distance(&p) - 0.98).abs() < 1e-12);
        assert!((min_distance_toroidal(&p) - 0.02).abs() < 1e-12);
        assert_eq!(
            min_distance(&PointSet::from_2d(&[[0.5, 0.5]]).unwrap()),
            f64::INFINITY
        );
        // The hexagonal bound is above what a square grid reaches.
        assert!(max_min_distance_2d(64) > 0.125);
    }
}
