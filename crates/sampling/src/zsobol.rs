//! The Morton-ordered Owen-scrambled Sobol' sampler (pbrt-v4 `zsobol`).
//!
//! **Pattern** (Ahmed & Wonka, "Screen-Space Blue-Noise Diffusion of Monte
//! Carlo Sampling Error via Hierarchical Ordering of Pixels", SIGGRAPH Asia
//! 2020; pbrt-v4 `ZSobolSampler`). `spp` is rounded up to a power of two.
//! Pixel `p` and sample `i` give the Morton index
//! `z = (interleave(p_x, p_y) << log2 spp) | i` (pixels taken modulo the
//! image side rounded up to a power of two). For each dimension its base-4
//! digits are permuted, from the most significant down, by one of the 24
//! permutations of {0,1,2,3} chosen by a hash of (seed, dimension, the
//! higher digits) — a random hierarchical reordering that keeps every
//! aligned block of 4^k indices a block (if `log2 spp` is odd the last digit
//! is binary and flipped by a hash). The resulting index `s` selects Sobol'
//! point `s`: a 1D value is Sobol' dimension 0 of `s`, a 2D value dimensions
//! 0 and 1, randomised by `randomization` (`none`, `permutedigits` = random
//! XOR, `fastowen` = hash-based Owen (default), `owen` = exact Owen) with a
//! seed per dimension. So each pixel's `spp` samples are an aligned block of
//! the (0,2)-sequence — a (0, log2 spp, 2)-net (tested) — and neighbouring
//! pixels get neighbouring blocks, spreading error as blue noise.
//!
//! **Arrays** (not in pbrt-v4): an `n`-value array of sample `i` in
//! dimension(s) `d` is the aligned block `s·n … s·n + n − 1` of the same
//! sequence, randomised with the dimension's seed, its elements shuffled.
//!
//! **Dimension layout.** Default ([`crate::sampler`]): film 0–1, time 2,
//! lens 3–4, arrays from 5, then `get_*`. Every dimension is computed this
//! way (no fallback): the padding by per-dimension index permutation and
//! scrambling has no dimension limit.

use crate::owen::Randomization;
use crate::pattern::{ArrayLayout, PixelPattern};
use crate::permute::{Permutation, scratch_len};
use crate::radical_inverse::bits_to_f32;
use crate::rng::{hash_keys, mix64};

/// The 24 permutations of {0, 1, 2, 3}.
const PERMUTATIONS_4: [[u8; 4]; 24] = [
    [0, 1, 2, 3],
    [0, 1, 3, 2],
    [0, 2, 1, 3],
    [0, 2, 3, 1],
    [0, 3, 2, 1],
    [0, 3, 1, 2],
    [1, 0, 2, 3],
    [1, 0, 3, 2],
    [1, 2, 0, 3],
    [1, 2, 3, 0],
    [1, 3, 2, 0],
    [1, 3, 0, 2],
    [2, 1, 0, 3],
    [2, 1, 3, 0],
    [2, 0, 1, 3],
    [2, 0, 3, 1],
    [2, 3, 0, 1],
    [2, 3, 1, 0],
    [3, 1, 2, 0],
    [3, 1, 0, 2],
    [3, 2, 1, 0],
    [3, 2, 0, 1],
    [3, 0, 2, 1],
    [3, 0, 1, 2],
];

/// Interleaves the bits of `x` (even positions) and `y` (odd positions).
#[inline]
pub fn morton2(x: u32, y: u32) -> u64 {
    fn spread(v: u32) -> u64 {
        let mut v = v as u64;
        v = (v | (v << 16)) & 0x0000_ffff_0000_ffff;
        v = (v | (v << 8)) & 0x00ff_00ff_00ff_00ff;
        v = (v | (v << 4)) & 0x0f0f_0f0f_0f0f_0f0f;
        v = (v | (v << 2)) & 0x3333_3333_3333_3333;
        (v | (v << 1)) & 0x5555_5555_5555_5555
    }
    spread(x) | (spread(y) << 1)
}

/// pbrt-v4-style ZSobol' pattern.
#[derive(Clone, Debug)]
pub struct ZSobolPattern {
    spp: u32,
    log2_spp: u32,
    log2_res: u32,
    n_base4_digits: u32,
    randomization: Randomization,
    seed: u64,
    morton_pixel: u64,
    /// The permutation table of the longest array (filled per sample).
    scratch: Vec<u32>,
}

impl ZSobolPattern {
    /// `spp` (rounded up to a power of two) samples per pixel over `resolution`.
    pub fn new(spp: u32, resolution: [u32; 2], randomization: Randomization, seed: u64) -> Self {
        let spp = spp.clamp(1, 1 << 20).next_power_of_two();
        let log2_spp = spp.trailing_zeros();
        let side = resolution[0]
            .max(resolution[1])
            .clamp(1, 1 << 16)
            .next_power_of_two();
        let log2_res = side.trailing_zeros();
        ZSobolPattern {
            spp,
            log2_spp,
            log2_res,
            n_base4_digits: log2_res + log2_spp.div_ceil(2),
            randomization,
            seed,
            morton_pixel: 0,
            scratch: Vec::new(),
        }
    }

