//! The blue-noise progressive multi-jittered (0,2) sampler (`pmj02bn`).
//!
//! **Point tables.** [`TABLE_SETS`] pmj02bn sequences of [`TABLE_POINTS`]
//! points, generated once (fixed seeds) by the construction of Christensen,
//! Kensler & Kilpatrick ("Progressive Multi-Jittered Sample Sequences", EGSR
//! 2018, §6, "pmj02bn"): the pmj02 construction of [`crate::pmj02`] — each new
//! point inside the sub-quadrant the construction assigns and inside a
//! `2^-m × 2^-m` cell whose elementary intervals of every shape are still
//! empty — but instead of one uniform choice, a uniform candidate point in
//! every valid cell (at most [`MAX_CELLS`], drawn at random beyond; at least
//! [`CANDIDATES`] candidates, cycling through the cells when fewer are
//! valid) is tried and the one farthest, in toroidal
//! distance, from every point so far is kept (best-candidate sampling
//! restricted to the strata). So every prefix of `2^m` points is still a
//! (0,m,2)-net — tested for m ≤ 12 — and the prefixes' minimum distances are
//! larger than plain pmj02's (tested; the numbers are in the crate README).
//!
//! **Randomisation** (`string randomization`). Each 2D dimension pair of a
//! pixel takes one of the tables, chosen by a hash of (seed, pixel,
//! dimension), and moves it by
//! * `rotation` (default, as pbrt-v4's `PMJ02BNSampler` does for its
//!   non-film dimensions): a Cranley–Patterson rotation by a hashed uniform
//!   offset. It keeps toroidal distances, so the blue noise, and makes every
//!   value uniform on [0,1) (an unbiased estimator), but it does not keep the
//!   elementary intervals: a rotated net is stratified only in the grid
//!   shifted with it.
//! * `symmetry`: one of the 32 symmetries of the torus that keep both the
//!   dyadic intervals and the toroidal distances — per axis the identity, the
//!   half shift `x ⊕ ½` (= `x + ½ mod 1`), the reflection `x ↦ 1 − x`
//!   (bitwise complement) and both, and the swap of the axes. Every pixel is
//!   then a blue-noise (0,m,2)-net, but there are only 256 variants (8
//!   tables × 32), so a value's distribution over pixels is not uniform: each
//!   pixel's estimate is a mean over 256 fixed point sets, biased by about
//!   their integration error. (An XOR — plain `pmj02`'s digital shift —
//!   keeps the nets but not the distances: points on either side of a
//!   flipped dyadic boundary move apart or together.)
//!
//! **Sampler** (cf. `pmj02`). `spp` is rounded up to a power of two (at
//! most 4096). For the film (dims 0–1) sample `i` is table point `i`, so
//! every power-of-two prefix of a pixel's samples is a blue-noise net (with
//! `symmetry`; a rotated one with `rotation`); every
//! other pair hands the first `spp` points to the sample indices in a hashed
//! random order. 1D dimensions are shuffled jittered strata `(π(i) + u)/spp`
//! (as `pmj02`). A 2D array of `n` values is the first `n` points of a hashed
//! table, randomised the same way, shuffled.
//!
//! **Dimension layout.** Default ([`crate::sampler`]): film 0–1, time 2,
//! lens 3–4, arrays from 5, then `get_*`. No fallback.

use std::sync::OnceLock;

use crate::pattern::key2;
use crate::pmj02::{generate_pmj02_with, point_in_cell};
use crate::rng::Pcg32;
use crate::table_pattern::{PointTable, TablePattern};

/// Number of independent pmj02bn tables.
pub const TABLE_SETS: usize = 8;
/// Points per table.
pub const TABLE_POINTS: usize = 4096;
/// Candidates tried per new point at least.
pub const CANDIDATES: usize = 32;
/// Valid cells tried per new point at most.
pub const MAX_CELLS: usize = 1024;

/// The pmj02bn tables: `TABLE_SETS` sequences of `TABLE_POINTS` points, each a
/// pair of 32-bit fractions.
pub fn pmj02bn_tables() -> &'static [Vec<[u32; 2]>] {
    static T: OnceLock<Vec<Vec<[u32; 2]>>> = OnceLock::new();
    T.get_or_init(|| {
        (0..TABLE_SETS as u64)
            .map(|set| {
                (0..)
                    .find_map(|attempt| {
                        let mut rng = Pcg32::new(0x626e_706d_6a30 + set, attempt);
                        generate_pmj02bn(TABLE_POINTS, &mut rng)
                    })
                    .expect("some attempt succeeds")
            })
            .collect()
    })
}

