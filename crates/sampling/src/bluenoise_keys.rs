//! Per-pixel keys of an Owen-scrambled Sobol' sequence, optimised over a
//! tile of pixels so that the pixels' integration errors form blue noise —
//! the method of Heitz, Belcour, Ostromoukhov, Coeurjolly & Iehl, "A
//! Low-Discrepancy Sampler that Distributes Monte Carlo Errors as a Blue
//! Noise in Screen Space" (SIGGRAPH 2019 Talks), with nyquist's own
//! optimiser. [`crate::bluenoise_sobol`] is the sampler that reads them.
//!
//! **Keys.** One Owen-scrambled Sobol' sequence per dimension pair is shared
//! by every pixel ([`sequence_seed`]; Sobol' dimensions 0–1, scrambled from
//! [`BASE_SEED`]). A pixel's key for a 2D dimension pair is a *ranking key*
//! `r` and two *scrambling keys* `s_x, s_y` (16 bits each): the pixel's
//! sample `i` is the sequence's point `i ⊕ r`, its top 16 bits XORed with
//! `s_x`, `s_y` ([`key_point`]). For `N = 2^m` samples, `i ⊕ r` for
//! `i < N` is the aligned block of `N` indices that contains `r`, so the
//! ranking key picks which block (a (t,m,2)-net: Owen scrambling keeps nets)
//! and the scrambling keys shift it digitally (which keeps nets too); every
//! power-of-two prefix of the pixel's samples is such a block.
//!
//! **Optimisation** ([`optimise_tile`]). The errors a key's point set makes
//! on a fixed set of test integrands — [`TEST_INTEGRANDS`] random half-plane
//! indicators of the unit square, the Heaviside functions of the paper, with
//! exact areas — with its first `N` points form the key's error vector `e`
//! (normalised by the RMS error). As in the paper, a tile is optimised for
//! one count `N`, and the data file holds one tile per count
//! `N = 1, 2, 4 … 256` ([`LOG2_COUNTS`]) and optimised dimension pair. (One
//! tile for all counts at once, tried first, reached only 0.80 of white
//! noise's low-pass power at 16 samples and 0.94 at 64.) The tile's
//! energy is the low-pass power of the error images,
//! `E = Σ_p Σ_q K(p − q) ⟨e_p, e_q⟩` with a Gaussian `K` (σ =
//! [`KERNEL_SIGMA`] pixels, toroidal, so the tile repeats seamlessly):
//! small when neighbouring pixels' errors cancel, i.e. when the error is
//! blue noise. The optimiser starts from independent random keys and swaps
//! the keys of random pairs of pixels when that lowers `E` (greedy; the
//! change of `E` is computed in `O(|e|)` from the blurred field
//! `B_p = Σ_q K(p − q) e_q`, kept up to date). Swapping, unlike redrawing,
//! keeps the set of keys — independent uniform draws — so each pixel's key is
//! still uniformly distributed over the tile (the approach of Heitz & Belcour's
//! "Distributing Monte Carlo errors as a blue noise in screen space by
//! permuting pixel seeds between frames", EGSR 2019, applied to the keys).
//!
//! **Data file.** `data/bluenoise_keys.bin`, made by
//! `cargo run --release -p nyquist-sampling --example optimize_bluenoise_keys`
//! (format: [`encode`]).

use crate::owen::sobol_owen;
use crate::rng::Pcg32;

/// The scramble seed of the Owen-scrambled Sobol' sequence the film pair's
/// keys index (the other pairs' seeds are hashed from it: [`sequence_seed`]).
pub const BASE_SEED: u32 = 0x4865_6974;
/// Number of random half-plane test integrands.
pub const TEST_INTEGRANDS: usize = 128;
/// Pixel point counts with a tile each: 1, 2, 4 … 256 (`2^0 … 2^8`).
pub const LOG2_COUNTS: std::ops::RangeInclusive<u32> = 0..=8;
/// Standard deviation (pixels) of the energy's Gaussian kernel.
pub const KERNEL_SIGMA: f64 = 1.5;
/// Kernel radius in pixels (the Gaussian is cut beyond).
pub const KERNEL_RADIUS: i32 = 4;
/// The file's magic number.
const MAGIC: &[u8; 4] = b"NQBK";

