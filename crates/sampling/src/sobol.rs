//! Sobol' generator matrices from the Joe–Kuo direction numbers, and the
//! inversion that finds the Sobol' index of a sample inside a given pixel.
//!
//! **Source.** S. Joe and F. Y. Kuo, "Constructing Sobol sequences with better
//! two-dimensional projections", SIAM J. Sci. Comput. 30 (2008), direction
//! numbers file `new-joe-kuo-6.21201`; the first 1024 lines (dimensions 2 …
//! 1025) are embedded in `data/` with their licence, and `build.rs` turns them
//! into [`SOBOL_MATRICES`] (64 columns, i.e. indices up to 2^64, each column a
//! 32-bit fraction). Dimension 0 here is Joe–Kuo's dimension 1 (Van der Corput).
//!
//! **Definition** (Sobol' 1967): the point of index `i` in dimension `d` is the
//! XOR of the columns `v_{d,j}` for the set bits `j` of `i` (see
//! [`crate::base2`]).

include!(concat!(env!("OUT_DIR"), "/sobol_matrices.rs"));

use crate::base2::generator_multiply;

/// Sobol' point `index` in dimension `dim` (`dim < SOBOL_DIMENSIONS`) as a
/// 32-bit binary fraction, XOR `scramble`.
///
/// ```
/// use nyquist_sampling::sobol::sobol_u32;
/// assert_eq!(sobol_u32(3, 1, 0), 0x4000_0000); // dimension 2 of Sobol': 1/4
/// ```
#[inline]
pub fn sobol_u32(index: u64, dim: usize, scramble: u32) -> u32 {
    generator_multiply(&SOBOL_MATRICES[dim], index) ^ scramble
}

/// [`sobol_u32`] as `f32` in [0, 1).
#[inline]
pub fn sobol_f32(index: u64, dim: usize, scramble: u32) -> f32 {
    crate::radical_inverse::bits_to_f32(sobol_u32(index, dim, scramble))
}

/// Finds Sobol' indices by pixel (pbrt-v3's `SobolIntervalToIndex`, derived
/// here by GF(2) linear algebra): for an image of `2^m × 2^m` pixels, the
/// `k`-th Sobol' point whose first two coordinates, scaled by 2^m, fall in
/// pixel `(px, py)`.
///
/// The low `m` index bits fix the top `m` bits of dimension 0 (Van der
/// Corput: bit reversal); index bits `m … 2m-1` then must solve a linear
/// system for the top `m` bits of dimension 1, whose matrix is invertible
/// because the first two dimensions form a (0,2)-sequence. Higher bits are `k`.
#[derive(Clone, Debug)]
pub struct SobolPixelIndexer {
    m: u32,
    /// Columns of the inverse of the m×m block (rows: top m bits of dim 1,
    /// columns: index bits m … 2m-1), as m-bit integers.
    inverse: Vec<u32>,
}

impl SobolPixelIndexer {
    /// An indexer for a `2^m × 2^m` image (`m ≤ 24`).
    pub fn new(m: u32) -> Self {
        assert!(m <= 24, "resolution up to 2^24 supported");
        // Matrix B: column j (index bit m + j) → top m bits of dimension 1.
        let col = |j: u32| -> u32 {
            if m == 0 {
                0
            } else {
                SOBOL_MATRICES[1][(m + j) as usize] >> (32 - m)
            }
        };
        // Invert B over GF(2) by Gauss–Jordan on [B | I], rows as bit masks.
        let n = m as usize;
        // rows[r] holds row r of B (bit j = column j) and of the identity (bit 32 + j).
        let mut rows: Vec<u64> = (0..n)
            .map(|r| {
                let mut v = 0u64;
                for j in 0..m {
                    // Row r of the m-bit value: bit (m-1-r) of the column.
                    if (col(j) >> (m as usize - 1 - r)) & 1 == 1 {
                        v |= 1 << j;
                    }
                }
                v | (1u64 << (32 + r))
            })
            .collect();
        for c in 0..n {
            let p = (c..n)
                .find(|&r| (rows[r] >> c) & 1 == 1)
                .expect("the (0,2)-sequence block is invertible");
            rows.swap(c, p);
            for r in 0..n {
                if r != c && (rows[r] >> c) & 1 == 1 {
                    rows[r] ^= rows[c];
                }
            }
        }
        // Now row c of the inverse is rows[c] >> 32: index bit (m + c) =
        // Σ_r inv[c][r] · target_row_r. Store per target row r the column of
        // index bits it toggles.
        let mut inverse = vec![0u32; n];
        for (c, row) in rows.iter().enumerate() {
            let inv_row = (row >> 32) as u32;
            for (r, inv) in inverse.iter_mut().enumerate() {
                if (inv_row >> r) & 1 == 1 {
                    *inv |= 1 << c;
                }
            }
        }
        SobolPixelIndexer { m, inverse }
    }

