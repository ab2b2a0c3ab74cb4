//! Minimum distance between points, in the cube and on the torus.

use crate::pointset::PointSet;

/// Smallest Euclidean distance `min_{i≠j} ‖x_i − x_j‖₂` (`f64::INFINITY`
/// for fewer than two points). In 2D a bucket grid of about `N` cells is
/// searched ring by ring around each point (expected `O(N)` for
/// well-spread sets); otherwise brute force over all pairs, `O(N² s)`.
pub fn min_distance(p: &PointSet) -> f64 {
    if p.dim() == 2 && p.len() > 64 {
        return grid_min_distance(p, false);
    }
    min_pair(p, |d| d)
}

/// Smallest distance on the unit torus, where coordinate differences wrap:
/// `min_{i≠j} ( Σ_k min(|x_ik − x_jk|, 1 − |x_ik − x_jk|)² )^{1/2}`. This is
/// the distance that matters for point sets tiled over the image plane and
/// the one unchanged by Cranley–Patterson rotation.
pub fn min_distance_toroidal(p: &PointSet) -> f64 {
    if p.dim() == 2 && p.len() > 64 {
        return grid_min_distance(p, true);
    }
    min_pair(p, |d| d.min(1.0 - d))
}

/// Minimum distance of a 2D set through a `g × g` bucket grid
/// (`g = ⌈√N⌉`): around each point, rings of cells at Chebyshev distance
/// `r = 0, 1, …` are searched until every unsearched cell is farther than
/// the best distance found (cells of ring `r + 1` are at least `r/g` away).
fn grid_min_distance(p: &PointSet, torus: bool) -> f64 {
    let n = p.len();
    let g = ((n as f64).sqrt().ceil() as usize).max(1);
    let cell = |v: f64| ((v * g as f64) as usize).min(g - 1);
    // Counting sort of the points by cell.
    let mut start = vec![0usize; g * g + 1];
    for q in p.iter() {
        start[cell(q[1]) * g + cell(q[0]) + 1] += 1;
    }
    for i in 0..g * g {
        start[i + 1] += start[i];
    }
    let mut fill = start.clone();
    let mut order = vec![0usize; n];
    for (i, q) in p.iter().enumerate() {
        let c = cell(q[1]) * g + cell(q[0]);
        order[fill[c]] = i;
        fill[c] += 1;
    }
    let wrap = |d: f64| if torus { d.min(1.0 - d) } else { d };
    let mut best2 = f64::INFINITY;
    let max_ring = if torus { g / 2 + 1 } else { g };
    for i in 0..n {
        let a = p.point(i);
        let (cx, cy) = (cell(a[0]) as i64, cell(a[1]) as i64);
        for r in 0..=max_ring as i64 {
            for dy in -r..=r {
                for dx in -r..=r {
                    if dx.abs() != r && dy.abs() != r {
                        continue; // inside the ring: already searched
                    }
                    let (mut x, mut y) = (cx + dx, cy + dy);
                    if torus {
                        x = x.rem_euclid(g as i64);
                        y = y.rem_euclid(g as i64);
                    } else if x < 0 || y < 0 || x >= g as i64 || y >= g as i64 {
                        continue;
                    }
                    let c = y as usize * g + x as usize;
                    for &j in &order[start[c]..start[c + 1]] {
                        if j <= i {
                            continue; // each pair once
                        }
                        let b = p.point(j);
                        let (ux, uy) = (wrap((a[0] - b[0]).abs()), wrap((a[1] - b[1]).abs()));
                        best2 = best2.min(ux * ux + uy * uy);
                    }
                }
            }
            let reach = r as f64 / g as f64;
            if reach * reach >= best2 {
                break;
            }
        }
    }
    best2.sqrt()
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
        // The bucket grid agrees with brute force (pairs counted from j > i
        // only, so every pair is still seen from its smaller index).
        for seed in 0..10u64 {
            let pts = crate::reference::random_points(300 + 37 * seed as usize, seed);
            let ps = PointSet::from_2d(&pts).unwrap();
            assert_eq!(grid_min_distance(&ps, false), min_pair(&ps, |d| d));
            assert_eq!(
                grid_min_distance(&ps, true),
                min_pair(&ps, |d| d.min(1.0 - d))
            );
        }
        let g = PointSet::from_2d(&regular_grid(16, 16)).unwrap();
        assert!((min_distance_toroidal(&g) - 1.0 / 16.0).abs() < 1e-15);
        // The hexagonal bound is above what a square grid reaches.
        assert!(max_min_distance_2d(64) > 0.125);
    }
}
