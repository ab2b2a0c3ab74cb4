//! Per-pixel caches of the sample-index shuffles, and the per-slot marks
//! ([`PixelStamps`]) that every per-pixel cache of the samplers uses.
//!
//! A stratified or (0,2)-sequence pixel hands its `spp` strata (points) to
//! the sample indices through one random permutation per pixel and
//! dimension. Evaluated one value at a time, every value pays a whole
//! Feistel evaluation; a [`ShuffleCache`] instead computes a dimension's
//! permutation whole ([`Permutation::fill`], vectorised) the first time the
//! pixel asks for that dimension, and answers the other samples of the pixel
//! by a table look-up. The values are exactly those of
//! [`crate::permute::permutation_element`]: the cache only changes when they
//! are computed, never what they are, so the order of calls does not matter.
//!
//! The buffers are allocated when the cache is created and grown only in
//! [`ShuffleCache::start_pixel`] (after a pixel asked for more slots than it
//! held); slots beyond the capacity are evaluated directly, so `get_1d`,
//! `get_2d` and `start_sample` never allocate.

use crate::permute::{Permutation, scratch_len};

/// Slots a new cache holds (2 per dimension: 1D and 2D shuffles).
const INITIAL_SLOTS: usize = 64;
/// Upper bound of the table, in entries (4 MiB).
const MAX_ENTRIES: usize = 1 << 20;

/// The permutations of `0 … n-1` (n = samples per pixel) of the current
/// pixel, one per slot, each computed on first use in the pixel.
#[derive(Clone, Debug)]
pub struct ShuffleCache {
    n: u32,
    stride: usize,
    max_slots: usize,
    /// Which slots hold the current pixel's table.
    stamps: PixelStamps,
    table: Vec<u32>,
    /// One more than the highest slot asked for since the buffers last grew.
    wanted: usize,
}

impl ShuffleCache {
    /// A cache of permutations of `0 … n-1`.
    pub fn new(n: u32) -> Self {
        let stride = scratch_len(n);
        let max_slots = (MAX_ENTRIES / stride).min(1 << 14);
        let slots = INITIAL_SLOTS.min(max_slots);
        ShuffleCache {
            n,
            stride,
            max_slots,
            stamps: PixelStamps::new(slots),
            table: vec![0; slots * stride],
            wanted: 0,
        }
    }

    /// Begins a pixel: forgets every table (the seeds change with the pixel)
    /// and grows the buffers if the last pixels asked for more slots.
    pub fn start_pixel(&mut self) {
        let slots = self.stamps.len();
        if self.wanted > slots && slots < self.max_slots {
            let grown = self.wanted.next_power_of_two().min(self.max_slots);
            self.stamps.grow(grown);
            self.table.resize(grown * self.stride, 0);
        }
        self.stamps.start_pixel();
    }

    /// Element `i` (modulo `n`) of the permutation chosen by `seed`, kept in
    /// slot `slot`. Within a pixel a slot must always be asked with the same
    /// seed (the callers derive both from the dimension).
    #[inline]
    pub fn element(&mut self, slot: usize, i: u32, seed: u32) -> u32 {
        let n = self.n;
        if n <= 1 {
            return 0;
        }
        if slot >= self.stamps.len() {
            self.wanted = self.wanted.max(slot + 1);
            return Permutation::new(n, seed).element(i);
        }
        let row = &mut self.table[slot * self.stride..(slot + 1) * self.stride];
        if self.stamps.claim(slot) {
            Permutation::new(n, seed).fill(row);
        }
        row[if i < n { i } else { i % n } as usize]
    }
}

/// Per slot, whether it was filled since the current pixel began: a
/// pixel starts in O(1) (a generation count; the marks are cleared only
/// when the count wraps). Shared by the per-pixel caches of the samplers.
#[derive(Clone, Debug)]
pub struct PixelStamps {
    generation: u32,
    /// `stamps[s] == generation`: slot `s` is filled for the current pixel.
    stamps: Vec<u32>,
}

impl PixelStamps {
    /// `slots` slots, none filled.
    pub fn new(slots: usize) -> Self {
        PixelStamps {
            generation: 1,
            stamps: vec![0; slots],
        }
    }

    /// The number of slots.
    pub fn len(&self) -> usize {
        self.stamps.len()
    }

    /// True if there are no slots.
    pub fn is_empty(&self) -> bool {
        self.stamps.is_empty()
    }

    /// Grows to `slots` slots (the new ones not filled).
    pub fn grow(&mut self, slots: usize) {
        self.stamps.resize(slots.max(self.stamps.len()), 0);
    }

    /// Begins a pixel: no slot is filled.
    pub fn start_pixel(&mut self) {
        if self.generation == u32::MAX {
            self.stamps.fill(0);
            self.generation = 0;
        }
        self.generation += 1;
    }

    /// True if `slot` was not filled yet in this pixel, and marks it filled
    /// (the caller fills it now).
    #[inline]
    pub fn claim(&mut self, slot: usize) -> bool {
        let fresh = self.stamps[slot] != self.generation;
        self.stamps[slot] = self.generation;
        fresh
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::permute::permutation_element;

    #[test]
    fn cached_elements_equal_direct_ones_in_any_order() {
        for n in [1u32, 2, 3, 4, 6, 16, 100] {
            let mut c = ShuffleCache::new(n);
            for pixel in 0..3u32 {
                c.start_pixel();
                // Slots far beyond the capacity take the direct path first,
                // then (after a later start_pixel) the grown cache.
                for _ in 0..2 {
                    for slot in [0usize, 5, 63, 64, 200, 5] {
                        for i in (0..n + 2).rev() {
                            let seed = pixel * 7919 + slot as u32 * 31;
                            assert_eq!(
                                c.element(slot, i, seed),
                                permutation_element(i, n, seed),
                                "n {n} pixel {pixel} slot {slot} i {i}"
                            );
                        }
                    }
                }
            }
            assert!(n <= 1 || c.stamps.len() > 200, "grew to {}", c.stamps.len());
        }
    }

    #[test]
    fn a_new_pixel_recomputes_its_tables() {
        let mut c = ShuffleCache::new(8);
        c.start_pixel();
        let a: Vec<u32> = (0..8).map(|i| c.element(3, i, 11)).collect();
        c.start_pixel();
        let b: Vec<u32> = (0..8).map(|i| c.element(3, i, 12)).collect();
        assert_eq!(
            b,
            (0..8)
                .map(|i| permutation_element(i, 8, 12))
                .collect::<Vec<_>>()
        );
        assert_ne!(a, b);
    }
}