/// One pmj02bn sequence of `n` (a power of two) points, or `None` at a dead end.
pub fn generate_pmj02bn(n: usize, rng: &mut Pcg32) -> Option<Vec<[u32; 2]>> {
    let mut grid = TorusGrid::new(n);
    let mut inserted = 0;
    let mut picks: Vec<usize> = Vec::with_capacity(CANDIDATES);
    generate_pmj02_with(n, rng, |cells, mt, pts, rng| {
        for &p in &pts[inserted..] {
            grid.insert(p);
        }
        inserted = pts.len();
        // Candidate cells in random order (a partial Fisher–Yates over the
        // cell indices), at most MAX_CELLS of them, cycled through until
        // CANDIDATES positions are tried: a uniform position in each.
        picks.clear();
        picks.extend(0..cells.len());
        let k = cells.len().min(MAX_CELLS);
        for j in 0..k {
            let r = j + rng.below((cells.len() - j) as u32) as usize;
            picks.swap(j, r);
        }
        let mut best = ([0u32; 2], -1.0f64);
        for j in 0..k.max(CANDIDATES) {
            let (col, row) = cells[picks[j % k]];
            let p = point_in_cell(col, row, mt, rng);
            let d = grid.nearest_sq(p);
            if d > best.1 {
                best = (p, d);
            }
        }
        best.0
    })
}

/// 32-bit fraction as `f64`.
#[inline]
fn frac(v: u32) -> f64 {
    v as f64 * (1.0 / 4_294_967_296.0)
}

/// Squared toroidal distance between two points of 32-bit fractions.
#[inline]
pub fn torus_distance_sq(p: [u32; 2], q: [u32; 2]) -> f64 {
    let mut d2 = 0.0;
    for k in 0..2 {
        // The wrapping difference, read as the shorter way round.
        let d = p[k].wrapping_sub(q[k]);
        let d = d.min(d.wrapping_neg());
        d2 += frac(d) * frac(d);
    }
    d2
}

/// A uniform grid over the unit torus for nearest-point queries.
struct TorusGrid {
    side: usize,
    cells: Vec<Vec<[u32; 2]>>,
}

impl TorusGrid {
    /// A grid with about one cell per point of a set of `n`.
    fn new(n: usize) -> Self {
        let side = ((n as f64).sqrt() as usize)
            .next_power_of_two()
            .clamp(1, 256);
        TorusGrid {
            side,
            cells: vec![Vec::new(); side * side],
        }
    }

    fn cell_of(&self, p: [u32; 2]) -> (usize, usize) {
        let shift = 32 - self.side.trailing_zeros();
        if self.side == 1 {
            (0, 0)
        } else {
            ((p[0] >> shift) as usize, (p[1] >> shift) as usize)
        }
    }

    fn insert(&mut self, p: [u32; 2]) {
        let (cx, cy) = self.cell_of(p);
        self.cells[cy * self.side + cx].push(p);
    }

    /// Squared toroidal distance from `p` to the nearest inserted point
    /// (`f64::INFINITY` when there is none): rings of cells around `p`'s cell
    /// until the ring's inner bound exceeds the best distance found.
    fn nearest_sq(&self, p: [u32; 2]) -> f64 {
        let side = self.side as i64;
        let h = 1.0 / side as f64;
        let (cx, cy) = self.cell_of(p);
        let mut best = f64::INFINITY;
        let max_ring = side / 2;
        for r in 0..=max_ring {
            // Points in ring r or beyond are at least r − 1 whole cells away.
            let bound = ((r - 1).max(0) as f64 * h).powi(2);
            if best <= bound {
                break;
            }
            for dy in -r..=r {
                for dx in -r..=r {
                    if dx.abs() != r && dy.abs() != r {
                        continue;
                    }
                    let x = (cx as i64 + dx).rem_euclid(side) as usize;
                    let y = (cy as i64 + dy).rem_euclid(side) as usize;
                    for &q in &self.cells[y * self.side + x] {
                        best = best.min(torus_distance_sq(p, q));
                    }
                }
            }
            if side == 1 {
                break;
            }
        }
        best
    }
}