/// One pixel's key for a 2D dimension pair.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct Key {
    /// Ranking key: XORed into the sample index.
    pub rank: u16,
    /// Scrambling keys: XORed into the top 16 bits of each coordinate.
    pub scramble: [u16; 2],
}

/// Keys of a `side × side` tile for the pair at sampler dimensions
/// `sobol_dim, sobol_dim + 1` (its sequence: [`sequence_seed`]).
#[derive(Clone, Debug, PartialEq)]
pub struct KeyTile {
    /// Tile side in pixels.
    pub side: usize,
    /// First sampler dimension of the pair the keys were optimised for.
    pub sobol_dim: u32,
    /// The keys were optimised for pixels of `2^log2_count` points.
    pub log2_count: u32,
    /// Keys row by row: pixel `(x, y)` at `y · side + x`.
    pub keys: Vec<Key>,
}

/// The Owen-scramble seed of the sequence that the pair (or 1D value) at
/// sampler dimension `dim` reads. Every pair reads Sobol' dimensions 0 and 1,
/// a (0,2)-sequence, so that a pixel's aligned blocks are (0,m,2)-nets in
/// every pair (pbrt-v4's padding); the pairs are scrambled independently,
/// the film pair (dimension 0) with [`BASE_SEED`] itself. (Reading Sobol'
/// dimensions `dim, dim + 1` instead, as the paper's 256-dimensional
/// sequence does, gives t = 1 for 16 and 64 points at dimensions 5–6 and
/// t = 3 for 16 points at 7–8: 1.7× zsobol's relMSE on the Buddha's soft
/// shadow, measured.)
#[inline]
pub fn sequence_seed(dim: u32) -> u32 {
    if dim == 0 {
        BASE_SEED
    } else {
        (crate::rng::hash_keys(BASE_SEED as u64, &[dim as u64]) >> 32) as u32
    }
}

/// Sample `i` of a pixel with key `key` in the pair at sampler dimensions
/// `dim, dim + 1`, as 32-bit fractions.
#[inline]
pub fn key_point(key: Key, i: u32, dim: u32) -> [u32; 2] {
    key_point_in(key, i, sequence_seed(dim))
}

/// [`key_point`] in the sequence of scramble seed `seed` (a
/// [`sequence_seed`]): for loops over one pair's points, which hash the
/// seed once.
#[inline]
pub fn key_point_in(key: Key, i: u32, seed: u32) -> [u32; 2] {
    let j = i ^ key.rank as u32;
    [
        sobol_owen(j, 0, seed) ^ ((key.scramble[0] as u32) << 16),
        sobol_owen(j, 1, seed) ^ ((key.scramble[1] as u32) << 16),
    ]
}

/// The 1D analogue of [`key_point`] (Sobol' dimension 0 of the sequence of
/// [`sequence_seed`]`(dim)`).
#[inline]
pub fn key_value(rank: u16, scramble: u16, i: u32, dim: u32) -> u32 {
    sobol_owen(i ^ rank as u32, 0, sequence_seed(dim)) ^ ((scramble as u32) << 16)
}

/// A half-plane `n · x < b` of the unit square with its exact area.
#[derive(Clone, Copy, Debug)]
pub struct HalfPlane {
    /// Unit normal.
    pub normal: [f64; 2],
    /// Offset.
    pub offset: f64,
    /// Area of `{x ∈ [0,1)² : n · x < b}`.
    pub area: f64,
}

impl HalfPlane {
    /// A random half-plane whose edge crosses the square: uniform direction,
    /// through a uniform point of the square.
    pub fn random(rng: &mut Pcg32) -> Self {
        let a = rng.uniform_f64() * std::f64::consts::TAU;
        let normal = [a.cos(), a.sin()];
        let p = [rng.uniform_f64(), rng.uniform_f64()];
        let offset = normal[0] * p[0] + normal[1] * p[1];
        HalfPlane {
            normal,
            offset,
            area: clipped_area(normal, offset),
        }
    }

