//! The progressive multi-jittered (0,2) sampler (`pmj02`, after pbrt-v4's
//! `pmj02bn`).
//!
//! **Point tables.** [`TABLE_SETS`] pmj02 sequences of [`TABLE_POINTS`]
//! points, generated once (fixed seeds) by the construction of Christensen,
//! Kensler & Kilpatrick ("Progressive Multi-Jittered Sample Sequences", EGSR
//! 2018, §5), implemented here from its description:
//!
//! * the first point is uniform in the unit square;
//! * from `N = 4^k` to `2N` points, the new point `N + s` goes into the
//!   sub-quadrant diagonally opposite to point `s` inside `s`'s cell of side
//!   `2^-k`;
//! * from `2N` to `4N`, the two empty sub-quadrants of each cell get one new
//!   point each, which of them goes first chosen at random (an x flip or a
//!   y flip of the parent's sub-quadrant);
//! * inside its sub-quadrant a new point is placed uniformly among the
//!   positions whose elementary intervals of every shape
//!   `2^a × 2^(m-a)` (`2^m` = the next power of two) hold no point yet — the
//!   paper draws random candidates until one is valid; here the valid
//!   `2^-m × 2^-m` cells are enumerated and one is drawn uniformly, then a
//!   uniform position inside it, which is the same distribution.
//!
//! So every prefix of `2^m` points is a (0,m,2)-net (stratified in all
//! elementary intervals, hence also multi-jittered) — tested for m ≤ 12. A
//! construction that reaches a dead end (no valid position) is restarted with
//! the next random stream; with the fixed seeds it never needs to. These are
//! plain pmj02 sequences, not pbrt-v4's blue-noise-optimised `pmj02bn`
//! tables.
//!
//! **Sampler** (after pbrt-v4's `PMJ02BNSampler`). `spp` is rounded up to a
//! power of two (at most 4096). Every 2D dimension pair of a pixel takes the
//! first `spp` points of one table — a (0, log2 spp, 2)-net — chosen by a
//! hash of (seed, pixel, dimension), with a random XOR (a digital shift,
//! which keeps every net). For the film (dims 0–1) sample `i` is table point
//! `i`, so any power-of-two prefix of a pixel's samples is itself a net
//! (progressive rendering keeps the stratification); every other pair hands
//! the points to the sample indices in a hashed random order, decorrelating
//! it from the film and from the other pairs. 1D dimensions are shuffled
//! jittered strata `(π(i) + u)/spp`. (pbrt-v4's tables are blue-noise
//! optimised across pixels; these are not.)
//!
//! **Dimension layout.** Default ([`crate::sampler`]): film 0–1, time 2,
//! lens 3–4, arrays from 5 (a 2D array of `n` values: the first `n` points
//! of a hashed table, shifted and shuffled; a 1D array: shuffled jittered
//! strata), then `get_*`. No fallback.

use std::sync::OnceLock;

use crate::pattern::key2;
use crate::rng::Pcg32;
use crate::table_pattern::{PointTable, TablePattern};

/// Number of independent pmj02 tables.
pub const TABLE_SETS: usize = 8;
/// Points per table.
pub const TABLE_POINTS: usize = 4096;

/// The pmj02 tables: `TABLE_SETS` sequences of `TABLE_POINTS` points, each a
/// pair of 32-bit fractions.
pub fn pmj02_tables() -> &'static [Vec<[u32; 2]>] {
    static T: OnceLock<Vec<Vec<[u32; 2]>>> = OnceLock::new();
    T.get_or_init(|| {
        (0..TABLE_SETS as u64)
            .map(|set| {
                (0..)
                    .find_map(|attempt| {
                        let mut rng = Pcg32::new(0x706d_6a30_3262 + set, attempt);
                        generate_pmj02(TABLE_POINTS, &mut rng)
                    })
                    .expect("some attempt succeeds")
            })
            .collect()
    })
}

/// One pmj02 sequence of `n` (a power of two) points, or `None` at a dead end.
pub fn generate_pmj02(n: usize, rng: &mut Pcg32) -> Option<Vec<[u32; 2]>> {
    generate_pmj02_with(n, rng, |cells, mt, _pts, rng| {
        let (col, row) = cells[rng.below(cells.len() as u32) as usize];
        point_in_cell(col, row, mt, rng)
    })
}

/// A uniform random point (32-bit fractions) inside the `2^-mt × 2^-mt` cell
/// at column `col`, row `row`.
pub fn point_in_cell(col: u32, row: u32, mt: u32, rng: &mut Pcg32) -> [u32; 2] {
    let low = |r: u32| if mt == 0 { r } else { r >> mt };
    [
        if mt == 0 { 0 } else { col << (32 - mt) } | low(rng.next_u32()),
        if mt == 0 { 0 } else { row << (32 - mt) } | low(rng.next_u32()),
    ]
}