/// One of the 32 symmetries of the torus that keep dyadic intervals and
/// toroidal distances (see the module docs), applied to a point.
#[inline]
pub fn symmetry(p: [u32; 2], s: u32) -> [u32; 2] {
    const MASKS: [u32; 4] = [0, 0x8000_0000, 0xffff_ffff, 0x7fff_ffff];
    let q = [
        p[0] ^ MASKS[(s & 3) as usize],
        p[1] ^ MASKS[((s >> 2) & 3) as usize],
    ];
    if s & 16 != 0 { [q[1], q[0]] } else { q }
}

/// How a pixel's table points are moved (see the module docs).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Pmj02bnRandomization {
    /// Cranley–Patterson rotation: unbiased, keeps distances, not strata.
    Rotation,
    /// One of 32 net- and distance-preserving symmetries: keeps both, 256 variants.
    Symmetry,
}

impl Pmj02bnRandomization {
    /// The scene-file names, in enum order.
    pub const NAMES: [&'static str; 2] = ["rotation", "symmetry"];

    /// From an index into [`Pmj02bnRandomization::NAMES`].
    pub fn from_index(i: usize) -> Self {
        if i == 0 {
            Self::Rotation
        } else {
            Self::Symmetry
        }
    }
}

/// pmj02bn's tables with their randomisation (the pattern's [`PointTable`]).
#[derive(Clone, Copy, Debug)]
pub struct Pmj02bnTables(pub Pmj02bnRandomization);

impl PointTable for Pmj02bnTables {
    const NAME: &'static str = "pmj02bn";
    const POINTS: usize = TABLE_POINTS;
    const DOMAINS: [u64; 4] = [0x1b, 0x2b, 0xb1, 0xb2];

    #[inline]
    fn point(&self, h: u64, j: u32) -> [u32; 2] {
        let set = (h % TABLE_SETS as u64) as usize;
        let p = pmj02bn_tables()[set][j as usize];
        match self.0 {
            Pmj02bnRandomization::Symmetry => symmetry(p, (h >> 8) as u32 & 31),
            Pmj02bnRandomization::Rotation => {
                let r = key2(h, 3, 3);
                [
                    p[0].wrapping_add(r as u32),
                    p[1].wrapping_add((r >> 32) as u32),
                ]
            }
        }
    }
}

/// The pmj02bn pattern.
pub type Pmj02bnPattern = TablePattern<Pmj02bnTables>;

impl Pmj02bnPattern {
    /// `spp` (rounded up to a power of two, at most 4096) samples per pixel.
    pub fn new(spp: u32, randomization: Pmj02bnRandomization, seed: u64) -> Self {
        Self::with_table(Pmj02bnTables(randomization), spp, seed)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn symmetries_keep_distances_and_dyadic_cells() {
        let mut rng = Pcg32::new(3, 4);
        for _ in 0..200 {
            let p = [rng.next_u32(), rng.next_u32()];
            let q = [rng.next_u32(), rng.next_u32()];
            for s in 0..32 {
                let (a, b) = (symmetry(p, s), symmetry(q, s));
                let (d0, d1) = (torus_distance_sq(p, q), torus_distance_sq(a, b));
                assert!((d0 - d1).abs() < 1e-15, "s {s}: {d0} vs {d1}");
                // Same dyadic cell of side 2^-k in, same cell out.
                for k in 1..12 {
                    let same = |u: [u32; 2], v: [u32; 2]| {
                        u[0] >> (32 - k) == v[0] >> (32 - k) && u[1] >> (32 - k) == v[1] >> (32 - k)
                    };
                    assert_eq!(same(p, q), same(a, b), "s {s} k {k}");
                }
            }
        }
    }

    #[test]
    fn grid_finds_the_nearest_point() {
        let mut rng = Pcg32::new(9, 1);
        let pts: Vec<[u32; 2]> = (0..300).map(|_| [rng.next_u32(), rng.next_u32()]).collect();
        let mut g = TorusGrid::new(1024);
        for &p in &pts {
            g.insert(p);
        }
        for _ in 0..500 {
            let q = [rng.next_u32(), rng.next_u32()];
            let brute = pts
                .iter()
                .map(|&p| torus_distance_sq(p, q))
                .fold(f64::INFINITY, f64::min);
            assert_eq!(g.nearest_sq(q), brute);
        }
    }
}