    /// The indicator at `p`.
    #[inline]
    pub fn eval(&self, p: [f64; 2]) -> f64 {
        if self.normal[0] * p[0] + self.normal[1] * p[1] < self.offset {
            1.0
        } else {
            0.0
        }
    }
}

/// Area of the unit square's part where `n · x < b` (Sutherland–Hodgman
/// clipping of the square by the line, then the shoelace formula).
pub fn clipped_area(n: [f64; 2], b: f64) -> f64 {
    let square = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
    let side = |p: [f64; 2]| n[0] * p[0] + n[1] * p[1] - b;
    let mut poly: Vec<[f64; 2]> = Vec::with_capacity(5);
    for k in 0..4 {
        let (p, q) = (square[k], square[(k + 1) % 4]);
        let (sp, sq) = (side(p), side(q));
        if sp < 0.0 {
            poly.push(p);
        }
        if (sp < 0.0) != (sq < 0.0) {
            let t = sp / (sp - sq);
            poly.push([p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])]);
        }
    }
    let mut twice = 0.0;
    for k in 0..poly.len() {
        let (p, q) = (poly[k], poly[(k + 1) % poly.len()]);
        twice += p[0] * q[1] - q[0] * p[1];
    }
    (twice / 2.0).abs()
}

/// What [`optimise_tile`] does.
#[derive(Clone, Debug)]
pub struct OptimiseConfig {
    /// Tile side in pixels.
    pub side: usize,
    /// First sampler dimension of the pair (its sequence: [`sequence_seed`]).
    pub sobol_dim: u32,
    /// The tile is optimised for pixels of `2^log2_count` points.
    pub log2_count: u32,
    /// Swap proposals per pixel.
    pub sweeps: u32,
    /// Seed of the initial keys, the test integrands and the proposals.
    pub seed: u64,
}

/// What the optimisation achieved.
#[derive(Clone, Debug, PartialEq)]
pub struct OptimiseReport {
    /// Energy of the random initial keys (sum over pixels, per error component).
    pub energy_before: f64,
    /// Energy after.
    pub energy_after: f64,
    /// `energy_before` plus the accepted swaps' computed changes (equal to
    /// `energy_after` up to rounding when the bookkeeping is right).
    pub energy_predicted: f64,
    /// Swaps accepted.
    pub accepted: u64,
    /// Swaps proposed.
    pub proposed: u64,
}

/// The error vectors of `keys`: per key and integrand, the mean of the
/// integrand over the key's first `2^log2_count` points minus its area,
/// divided by the RMS over all keys and integrands. Returns
/// `(vectors, dimension)`.
pub fn error_vectors(
    keys: &[Key],
    sobol_dim: u32,
    log2_count: u32,
    integrands: &[HalfPlane],
) -> (Vec<f32>, usize) {
    let d = integrands.len();
    let n = 1usize << log2_count;
    let mut out = vec![0f32; keys.len() * d];
    let mut sums = vec![0.0f64; d];
    for (k, &key) in keys.iter().enumerate() {
        sums.iter_mut().for_each(|s| *s = 0.0);
        for i in 0..n {
            let q = key_point(key, i as u32, sobol_dim);
            let p = [
                crate::radical_inverse::bits_to_f64((q[0] as u64) << 32),
                crate::radical_inverse::bits_to_f64((q[1] as u64) << 32),
            ];
            for (s, f) in sums.iter_mut().zip(integrands) {
                *s += f.eval(p);
            }
        }
        for (t, f) in integrands.iter().enumerate() {
            out[k * d + t] = (sums[t] / n as f64 - f.area) as f32;
        }
    }
    let ms: f64 = out.iter().map(|&e| e as f64 * e as f64).sum::<f64>() / out.len().max(1) as f64;
    let inv = if ms > 0.0 { 1.0 / ms.sqrt() } else { 0.0 };
    out.iter_mut().for_each(|e| *e = (*e as f64 * inv) as f32);
    (out, d)
}

