//! Star discrepancy: exact in 2D, bracketing bounds in any dimension.
//!
//! Definition (e.g. Niederreiter, *Random Number Generation and Quasi-Monte
//! Carlo Methods*, SIAM 1992, §2.1):
//! `D*_N = sup_{t ∈ [0,1]^s} | A([0,t))/N − Π_k t_k |`, the supremum over
//! all boxes anchored at the origin of the local discrepancy.

use crate::error::{Result, invalid};
use crate::pointset::PointSet;

/// Exact star discrepancy of a 2D point set, in `O(N²)` time and `O(N)`
/// memory.
///
/// The supremum is attained (as a limit) at boxes whose upper corner lies on
/// the grid `Γ = ({x_i} ∪ {1}) × ({y_i} ∪ {1})` of point coordinates
/// (Niederreiter 1972, "Discrepancy and convex programming"): for a grid
/// corner `(a, b)` the candidates are
/// `ab − #{x < a, y < b}/N` (open box, too few points) and
/// `#{x ≤ a, y ≤ b}/N − ab` (closed box, too many points).
/// Both counts are obtained for all `b` at once by a prefix sum over the
/// rank of `y`, one sweep per `a`.
pub fn star_discrepancy_2d(points: &[[f64; 2]]) -> f64 {
    let n = points.len();
    if n == 0 {
        return 0.0;
    }
    let nf = n as f64;
    // Distinct coordinate values plus 1, sorted.
    let grid = |k: usize| {
        let mut v: Vec<f64> = points.iter().map(|p| p[k]).chain([1.0]).collect();
        v.sort_by(f64::total_cmp);
        v.dedup();
        v
    };
    let xs = grid(0);
    let ys = grid(1);
    let rank = |v: &[f64], t: f64| v.partition_point(|&u| u < t);
    // Points sorted by x, with their y rank.
    let mut pts: Vec<(f64, usize)> = points.iter().map(|p| (p[0], rank(&ys, p[1]))).collect();
    pts.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut hist_open = vec![0u32; ys.len()]; // points with x < a, by y rank
    let mut hist_closed = vec![0u32; ys.len()]; // points with x ≤ a, by y rank
    let (mut lo, mut hi) = (0usize, 0usize);
    let mut best = 0.0f64;
    for &a in &xs {
        while lo < n && pts[lo].0 < a {
            hist_open[pts[lo].1] += 1;
            lo += 1;
        }
        while hi < n && pts[hi].0 <= a {
            hist_closed[pts[hi].1] += 1;
            hi += 1;
        }
        let (mut open, mut closed) = (0u32, 0u32);
        for (r, &b) in ys.iter().enumerate() {
            // #{y < b} = sum of ranks < r; #{y ≤ b} adds rank r.
            let open_count = open;
            closed += hist_closed[r];
            open += hist_open[r];
            best = best.max(a * b - open_count as f64 / nf);
            best = best.max(closed as f64 / nf - a * b);
        }
    }
    best
}

/// Exact star discrepancy of a 1D point set (Niederreiter 1992, Thm. 2.6):
/// with the points sorted, `x_(1) ≤ … ≤ x_(N)`,
/// `D*_N = 1/(2N) + max_i | x_(i) − (2i − 1)/(2N) |`.
pub fn star_discrepancy_1d(points: &[f64]) -> f64 {
    if points.is_empty() {
        return 0.0;
    }
    let mut x = points.to_vec();
    x.sort_by(f64::total_cmp);
    let n = x.len() as f64;
    let m = x
        .iter()
        .enumerate()
        .map(|(i, &v)| (v - (2 * i + 1) as f64 / (2.0 * n)).abs())
        .fold(0.0, f64::max);
    1.0 / (2.0 * n) + m
}

/// Lower and upper bounds on the star discrepancy.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StarBounds {
    /// A value of the local discrepancy actually attained: `lower ≤ D*_N`.
    pub lower: f64,
    /// A proven bound: `D*_N ≤ upper`.
    pub upper: f64,
    /// Grid cells per axis used by the bracketing.
    pub cells: u32,
}

