//! The best-candidate sampler (pbrt-v1 `bestcandidate`).
//!
//! **Pattern.** A table of 4096 five-dimensional samples (image x, y, time,
//! lens u, v) is computed once (deterministically) by Mitchell's
//! best-candidate algorithm ("Spectrally optimal sampling for distribution ray
//! tracing", SIGGRAPH 1991) on the unit torus: each new image position is the
//! one, among `min(k + 1, 400)` uniform candidates, farthest from the `k`
//! positions placed so far. Its time and lens values are likewise the best of
//! 16 candidates, judged by their distance (in time, resp. on the lens) to
//! the samples already placed near it in the image. As in pbrt-v1 the table
//! covers a tile of `w × w` pixels, `w = 64 / √spp`, repeated over the image
//! (a periodic pattern); time and lens values get a random toroidal shift per
//! tile.
//!
//! **Samples per pixel.** Because the tile is not aligned with pixels and
//! best-candidate points are not stratified per pixel, a pixel receives
//! `spp` samples only *on average* (exactly `4096 / w²` per tile): an
//! individual pixel receives any count near it — with `spp = 1` some pixels
//! get 0 and some 2 or 3. [`crate::Sampler::pixel_sample_count`] tells the
//! real count after `start_pixel`; loop over it. `samples_per_pixel()`
//! reports the nominal `spp`. Measured over 256 × 256 pixels:
//!
//! | spp | samples a pixel receives (share of pixels) |
//! |---|---|
//! | 1 | 0: 14.4 %, 1: 71.4 %, 2: 13.9 %, 3: 0.2 % |
//! | 2 | 0: 0.2 %, 1: 26.0 %, 2: 49.5 %, 3: 22.2 %, 4: 2.1 % |
//! | 4 | 2: 4.0 %, 3: 24.4 %, 4: 43.8 %, 5: 23.5 %, 6: 4.0 %, 7: 0.3 % |
//! | 16 | 12–13: 2.4 %, 14: 12.5 %, 15: 24.6 %, 16: 21.9 %, 17: 23.4 %, 18: 12.1 %, 19–20: 3.1 % |
//!
//! A sample index at or beyond the real count gets
//! independent uniform (hashed) values, so a renderer that loops over
//! `samples_per_pixel()` still integrates correctly, without the pattern.
//!
//! **Other dimensions** (pbrt-v1): each requested array of a sample is an
//! independently scrambled (0,2)-sequence (1D: Van der Corput) of its `n`
//! points; each later `get_1d`/`get_2d` dimension is a scrambled (0,2)
//! point set over the pixel's samples, shuffled.
//!
//! **Dimension layout.** The default one of [`crate::sampler`]: film 0–1,
//! time 2, lens 3–4, arrays from 5 (light samples of a direct-lighting render
//! at 5–6), then the `get_*` dimensions.

use std::sync::OnceLock;

use crate::base2::{sample_02, van_der_corput};
use crate::pattern::{ArrayLayout, PixelPattern, hashed_uniform, key2, pixel_key};
use crate::permute::{Permutation, permutation_element, scratch_len};
use crate::radical_inverse::bits_to_f32;
use crate::rng::{ONE_MINUS_EPSILON_F32, Pcg32};

/// Number of samples in the best-candidate table.
pub const TABLE_SIZE: usize = 4096;
const GRID: usize = 64;

/// Seed of the table's generator (the bytes of "bestcand").
pub const TABLE_SEED: u64 = 0x6265_7374_6361_6e64;

/// The best-candidate table: `[x, y, time, lens u, lens v]`, as
/// [`compute_table`] makes it. It is shipped in
/// `data/best_candidate_table.bin` (little-endian `f32` bits, 20 bytes a
/// sample), because computing it takes about 1.4 G instructions — most of a
/// small render — and decoded once per process. A test proves the file
/// bit-identical to [`compute_table`]'s output; the example
/// `write_best_candidate_table` rewrites it.
pub fn best_candidate_table() -> &'static [[f32; 5]] {
    static T: OnceLock<Vec<[f32; 5]>> = OnceLock::new();
    T.get_or_init(|| {
        decode_table(include_bytes!("../data/best_candidate_table.bin")).unwrap_or_else(|e| {
            panic!(
                "crates/sampling/data/best_candidate_table.bin: {e} (regenerate it: cargo run --release -p nyquist-sampling --example write_best_candidate_table)"
            )
        })
    })
}

