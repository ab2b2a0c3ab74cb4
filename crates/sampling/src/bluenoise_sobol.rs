//! The screen-space blue-noise Sobol' sampler (`bluenoisesobol`), after
//! Heitz, Belcour, Ostromoukhov, Coeurjolly & Iehl, "A Low-Discrepancy
//! Sampler that Distributes Monte Carlo Errors as a Blue Noise in Screen
//! Space" (SIGGRAPH 2019 Talks).
//!
//! **Pattern.** Every 2D pair of dimensions reads Sobol' dimensions 0–1 of
//! its own Owen-scrambled Sobol' sequence, shared by all pixels
//! ([`crate::bluenoise_keys::sequence_seed`]; 1D values read Sobol'
//! dimension 0); each pixel reads it through its own ranking and scrambling
//! keys ([`crate::bluenoise_keys::key_point`]): sample `i` of a 2D pair is
//! point `i ⊕ r`, its top 16 bits XORed with `s_x, s_y`. `spp` is rounded up
//! to a power of two, so a pixel's samples are an aligned block of the
//! sequence, digitally shifted: every pair is a (0, log2 spp, 2)-net in every
//! pixel and for every power-of-two prefix (tested for the film and a light
//! array). (The paper reads Sobol' dimension `d` for dimension `d`; its
//! higher pairs are (t, m, 2)-nets with t up to 3, which cost 1.7×
//! zsobol's relMSE on the Buddha's soft shadow: see
//! [`crate::bluenoise_keys::sequence_seed`].)
//!
//! **Keys.** For the 2D pairs at [`OPTIMISED_DIMS`] — film 0–1 and 5–6 (the
//! first requested 2D array, e.g. a direct-lighting render's first light
//! samples, or else the first `get_2d`) — the keys come from a 128 × 128
//! tile optimised for the pixel's point count (`spp`, or `spp · n` for an
//! array of `n`; 1 … 256, larger counts use the 256 tile) so that the
//! pixels' errors on edge-like test integrands form blue noise
//! ([`crate::bluenoise_keys`], data file `data/bluenoise_keys.bin`); the
//! tile repeats over the image, each pair's tiles shifted and turned (one of
//! the square's 8 symmetries, which keep the optimised property) by a hash
//! of (seed, pair). (The lens pair is not optimised: the shared scenes use
//! pinhole cameras; each optimised pair costs 9 tiles, 884 KiB.) Every other dimension takes
//! keys hashed from (seed, pixel, dimension): white-noise error, still
//! stratified. Each pixel's keys are uniformly distributed (the optimiser only
//! permutes independent random keys among the pixels), so every value is
//! uniform on [0, 1).
//!
//! **Arrays.** An `n`-value array (rounded to a power of two) of sample `i`
//! takes points `i·n + j` (`j < n`) through the pair's keys: the pixel's
//! `spp · n` array points are one aligned block of the sequence, which is
//! what the optimiser's prefixes of 1 … 256 points describe.
//!
//! **Dimension layout.** Default ([`crate::sampler`]): film 0–1, time 2,
//! lens 3–4, arrays from 5, then `get_*`; every dimension is stratified.

use std::sync::OnceLock;

use crate::bluenoise_keys::{
    Key, KeyTile, LOG2_COUNTS, decode, key_point, key_point_in, key_value, sequence_seed,
};
use crate::pattern::{ArrayLayout, PixelPattern, key2, pixel_key};
use crate::radical_inverse::bits_to_f32;
use crate::rng::hash_keys;

/// First dimensions of the 2D pairs whose keys are optimised: the film and
/// the first requested 2D array (a direct-lighting render's first light
/// samples) or, without arrays, the first `get_2d`.
pub const OPTIMISED_DIMS: [u32; 2] = [0, 5];

/// The optimised key tiles of `data/bluenoise_keys.bin`: for each entry of
/// [`OPTIMISED_DIMS`], one per count of
/// [`crate::bluenoise_keys::LOG2_COUNTS`], in that order.
pub fn key_tiles() -> &'static [KeyTile] {
    static T: OnceLock<Vec<KeyTile>> = OnceLock::new();
    T.get_or_init(|| {
        let tiles = decode(include_bytes!("../data/bluenoise_keys.bin")).unwrap_or_else(|e| {
            panic!(
                "crates/sampling/data/bluenoise_keys.bin: {e} (regenerate it: see the bluenoise_keys module)"
            )
        });
        let got: Vec<(u32, u32)> = tiles.iter().map(|t| (t.sobol_dim, t.log2_count)).collect();
        assert_eq!(
            got,
            tile_order(),
            "crates/sampling/data/bluenoise_keys.bin holds tiles for other dimensions or counts"
        );
        tiles
    })
}

/// (Sobol' dimension, log2 count) of every tile, in file order.
pub fn tile_order() -> Vec<(u32, u32)> {
    OPTIMISED_DIMS
        .iter()
        .flat_map(|&d| LOG2_COUNTS.map(move |m| (d, m)))
        .collect()
}

/// Index of the tile for the pair at `dim` (an entry of [`OPTIMISED_DIMS`]
/// at position `pair`) with `2^log2_count` points per pixel (counts above the
/// largest use the largest).
#[inline]
fn tile_index(pair: usize, log2_count: u32) -> usize {
    let counts = LOG2_COUNTS.end() - LOG2_COUNTS.start() + 1;
    pair * counts as usize + (log2_count.min(*LOG2_COUNTS.end()) - LOG2_COUNTS.start()) as usize
}

/// Where a tile lies over the image: a toroidal offset and one of the 8
/// symmetries of the square (bit 0: mirror x, bit 1: mirror y, bit 2: swap).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Placement {
    offset: [u32; 2],
    symmetry: u32,
}