/// The energy kernel: `K(dx, dy)` for `|dx|, |dy| ≤ KERNEL_RADIUS`, row by row.
pub fn kernel() -> Vec<f64> {
    let r = KERNEL_RADIUS;
    let mut k = Vec::new();
    for dy in -r..=r {
        for dx in -r..=r {
            k.push((-((dx * dx + dy * dy) as f64) / (2.0 * KERNEL_SIGMA * KERNEL_SIGMA)).exp());
        }
    }
    k
}

/// `E = Σ_p Σ_q K(p − q) ⟨e_p, e_q⟩` over a toroidal `side × side` tile of
/// error vectors of dimension `d` (per pixel and component: divided by
/// `side² · d`).
pub fn tile_energy(errors: &[f32], d: usize, side: usize) -> f64 {
    let k = kernel();
    let r = KERNEL_RADIUS;
    let w = (2 * r + 1) as usize;
    let mut e = 0.0;
    for y in 0..side {
        for x in 0..side {
            let a = &errors[(y * side + x) * d..][..d];
            for dy in -r..=r {
                for dx in -r..=r {
                    let qx = (x as i64 + dx as i64).rem_euclid(side as i64) as usize;
                    let qy = (y as i64 + dy as i64).rem_euclid(side as i64) as usize;
                    let b = &errors[(qy * side + qx) * d..][..d];
                    let kv = k[(dy + r) as usize * w + (dx + r) as usize];
                    e += kv
                        * a.iter()
                            .zip(b)
                            .map(|(u, v)| *u as f64 * *v as f64)
                            .sum::<f64>();
                }
            }
        }
    }
    e / (side * side * d) as f64
}

/// The test integrands of a seed.
pub fn test_integrands(seed: u64) -> Vec<HalfPlane> {
    let mut rng = Pcg32::new(seed, 0x7465_7374);
    (0..TEST_INTEGRANDS)
        .map(|_| HalfPlane::random(&mut rng))
        .collect()
}

/// Random keys for a tile, then greedy swaps that lower the energy (see the
/// module docs). Deterministic for a configuration.
pub fn optimise_tile(cfg: &OptimiseConfig) -> (KeyTile, OptimiseReport) {
    let side = cfg.side;
    let n = side * side;
    let mut rng = Pcg32::new(
        cfg.seed,
        ((cfg.sobol_dim as u64) << 8) | cfg.log2_count as u64,
    );
    let mut keys: Vec<Key> = (0..n)
        .map(|_| {
            let a = rng.next_u32();
            let b = rng.next_u32();
            Key {
                rank: a as u16,
                scramble: [(a >> 16) as u16, b as u16],
            }
        })
        .collect();
    let integrands = test_integrands(cfg.seed);
    let (mut err, d) = error_vectors(&keys, cfg.sobol_dim, cfg.log2_count, &integrands);
    let energy_before = tile_energy(&err, d, side);
    let k = kernel();
    let r = KERNEL_RADIUS;
    let w = (2 * r + 1) as usize;
    let wrap = |v: i64| v.rem_euclid(side as i64) as usize;
    // The blurred field B_p = Σ_q K(p − q) e_q.
    let mut blur = vec![0f64; n * d];
    for y in 0..side {
        for x in 0..side {
            let src = (y * side + x) * d;
            for dy in -r..=r {
                for dx in -r..=r {
                    let p = wrap(y as i64 + dy as i64) * side + wrap(x as i64 + dx as i64);
                    let kv = k[(dy + r) as usize * w + (dx + r) as usize];
                    for c in 0..d {
                        blur[p * d + c] += kv * err[src + c] as f64;
                    }
                }
            }
        }
    }
    let k0 = 1.0;
    let mut delta = vec![0f64; d];
    let (mut accepted, proposed) = (0u64, cfg.sweeps as u64 * n as u64);
    let mut total_change = 0.0;
    for _ in 0..proposed {
        let a = rng.below(n as u32) as usize;
        let b = rng.below(n as u32) as usize;
        if a == b {
            continue;
        }
        let (ax, ay) = ((a % side) as i64, (a / side) as i64);
        let (bx, by) = ((b % side) as i64, (b / side) as i64);
        // Toroidal offset a − b, and K at it (0 beyond the radius).
        let off = |u: i64, v: i64| {
            let t = (u - v).rem_euclid(side as i64);
            if t > side as i64 / 2 {
                t - side as i64
            } else {
                t
            }
        };
        let (ox, oy) = (off(ax, bx), off(ay, by));
        let kab = if ox.abs() <= r as i64 && oy.abs() <= r as i64 {
            k[(oy + r as i64) as usize * w + (ox + r as i64) as usize]
        } else {
            0.0
        };
        // δ = e_b − e_a: the change at a (and −δ at b).
        let (mut dot, mut norm) = (0.0, 0.0);
        for c in 0..d {
            let dl = err[b * d + c] as f64 - err[a * d + c] as f64;
            delta[c] = dl;
            dot += dl * (blur[a * d + c] - blur[b * d + c]);
            norm += dl * dl;
        }
        let change = 2.0 * dot + 2.0 * (k0 - kab) * norm;
        if change >= 0.0 {
            continue;
        }
        accepted += 1;
        total_change += change;
        keys.swap(a, b);
        for c in 0..d {
            err.swap(a * d + c, b * d + c);
        }
        for (px, py, sign) in [(ax, ay, 1.0), (bx, by, -1.0)] {
            for dy in -r..=r {
                for dx in -r..=r {
                    let p = wrap(py + dy as i64) * side + wrap(px + dx as i64);
                    let kv = sign * k[(dy + r) as usize * w + (dx + r) as usize];
                    for c in 0..d {
                        blur[p * d + c] += kv * delta[c];
                    }
                }
            }
        }
    }
    let energy_after = tile_energy(&err, d, side);
    (
        KeyTile {
            side,
            sobol_dim: cfg.sobol_dim,
            log2_count: cfg.log2_count,
            keys,
        },
        OptimiseReport {
            energy_before,
            energy_after,
            energy_predicted: energy_before + total_change / (n * d) as f64,
            accepted,
            proposed,
        },
    )
}

