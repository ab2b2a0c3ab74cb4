//! The (t, m, 2)-net property in base 2.
//!
//! A point set of `N = 2^m` points in `[0,1)²` is a (t, m, 2)-net in base 2
//! when every *elementary interval* of volume `2^{t−m}`,
//! `[a 2^{−k}, (a+1) 2^{−k}) × [b 2^{−(m−t−k)}, (b+1) 2^{−(m−t−k)})` for
//! `0 ≤ k ≤ m − t`, holds exactly `2^t` points (Niederreiter 1992, Def. 4.1).
//! A (0, m, 2)-net has one point in every elementary interval of area `1/N`.

use crate::error::{Result, invalid};

/// An elementary interval `[x 2^{−k}, (x+1) 2^{−k}) × [y 2^{−(m−k)}, …)`
/// and how many points it holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ElementaryInterval {
    /// The split: `2^k` columns and `2^(level − k)` rows.
    pub k: u32,
    /// Column index `x`, `0 ≤ x < 2^k`.
    pub x: u32,
    /// Row index `y`.
    pub y: u32,
    /// Points found in it.
    pub count: u32,
    /// Points it should hold.
    pub expected: u32,
}

fn cell(v: f64, bits: u32) -> u32 {
    // Multiplication by a power of two is exact, so floor is exact.
    ((v * (1u64 << bits) as f64).floor() as u64).min((1u64 << bits) - 1) as u32
}

/// Checks that `points` form a (t, m, 2)-net in base 2 (`N = 2^m` points
/// required). Returns `Ok(None)` when they do, or the first elementary
/// interval (in order of `k`, then `y`, then `x`) with a wrong count.
pub fn check_tnet_base2(points: &[[f64; 2]], t: u32) -> Result<Option<ElementaryInterval>> {
    let n = points.len();
    if n == 0 || !n.is_power_of_two() {
        return Err(invalid(format!("a base-2 net has 2^m points, got {n}")));
    }
    if let Some(p) = points
        .iter()
        .find(|p| !(0.0..1.0).contains(&p[0]) || !(0.0..1.0).contains(&p[1]))
    {
        return Err(invalid(format!(
            "point ({}, {}) is outside [0,1)²",
            p[0], p[1]
        )));
    }
    let m = n.trailing_zeros();
    if t > m {
        return Err(invalid(format!("t = {t} exceeds m = {m}")));
    }
    let level = m - t;
    let mut counts = vec![0u32; 1 << level];
    for k in 0..=level {
        counts.iter_mut().for_each(|c| *c = 0);
        for p in points {
            let x = cell(p[0], k);
            let y = cell(p[1], level - k);
            counts[((y as usize) << k) | x as usize] += 1;
        }
        if let Some(i) = counts.iter().position(|&c| c != 1 << t) {
            return Ok(Some(ElementaryInterval {
                k,
                x: (i & ((1 << k) - 1)) as u32,
                y: (i >> k) as u32,
                count: counts[i],
                expected: 1 << t,
            }));
        }
    }
    Ok(None)
}

/// Checks the (0, m, 2)-net property; see [`check_tnet_base2`].
pub fn check_net_base2(points: &[[f64; 2]]) -> Result<Option<ElementaryInterval>> {
    check_tnet_base2(points, 0)
}

/// The smallest `t` for which `points` (`2^m` of them) form a
/// (t, m, 2)-net in base 2 (always ≤ m).
pub fn t_value_base2(points: &[[f64; 2]]) -> Result<u32> {
    let m = points.len().trailing_zeros();
    for t in 0..=m {
        if check_tnet_base2(points, t)?.is_none() {
            return Ok(t);
        }
    }
    Ok(m)
}

/// Checks the stratification of a jittered pattern: every cell
/// `[x/nx, (x+1)/nx) × [y/ny, (y+1)/ny)` of the `nx × ny` grid must hold
/// exactly `N/(nx·ny)` points (`N` must be a multiple of `nx·ny`). Returns
/// the first cell (row by row) with another count, as `([x, y], count)`.
pub fn check_strata(points: &[[f64; 2]], nx: u32, ny: u32) -> Result<Option<([u32; 2], u32)>> {
    let cells = nx as usize * ny as usize;
    if cells == 0 || points.is_empty() || points.len() % cells != 0 || cells > 1 << 24 {
        return Err(invalid(format!(
            "{} points cannot fill {nx}×{ny} strata equally",
            points.len()
        )));
    }
    let per = (points.len() / cells) as u32;
    let mut counts = vec![0u32; cells];
    for p in points {
        if !(0.0..1.0).contains(&p[0]) || !(0.0..1.0).contains(&p[1]) {
            return Err(invalid(format!(
                "point ({}, {}) is outside [0,1)²",
                p[0], p[1]
            )));
        }
        let x = ((p[0] * nx as f64) as u32).min(nx - 1);
        let y = ((p[1] * ny as f64) as u32).min(ny - 1);
        counts[(y * nx + x) as usize] += 1;
    }
    Ok(counts
        .iter()
        .position(|&c| c != per)
        .map(|i| ([i as u32 % nx, i as u32 / nx], counts[i])))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reference::{hammersley_2d, random_points, regular_grid, sobol_2d};

    #[test]
    fn sobol_and_hammersley_are_0m2_nets() {
        for m in 0..=12 {
            assert_eq!(check_net_base2(&sobol_2d(m)).unwrap(), None, "sobol m={m}");
            assert_eq!(
                check_net_base2(&hammersley_2d(m)).unwrap(),
                None,
                "hammersley m={m}"
            );
        }
    }

    #[test]
    fn strata_check() {
        use crate::reference::jittered;
        assert_eq!(check_strata(&jittered(5, 3, 1), 5, 3).unwrap(), None);
        assert_eq!(check_strata(&jittered(4, 4, 1), 2, 2).unwrap(), None);
        let mut p = jittered(4, 4, 2);
        p[0] = [0.9, 0.9];
        assert_eq!(check_strata(&p, 4, 4).unwrap(), Some(([0, 0], 0)));
        assert_eq!(
            check_strata(&p, 3, 3).unwrap_err().to_string(),
            "16 points cannot fill 3×3 strata equally"
        );
    }

    #[test]
    fn perturbed_net_is_rejected_with_the_violating_interval() {
        let mut pts = sobol_2d(6);
        // Point 1 is (0.5, 0.5); move it to (0.5 + 1/64 · ½, 0.5): it stays in
        // its column at k = 6 … but moves to the next column of width 1/64.
        pts[1][0] = 0.5 + 1.0 / 64.0;
        let v = check_net_base2(&pts).unwrap().expect("must be rejected");
        // Columns of width 1/64 (k = 6) first see the change; coarser splits
        // do not, because the moved point stays in its coarser cells only
        // when k < 6.
        assert_eq!(v.k, 6);
        assert_eq!(v.expected, 1);
        assert_eq!((v.x, v.y, v.count), (32, 0, 0));
        // A regular 8×8 grid is not a (0,6,2)-net: 8 points share a row at k = 0.
        let g = regular_grid(8, 8);
        let v = check_net_base2(&g).unwrap().unwrap();
        assert_eq!((v.k, v.x, v.y, v.count), (0, 0, 0, 0));
        assert_eq!(t_value_base2(&g).unwrap(), 3);
        assert!(t_value_base2(&random_points(64, 3)).unwrap() > 0);
        assert_eq!(
            check_net_base2(&random_points(63, 3))
                .unwrap_err()
                .to_string(),
            "a base-2 net has 2^m points, got 63"
        );
    }
}
