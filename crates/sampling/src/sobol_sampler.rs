//! The global Sobol' sampler (pbrt-v3 `sobol`): one Sobol' sequence over the
//! whole image.
//!
//! **Pattern** (pbrt-v3 §7.7). The image is embedded in a `2^m × 2^m`
//! square (`2^m ≥ max(width, height)`); the Sobol' points whose first two
//! coordinates, scaled by `2^m`, fall in pixel `p` are found by
//! [`crate::sobol::SobolPixelIndexer`] (sample `i` of the pixel is the `i`-th
//! such point). The film offset is the fractional part of the scaled first
//! two coordinates; dimension `d ≥ 2` is Sobol' dimension `d` (Joe–Kuo
//! direction numbers), unscrambled as in pbrt-v3, so the seed has no effect.
//! `spp` is rounded up to a power of two; in each pixel the `spp` film
//! offsets form a (0, log2 spp, 2)-net (the (0,2)-sequence property of the
//! first two dimensions).
//!
//! **Arrays** (pbrt-v3 `GlobalSampler`): an `n`-value array of sample `i`
//! uses the pixel's sample numbers `i·n … i·n + n − 1`.
//!
//! **Dimension layout.** Default ([`crate::sampler`]): film 0–1, time 2,
//! lens 3–4, arrays from 5, then `get_*`. Dimensions ≥ 1025 (the embedded
//! direction numbers) fall back to hashed uniform random values.

use crate::pattern::{ArrayLayout, PixelPattern, hashed_uniform, pixel_key};
use crate::radical_inverse::bits_to_f32;
use crate::sobol::{SOBOL_DIMENSIONS, SobolPixelIndexer, sobol_u32};

/// pbrt-v3-style global Sobol' pattern.
#[derive(Clone, Debug)]
pub struct SobolPattern {
    spp: u32,
    seed: u64,
    indexer: SobolPixelIndexer,
    pixel: [u32; 2],
    key: u64,
}

impl SobolPattern {
    /// `spp` (rounded up to a power of two) samples per pixel over `resolution`.
    pub fn new(spp: u32, resolution: [u32; 2], seed: u64) -> Self {
        let side = resolution[0]
            .max(resolution[1])
            .clamp(1, 1 << 24)
            .next_power_of_two();
        SobolPattern {
            spp: spp.max(1).next_power_of_two(),
            seed,
            indexer: SobolPixelIndexer::new(side.trailing_zeros()),
            pixel: [0, 0],
            key: 0,
        }
    }

    #[inline]
    fn value(&self, g: u64, dim: u32) -> f32 {
        let m = self.indexer.log2_resolution();
        if dim < 2 {
            // Drop the top m bits (the pixel coordinate): the offset inside the pixel.
            let v = sobol_u32(g, dim as usize, 0);
            return bits_to_f32(if m == 0 { v } else { v << m });
        }
        if (dim as usize) < SOBOL_DIMENSIONS {
            bits_to_f32(sobol_u32(g, dim as usize, 0))
        } else {
            hashed_uniform(self.key, g as u32, dim)
        }
    }

    #[inline]
    fn index(&self, sample_number: u64) -> u64 {
        self.indexer
            .index(sample_number, self.pixel[0], self.pixel[1])
    }
}

impl PixelPattern for SobolPattern {
    fn name(&self) -> &'static str {
        "sobol"
    }

    fn samples_per_pixel(&self) -> u32 {
        self.spp
    }

    fn round_count(&self, n: u32) -> u32 {
        n.max(1).next_power_of_two()
    }

    fn start_pixel(&mut self, pixel: [i32; 2]) {
        self.key = pixel_key(self.seed, pixel);
        let side = 1i64 << self.indexer.log2_resolution();
        self.pixel = [
            (pixel[0] as i64).rem_euclid(side) as u32,
            (pixel[1] as i64).rem_euclid(side) as u32,
        ];
    }

    fn value_1d(&mut self, index: u32, dim: u32) -> f32 {
        self.value(self.index(index as u64), dim)
    }

    fn value_2d(&mut self, index: u32, dim: u32) -> [f32; 2] {
        let g = self.index(index as u64);
        [self.value(g, dim), self.value(g, dim + 1)]
    }

    fn fill_array_1d(&mut self, index: u32, array: &ArrayLayout, out: &mut [f32]) {
        let n = out.len() as u64;
        for (t, v) in out.iter_mut().enumerate() {
            *v = self.value(self.index(index as u64 * n + t as u64), array.first_dim);
        }
    }

    fn fill_array_2d(&mut self, index: u32, array: &ArrayLayout, out: &mut [[f32; 2]]) {
        let n = out.len() as u64;
        for (t, v) in out.iter_mut().enumerate() {
            let g = self.index(index as u64 * n + t as u64);
            *v = [
                self.value(g, array.first_dim),
                self.value(g, array.first_dim + 1),
            ];
        }
    }
}