    /// The permuted Sobol' index of sample `i` for dimension `dim`.
    #[inline]
    pub fn sample_index(&self, i: u32, dim: u32) -> u64 {
        let z = (self.morton_pixel << self.log2_spp) | (i & (self.spp - 1)) as u64;
        let odd = self.log2_spp & 1 == 1;
        let mut out = 0u64;
        let last = if odd { 1 } else { 0 };
        let dim_key = hash_keys(self.seed, &[dim as u64]);
        let mut digit_pos = self.n_base4_digits;
        while digit_pos > last {
            digit_pos -= 1;
            let shift = 2 * digit_pos - odd as u32;
            let digit = (z >> shift) & 3;
            // The digits above this one, tagged with their count so that
            // different levels draw different permutations.
            let higher = z.checked_shr(shift + 2).unwrap_or(0);
            let h = mix64(higher.wrapping_mul(0x9e37_79b9_7f4a_7c15) ^ dim_key ^ digit_pos as u64);
            let p = &PERMUTATIONS_4[((h >> 32) % 24) as usize];
            out |= (p[digit as usize] as u64) << shift;
        }
        if odd {
            let h = mix64((z >> 1).wrapping_mul(0x9e37_79b9_7f4a_7c15) ^ dim_key ^ 0xff);
            out |= (z & 1) ^ (h >> 63);
        }
        out
    }

    /// Sample indices beyond `spp` start new rounds: the same pixel block of
    /// the sequence, with the permutations and scrambles of another
    /// "dimension" (so they are fresh, independent randomisations).
    #[inline]
    fn round_dim(&self, index: u32, dim: u32) -> u32 {
        let round = index >> self.log2_spp;
        dim ^ round.wrapping_mul(0x9e37_79b9)
    }

    #[inline]
    fn dim_seed(&self, dim: u32, k: u64) -> u32 {
        (hash_keys(self.seed ^ 0x05a5_0b01, &[dim as u64, k]) >> 32) as u32
    }

    #[inline]
    fn sobol(&self, s: u64, sobol_dim: usize, seed: u32) -> f32 {
        bits_to_f32(self.randomization.sobol(s, sobol_dim, seed))
    }
}

impl PixelPattern for ZSobolPattern {
    fn name(&self) -> &'static str {
        "zsobol"
    }

    fn samples_per_pixel(&self) -> u32 {
        self.spp
    }

    fn round_count(&self, n: u32) -> u32 {
        n.max(1).next_power_of_two()
    }

    fn set_layout(&mut self, arrays: &[ArrayLayout]) {
        let longest = arrays.iter().map(|a| a.len).max().unwrap_or(1);
        self.scratch.resize(scratch_len(longest), 0);
    }

    fn start_pixel(&mut self, pixel: [i32; 2]) {
        let side = 1i64 << self.log2_res;
        self.morton_pixel = morton2(
            (pixel[0] as i64).rem_euclid(side) as u32,
            (pixel[1] as i64).rem_euclid(side) as u32,
        );
    }

    fn value_1d(&mut self, index: u32, dim: u32) -> f32 {
        let dim = self.round_dim(index, dim);
        self.sobol(self.sample_index(index, dim), 0, self.dim_seed(dim, 0))
    }

    fn value_2d(&mut self, index: u32, dim: u32) -> [f32; 2] {
        let dim = self.round_dim(index, dim);
        let s = self.sample_index(index, dim);
        [
            self.sobol(s, 0, self.dim_seed(dim, 0)),
            self.sobol(s, 1, self.dim_seed(dim, 1)),
        ]
    }

    fn fill_array_1d(&mut self, index: u32, array: &ArrayLayout, out: &mut [f32]) {
        let d = self.round_dim(index, array.first_dim);
        let base = self.sample_index(index, d) * out.len() as u64;
        let n = out.len() as u32;
        let shuffle = self.dim_seed(d, 2) ^ index;
        let s0 = self.dim_seed(d, 0);
        let mut perm = std::mem::take(&mut self.scratch);
        Permutation::new(n, shuffle).fill(&mut perm);
        for (&t, v) in perm.iter().zip(out.iter_mut()) {
            *v = self.sobol(base + t as u64, 0, s0);
        }
        self.scratch = perm;
    }

    fn fill_array_2d(&mut self, index: u32, array: &ArrayLayout, out: &mut [[f32; 2]]) {
        let d = self.round_dim(index, array.first_dim);
        let base = self.sample_index(index, d) * out.len() as u64;
        let n = out.len() as u32;
        let shuffle = self.dim_seed(d, 2) ^ index;
        let (s0, s1) = (self.dim_seed(d, 0), self.dim_seed(d, 1));
        let mut perm = std::mem::take(&mut self.scratch);
        Permutation::new(n, shuffle).fill(&mut perm);
        for (&t, v) in perm.iter().zip(out.iter_mut()) {
            let t = base + t as u64;
            *v = [self.sobol(t, 0, s0), self.sobol(t, 1, s1)];
        }
        self.scratch = perm;
    }
}
