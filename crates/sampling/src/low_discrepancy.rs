//! The (0,2)-sequence sampler (pbrt-v1 `lowdiscrepancy`, pbrt-v3
//! `02sequence`) with the study's Larcher–Pillichshammer option, and pbrt-v3's
//! `maxmindist` sampler, which shares it.
//!
//! **Pattern** (pbrt-v1 `LDShuffleScrambled1D/2D`). `spp` is rounded up to a
//! power of two `2^m`. For every pixel and every 2D dimension pair (film 0–1,
//! lens 3–4, each later `get_2d`) the pixel's `2^m` samples are the points of
//! a base-2 point set, XOR-scrambled with random bits of (seed, pixel,
//! dimension) and handed to the sample indices in a random order (shuffled);
//! 1D dimensions (time, later `get_1d`) use scrambled, shuffled Van der Corput.
//! `scramble` picks the second coordinate's generator, `variant` the point set:
//!
//! | scramble | variant | 2D point `j` of `2^m` | (0,m,2)-net? |
//! |---|---|---|---|
//! | `sobol` | `study` | `(VdC(j), Sobol2(j))`: pbrt's `Sample02` | yes: a (0,2)-sequence |
//! | `larcher-pillichshammer` | `study` | `(VdC(j), LP(j))`: the study's literal change | **no** for `2^m ≥ 8` |
//! | `sobol` | `net` | `(j/2^m, Sobol2(j))` | yes |
//! | `larcher-pillichshammer` | `net` | `(j/2^m, LP(j))` (Kollig & Keller 2002) | yes |
//!
//! The tests check the right-hand column for m = 0 … 12.
//!
//! **Arrays.** `study`: as pbrt-v1, an `n`-value array of the pixel's samples
//! takes `n · 2^m` consecutive points of the scrambled sequence, each sample
//! one block of `n` (blocks shuffled over samples, points shuffled inside a
//! block, so that two arrays' element `t` are not paired). `net`: each sample
//! gets its own freshly scrambled `n`-point net (for `n` a power of two; other
//! `n` use the `study` rule). `round_count` rounds to powers of two.
//!
//! **maxmindist** (pbrt-v3): the film dimensions use Grünschloß & Keller's
//! max-min-distance (0,m,2)-net `(j/2^m, C_m j)` — the same, unscrambled
//! pattern in every pixel, as pbrt-v3 does (`spp ≤ 2^16`); every other
//! dimension is the `sobol`/`study` rule above.
//!
//! **Dimension layout.** The default one of [`crate::sampler`] (film 0–1,
//! time 2, lens 3–4, arrays from 5, then `get_*` dimensions); every
//! dimension is computed this way, with no fallback.

use std::sync::OnceLock;

use crate::base2::{
    generator_multiply, lp_net_point, sample_02, sample_vdc_lp, sobol_net_point, van_der_corput,
};
use crate::pattern::{ArrayLayout, PixelPattern, key2, pixel_key};
use crate::permute::{Permutation, permutation_element, scratch_len};
use crate::pixel_cache::ShuffleCache;
use crate::radical_inverse::bits_to_f32;

/// The second-coordinate generator of the 2D points.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scramble {
    /// Sobol's second dimension (pbrt's choice).
    Sobol,
    /// Larcher–Pillichshammer (the study's option).
    LarcherPillichshammer,
}

/// Which point set a pixel's samples form.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Variant {
    /// First coordinate Van der Corput (the study's literal code).
    Study,
    /// First coordinate `j / 2^m`: a (0,m,2)-net for both generators.
    Net,
}

/// The film pattern.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Film {
    Shuffled,
    MaxMinDist,
}

/// Grünschloß–Keller max-min-distance generator matrices, `m = 0 … 16`
/// (from `data/maxmindist.txt`).
pub fn max_min_dist_matrices() -> &'static [Vec<u32>] {
    static M: OnceLock<Vec<Vec<u32>>> = OnceLock::new();
    M.get_or_init(|| {
        include_str!("../data/maxmindist.txt")
            .lines()
            .filter(|l| !l.starts_with('#'))
            .map(|l| {
                l.split_whitespace()
                    .map(|t| u32::from_str_radix(t, 16).expect("hex matrix column"))
                    .collect()
            })
            .collect()
    })
}

/// The (0,2)-sequence / max-min-distance pattern.
#[derive(Clone, Debug)]
pub struct LowDiscrepancyPattern {
    spp: u32,
    m: u32,
    scramble: Scramble,
    variant: Variant,
    film: Film,
    seed: u64,
    key: u64,
    name: &'static str,
    /// The current pixel's shuffles of the `spp` points: slot `2 dim` for a
    /// 1D dimension or a 1D array at `dim`, `2 dim + 1` for a 2D pair or a
    /// 2D array.
    shuffles: ShuffleCache,
    /// The permutation table of the longest array (filled per sample).
    scratch: Vec<u32>,
}

impl LowDiscrepancyPattern {
    /// The `lowdiscrepancy` pattern; `spp` is rounded up to a power of two.
    pub fn new(spp: u32, scramble: Scramble, variant: Variant, seed: u64) -> Self {
        let spp = spp.max(1).next_power_of_two();
        LowDiscrepancyPattern {
            spp,
            m: spp.trailing_zeros(),
            scramble,
            variant,
            film: Film::Shuffled,
            seed,
            key: 0,
            name: "lowdiscrepancy",
            shuffles: ShuffleCache::new(spp),
            scratch: Vec::new(),
        }
    }

