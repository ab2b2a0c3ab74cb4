//! The padded Owen-scrambled Sobol' sampler (pbrt-v4 `paddedsobol`).
//!
//! **Pattern** (pbrt-v4 `PaddedSobolSampler`; Kollig & Keller's padding of
//! low-dimensional sets). `spp` is rounded up to a power of two. For each
//! pixel and dimension a hash of (seed, pixel, dimension) chooses a random
//! permutation of the pixel's sample indices and a scramble seed: sample `i`
//! takes the point `π(i)` of the first `spp` Sobol' points — dimension 0 for
//! a 1D value, dimensions 0 and 1 for a 2D value — randomised by
//! `randomization` (`none`, `permutedigits`, `fastowen` (default), `owen`).
//! Each 2D dimension pair of a pixel is thus a (0, log2 spp, 2)-net (tested),
//! and different dimensions are decorrelated by the independent permutations.
//!
//! **Arrays** (not in pbrt-v4): an `n`-value array of sample `i` is the
//! aligned block `π(i)·n … π(i)·n + n − 1` of the sequence, randomised, its
//! elements shuffled.
//!
//! **Dimension layout.** Default ([`crate::sampler`]): film 0–1, time 2,
//! lens 3–4, arrays from 5, then `get_*`. No dimension limit, no fallback.

use crate::owen::Randomization;
use crate::pattern::{ArrayLayout, PixelPattern, pixel_key};
use crate::permute::{Permutation, scratch_len};
use crate::pixel_cache::ShuffleCache;
use crate::radical_inverse::bits_to_f32;
use crate::rng::hash_keys;

/// pbrt-v4-style padded Sobol' pattern.
#[derive(Clone, Debug)]
pub struct PaddedSobolPattern {
    spp: u32,
    randomization: Randomization,
    seed: u64,
    key: u64,
    /// The current pixel's shuffles of the `spp` points: slot `2 dim` for a
    /// 1D dimension or array, `2 dim + 1` for a 2D one.
    shuffles: ShuffleCache,
    /// The permutation table of the longest array (filled per sample).
    scratch: Vec<u32>,
}

impl PaddedSobolPattern {
    /// `spp` (rounded up to a power of two) samples per pixel.
    pub fn new(spp: u32, randomization: Randomization, seed: u64) -> Self {
        let spp = spp.clamp(1, 1 << 24).next_power_of_two();
        PaddedSobolPattern {
            spp,
            randomization,
            seed,
            key: 0,
            shuffles: ShuffleCache::new(spp),
            scratch: Vec::new(),
        }
    }

    #[inline]
    fn dim_hash(&self, dim: u32) -> u64 {
        hash_keys(self.key, &[dim as u64])
    }

    #[inline]
    fn sobol(&self, s: u64, sobol_dim: usize, seed: u32) -> f32 {
        bits_to_f32(self.randomization.sobol(s, sobol_dim, seed))
    }
}

impl PixelPattern for PaddedSobolPattern {
    fn builds_pixel_tables(&self) -> bool {
        true
    }
    fn name(&self) -> &'static str {
        "paddedsobol"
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
        self.key = pixel_key(self.seed, pixel);
        self.shuffles.start_pixel();
    }

    fn value_1d(&mut self, index: u32, dim: u32) -> f32 {
        let h = self.dim_hash(dim);
        let s = self.shuffles.element(2 * dim as usize, index, h as u32);
        self.sobol(s as u64, 0, (h >> 32) as u32)
    }

    fn value_2d(&mut self, index: u32, dim: u32) -> [f32; 2] {
        let h = self.dim_hash(dim);
        let s = self.shuffles.element(2 * dim as usize + 1, index, h as u32) as u64;
        let h2 = hash_keys(h, &[1]);
        [
            self.sobol(s, 0, (h >> 32) as u32),
            self.sobol(s, 1, (h2 >> 32) as u32),
        ]
    }

    fn fill_array_1d(&mut self, index: u32, array: &ArrayLayout, out: &mut [f32]) {
        let h = self.dim_hash(array.first_dim);
        let n = out.len() as u32;
        let slot = 2 * array.first_dim as usize;
        let base = self.shuffles.element(slot, index, h as u32) as u64 * n as u64;
        let shuffle = hash_keys(h, &[2, index as u64]) as u32;
        let perm = &mut self.scratch[..scratch_len(n)];
        Permutation::new(n, shuffle).fill(perm);
        let (randomization, seed) = (self.randomization, (h >> 32) as u32);
        for (&t, v) in perm.iter().zip(out.iter_mut()) {
            *v = bits_to_f32(randomization.sobol(base + t as u64, 0, seed));
        }
    }

    fn fill_array_2d(&mut self, index: u32, array: &ArrayLayout, out: &mut [[f32; 2]]) {
        let h = self.dim_hash(array.first_dim);
        let h2 = hash_keys(h, &[1]);
        let n = out.len() as u32;
        let slot = 2 * array.first_dim as usize + 1;
        let base = self.shuffles.element(slot, index, h as u32) as u64 * n as u64;
        let shuffle = hash_keys(h, &[2, index as u64]) as u32;
        let perm = &mut self.scratch[..scratch_len(n)];
        Permutation::new(n, shuffle).fill(perm);
        let r = self.randomization;
        let (s0, s1) = ((h >> 32) as u32, (h2 >> 32) as u32);
        for (&t, v) in perm.iter().zip(out.iter_mut()) {
            let t = base + t as u64;
            *v = [
                bits_to_f32(r.sobol(t, 0, s0)),
                bits_to_f32(r.sobol(t, 1, s1)),
            ];
        }
    }
}