/// The file format: `NQBK`, then little-endian `u32` version (2), tile count
/// and tile side, then per tile its Sobol' dimension and `log2_count`
/// (`u32` each) and `side²`
/// keys row by row as `u16` rank, `u16` x scramble, `u16` y scramble.
pub fn encode(tiles: &[KeyTile]) -> Vec<u8> {
    let side = tiles.first().map_or(0, |t| t.side);
    let mut out = Vec::new();
    out.extend_from_slice(MAGIC);
    for v in [2u32, tiles.len() as u32, side as u32] {
        out.extend_from_slice(&v.to_le_bytes());
    }
    for t in tiles {
        out.extend_from_slice(&t.sobol_dim.to_le_bytes());
        out.extend_from_slice(&t.log2_count.to_le_bytes());
        for k in &t.keys {
            for v in [k.rank, k.scramble[0], k.scramble[1]] {
                out.extend_from_slice(&v.to_le_bytes());
            }
        }
    }
    out
}

/// Reads [`encode`]'s format; the error says what is wrong and where.
pub fn decode(bytes: &[u8]) -> Result<Vec<KeyTile>, String> {
    let u32_at = |o: usize| -> Result<u32, String> {
        bytes
            .get(o..o + 4)
            .map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
            .ok_or_else(|| format!("truncated at byte {o} of {}", bytes.len()))
    };
    if bytes.get(..4) != Some(&MAGIC[..]) {
        return Err("not a key file (no NQBK magic)".into());
    }
    let (version, count, side) = (u32_at(4)?, u32_at(8)? as usize, u32_at(12)? as usize);
    if version != 2 {
        return Err(format!("unknown version {version}"));
    }
    if side == 0 || side > 4096 || count > 256 {
        return Err(format!("implausible header: {count} tiles of side {side}"));
    }
    let per_tile = 8 + side * side * 6;
    if bytes.len() != 16 + count * per_tile {
        return Err(format!(
            "{} bytes, expected {} for {count} tiles of side {side}",
            bytes.len(),
            16 + count * per_tile
        ));
    }
    let u16_at = |o: usize| u16::from_le_bytes([bytes[o], bytes[o + 1]]);
    (0..count)
        .map(|t| {
            let base = 16 + t * per_tile;
            let sobol_dim = u32_at(base)?;
            let log2_count = u32_at(base + 4)?;
            let keys = (0..side * side)
                .map(|i| {
                    let o = base + 8 + 6 * i;
                    Key {
                        rank: u16_at(o),
                        scramble: [u16_at(o + 2), u16_at(o + 4)],
                    }
                })
                .collect();
            Ok(KeyTile {
                side,
                sobol_dim,
                log2_count,
                keys,
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::base2::is_02_net;

    #[test]
    fn clipped_areas_are_exact() {
        // x < 0.3: area 0.3; x + y < 1: 1/2; a corner x + y < 0.5: 1/8.
        assert!((clipped_area([1.0, 0.0], 0.3) - 0.3).abs() < 1e-12);
        let s = std::f64::consts::FRAC_1_SQRT_2;
        assert!((clipped_area([s, s], s) - 0.5).abs() < 1e-12);
        assert!((clipped_area([s, s], 0.5 * s) - 0.125).abs() < 1e-12);
        assert!((clipped_area([-1.0, 0.0], -0.25) - 0.75).abs() < 1e-12);
        // Against a 1000 × 1000 grid of cell centres for random half-planes.
        let mut rng = Pcg32::new(1, 2);
        for _ in 0..20 {
            let h = HalfPlane::random(&mut rng);
            let m = 1000;
            let inside = (0..m * m)
                .filter(|i| {
                    h.eval([
                        (i % m) as f64 / m as f64 + 0.0005,
                        (i / m) as f64 / m as f64 + 0.0005,
                    ]) > 0.0
                })
                .count();
            assert!((inside as f64 / (m * m) as f64 - h.area).abs() < 3e-3);
        }
    }

    #[test]
    fn key_blocks_are_nets() {
        // Film dimensions (Sobol' 0, 1): every power-of-two prefix of a key's
        // points is a (0,m,2)-net.
        let key = Key {
            rank: 0xa5c3,
            scramble: [0x1234, 0xfedc],
        };
        let pts: Vec<[u32; 2]> = (0..256).map(|i| key_point(key, i, 0)).collect();
        for m in 0..=8 {
            assert!(is_02_net(&pts[..1 << m], m), "m {m}");
        }
    }

    #[test]
    fn swaps_lower_the_energy_and_keep_the_keys() {
        let cfg = OptimiseConfig {
            side: 16,
            sobol_dim: 0,
            log2_count: 2,
            sweeps: 40,
            seed: 5,
        };
        let (tile, rep) = optimise_tile(&cfg);
        assert!(rep.accepted > 0);
        assert!(rep.energy_after < 0.8 * rep.energy_before, "{rep:?}");
        // The same keys, permuted.
        let (start, _) = optimise_tile(&OptimiseConfig {
            sweeps: 0,
            ..cfg.clone()
        });
        let mut a = tile.keys.clone();
        let mut b = start.keys.clone();
        a.sort_by_key(|k| (k.rank, k.scramble));
        b.sort_by_key(|k| (k.rank, k.scramble));
        assert_eq!(a, b);
        // The energy bookkeeping matches a recomputation from the keys.
        let (err, d) = error_vectors(&tile.keys, 0, 2, &test_integrands(5));
        assert!((tile_energy(&err, d, 16) - rep.energy_after).abs() < 1e-9);
        assert!(
            (rep.energy_predicted - rep.energy_after).abs() < 1e-6 * rep.energy_before,
            "{rep:?}"
        );
        // Round trip through the file format.
        let bytes = encode(std::slice::from_ref(&tile));
        assert_eq!(decode(&bytes).unwrap(), vec![tile]);
        assert!(
            decode(&bytes[..bytes.len() - 1])
                .unwrap_err()
                .contains("expected")
        );
        assert!(decode(b"XXXX").is_err());
    }
}
