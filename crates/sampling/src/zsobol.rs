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
use crate::pixel_cache::PixelStamps;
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

/// Dimensions whose hashes ([`DimKeys`]) and per-pixel digits are kept;
/// higher ones (and the extra rounds' dimensions) are computed per value.
const CACHED_DIMS: usize = 128;

/// The hashes of one dimension: the key of its digit permutations and the
/// seeds of its randomisations (Sobol' dimension 0, 1) and array shuffle.
#[derive(Clone, Copy, Debug)]
struct DimKeys {
    key: u64,
    seeds: [u32; 3],
}

/// pbrt-v4-style ZSobol' pattern.
#[derive(Clone, Debug)]
pub struct ZSobolPattern {
    spp: u32,
    log2_spp: u32,
    log2_res: u32,
    n_base4_digits: u32,
    /// The base-4 digits below this one hold sample-index bits; it and
    /// those above hold only the pixel's.
    n_sample_digits: u32,
    randomization: Randomization,
    seed: u64,
    morton_pixel: u64,
    /// [`DimKeys`] of the dimensions below [`CACHED_DIMS`].
    keys: Vec<DimKeys>,
    /// Per dimension below [`CACHED_DIMS`]: the permuted pixel digits of the
    /// current pixel, valid where `stamps` says it was filled.
    pixel_digits: Vec<u64>,
    stamps: PixelStamps,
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
        let mut z = ZSobolPattern {
            spp,
            log2_spp,
            log2_res,
            n_base4_digits: log2_res + log2_spp.div_ceil(2),
            n_sample_digits: log2_spp.div_ceil(2),
            randomization,
            seed,
            morton_pixel: 0,
            keys: Vec::new(),
            pixel_digits: vec![0; CACHED_DIMS],
            stamps: PixelStamps::new(CACHED_DIMS),
            scratch: Vec::new(),
        };
        z.keys = (0..CACHED_DIMS as u32).map(|d| z.compute_keys(d)).collect();
        z
    }

    /// The hashes of dimension `dim`, computed.
    fn compute_keys(&self, dim: u32) -> DimKeys {
        let seed = |k: u64| (hash_keys(self.seed ^ 0x05a5_0b01, &[dim as u64, k]) >> 32) as u32;
        DimKeys {
            key: hash_keys(self.seed, &[dim as u64]),
            seeds: [seed(0), seed(1), seed(2)],
        }
    }

    /// The hashes of dimension `dim`, from the table where it has them.
    #[inline]
    fn keys_of(&self, dim: u32) -> DimKeys {
        match self.keys.get(dim as usize) {
            Some(&k) => k,
            None => self.compute_keys(dim),
        }
    }

    /// The permuted base-4 digits `lo … hi − 1` of Morton index `z` for the
    /// dimension of key `dim_key`, each in its place (the others zero).
    #[inline]
    fn permuted_digits(&self, z: u64, dim_key: u64, lo: u32, hi: u32) -> u64 {
        let odd = self.log2_spp & 1;
        let mut out = 0u64;
        for digit_pos in (lo..hi).rev() {
            let shift = 2 * digit_pos - odd;
            let digit = (z >> shift) & 3;
            // The digits above this one, tagged with their count so that
            // different levels draw different permutations.
            let higher = z.checked_shr(shift + 2).unwrap_or(0);
            let h = mix64(higher.wrapping_mul(0x9e37_79b9_7f4a_7c15) ^ dim_key ^ digit_pos as u64);
            let p = &PERMUTATIONS_4[((h >> 32) % 24) as usize];
            out |= (p[digit as usize] as u64) << shift;
        }
        out
    }

    /// The permuted low digits of `z` (those holding sample-index bits),
    /// with the binary last digit if `log2 spp` is odd.
    #[inline]
    fn sample_digits(&self, z: u64, dim_key: u64) -> u64 {
        let odd = self.log2_spp & 1 == 1;
        let mut out = self.permuted_digits(z, dim_key, odd as u32, self.n_sample_digits);
        if odd {
            let h = mix64((z >> 1).wrapping_mul(0x9e37_79b9_7f4a_7c15) ^ dim_key ^ 0xff);
            out |= (z & 1) ^ (h >> 63);
        }
        out
    }

    /// The Morton index of sample `i` of the current pixel.
    #[inline]
    fn morton_index(&self, i: u32) -> u64 {
        (self.morton_pixel << self.log2_spp) | (i & (self.spp - 1)) as u64
    }

    /// The permuted high digits of `z` (those holding only the pixel's
    /// bits), the same for every sample of a pixel.
    #[inline]
    fn pixel_part(&self, z: u64, dim_key: u64) -> u64 {
        self.permuted_digits(z, dim_key, self.n_sample_digits, self.n_base4_digits)
    }

    /// The permuted Sobol' index of sample `i` for dimension `dim`.
    pub fn sample_index(&self, i: u32, dim: u32) -> u64 {
        let z = self.morton_index(i);
        let key = self.keys_of(dim).key;
        self.pixel_part(z, key) | self.sample_digits(z, key)
    }

    /// [`ZSobolPattern::sample_index`] and the dimension's hashes; the pixel
    /// digits of a dimension below [`CACHED_DIMS`] are computed once per
    /// pixel (they do not depend on the sample).
    #[inline]
    fn cached_index(&mut self, i: u32, dim: u32) -> (u64, DimKeys) {
        let z = self.morton_index(i);
        let keys = self.keys_of(dim);
        let d = dim as usize;
        let pixel = if d < CACHED_DIMS {
            if self.stamps.claim(d) {
                self.pixel_digits[d] = self.pixel_part(z, keys.key);
            }
            self.pixel_digits[d]
        } else {
            self.pixel_part(z, keys.key)
        };
        (pixel | self.sample_digits(z, keys.key), keys)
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

    /// The pixel's permuted digits are kept per dimension (computed on the
    /// dimension's first use in the pixel).
    fn builds_pixel_tables(&self) -> bool {
        true
    }

    fn set_layout(&mut self, arrays: &[ArrayLayout]) {
        let longest = arrays.iter().map(|a| a.len).max().unwrap_or(1);
        self.scratch.resize(scratch_len(longest), 0);
    }

    fn start_pixel(&mut self, pixel: [i32; 2]) {
        self.stamps.start_pixel();
        let side = 1i64 << self.log2_res;
        self.morton_pixel = morton2(
            (pixel[0] as i64).rem_euclid(side) as u32,
            (pixel[1] as i64).rem_euclid(side) as u32,
        );
    }

    fn value_1d(&mut self, index: u32, dim: u32) -> f32 {
        let (s, keys) = self.cached_index(index, self.round_dim(index, dim));
        self.sobol(s, 0, keys.seeds[0])
    }

    fn value_2d(&mut self, index: u32, dim: u32) -> [f32; 2] {
        let (s, keys) = self.cached_index(index, self.round_dim(index, dim));
        [
            self.sobol(s, 0, keys.seeds[0]),
            self.sobol(s, 1, keys.seeds[1]),
        ]
    }

    fn fill_array_1d(&mut self, index: u32, array: &ArrayLayout, out: &mut [f32]) {
        let (s, keys) = self.cached_index(index, self.round_dim(index, array.first_dim));
        let base = s * out.len() as u64;
        let n = out.len() as u32;
        let shuffle = keys.seeds[2] ^ index;
        let s0 = keys.seeds[0];
        let mut perm = std::mem::take(&mut self.scratch);
        Permutation::new(n, shuffle).fill(&mut perm);
        for (&t, v) in perm.iter().zip(out.iter_mut()) {
            *v = self.sobol(base + t as u64, 0, s0);
        }
        self.scratch = perm;
    }

    fn fill_array_2d(&mut self, index: u32, array: &ArrayLayout, out: &mut [[f32; 2]]) {
        let (s, keys) = self.cached_index(index, self.round_dim(index, array.first_dim));
        let base = s * out.len() as u64;
        let n = out.len() as u32;
        let shuffle = keys.seeds[2] ^ index;
        let [s0, s1, _] = keys.seeds;
        let mut perm = std::mem::take(&mut self.scratch);
        Permutation::new(n, shuffle).fill(&mut perm);
        for (&t, v) in perm.iter().zip(out.iter_mut()) {
            let t = base + t as u64;
            *v = [self.sobol(t, 0, s0), self.sobol(t, 1, s1)];
        }
        self.scratch = perm;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cached_pixel_digits_give_the_computed_indices_in_any_order() {
        for spp in [1u32, 2, 8, 16, 32] {
            let mut z = ZSobolPattern::new(spp, [40, 24], Randomization::FastOwen, 9);
            for pixel in [[0, 0], [39, 23], [5, 17], [0, 0], [-3, 70]] {
                z.start_pixel(pixel);
                // Dimensions in and beyond the table, sample indices in and
                // beyond the first round, each asked twice.
                for _ in 0..2 {
                    for dim in [0u32, 7, 127, 128, 1000, 7] {
                        for i in (0..3 * spp).rev() {
                            let d = z.round_dim(i, dim);
                            let (s, keys) = z.cached_index(i, d);
                            assert_eq!(
                                s,
                                z.sample_index(i, d),
                                "spp {spp} {pixel:?} dim {dim} i {i}"
                            );
                            assert_eq!(keys.seeds, z.compute_keys(d).seeds);
                            assert_eq!(keys.key, hash_keys(z.seed, &[d as u64]));
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn a_pixels_samples_fill_one_aligned_block_of_indices() {
        // The permuted indices of one pixel's samples are one aligned block
        // of spp indices (the pixel's digits permuted), each index once.
        for spp in [4u32, 8, 64] {
            let mut z = ZSobolPattern::new(spp, [16, 16], Randomization::FastOwen, 3);
            z.start_pixel([5, 9]);
            let mut got: Vec<u64> = (0..spp).map(|i| z.cached_index(i, 4).0).collect();
            got.sort_unstable();
            let base = got[0];
            assert_eq!(base % spp as u64, 0, "spp {spp}");
            assert_eq!(
                got,
                (base..base + spp as u64).collect::<Vec<_>>(),
                "spp {spp}"
            );
        }
    }
}