/// Bounds on the star discrepancy of points in any dimension `s`, from a
/// grid of `m` cells per axis (`m^s` corners, at most 2²⁴).
///
/// Upper bound (bracketing, as in Thiémard, "An algorithm to compute bounds
/// for the star discrepancy", *J. Complexity* 17 (2001), here with the
/// simplest, uniform grid): every `t` lies in a grid cell `[a, b]` (`a`, `b`
/// neighbouring corners), and monotonicity of the count and the volume gives
/// `A(a)/N − vol(b) ≤ A(t)/N − vol(t) ≤ A(b)/N − vol(a)`, so
/// `D*_N ≤ max over cells of max(A(b)/N − vol(a), vol(b) − A(a)/N)`;
/// the gap to the truth is at most `vol(b) − vol(a) ≤ s/m`.
/// Lower bound: the largest `|A(t)/N − vol(t)|` at the grid corners and, for
/// N ≤ 4096, at the boxes `[0, x_i]` and `[0, x_i)` of every point.
pub fn star_discrepancy_bounds(p: &PointSet, m: u32) -> Result<StarBounds> {
    let s = p.dim();
    if m == 0 {
        return Err(invalid("the grid needs at least one cell per axis"));
    }
    let corners_per_axis = m as usize + 1;
    let total = (corners_per_axis as f64).powi(s as i32);
    if total > (1u64 << 24) as f64 {
        return Err(invalid(format!(
            "{} corners in dimension {s} are too many; use fewer cells than {m}",
            total as u64
        )));
    }
    let total = total as usize;
    let n = p.len() as f64;
    if p.is_empty() {
        return Ok(StarBounds {
            lower: 0.0,
            upper: 0.0,
            cells: m,
        });
    }
    // A point with a coordinate 1 lies in no box [0, t), t ≤ 1: refuse it
    // rather than miscount it.
    if p.iter().any(|x| x.iter().any(|&u| u >= 1.0)) {
        return Err(invalid(
            "star-discrepancy bounds need points in [0,1)^s (a coordinate equals 1)",
        ));
    }
    // count[c] for corner index vector c: points with floor(x_k m) < c_k for all k,
    // i.e. points strictly inside [0, c/m). Histogram by cell, then prefix sums.
    let mut count = vec![0f64; total];
    for x in p.iter() {
        let mut idx = 0usize;
        for k in (0..s).rev() {
            let cell = ((x[k] * m as f64).floor() as usize).min(m as usize - 1);
            idx = idx * corners_per_axis + cell + 1;
        }
        count[idx] += 1.0;
    }
    let mut stride = 1usize;
    for _ in 0..s {
        for i in 0..total {
            if (i / stride) % corners_per_axis > 0 {
                count[i] += count[i - stride];
            }
        }
        stride *= corners_per_axis;
    }
    let mut lower = 0.0f64;
    let mut upper = 0.0f64;
    let mut c = vec![0usize; s];
    for i in 0..total {
        // Decode corner i.
        let mut r = i;
        for ck in c.iter_mut() {
            *ck = r % corners_per_axis;
            r /= corners_per_axis;
        }
        let vol_b: f64 = c.iter().map(|&ck| ck as f64 / m as f64).product();
        let ab = count[i] / n;
        lower = lower.max((ab - vol_b).abs());
        if c.iter().all(|&ck| ck > 0) {
            let vol_a: f64 = c.iter().map(|&ck| (ck - 1) as f64 / m as f64).product();
            let mut ia = 0usize;
            let mut w = 1usize;
            for &ck in c.iter() {
                ia += (ck - 1) * w;
                w *= corners_per_axis;
            }
            let aa = count[ia] / n;
            upper = upper.max(ab - vol_a).max(vol_b - aa);
        }
    }
    // Boxes at the points themselves: [0, x_i] closed (count ≤) and open
    // (O(N² s), so only for N ≤ 4096).
    for x in p.iter().take(if p.len() <= 4096 { p.len() } else { 0 }) {
        let vol: f64 = x.iter().product();
        let closed = p
            .iter()
            .filter(|y| y.iter().zip(x).all(|(u, v)| u <= v))
            .count() as f64;
        let open = p
            .iter()
            .filter(|y| y.iter().zip(x).all(|(u, v)| u < v))
            .count() as f64;
        lower = lower.max(closed / n - vol).max(vol - open / n);
    }
    Ok(StarBounds {
        lower,
        upper: upper.max(lower),
        cells: m,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reference::{hammersley_2d, random_points};

    /// O(N³) reference: evaluate every grid corner by counting directly.
    fn cubic(points: &[[f64; 2]]) -> f64 {
        let n = points.len() as f64;
        let mut xs: Vec<f64> = points.iter().map(|p| p[0]).chain([1.0]).collect();
        let mut ys: Vec<f64> = points.iter().map(|p| p[1]).chain([1.0]).collect();
        xs.sort_by(f64::total_cmp);
        ys.sort_by(f64::total_cmp);
        let mut best = 0.0f64;
        for &a in &xs {
            for &b in &ys {
                let open = points.iter().filter(|p| p[0] < a && p[1] < b).count() as f64;
                let closed = points.iter().filter(|p| p[0] <= a && p[1] <= b).count() as f64;
                best = best.max(a * b - open / n).max(closed / n - a * b);
            }
        }
        best
    }

    #[test]
    fn one_dimensional_formula() {
        // Midpoints (2i−1)/(2N) are optimal: D* = 1/(2N).
        let mid: Vec<f64> = (0..8).map(|i| (2 * i + 1) as f64 / 16.0).collect();
        assert!((star_discrepancy_1d(&mid) - 1.0 / 16.0).abs() < 1e-15);
        // One point x: D* = max(x, 1 − x).
        assert!((star_discrepancy_1d(&[0.3]) - 0.7).abs() < 1e-15);
        // Random points: the exact value lies within the grid bounds.
        let x: Vec<f64> = crate::reference::random_points(40, 3)
            .iter()
            .map(|p| p[0])
            .collect();
        let b = star_discrepancy_bounds(&PointSet::new(1, x.clone()).unwrap(), 4096).unwrap();
        let d = star_discrepancy_1d(&x);
        assert!(b.lower <= d + 1e-15 && d <= b.upper + 1e-15);
    }

    #[test]
    fn single_point_known_value() {
        // One point (x, y): boxes missing it reach area max(x, y); boxes
        // holding it have area down to xy, so D* = max(x, y, 1 − xy).
        for (x, y) in [(0.3, 0.6), (0.9, 0.8), (0.5, 0.5), (0.0, 0.0), (0.99, 0.2)] {
            let d = star_discrepancy_2d(&[[x, y]]);
            let e = f64::max(f64::max(x, y), 1.0 - x * y);
            assert!((d - e).abs() < 1e-15, "({x},{y}): {d} vs {e}");
        }
    }

    #[test]
    fn sweep_matches_cubic_reference() {
        for seed in 0..20u64 {
            let pts = random_points(1 + seed as usize * 3, seed);
            assert!((star_discrepancy_2d(&pts) - cubic(&pts)).abs() < 1e-15);
        }
        let h = hammersley_2d(5);
        assert!((star_discrepancy_2d(&h) - cubic(&h)).abs() < 1e-15);
    }

    #[test]
    fn halton_ten_points_within_published_bounds() {
        // DISCRBOUND (Thiémard's algorithm, J. Burkardt's output file
        // halton_02_00010_output.txt): for the first 10 Halton points in bases
        // 2 and 3, 0.266667 ≤ D* ≤ 0.267443.
        let pts: Vec<[f64; 2]> = (0..10u64)
            .map(|i| {
                [
                    crate::reference::radical_inverse(2, i),
                    crate::reference::radical_inverse(3, i),
                ]
            })
            .collect();
        let d = star_discrepancy_2d(&pts);
        assert!((0.266_666..=0.267_443).contains(&d), "{d}");
    }

    #[test]
    fn hammersley_star_closed_form() {
        // De Clerck, "A method for exact calculation of the star-discrepancy
        // of plane sets applied to the sequences of Hammersley", Monatsh. Math.
        // 101 (1986) 261–278, as restated by Kritzer (J. Théor. Nombres
        // Bordeaux 18 (2006) 203–221): for the 2D Hammersley set in base 2 with
        // N = 2^m points, N D*_N = m/3 + 13/9 − (−1)^m (4/9) 2^{−m}, m ≥ 2.
        // (m = 1: the points (0,0), (½,½) give N D* = 3/2 directly.)
        for m in 2..=12u32 {
            let n = (1u64 << m) as f64;
            let d = star_discrepancy_2d(&hammersley_2d(m));
            let sign = if m % 2 == 0 { 1.0 } else { -1.0 };
            let formula = m as f64 / 3.0 + 13.0 / 9.0 - sign * 4.0 / 9.0 / n;
            assert!(
                (n * d - formula).abs() < 1e-10,
                "m={m}: {} vs {formula}",
                n * d
            );
        }
        assert!((2.0 * star_discrepancy_2d(&hammersley_2d(1)) - 1.5).abs() < 1e-15);
    }

    #[test]
    fn bounds_bracket_the_exact_value() {
        for seed in 0..5u64 {
            let pts = random_points(50, 77 + seed);
            let exact = star_discrepancy_2d(&pts);
            let b = star_discrepancy_bounds(&PointSet::from_2d(&pts).unwrap(), 256).unwrap();
            assert!(
                b.lower <= exact + 1e-15 && exact <= b.upper + 1e-15,
                "{b:?} {exact}"
            );
            assert!(b.upper - b.lower <= 2.0 / 256.0 + 1e-12);
        }
        // 3D: one point at the origin. Boxes [0,t) never hold it unless
        // t > 0 in every axis; D* = 1 (t → 0⁺ holds it with volume → 0).
        let p = PointSet::new(3, vec![0.0, 0.0, 0.0]).unwrap();
        let b = star_discrepancy_bounds(&p, 16).unwrap();
        assert!(b.upper >= 1.0 - 1e-12 && b.lower >= 1.0 - 3.0 / 16.0);
    }
}