/// Computes the table from scratch: [`TABLE_SIZE`] samples by the
/// best-candidate algorithm with [`TABLE_SEED`] (what the shipped file holds).
pub fn compute_table() -> Vec<[f32; 5]> {
    build_table(TABLE_SIZE, TABLE_SEED)
}

/// The bytes of a table as the shipped file holds them.
pub fn encode_table(table: &[[f32; 5]]) -> Vec<u8> {
    table
        .iter()
        .flat_map(|s| s.iter().flat_map(|v| v.to_bits().to_le_bytes()))
        .collect()
}

/// Reads a table written by [`encode_table`]; it must hold [`TABLE_SIZE`] samples.
pub fn decode_table(bytes: &[u8]) -> Result<Vec<[f32; 5]>, String> {
    if bytes.len() != TABLE_SIZE * 20 {
        return Err(format!(
            "{} bytes, expected {} ({TABLE_SIZE} samples of 5 f32)",
            bytes.len(),
            TABLE_SIZE * 20
        ));
    }
    Ok(bytes
        .chunks_exact(20)
        .map(|c| {
            std::array::from_fn(|k| {
                f32::from_bits(u32::from_le_bytes([
                    c[4 * k],
                    c[4 * k + 1],
                    c[4 * k + 2],
                    c[4 * k + 3],
                ]))
            })
        })
        .collect())
}

fn torus_d2(a: [f64; 2], b: [f64; 2]) -> f64 {
    let mut s = 0.0;
    for k in 0..2 {
        let d = (a[k] - b[k]).abs();
        let d = d.min(1.0 - d);
        s += d * d;
    }
    s
}

fn build_table(n: usize, seed: u64) -> Vec<[f32; 5]> {
    let mut rng = Pcg32::new(seed, 1);
    let mut pts: Vec<[f64; 5]> = Vec::with_capacity(n);
    let mut grid: Vec<Vec<u32>> = vec![Vec::new(); GRID * GRID];
    let cell = |p: [f64; 2]| -> (usize, usize) {
        (
            ((p[0] * GRID as f64) as usize).min(GRID - 1),
            ((p[1] * GRID as f64) as usize).min(GRID - 1),
        )
    };
    // Nearest squared distance from `p` to any placed image position.
    let nearest = |pts: &[[f64; 5]], grid: &[Vec<u32>], p: [f64; 2]| -> f64 {
        if pts.is_empty() {
            return f64::INFINITY;
        }
        let (cx, cy) = cell(p);
        let mut best = f64::INFINITY;
        for r in 0..=(GRID / 2) as i64 {
            // Once a point is found at ring r, points beyond ring r+1 cannot be closer.
            let ring_min = (r as f64 - 1.0).max(0.0) / GRID as f64;
            if best < ring_min * ring_min {
                break;
            }
            for dy in -r..=r {
                for dx in -r..=r {
                    if dx.abs() != r && dy.abs() != r {
                        continue;
                    }
                    let gx = (cx as i64 + dx).rem_euclid(GRID as i64) as usize;
                    let gy = (cy as i64 + dy).rem_euclid(GRID as i64) as usize;
                    for &q in &grid[gy * GRID + gx] {
                        let q = pts[q as usize];
                        best = best.min(torus_d2(p, [q[0], q[1]]));
                    }
                }
            }
        }
        best
    };
    for k in 0..n {
        let candidates = (k + 1).min(400);
        let mut best_p = [0.0; 2];
        let mut best_d = -1.0;
        for _ in 0..candidates {
            let p = [rng.uniform_f64(), rng.uniform_f64()];
            let d = nearest(&pts, &grid, p);
            if d > best_d {
                best_d = d;
                best_p = p;
            }
        }
        // Time and lens: best of 16 against the samples in the 5×5 neighbouring cells.
        let (cx, cy) = cell(best_p);
        let mut near: Vec<[f64; 5]> = Vec::new();
        for dy in -2i64..=2 {
            for dx in -2i64..=2 {
                let gx = (cx as i64 + dx).rem_euclid(GRID as i64) as usize;
                let gy = (cy as i64 + dy).rem_euclid(GRID as i64) as usize;
                near.extend(grid[gy * GRID + gx].iter().map(|&q| pts[q as usize]));
            }
        }
        let mut best_t = rng.uniform_f64();
        let mut best_td = -1.0;
        let mut best_l = [rng.uniform_f64(), rng.uniform_f64()];
        let mut best_ld = -1.0;
        for _ in 0..16 {
            let t = rng.uniform_f64();
            let td = near
                .iter()
                .map(|q| {
                    let d = (t - q[2]).abs();
                    d.min(1.0 - d)
                })
                .fold(f64::INFINITY, f64::min);
            if td > best_td {
                best_td = td;
                best_t = t;
            }
            let l = [rng.uniform_f64(), rng.uniform_f64()];
            let ld = near
                .iter()
                .map(|q| torus_d2(l, [q[3], q[4]]))
                .fold(f64::INFINITY, f64::min);
            if ld > best_ld {
                best_ld = ld;
                best_l = l;
            }
        }
        grid[cy * GRID + cx].push(k as u32);
        pts.push([best_p[0], best_p[1], best_t, best_l[0], best_l[1]]);
    }
    pts.iter()
        .map(|p| p.map(|v| (v as f32).min(ONE_MINUS_EPSILON_F32)))
        .collect()
}

