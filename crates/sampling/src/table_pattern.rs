//! The pixel pattern shared by the samplers whose 2D points come from
//! precomputed progressive tables (`pmj02`, `pmj02bn`).
//!
//! Per pixel and dimension a hash picks the randomisation; 2D pairs take
//! the table's first `spp` points in a shuffled order (dimension 0 — the
//! camera sample — in table order, so that every prefix of 2^k samples keeps
//! the table's stratification); 1D values are a shuffled stratification of
//! `spp` strata; the arrays of a pixel's `spp` samples are together its first
//! `spp · n` table points, each sample a shuffled block of `n` in a shuffled
//! order (1D: `spp · n` strata, each sample every spp-th). What differs between
//! the samplers is the table and its randomisation ([`PointTable`]) and the
//! hash domains (so that two samplers draw independent values).

use crate::pattern::{ArrayLayout, PixelPattern, key2, pixel_key, stratum_value};
use crate::permute::{Permutation, permutation_element, scratch_len};
use crate::pixel_cache::ShuffleCache;
use crate::radical_inverse::bits_to_f32;

/// A set of progressive 2D tables with their randomisation.
pub trait PointTable: Clone + std::fmt::Debug + Send + Sync + 'static {
    /// The sampler's registry name.
    const NAME: &'static str;
    /// Points per table (a power of two).
    const POINTS: usize;
    /// Hash domains: a 1D dimension, a 2D dimension, and the values xor-ed
    /// into a 1D and a 2D array's sample index.
    const DOMAINS: [u64; 4];
    /// Point `j` of the table chosen by hash `h`, randomised by `h`, as
    /// 32-bit fixed-point coordinates.
    fn point(&self, h: u64, j: u32) -> [u32; 2];
}

/// The pattern of a [`PointTable`].
#[derive(Clone, Debug)]
pub struct TablePattern<T: PointTable> {
    table: T,
    spp: u32,
    seed: u64,
    key: u64,
    /// The current pixel's shuffles of the `spp` points: slot `2 dim` for a
    /// 1D dimension, `2 dim + 1` for a 2D pair.
    shuffles: ShuffleCache,
    /// The permutation table of the longest array (filled per sample).
    scratch: Vec<u32>,
}

impl<T: PointTable> TablePattern<T> {
    /// `spp` (rounded up to a power of two, at most `T::POINTS`) samples per pixel.
    pub fn with_table(table: T, spp: u32, seed: u64) -> Self {
        let spp = spp.clamp(1, T::POINTS as u32).next_power_of_two();
        TablePattern {
            table,
            spp,
            seed,
            key: 0,
            shuffles: ShuffleCache::new(spp),
            scratch: Vec::new(),
        }
    }

    /// The 32-bit point of a 2D pair for sample `index` (for tests and the lab).
    pub fn point_bits(&self, index: u32, dim: u32) -> [u32; 2] {
        let h = key2(self.key, dim as u64, T::DOMAINS[1]);
        let j = if dim == 0 {
            index % self.spp
        } else {
            permutation_element(index, self.spp, (h >> 32) as u32)
        };
        self.table.point(h, j)
    }
}

impl<T: PointTable> PixelPattern for TablePattern<T> {
    fn builds_pixel_tables(&self) -> bool {
        true
    }
    fn name(&self) -> &'static str {
        T::NAME
    }

    fn samples_per_pixel(&self) -> u32 {
        self.spp
    }

    fn round_count(&self, n: u32) -> u32 {
        n.clamp(1, T::POINTS as u32).next_power_of_two()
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
        let h = key2(self.key, dim as u64, T::DOMAINS[0]);
        let s = self.shuffles.element(2 * dim as usize, index, h as u32);
        stratum_value(s, self.spp, key2(h, index as u64, 0) as u32)
    }

    fn value_2d(&mut self, index: u32, dim: u32) -> [f32; 2] {
        // point_bits with the shuffle from the pixel's cache.
        let h = key2(self.key, dim as u64, T::DOMAINS[1]);
        let j = if dim == 0 {
            index % self.spp
        } else {
            self.shuffles
                .element(2 * dim as usize + 1, index, (h >> 32) as u32)
        };
        let p = self.table.point(h, j);
        [bits_to_f32(p[0]), bits_to_f32(p[1])]
    }

    fn fill_array_1d(&mut self, index: u32, array: &ArrayLayout, out: &mut [f32]) {
        let n = out.len() as u32;
        let slot = 2 * array.first_dim as usize;
        // Sample `index` takes every `samples`-th of the pixel's `samples · n`
        // strata, from its block on: its own values span [0, 1).
        let at = self.array_place(slot, index, n, array, T::DOMAINS[2]);
        let order = key2(at.hash, index as u64, 1);
        let perm = &mut self.scratch[..scratch_len(n)];
        Permutation::new(n, order as u32).fill(perm);
        for (t, (&s, v)) in perm.iter().zip(out.iter_mut()).enumerate() {
            let jitter = key2(order, t as u64, 0) as u32;
            *v = stratum_value(s * at.samples + at.block, at.samples * n, jitter);
        }
    }

    fn fill_array_2d(&mut self, index: u32, array: &ArrayLayout, out: &mut [[f32; 2]]) {
        let n = (out.len() as u32).min(T::POINTS as u32);
        let slot = 2 * array.first_dim as usize + 1;
        let at = self.array_place(slot, index, n, array, T::DOMAINS[3]);
        let perm = &mut self.scratch[..scratch_len(n)];
        Permutation::new(n, (key2(at.hash, index as u64, 1) >> 32) as u32).fill(perm);
        for (t, v) in out.iter_mut().enumerate() {
            // Elements beyond the table's points repeat it (modulo n).
            let p = self
                .table
                .point(at.hash, at.block * n + perm[t % n as usize]);
            *v = [bits_to_f32(p[0]), bits_to_f32(p[1])];
        }
    }
}

/// Where one sample's `n` array values sit among its pixel's
/// ([`TablePattern::array_place`]).
struct ArrayPlace {
    /// The sample's block among the pixel's `samples` blocks of `n`.
    block: u32,
    /// Samples sharing the array's points: spp, or 1 when each sample
    /// randomises its own.
    samples: u32,
    /// The randomisation hash of the points.
    hash: u64,
}

impl<T: PointTable> TablePattern<T> {
    /// Where sample `index`'s `n` array values sit: normally a shuffled block
    /// of the pixel's `spp · n`, with one hash of the array for all its
    /// samples, so that together the pixel's arrays are the first `spp · n`
    /// table points (1D: strata), stratified as one set; if those would
    /// exceed the table, the sample's own `n` points with its own hash.
    fn array_place(
        &mut self,
        slot: usize,
        index: u32,
        n: u32,
        array: &ArrayLayout,
        domain: u64,
    ) -> ArrayPlace {
        let dim = array.first_dim as u64;
        if self.spp as u64 * n as u64 > T::POINTS as u64 {
            return ArrayPlace {
                block: 0,
                samples: 1,
                hash: key2(self.key, dim, index as u64 ^ domain),
            };
        }
        let hash = key2(self.key, dim, domain ^ 0x0a77_a75e);
        ArrayPlace {
            block: self.shuffles.element(slot, index, hash as u32),
            samples: self.spp,
            hash,
        }
    }
}
