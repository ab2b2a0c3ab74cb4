//! L2-type discrepancies by their closed-form (Warnock-type) expressions.
//!
//! For points `x_0 … x_{N-1}` in `[0,1]^s` every function here returns the
//! discrepancy itself (the square root of the closed form), computed in
//! `f64` by an `O(N² s)` double sum.

use crate::pointset::PointSet;

/// Neumaier's compensated sum: keeps the rounding error of a long sum of
/// terms of one sign near one ulp (the closed forms below subtract sums of
/// order 1 to get results of order 1/N², so plain summation loses digits).
#[derive(Default)]
struct CompensatedSum {
    sum: f64,
    c: f64,
}

impl CompensatedSum {
    fn add(&mut self, v: f64) {
        let t = self.sum + v;
        if self.sum.abs() >= v.abs() {
            self.c += (self.sum - t) + v;
        } else {
            self.c += (v - t) + self.sum;
        }
        self.sum = t;
    }

    fn value(&self) -> f64 {
        self.sum + self.c
    }
}

/// Sum over all ordered pairs `(i, j)` of `Π_k kernel(x_ik, x_jk)`, using the
/// symmetry of the kernel (each unordered pair once, doubled). Rows `i` are
/// summed in parallel, each with its own compensated sum, and the row sums
/// are then added in row order: the result does not depend on the number of
/// threads.
fn pair_sum(p: &PointSet, kernel: impl Fn(f64, f64) -> f64 + Sync) -> f64 {
    use rayon::prelude::*;
    let n = p.len();
    let rows: Vec<(f64, f64)> = (0..n)
        .into_par_iter()
        .map(|i| {
            let a = p.point(i);
            let diag = a.iter().map(|&u| kernel(u, u)).product::<f64>();
            let mut row = CompensatedSum::default();
            for j in i + 1..n {
                let b = p.point(j);
                let mut prod = 1.0;
                for k in 0..a.len() {
                    prod *= kernel(a[k], b[k]);
                }
                row.add(prod);
            }
            (diag, row.value())
        })
        .collect();
    let mut off = CompensatedSum::default();
    let mut diag = CompensatedSum::default();
    for (d, r) in rows {
        diag.add(d);
        off.add(r);
    }
    diag.value() + 2.0 * off.value()
}

fn single_sum(p: &PointSet, f: impl Fn(f64) -> f64) -> f64 {
    let mut s = CompensatedSum::default();
    for x in p.iter() {
        s.add(x.iter().map(|&u| f(u)).product::<f64>());
    }
    s.value()
}

fn finish(sq: f64) -> f64 {
    // Round-off can make a tiny positive square slightly negative.
    sq.max(0.0).sqrt()
}

/// L2-star discrepancy
/// `T_N = ( ∫_{[0,1]^s} ( A([0,t))/N − Π_k t_k )² dt )^{1/2}`, where
/// `A([0,t))` counts the points in the anchored box `[0,t)`.
///
/// Computed with Warnock's formula (T. T. Warnock, "Computational
/// investigations of low-discrepancy point sets", in *Applications of Number
/// Theory to Numerical Analysis*, Academic Press 1972):
/// `T_N² = 3^{-s} − (2^{1-s}/N) Σ_i Π_k (1 − x_ik²)
///        + (1/N²) Σ_i Σ_j Π_k (1 − max(x_ik, x_jk))`.
///
/// For N independent uniform points, `E[T_N²] = (2^{-s} − 3^{-s})/N`.
pub fn l2_star(p: &PointSet) -> f64 {
    let n = p.len() as f64;
    if p.is_empty() {
        return 0.0;
    }
    let s = p.dim() as i32;
    let a = 3f64.powi(-s);
    let b = 2f64.powi(1 - s) / n * single_sum(p, |u| 1.0 - u * u);
    let c = pair_sum(p, |u, v| 1.0 - u.max(v)) / (n * n);
    finish(a - b + c)
}

/// Centered L2 discrepancy of Hickernell (F. J. Hickernell, "A generalized
/// discrepancy and quadrature error bound", *Math. Comp.* 67 (1998) 299–322):
/// `CD² = (13/12)^s − (2/N) Σ_i Π_k (1 + ½|x_ik − ½| − ½|x_ik − ½|²)
///       + (1/N²) Σ_i Σ_j Π_k (1 + ½|x_ik − ½| + ½|x_jk − ½| − ½|x_ik − x_jk|)`.
///
/// It is the L2 norm of the local discrepancy over boxes with one corner at
/// the vertex of the cube nearest to the other corner (and all projections),
/// so it is invariant under the reflections `x_k ↦ 1 − x_k`.
pub fn centered_l2(p: &PointSet) -> f64 {
    let n = p.len() as f64;
    if p.is_empty() {
        return 0.0;
    }
    let s = p.dim() as i32;
    let a = (13.0f64 / 12.0).powi(s);
    let b = 2.0 / n
        * single_sum(p, |u| {
            let d = (u - 0.5).abs();
            1.0 + 0.5 * d - 0.5 * d * d
        });
    let c = pair_sum(p, |u, v| {
        1.0 + 0.5 * (u - 0.5).abs() + 0.5 * (v - 0.5).abs() - 0.5 * (u - v).abs()
    }) / (n * n);
    finish(a - b + c)
}