/// Table samples bucketed in a 64×64 grid over the unit square (for lookup).
fn table_grid() -> &'static [Vec<u16>] {
    static G: OnceLock<Vec<Vec<u16>>> = OnceLock::new();
    G.get_or_init(|| {
        let mut g = vec![Vec::new(); GRID * GRID];
        for (k, p) in best_candidate_table().iter().enumerate() {
            let cx = ((p[0] as f64 * GRID as f64) as usize).min(GRID - 1);
            let cy = ((p[1] as f64 * GRID as f64) as usize).min(GRID - 1);
            g[cy * GRID + cx].push(k as u16);
        }
        g
    })
}

/// One sample of a pixel: the tile it comes from and its table index.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
struct Entry {
    tile: [i64; 2],
    index: u16,
}

/// The best-candidate pattern.
#[derive(Clone, Debug)]
pub struct BestCandidatePattern {
    spp: u32,
    tile_width: f64,
    seed: u64,
    key: u64,
    pixel: [i32; 2],
    entries: Vec<Entry>,
    /// The permutation table of the longest array (filled per sample).
    scratch: Vec<u32>,
}

impl BestCandidatePattern {
    /// A nominal `spp` samples per pixel.
    pub fn new(spp: u32, seed: u64) -> Self {
        let spp = spp.clamp(1, TABLE_SIZE as u32);
        BestCandidatePattern {
            spp,
            tile_width: (TABLE_SIZE as f64).sqrt() / (spp as f64).sqrt(),
            seed,
            key: 0,
            pixel: [0, 0],
            entries: Vec::new(),
            scratch: Vec::new(),
        }
    }

    /// Side of the table tile in pixels (`64 / √spp`).
    pub fn tile_width(&self) -> f64 {
        self.tile_width
    }

    /// Raster position of table sample `k` in tile `tile` (axis `a`).
    #[inline]
    fn raster(&self, tile: i64, u: f32) -> f64 {
        tile as f64 * self.tile_width + self.tile_width * u as f64
    }

    fn tile_shift(&self, tile: [i64; 2], what: u64) -> f32 {
        let h = crate::rng::hash_keys(self.seed, &[tile[0] as u64, tile[1] as u64, what]);
        bits_to_f32((h >> 32) as u32)
    }

    fn wrap(v: f32, shift: f32) -> f32 {
        let s = v + shift;
        let s = if s >= 1.0 { s - 1.0 } else { s };
        s.clamp(0.0, ONE_MINUS_EPSILON_F32)
    }
}

