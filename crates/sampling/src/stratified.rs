//! The stratified sampler (pbrt-v1/v3 `stratified`), and with `jitter` off the
//! study's "uniform" sampler.
//!
//! **Pattern.** A pixel holds `xsamples × ysamples` samples. Every 2D
//! dimension pair (film at dims 0–1, lens at 3–4, each later `get_2d`) puts
//! one sample in each cell of the `xsamples × ysamples` grid; every 1D
//! dimension (time at dim 2, each later `get_1d`) one sample in each of
//! `spp` intervals. The assignment of cells to sample indices is an
//! independent random permutation per pixel and dimension (pbrt's
//! `Shuffle`), so dimensions are not correlated with one another. With
//! `jitter = true` each sample is uniform inside its cell; with
//! `jitter = false` it sits at the cell centre (the study's "uniform"
//! sampling: with 1 sample per pixel every film sample is the pixel centre).
//!
//! **Arrays** (pbrt-v3): a 1D array of `n` values is stratified in `n`
//! intervals; a 2D array is a Latin hypercube of `n` points (each axis
//! stratified in `n` intervals, axes permuted independently), drawn afresh for
//! every sample.
//!
//! **Dimension layout.** The default one of [`crate::sampler`]: film 0–1,
//! time 2, lens 3–4, arrays from 5 (1 dimension per 1D array, 2 per 2D array;
//! a direct-lighting render's first light array takes dims 5–6), then one
//! dimension per `get_1d`, two per `get_2d`. Every dimension is stratified;
//! there is no fallback.

use crate::pattern::{ArrayLayout, PixelPattern, key2, pixel_key, stratum_value};
use crate::permute::{Permutation, scratch_len};
use crate::pixel_cache::ShuffleCache;

/// Stratified (jittered or cell-centred) sampling.
#[derive(Clone, Debug)]
pub struct StratifiedPattern {
    xs: u32,
    ys: u32,
    jitter: bool,
    seed: u64,
    key: u64,
    name: &'static str,
    /// The current pixel's shuffles of the `spp` strata, slot `2 dim` for a
    /// 1D dimension, `2 dim + 1` for a 2D pair.
    shuffles: ShuffleCache,
    /// Two permutation tables of the longest array (filled per sample).
    scratch: Vec<u32>,
}

impl StratifiedPattern {
    /// `xs × ys` samples per pixel; `jitter` false places samples at cell centres.
    pub fn new(xs: u32, ys: u32, jitter: bool, seed: u64) -> Self {
        let (xs, ys) = (xs.max(1), ys.max(1));
        StratifiedPattern {
            xs,
            ys,
            jitter,
            seed,
            key: 0,
            name: if jitter { "stratified" } else { "uniform" },
            shuffles: ShuffleCache::new(xs * ys),
            scratch: Vec::new(),
        }
    }

    /// The same pattern under another registry name.
    pub fn named(mut self, name: &'static str) -> Self {
        self.name = name;
        self
    }

    #[inline]
    fn jitter_bits(&self, h: u64) -> u32 {
        if self.jitter {
            (h >> 32) as u32
        } else {
            1 << 31
        }
    }
}

impl PixelPattern for StratifiedPattern {
    fn builds_pixel_tables(&self) -> bool {
        true
    }
    fn name(&self) -> &'static str {
        self.name
    }

    fn samples_per_pixel(&self) -> u32 {
        self.xs * self.ys
    }

    fn set_layout(&mut self, arrays: &[ArrayLayout]) {
        let longest = arrays.iter().map(|a| a.len).max().unwrap_or(1);
        self.scratch.resize(2 * scratch_len(longest), 0);
    }

    fn start_pixel(&mut self, pixel: [i32; 2]) {
        self.key = pixel_key(self.seed, pixel);
        self.shuffles.start_pixel();
    }

    fn value_1d(&mut self, index: u32, dim: u32) -> f32 {
        let spp = self.samples_per_pixel();
        let k = key2(self.key, dim as u64, u64::MAX);
        let s = self.shuffles.element(2 * dim as usize, index, k as u32);
        stratum_value(s, spp, self.jitter_bits(key2(k, index as u64, 1)))
    }

    fn value_2d(&mut self, index: u32, dim: u32) -> [f32; 2] {
        let k = key2(self.key, dim as u64, u64::MAX - 1);
        let s = self.shuffles.element(2 * dim as usize + 1, index, k as u32);
        let (sx, sy) = (s % self.xs, s / self.xs);
        let h = key2(k, index as u64, 2);
        [
            stratum_value(sx, self.xs, self.jitter_bits(h)),
            stratum_value(sy, self.ys, self.jitter_bits(h << 32)),
        ]
    }

    fn fill_array_1d(&mut self, index: u32, array: &ArrayLayout, out: &mut [f32]) {
        let n = out.len() as u32;
        let k = key2(self.key, array.first_dim as u64, index as u64);
        let perm = &mut self.scratch[..scratch_len(n)];
        Permutation::new(n, k as u32).fill(perm);
        for (j, v) in out.iter_mut().enumerate() {
            let h = key2(k, j as u64, 3);
            let bits = if self.jitter {
                (h >> 32) as u32
            } else {
                1 << 31
            };
            *v = stratum_value(perm[j], n, bits);
        }
    }

    fn fill_array_2d(&mut self, index: u32, array: &ArrayLayout, out: &mut [[f32; 2]]) {
        let n = out.len() as u32;
        let k = key2(self.key, array.first_dim as u64, index as u64);
        let len = scratch_len(n);
        let (px, py) = self.scratch[..2 * len].split_at_mut(len);
        Permutation::new(n, k as u32).fill(px);
        Permutation::new(n, (k >> 32) as u32).fill(py);
        let jitter = self.jitter;
        let bits = |h: u64| if jitter { (h >> 32) as u32 } else { 1 << 31 };
        for (j, v) in out.iter_mut().enumerate() {
            let h = key2(k, j as u64, 4);
            *v = [
                stratum_value(px[j], n, bits(h)),
                stratum_value(py[j], n, bits(h << 32)),
            ];
        }
    }
}
