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
use crate::permute::permutation_element;
use crate::radical_inverse::bits_to_f32;
use crate::rng::hash_keys;

/// pbrt-v4-style padded Sobol' pattern.
#[derive(Clone, Debug)]
pub struct PaddedSobolPattern {
    spp: u32,
    randomization: Randomization,
    seed: u64,
    key: u64,
}

impl PaddedSobolPattern {
    /// `spp` (rounded up to a power of two) samples per pixel.
    pub fn new(spp: u32, randomization: Randomization, seed: u64) -> Self {
        PaddedSobolPattern {
            spp: spp.clamp(1, 1 << 24).next_power_of_two(),
            randomization,
            seed,
            key: 0,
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
    fn name(&self) -> &'static str {
        "paddedsobol"
    }

    fn samples_per_pixel(&self) -> u32 {
        self.spp
    }

    fn round_count(&self, n: u32) -> u32 {
        n.max(1).next_power_of_two()
    }

    fn start_pixel(&mut self, pixel: [i32; 2]) {
        self.key = pixel_key(self.seed, pixel);
    }

    fn value_1d(&mut self, index: u32, dim: u32) -> f32 {
        let h = self.dim_hash(dim);
        let s = permutation_element(index, self.spp, h as u32);
        self.sobol(s as u64, 0, (h >> 32) as u32)
    }

    fn value_2d(&mut self, index: u32, dim: u32) -> [f32; 2] {
        let h = self.dim_hash(dim);
        let s = permutation_element(index, self.spp, h as u32) as u64;
        let h2 = hash_keys(h, &[1]);
        [
            self.sobol(s, 0, (h >> 32) as u32),
            self.sobol(s, 1, (h2 >> 32) as u32),
        ]
    }

    fn fill_array_1d(&mut self, index: u32, array: &ArrayLayout, out: &mut [f32]) {
        let h = self.dim_hash(array.first_dim);
        let n = out.len() as u32;
        let base = permutation_element(index, self.spp, h as u32) as u64 * n as u64;
        let shuffle = hash_keys(h, &[2, index as u64]) as u32;
        for (t, v) in out.iter_mut().enumerate() {
            let t = permutation_element(t as u32, n, shuffle) as u64;
            *v = self.sobol(base + t, 0, (h >> 32) as u32);
        }
    }

    fn fill_array_2d(&mut self, index: u32, array: &ArrayLayout, out: &mut [[f32; 2]]) {
        let h = self.dim_hash(array.first_dim);
        let h2 = hash_keys(h, &[1]);
        let n = out.len() as u32;
        let base = permutation_element(index, self.spp, h as u32) as u64 * n as u64;
        let shuffle = hash_keys(h, &[2, index as u64]) as u32;
        for (t, v) in out.iter_mut().enumerate() {
            let t = permutation_element(t as u32, n, shuffle) as u64;
            *v = [
                self.sobol(base + t, 0, (h >> 32) as u32),
                self.sobol(base + t, 1, (h2 >> 32) as u32),
            ];
        }
    }
}