impl PixelPattern for BestCandidatePattern {
    fn builds_pixel_tables(&self) -> bool {
        true
    }
    fn name(&self) -> &'static str {
        "bestcandidate"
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
        self.pixel = pixel;
        self.key = pixel_key(self.seed, pixel);
        self.entries.clear();
        let table = best_candidate_table();
        let grid = table_grid();
        let w = self.tile_width;
        let (x0, y0) = (pixel[0] as f64, pixel[1] as f64);
        for ty in ((y0 / w).floor() as i64 - 1)..=((y0 + 1.0) / w).floor() as i64 {
            for tx in ((x0 / w).floor() as i64 - 1)..=((x0 + 1.0) / w).floor() as i64 {
                // The pixel in this tile's unit coordinates, with a one-cell margin.
                let ux0 = (x0 - tx as f64 * w) / w;
                let ux1 = (x0 + 1.0 - tx as f64 * w) / w;
                let uy0 = (y0 - ty as f64 * w) / w;
                let uy1 = (y0 + 1.0 - ty as f64 * w) / w;
                if ux1 < 0.0 || ux0 >= 1.0 || uy1 < 0.0 || uy0 >= 1.0 {
                    continue;
                }
                let c = |u: f64| ((u * GRID as f64).floor() as i64).clamp(0, GRID as i64 - 1);
                for cy in (c(uy0) - 1).max(0)..=(c(uy1) + 1).min(GRID as i64 - 1) {
                    for cx in (c(ux0) - 1).max(0)..=(c(ux1) + 1).min(GRID as i64 - 1) {
                        for &k in &grid[(cy * GRID as i64 + cx) as usize] {
                            let p = table[k as usize];
                            if self.raster(tx, p[0]).floor() == x0
                                && self.raster(ty, p[1]).floor() == y0
                            {
                                self.entries.push(Entry {
                                    tile: [tx, ty],
                                    index: k,
                                });
                            }
                        }
                    }
                }
            }
        }
        self.entries.sort_unstable();
    }

    fn pixel_sample_count(&self) -> u32 {
        self.entries.len() as u32
    }

    fn value_1d(&mut self, index: u32, dim: u32) -> f32 {
        let count = self.entries.len() as u32;
        if index >= count {
            return hashed_uniform(self.key, index, dim);
        }
        if dim == 2 {
            let e = self.entries[index as usize];
            let t = best_candidate_table()[e.index as usize][2];
            return Self::wrap(t, self.tile_shift(e.tile, 2));
        }
        let k = key2(self.key, dim as u64, 0x01);
        let j = permutation_element(index, count, k as u32);
        bits_to_f32(van_der_corput(j, (k >> 32) as u32))
    }

    fn value_2d(&mut self, index: u32, dim: u32) -> [f32; 2] {
        let count = self.entries.len() as u32;
        if index >= count {
            return [
                hashed_uniform(self.key, index, dim),
                hashed_uniform(self.key, index, dim + 1),
            ];
        }
        let e = self.entries[index as usize];
        let p = best_candidate_table()[e.index as usize];
        match dim {
            0 => {
                let fx = self.raster(e.tile[0], p[0]) - self.pixel[0] as f64;
                let fy = self.raster(e.tile[1], p[1]) - self.pixel[1] as f64;
                [
                    (fx as f32).clamp(0.0, ONE_MINUS_EPSILON_F32),
                    (fy as f32).clamp(0.0, ONE_MINUS_EPSILON_F32),
                ]
            }
            3 => [
                Self::wrap(p[3], self.tile_shift(e.tile, 3)),
                Self::wrap(p[4], self.tile_shift(e.tile, 4)),
            ],
            _ => {
                let k = key2(self.key, dim as u64, 0x02);
                let j = permutation_element(index, count, k as u32);
                let h = key2(k, 1, 2);
                let q = sample_02(j, [h as u32, (h >> 32) as u32]);
                [bits_to_f32(q[0]), bits_to_f32(q[1])]
            }
        }
    }

    fn fill_array_1d(&mut self, index: u32, array: &ArrayLayout, out: &mut [f32]) {
        let h = key2(self.key, array.first_dim as u64, index as u64);
        let n = out.len() as u32;
        let perm = &mut self.scratch[..scratch_len(n)];
        Permutation::new(n, (h >> 32) as u32).fill(perm);
        for (&t, v) in perm.iter().zip(out.iter_mut()) {
            *v = bits_to_f32(van_der_corput(t, h as u32));
        }
    }

    fn fill_array_2d(&mut self, index: u32, array: &ArrayLayout, out: &mut [[f32; 2]]) {
        let h = key2(self.key, array.first_dim as u64, index as u64);
        let inner = key2(h, 0, 0) as u32;
        let n = out.len() as u32;
        let perm = &mut self.scratch[..scratch_len(n)];
        Permutation::new(n, inner).fill(perm);
        for (&t, v) in perm.iter().zip(out.iter_mut()) {
            let q = sample_02(t, [h as u32, (h >> 32) as u32]);
            *v = [bits_to_f32(q[0]), bits_to_f32(q[1])];
        }
    }
}
