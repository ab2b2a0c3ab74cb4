//! The progressive multi-jittered (0,2) sampler (`pmj02`, after pbrt-v4's
//! `pmj02bn`).
//!
//! **Point tables.** A pmj02 sequence (Christensen, Kensler & Kilpatrick,
//! "Progressive Multi-Jittered Sample Sequences", EGSR 2018) is a stochastic
//! base-2 (0,2)-sequence: every prefix of `2^m` points, and every aligned block
//! of `2^m` points, is a (0,m,2)-net — stratified in all `2^k × 2^(m-k)`
//! elementary intervals, hence also multi-jittered — while the positions are
//! random. Here the [`TABLE_SETS`] tables of [`TABLE_POINTS`] points are such
//! sequences drawn by **exact nested uniform (Owen) scrambling** of the first
//! two Sobol' dimensions ([`crate::owen::exact_owen_scramble`], one
//! independent random tree per set and axis). This has exactly pmj02's
//! progressive stratification (tested for m ≤ 12), but it is not the authors'
//! rejection-sampling construction, nor pbrt-v4's blue-noise-optimised
//! `pmj02bn` tables.
//!
//! **Sampler** (pbrt-v4 `PMJ02BNSampler` structure). `spp` is rounded up to
//! a power of two (at most 4096). The film samples of a pixel are an aligned
//! block of `spp` consecutive table points — a (0, log2 spp, 2)-net — chosen
//! by the pixel's position in a tile of `4096 / spp` blocks (neighbouring
//! pixels get different blocks of the same sequence), handed to the sample
//! indices in a hashed random order. Every other 2D pair uses a table set
//! and block picked by a hash of (seed, pixel, dimension), a random
//! permutation of the indices and a random XOR (digital shift, which keeps
//! the net); 1D dimensions are jittered strata `(π(i) + u)/spp`.
//!
//! **Dimension layout.** Default ([`crate::sampler`]): film 0–1, time 2,
//! lens 3–4, arrays from 5 (each array: an aligned block of `n` table
//! points, shifted), then `get_*`. No fallback.

use std::sync::OnceLock;

use crate::owen::exact_owen_scramble;
use crate::pattern::{ArrayLayout, PixelPattern, key2, pixel_key, stratum_value};
use crate::permute::permutation_element;
use crate::radical_inverse::bits_to_f32;
use crate::sobol::sobol_u32;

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
                (0..TABLE_POINTS as u64)
                    .map(|i| {
                        [
                            exact_owen_scramble(sobol_u32(i, 0, 0), 0x706d_6a30 + 2 * set),
                            exact_owen_scramble(sobol_u32(i, 1, 0), 0x706d_6a31 + 2 * set),
                        ]
                    })
                    .collect()
            })
            .collect()
    })
}

/// The pmj02 pattern.
#[derive(Clone, Debug)]
pub struct Pmj02Pattern {
    spp: u32,
    seed: u64,
    key: u64,
    film_block: u32,
}

impl Pmj02Pattern {
    /// `spp` (rounded up to a power of two, at most 4096) samples per pixel.
    pub fn new(spp: u32, seed: u64) -> Self {
        Pmj02Pattern {
            spp: spp.clamp(1, TABLE_POINTS as u32).next_power_of_two(),
            seed,
            key: 0,
            film_block: 0,
        }
    }

    fn blocks(&self, n: u32) -> u32 {
        (TABLE_POINTS as u32 / n.max(1)).max(1)
    }

    /// The 32-bit point of a 2D pair for sample `index` (for tests and the lab).
    pub fn point_bits(&self, index: u32, dim: u32) -> [u32; 2] {
        let tables = pmj02_tables();
        if dim == 0 {
            let k = key2(self.key, 0, 0x9);
            let j = permutation_element(index, self.spp, k as u32);
            return tables[0][(self.film_block * self.spp + j) as usize];
        }
        let h = key2(self.key, dim as u64, 0x2);
        let set = (h % TABLE_SETS as u64) as usize;
        let block = ((h >> 8) as u32) % self.blocks(self.spp);
        let j = permutation_element(index, self.spp, (h >> 32) as u32);
        let p = tables[set][(block * self.spp + j) as usize];
        let s = key2(h, 1, 1);
        [p[0] ^ s as u32, p[1] ^ (s >> 32) as u32]
    }
}

impl PixelPattern for Pmj02Pattern {
    fn name(&self) -> &'static str {
        "pmj02"
    }

    fn samples_per_pixel(&self) -> u32 {
        self.spp
    }

    fn round_count(&self, n: u32) -> u32 {
        n.clamp(1, TABLE_POINTS as u32).next_power_of_two()
    }

    fn start_pixel(&mut self, pixel: [i32; 2]) {
        self.key = pixel_key(self.seed, pixel);
        // Tile the image with blocks: pixel (x, y) of a b×b tile (b² ≈ number of blocks).
        let blocks = self.blocks(self.spp);
        let side = ((blocks as f64).sqrt() as u32).max(1);
        let bx = (pixel[0] as i64).rem_euclid(side as i64) as u32;
        let by = (pixel[1] as i64).rem_euclid(side as i64) as u32;
        let tile_shift = (crate::rng::hash_keys(
            self.seed,
            &[
                (pixel[0] as i64).div_euclid(side as i64) as u64,
                (pixel[1] as i64).div_euclid(side as i64) as u64,
            ],
        ) % blocks as u64) as u32;
        self.film_block = (by * side + bx + tile_shift) % blocks;
    }

    fn value_1d(&self, index: u32, dim: u32) -> f32 {
        let h = key2(self.key, dim as u64, 0x1);
        let s = permutation_element(index, self.spp, h as u32);
        stratum_value(s, self.spp, key2(h, index as u64, 0) as u32)
    }

    fn value_2d(&self, index: u32, dim: u32) -> [f32; 2] {
        let p = self.point_bits(index, dim);
        [bits_to_f32(p[0]), bits_to_f32(p[1])]
    }

    fn fill_array_1d(&self, index: u32, array: &ArrayLayout, out: &mut [f32]) {
        let n = out.len() as u32;
        let h = key2(self.key, array.first_dim as u64, index as u64);
        for (t, v) in out.iter_mut().enumerate() {
            let s = permutation_element(t as u32, n, h as u32);
            *v = stratum_value(s, n, key2(h, t as u64, 0) as u32);
        }
    }

    fn fill_array_2d(&self, index: u32, array: &ArrayLayout, out: &mut [[f32; 2]]) {
        let tables = pmj02_tables();
        let n = (out.len() as u32).min(TABLE_POINTS as u32);
        let h = key2(self.key, array.first_dim as u64, index as u64);
        let set = (h % TABLE_SETS as u64) as usize;
        let block = ((h >> 8) as u32) % self.blocks(n);
        let s = key2(h, 1, 1);
        for (t, v) in out.iter_mut().enumerate() {
            let j = permutation_element(t as u32 % n, n, (h >> 32) as u32);
            let p = tables[set][(block * n + j) as usize % TABLE_POINTS];
            *v = [
                bits_to_f32(p[0] ^ s as u32),
                bits_to_f32(p[1] ^ (s >> 32) as u32),
            ];
        }
    }
}