    /// The `maxmindist` pattern; `spp` is rounded up to a power of two ≤ 2^16.
    pub fn max_min_dist(spp: u32, seed: u64) -> Self {
        let mut p = Self::new(spp.min(1 << 16), Scramble::Sobol, Variant::Study, seed);
        p.film = Film::MaxMinDist;
        p.name = "maxmindist";
        p
    }

    #[inline]
    fn point(&self, j: u32, m: u32, scr: [u32; 2]) -> [u32; 2] {
        match (self.variant, self.scramble) {
            (Variant::Study, Scramble::Sobol) => sample_02(j, scr),
            (Variant::Study, Scramble::LarcherPillichshammer) => sample_vdc_lp(j, scr),
            (Variant::Net, Scramble::Sobol) => sobol_net_point(j, m, scr),
            (Variant::Net, Scramble::LarcherPillichshammer) => lp_net_point(j, m, scr),
        }
    }

    /// The 32-bit points of a 2D dimension pair of the current pixel, for
    /// sample `index` (exposed for tests and the lab).
    pub fn point_bits(&self, index: u32, dim: u32) -> [u32; 2] {
        if dim == 0 && self.film == Film::MaxMinDist {
            let c = &max_min_dist_matrices()[self.m as usize];
            let j = index & (self.spp - 1); // indices beyond spp repeat the net
            let x = if self.m == 0 { 0 } else { j << (32 - self.m) };
            return [x, generator_multiply(c, j as u64)];
        }
        let k = key2(self.key, dim as u64, 0x02);
        let j = permutation_element(index, self.spp, k as u32);
        let h = key2(k, 1, 2);
        self.point(j, self.m, [h as u32, (h >> 32) as u32])
    }

    /// [`Self::point_bits`] with the shuffle taken from the pixel's cache.
    #[inline]
    fn point_bits_cached(&mut self, index: u32, dim: u32) -> [u32; 2] {
        if dim == 0 && self.film == Film::MaxMinDist {
            return self.point_bits(index, dim);
        }
        let k = key2(self.key, dim as u64, 0x02);
        let j = self.shuffles.element(2 * dim as usize + 1, index, k as u32);
        let h = key2(k, 1, 2);
        self.point(j, self.m, [h as u32, (h >> 32) as u32])
    }
}

impl PixelPattern for LowDiscrepancyPattern {
    fn builds_pixel_tables(&self) -> bool {
        true
    }
    fn name(&self) -> &'static str {
        self.name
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
        let k = key2(self.key, dim as u64, 0x01);
        let j = self.shuffles.element(2 * dim as usize, index, k as u32);
        bits_to_f32(van_der_corput(j, (k >> 32) as u32))
    }

    fn value_2d(&mut self, index: u32, dim: u32) -> [f32; 2] {
        let p = self.point_bits_cached(index, dim);
        [bits_to_f32(p[0]), bits_to_f32(p[1])]
    }

    fn fill_array_1d(&mut self, index: u32, array: &ArrayLayout, out: &mut [f32]) {
        let n = out.len() as u32;
        let k = key2(self.key, array.first_dim as u64, 0x11);
        let (block, scr) = match self.variant {
            Variant::Net if n.is_power_of_two() => (0, key2(k, index as u64, 1) as u32),
            _ => (
                self.shuffles
                    .element(2 * array.first_dim as usize, index, k as u32),
                (k >> 32) as u32,
            ),
        };
        let inner = key2(k, block as u64, 2) as u32;
        let perm = &mut self.scratch[..scratch_len(n)];
        Permutation::new(n, inner).fill(perm);
        for (&t, v) in perm.iter().zip(out.iter_mut()) {
            *v = bits_to_f32(van_der_corput(block.wrapping_mul(n).wrapping_add(t), scr));
        }
    }

    fn fill_array_2d(&mut self, index: u32, array: &ArrayLayout, out: &mut [[f32; 2]]) {
        let n = out.len() as u32;
        let k = key2(self.key, array.first_dim as u64, 0x12);
        let net = self.variant == Variant::Net && n.is_power_of_two();
        let (block, h) = if net {
            (0, key2(k, index as u64, 1))
        } else {
            (
                self.shuffles
                    .element(2 * array.first_dim as usize + 1, index, k as u32),
                key2(k, 0, 1),
            )
        };
        let scr = [h as u32, (h >> 32) as u32];
        let inner = key2(k, block as u64, index as u64 | 1 << 40) as u32;
        let m = n.trailing_zeros();
        let mut perm = std::mem::take(&mut self.scratch);
        Permutation::new(n, inner).fill(&mut perm);
        for (&t, v) in perm.iter().zip(out.iter_mut()) {
            let p = if net {
                self.point(t, m, scr)
            } else {
                let j = block.wrapping_mul(n).wrapping_add(t);
                match self.scramble {
                    Scramble::Sobol => sample_02(j, scr),
                    Scramble::LarcherPillichshammer => sample_vdc_lp(j, scr),
                }
            };
            *v = [bits_to_f32(p[0]), bits_to_f32(p[1])];
        }
        self.scratch = perm;
    }
}