/// Wrap-around L2 discrepancy of Hickernell (same source as
/// [`centered_l2`]; also F. J. Hickernell, "Lattice rules: how well do they
/// measure up?", 1998):
/// `WD² = −(4/3)^s + (1/N²) Σ_i Σ_j Π_k (3/2 − |x_ik − x_jk| (1 − |x_ik − x_jk|))`.
///
/// It measures boxes on the torus (every box wrapping around the cube), so it
/// is invariant under Cranley–Patterson rotations `x ↦ (x + r) mod 1`.
pub fn wrap_around_l2(p: &PointSet) -> f64 {
    let n = p.len() as f64;
    if p.is_empty() {
        return 0.0;
    }
    let s = p.dim() as i32;
    let c = pair_sum(p, |u, v| {
        let d = (u - v).abs();
        1.5 - d * (1.0 - d)
    }) / (n * n);
    finish(c - (4.0f64 / 3.0).powi(s))
}

/// Symmetric L2 discrepancy of Hickernell (same source as [`centered_l2`]):
/// `SD² = (4/3)^s − (2/N) Σ_i Π_k (1 + 2x_ik − 2x_ik²)
///       + (2^s/N²) Σ_i Σ_j Π_k (1 − |x_ik − x_jk|)`.
pub fn symmetric_l2(p: &PointSet) -> f64 {
    let n = p.len() as f64;
    if p.is_empty() {
        return 0.0;
    }
    let s = p.dim() as i32;
    let a = (4.0f64 / 3.0).powi(s);
    let b = 2.0 / n * single_sum(p, |u| 1.0 + 2.0 * u - 2.0 * u * u);
    let c = 2f64.powi(s) * pair_sum(p, |u, v| 1.0 - (u - v).abs()) / (n * n);
    finish(a - b + c)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reference::{hammersley_2d, random_points};

    /// ∫∫ (A([0,a)×[0,b))/N − ab)² da db, integrated exactly cell by cell
    /// over the grid of point coordinates (A is constant on each cell).
    fn brute_force_l2_star_sq(pts: &[[f64; 2]]) -> f64 {
        let mut xs: Vec<f64> = pts.iter().map(|p| p[0]).chain([0.0, 1.0]).collect();
        let mut ys: Vec<f64> = pts.iter().map(|p| p[1]).chain([0.0, 1.0]).collect();
        xs.sort_by(f64::total_cmp);
        ys.sort_by(f64::total_cmp);
        let n = pts.len() as f64;
        let mut total = 0.0;
        for wx in xs.windows(2) {
            for wy in ys.windows(2) {
                let (a0, a1, b0, b1) = (wx[0], wx[1], wy[0], wy[1]);
                if a1 <= a0 || b1 <= b0 {
                    continue;
                }
                // For a in (a0, a1], b in (b0, b1] the box [0,a)×[0,b) holds
                // the points with x ≤ a0 and y ≤ b0.
                let c = pts.iter().filter(|p| p[0] <= a0 && p[1] <= b0).count() as f64 / n;
                let ia = a1 - a0;
                let ib = b1 - b0;
                let ia2 = (a1 * a1 - a0 * a0) / 2.0;
                let ib2 = (b1 * b1 - b0 * b0) / 2.0;
                let ia3 = (a1.powi(3) - a0.powi(3)) / 3.0;
                let ib3 = (b1.powi(3) - b0.powi(3)) / 3.0;
                total += c * c * ia * ib - 2.0 * c * ia2 * ib2 + ia3 * ib3;
            }
        }
        total
    }

    #[test]
    fn warnock_matches_exact_integration_for_small_sets() {
        for (seed, n) in [(1u64, 1usize), (2, 2), (3, 5), (4, 9), (5, 17)] {
            let pts = random_points(n, seed);
            let w = l2_star(&PointSet::from_2d(&pts).unwrap());
            let b = brute_force_l2_star_sq(&pts).sqrt();
            assert!((w - b).abs() < 1e-12, "n={n}: Warnock {w} vs integral {b}");
        }
    }

    #[test]
    fn single_point_closed_forms() {
        // One point x in 1D: T² = ∫ (1[x<t] − t)² dt = 1/3 − x + x² … check at x = 0.25:
        // ∫_0^x t² dt + ∫_x^1 (1−t)² dt = x³/3 + (1−x)³/3.
        let x: f64 = 0.25;
        let p = PointSet::new(1, vec![x]).unwrap();
        let expect = ((x.powi(3) + (1.0 - x).powi(3)) / 3.0).sqrt();
        assert!((l2_star(&p) - expect).abs() < 1e-15);
        // The origin in s dimensions: A = 1 everywhere, T² = ∫ (1 − Π t)² = 1 − 2^{1−s} + 3^{−s}.
        for s in 1..5 {
            let p = PointSet::new(s, vec![0.0; s]).unwrap();
            let e = (1.0 - 2f64.powi(1 - s as i32) + 3f64.powi(-(s as i32))).sqrt();
            assert!((l2_star(&p) - e).abs() < 1e-14);
        }
    }

    #[test]
    fn hammersley_l2_star_closed_form() {
        // Halton & Zaremba, "The extreme and L2 discrepancies of some plane
        // sets", Monatsh. Math. 73 (1969) 316–328 (restated by Kritzinger,
        // arXiv:1711.06058): for the 2D Hammersley set {(i/N, φ₂(i))}, N = 2^m,
        // N² T_N² = m²/64 + 29m/192 + 3/8 − m/(16N) + 1/(4N) − 1/(72N²).
        for m in 1..=12u32 {
            let n = (1u64 << m) as f64;
            let t = l2_star(&PointSet::from_2d(&hammersley_2d(m)).unwrap());
            let mf = m as f64;
            let formula = mf * mf / 64.0 + 29.0 * mf / 192.0 + 3.0 / 8.0 - mf / (16.0 * n)
                + 1.0 / (4.0 * n)
                - 1.0 / (72.0 * n * n);
            let got = n * n * t * t;
            assert!(
                (got - formula).abs() < 1e-10 * formula,
                "m={m}: N²T² = {got}, formula {formula}"
            );
        }
    }

    #[test]
    fn other_l2_discrepancies_closed_forms() {
        // One point at the centre, s = 1: CD² = 13/12 − 2 + 1 = 1/12;
        // WD² = 3/2 − 4/3 = 1/6; SD² = 4/3 − 2·(3/2) + 2 = 1/3.
        let c = PointSet::new(1, vec![0.5]).unwrap();
        assert!((centered_l2(&c).powi(2) - 1.0 / 12.0).abs() < 1e-15);
        assert!((wrap_around_l2(&c).powi(2) - 1.0 / 6.0).abs() < 1e-15);
        assert!((symmetric_l2(&c).powi(2) - 1.0 / 3.0).abs() < 1e-15);
        // Wrap-around discrepancy is invariant under Cranley–Patterson rotation,
        // centred discrepancy under reflection x ↦ 1 − x.
        let h = hammersley_2d(6);
        let w0 = wrap_around_l2(&PointSet::from_2d(&h).unwrap());
        let rot = crate::reference::cranley_patterson(&h, [0.3141, 0.2718]);
        let w1 = wrap_around_l2(&PointSet::from_2d(&rot).unwrap());
        assert!((w0 - w1).abs() < 1e-12);
        let refl: Vec<[f64; 2]> = h.iter().map(|p| [1.0 - p[0], p[1]]).collect();
        let c0 = centered_l2(&PointSet::from_2d(&h).unwrap());
        let c1 = centered_l2(&PointSet::from_2d(&refl).unwrap());
        assert!((c0 - c1).abs() < 1e-12);
        // Random points: E[WD²] = ((3/2)^s − (4/3)^s)/N (the diagonal terms), s = 2.
        let n = 32;
        let mean: f64 = (0..1000)
            .map(|k| {
                wrap_around_l2(&PointSet::from_2d(&random_points(n, 9000 + k)).unwrap()).powi(2)
            })
            .sum::<f64>()
            / 1000.0;
        let e = (2.25 - 16.0 / 9.0) / n as f64;
        assert!((mean - e).abs() / e < 0.05, "{mean} vs {e}");
    }

    #[test]
    fn mean_square_of_random_points_is_5_over_36n() {
        // E[T_N²] = (1/4 − 1/9)/N = 5/(36N) for independent uniform points in 2D.
        let n = 64;
        let sets = 2000;
        let mut sum = 0.0;
        let mut sum2 = 0.0;
        for s in 0..sets {
            let t2 = l2_star(&PointSet::from_2d(&random_points(n, 1000 + s)).unwrap()).powi(2);
            sum += t2;
            sum2 += t2 * t2;
        }
        let mean = sum / sets as f64;
        let sd = ((sum2 / sets as f64 - mean * mean) / sets as f64).sqrt();
        let expect = 5.0 / (36.0 * n as f64);
        assert!(
            (mean - expect).abs() < 4.0 * sd,
            "mean {mean} vs {expect} (standard error {sd})"
        );
        assert!((mean - expect).abs() / expect < 0.05);
    }
}