/// The pmj02 construction with the placement of each new point left to
/// `place(cells, mt, points, rng)`: `cells` are the valid `2^-mt × 2^-mt`
/// cells (column, row) of the new point's sub-quadrant — any point inside
/// any of them keeps every elementary interval of the next `2^mt` points
/// holding one point — and `points` the points so far. `place` must return a
/// point inside one of `cells` ([`point_in_cell`]). Plain pmj02 draws one
/// uniformly ([`generate_pmj02`]); the blue-noise variant picks the candidate
/// farthest from `points` ([`crate::pmj02bn`]).
pub fn generate_pmj02_with<F>(n: usize, rng: &mut Pcg32, mut place: F) -> Option<Vec<[u32; 2]>>
where
    F: FnMut(&[(u32, u32)], u32, &[[u32; 2]], &mut Pcg32) -> [u32; 2],
{
    let mut pts: Vec<[u32; 2]> = Vec::with_capacity(n);
    pts.push([rng.next_u32(), rng.next_u32()]);
    let mut candidates: Vec<(u32, u32)> = Vec::new();
    while pts.len() < n {
        let cur = pts.len();
        let t = 2 * cur; // the points after this step
        let mt = t.trailing_zeros();
        // occupied[a][cell]: the elementary interval of shape 2^a × 2^(mt-a) holding a point.
        let mut occupied = vec![vec![false; t]; mt as usize + 1];
        let cell = |p: [u32; 2], a: u32| -> usize {
            let x = if a == 0 { 0 } else { p[0] >> (32 - a) } as usize;
            let y = if a == mt { 0 } else { p[1] >> (32 - (mt - a)) } as usize;
            (x << (mt - a)) | y
        };
        for &p in &pts {
            for a in 0..=mt {
                occupied[a as usize][cell(p, a)] = true;
            }
        }
        let lg = cur.trailing_zeros();
        let k = lg / 2; // parents' cells have side 2^-k; sub-quadrants 2^-(k+1)
        let quadrant = |p: [u32; 2]| ((p[0] >> (31 - k)) as usize, (p[1] >> (31 - k)) as usize);
        let mut targets: Vec<(usize, usize)> = Vec::with_capacity(cur);
        if lg % 2 == 0 {
            for &p in &pts {
                let (qx, qy) = quadrant(p);
                targets.push((qx ^ 1, qy ^ 1));
            }
        } else {
            let mut second = Vec::with_capacity(cur / 2);
            for &p in &pts[..cur / 2] {
                let (qx, qy) = quadrant(p);
                if rng.next_u32() & 1 == 0 {
                    targets.push((qx ^ 1, qy));
                    second.push((qx, qy ^ 1));
                } else {
                    targets.push((qx, qy ^ 1));
                    second.push((qx ^ 1, qy));
                }
            }
            targets.extend(second);
        }
        // Finest strips (width 2^-mt) per sub-quadrant side.
        let per = t >> (k + 1);
        for (qx, qy) in targets {
            candidates.clear();
            for col in qx * per..(qx + 1) * per {
                if occupied[mt as usize][col] {
                    continue;
                }
                for row in qy * per..(qy + 1) * per {
                    if occupied[0][row] {
                        continue;
                    }
                    let free = (1..mt).all(|a| {
                        !occupied[a as usize][((col >> (mt - a)) << (mt - a)) | (row >> a)]
                    });
                    if free {
                        candidates.push((col as u32, row as u32));
                    }
                }
            }
            if candidates.is_empty() {
                return None;
            }
            let p = place(&candidates, mt, &pts, rng);
            for a in 0..=mt {
                occupied[a as usize][cell(p, a)] = true;
            }
            pts.push(p);
        }
    }
    Some(pts)
}

/// pmj02's tables, each point xor-scrambled by the hash (the pattern's
/// [`PointTable`]).
#[derive(Clone, Copy, Debug, Default)]
pub struct Pmj02Tables;

impl PointTable for Pmj02Tables {
    const NAME: &'static str = "pmj02";
    const POINTS: usize = TABLE_POINTS;
    const DOMAINS: [u64; 4] = [0x1, 0x2, 0, 0];

    #[inline]
    fn point(&self, h: u64, j: u32) -> [u32; 2] {
        let set = (h % TABLE_SETS as u64) as usize;
        let p = pmj02_tables()[set][j as usize];
        let s = key2(h, 1, 1);
        [p[0] ^ s as u32, p[1] ^ (s >> 32) as u32]
    }
}

/// The pmj02 pattern.
pub type Pmj02Pattern = TablePattern<Pmj02Tables>;

impl Pmj02Pattern {
    /// `spp` (rounded up to a power of two, at most 4096) samples per pixel.
    pub fn new(spp: u32, seed: u64) -> Self {
        Self::with_table(Pmj02Tables, spp, seed)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn children_sit_in_the_diagonally_opposite_sub_quadrant() {
        for table in pmj02_tables() {
            for k in 0..6u32 {
                let n = 1usize << (2 * k);
                for s in 0..n {
                    let (p, c) = (table[s], table[n + s]);
                    // Same cell of side 2^-k …
                    if k > 0 {
                        assert_eq!(p[0] >> (32 - k), c[0] >> (32 - k));
                        assert_eq!(p[1] >> (32 - k), c[1] >> (32 - k));
                    }
                    // … opposite halves of it in x and in y.
                    assert_ne!((p[0] >> (31 - k)) & 1, (c[0] >> (31 - k)) & 1);
                    assert_ne!((p[1] >> (31 - k)) & 1, (c[1] >> (31 - k)) & 1);
                }
            }
        }
    }

    #[test]
    fn construction_succeeds_for_other_seeds() {
        for stream in 0..5 {
            let mut rng = Pcg32::new(12345, stream);
            let pts = generate_pmj02(1024, &mut rng).expect("no dead end");
            assert_eq!(pts.len(), 1024);
            assert!(crate::base2::is_02_net(&pts, 10));
        }
    }
}