/// The blue-noise Sobol' pattern.
#[derive(Clone, Debug)]
pub struct BlueNoiseSobolPattern {
    spp: u32,
    log2_spp: u32,
    seed: u64,
    key: u64,
    pixel: [i32; 2],
    /// The current pixel's keys for the optimised pairs at `spp` points.
    keys: [Key; OPTIMISED_DIMS.len()],
    placements: [Placement; OPTIMISED_DIMS.len()],
}

impl BlueNoiseSobolPattern {
    /// `spp` (rounded up to a power of two) samples per pixel.
    pub fn new(spp: u32, seed: u64) -> Self {
        let spp = spp.clamp(1, 1 << 24).next_power_of_two();
        let placements = std::array::from_fn(|t| {
            let h = hash_keys(seed ^ 0x626e_736f_626f_6c00, &[t as u64]);
            Placement {
                offset: [h as u32, (h >> 32) as u32],
                symmetry: (hash_keys(h, &[1]) & 7) as u32,
            }
        });
        BlueNoiseSobolPattern {
            spp,
            log2_spp: spp.trailing_zeros(),
            seed,
            key: 0,
            pixel: [0, 0],
            keys: [Key::default(); OPTIMISED_DIMS.len()],
            placements,
        }
    }

    /// The key at pixel `p` of the optimised pair `pair` for pixels of
    /// `2^log2_count` points.
    fn tile_key(&self, pair: usize, log2_count: u32, p: [i32; 2]) -> Key {
        let tile = &key_tiles()[tile_index(pair, log2_count)];
        let side = tile.side as i64;
        let pl = self.placements[pair];
        let mut x = (p[0] as i64).rem_euclid(side);
        let mut y = (p[1] as i64).rem_euclid(side);
        if pl.symmetry & 1 != 0 {
            x = side - 1 - x;
        }
        if pl.symmetry & 2 != 0 {
            y = side - 1 - y;
        }
        if pl.symmetry & 4 != 0 {
            std::mem::swap(&mut x, &mut y);
        }
        let x = (x + pl.offset[0] as i64).rem_euclid(side) as usize;
        let y = (y + pl.offset[1] as i64).rem_euclid(side) as usize;
        tile.keys[y * tile.side + x]
    }

    /// The current pixel's key of the 2D pair at `dim` for pixels of
    /// `2^log2_count` points.
    #[inline]
    fn pair_key(&self, dim: u32, log2_count: u32) -> Key {
        match OPTIMISED_DIMS.iter().position(|&d| d == dim) {
            Some(t) if log2_count == self.log2_spp => self.keys[t],
            Some(t) => self.tile_key(t, log2_count, self.pixel),
            None => {
                let h = key2(self.key, dim as u64, 0x62);
                Key {
                    rank: h as u16,
                    scramble: [(h >> 16) as u16, (h >> 32) as u16],
                }
            }
        }
    }

    /// Point `i` of the pair at `dim` whose pixel holds `2^log2_count` points.
    #[inline]
    fn point(&self, i: u32, dim: u32, log2_count: u32) -> [f32; 2] {
        let p = key_point(self.pair_key(dim, log2_count), i, dim);
        [bits_to_f32(p[0]), bits_to_f32(p[1])]
    }
}

impl PixelPattern for BlueNoiseSobolPattern {
    fn name(&self) -> &'static str {
        "bluenoisesobol"
    }

    fn samples_per_pixel(&self) -> u32 {
        self.spp
    }

    fn round_count(&self, n: u32) -> u32 {
        n.max(1).next_power_of_two()
    }

    fn start_pixel(&mut self, pixel: [i32; 2]) {
        self.key = pixel_key(self.seed, pixel);
        self.pixel = pixel;
        self.keys = std::array::from_fn(|t| self.tile_key(t, self.log2_spp, pixel));
    }

    fn value_1d(&mut self, index: u32, dim: u32) -> f32 {
        let h = key2(self.key, dim as u64, 0x61);
        bits_to_f32(key_value(h as u16, (h >> 16) as u16, index, dim))
    }

    fn value_2d(&mut self, index: u32, dim: u32) -> [f32; 2] {
        self.point(index, dim, self.log2_spp)
    }

    fn fill_array_1d(&mut self, index: u32, array: &ArrayLayout, out: &mut [f32]) {
        let n = out.len() as u32;
        for (j, v) in out.iter_mut().enumerate() {
            *v = self.value_1d(
                index.wrapping_mul(n).wrapping_add(j as u32),
                array.first_dim,
            );
        }
    }

    fn fill_array_2d(&mut self, index: u32, array: &ArrayLayout, out: &mut [[f32; 2]]) {
        let n = out.len() as u32;
        // The pixel's spp · n array points: the tile for that count.
        let log2_count = self.log2_spp + n.max(1).next_power_of_two().trailing_zeros();
        let dim = array.first_dim;
        let key = self.pair_key(dim, log2_count);
        let seed = sequence_seed(dim);
        for (j, v) in out.iter_mut().enumerate() {
            let i = index.wrapping_mul(n).wrapping_add(j as u32);
            let p = key_point_in(key, i, seed);
            *v = [bits_to_f32(p[0]), bits_to_f32(p[1])];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_data_file_holds_128_tiles_of_permuted_random_keys() {
        let tiles = key_tiles();
        assert_eq!(tiles.len(), 18);
        for t in tiles {
            assert_eq!(t.side, 128);
            // Keys are spread: the top 4 bits of the ranks fill 16 bins evenly
            // (16384 keys: 1024 ± 5 sd of 31).
            let mut bins = [0u32; 16];
            for k in &t.keys {
                bins[(k.rank >> 12) as usize] += 1;
            }
            assert!(bins.iter().all(|&b| (869..=1179).contains(&b)), "{bins:?}");
        }
    }
}