    /// log2 of the image side.
    pub fn log2_resolution(&self) -> u32 {
        self.m
    }

    /// The index of the `k`-th Sobol' point in pixel `(px, py)` (each `< 2^m`).
    pub fn index(&self, k: u64, px: u32, py: u32) -> u64 {
        let m = self.m;
        if m == 0 {
            return k;
        }
        let low = (px.reverse_bits() >> (32 - m)) as u64;
        let base = (k << (2 * m)) | low;
        let have = sobol_u32(base, 1, 0) >> (32 - m);
        let want = have ^ py;
        let mut mid = 0u64;
        for (r, &inv) in self.inverse.iter().enumerate() {
            // target row r is bit (m-1-r) of `want`
            if (want >> (m as usize - 1 - r)) & 1 == 1 {
                mid ^= inv as u64;
            }
        }
        base | (mid << m)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn first_dimensions_match_known_sobol_points() {
        // Sobol' points (Joe–Kuo), dimensions 1–3, indices 0–7 (×8):
        // i: 0 1 2 3 4 5 6 7
        // d1: 0 4 2 6 1 5 3 7
        // d2: 0 4 6 2 5 1 3 7
        // d3: 0 4 6 2 3 7 5 1   (s = 2, a = 1, m = 1 3; v3 = 3/8)
        let d: Vec<Vec<u32>> = (0..3)
            .map(|dim| (0..8).map(|i| sobol_u32(i, dim, 0) >> 29).collect())
            .collect();
        assert_eq!(d[0], [0, 4, 2, 6, 1, 5, 3, 7]);
        assert_eq!(d[1], [0, 4, 6, 2, 5, 1, 3, 7]);
        assert_eq!(d[2], [0, 4, 6, 2, 3, 7, 5, 1]);
        assert_eq!(SOBOL_DIMENSIONS, 1025);
        // Matrices are upper triangular with ones on the diagonal.
        for dim in 0..SOBOL_DIMENSIONS {
            for j in 0..32 {
                let c = SOBOL_MATRICES[dim][j];
                assert_eq!(c & (u32::MAX >> j), 1 << (31 - j), "dim {dim} column {j}");
            }
        }
    }

    #[test]
    fn sobol_projections_are_nets() {
        use crate::base2::is_02_net;
        // (0,m,2)-net for dims (0,1): exactly, for every m.
        for m in 0..=12u32 {
            let pts: Vec<[u32; 2]> = (0..1u64 << m)
                .map(|i| [sobol_u32(i, 0, 0), sobol_u32(i, 1, 0)])
                .collect();
            assert!(is_02_net(&pts, m));
        }
        // Every 1D projection is a (0,1)-sequence: 2^m points stratify 2^m intervals.
        for dim in [2usize, 7, 100, 1024] {
            for m in [4u32, 10] {
                let mut seen = vec![false; 1 << m];
                for i in 0..1u64 << m {
                    let c = (sobol_u32(i + (3 << m), dim, 0) >> (32 - m)) as usize;
                    assert!(!seen[c]);
                    seen[c] = true;
                }
            }
        }
    }

    #[test]
    fn pixel_indexer_finds_pixels_of_large_images() {
        let mut rng = crate::rng::Pcg32::new(1, 2);
        for m in [8u32, 12, 16] {
            let ix = SobolPixelIndexer::new(m);
            for _ in 0..200 {
                let (px, py) = (rng.below(1 << m), rng.below(1 << m));
                let k = rng.below(1 << 10) as u64;
                let i = ix.index(k, px, py);
                assert_eq!(i >> (2 * m), k);
                assert_eq!(sobol_u32(i, 0, 0) >> (32 - m), px);
                assert_eq!(sobol_u32(i, 1, 0) >> (32 - m), py);
            }
        }
    }

    #[test]
    fn pixel_indexer_finds_pixels() {
        for m in [0u32, 1, 3, 5] {
            let ix = SobolPixelIndexer::new(m);
            for py in 0..1u32 << m {
                for px in 0..1u32 << m {
                    for k in 0..4u64 {
                        let i = ix.index(k, px, py);
                        assert_eq!(i >> (2 * m), k);
                        if m > 0 {
                            assert_eq!(sobol_u32(i, 0, 0) >> (32 - m), px);
                            assert_eq!(sobol_u32(i, 1, 0) >> (32 - m), py);
                        }
                    }
                }
            }
        }
    }
}
