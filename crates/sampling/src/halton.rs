//! The Halton sampler (pbrt-v3 `halton`): one Halton sequence over the
//! whole image, digit-permuted.
//!
//! **Pattern** (Halton 1960; pbrt-v3 §7.4). Dimension `d` of global index
//! `g` is the radical inverse of `g` in the `d`-th prime base (`d = 0`: 2,
//! `d = 1`: 3, `d = 2`: 5, …). The image is tiled by `2^j × 3^k` pixel tiles
//! (`2^j ≥ min(width, 128)`, `3^k ≥ min(height, 128)`); because `Φ_2(g)·2^j`
//! has integer part fixed by the low `j` binary digits of `g` and `Φ_3(g)·3^k`
//! by its low `k` ternary digits, the indices whose first two coordinates
//! fall in pixel `p` are `g = g_0(p) + i · 2^j 3^k`, `g_0(p)` found by
//! inverting the radical inverses and the Chinese remainder theorem. The
//! film offset is the fractional part `(Φ_2(g) 2^j, Φ_3(g) 3^k) − p`, i.e.
//! `Φ_2(g >> j)` and `Φ_3(g / 3^k)`. Dimensions `d ≥ 2` use the scrambled
//! radical inverse with one random digit permutation per base (drawn from
//! the seed; [`crate::radical_inverse::DigitPermutations`], stored for the
//! first 256 bases — 1 ms to build — and evaluated as a hashed permutation,
//! [`crate::permute::permutation_element`], for the bases beyond).
//!
//! **Stratification.** Within a pixel, dims 0 and 1 are the radical inverses
//! of `i` in bases 2 and 3: with `spp = 2^a` samples the film x offsets hit
//! each of the `2^a` intervals once, with `spp = 3^b` the y offsets each of
//! `3^b` intervals (tested).
//!
//! **Arrays** (pbrt-v3 `GlobalSampler`): an `n`-value array of sample `i` uses
//! the pixel's sample numbers `i·n … i·n + n − 1` in its dimension(s).
//!
//! **Dimension layout.** Default ([`crate::sampler`]): film 0–1 (bases 2, 3),
//! time 2 (base 5), lens 3–4 (7, 11), arrays from 5, then `get_*`.
//! Dimensions ≥ 1000 fall back to hashed uniform random values.

use std::sync::Arc;

use crate::pattern::{ArrayLayout, PixelPattern, hashed_uniform, pixel_key};
use crate::permute::permutation_element;
use crate::primes::{PRIME_COUNT, PRIMES};
use crate::radical_inverse::{
    DigitPermutations, bits_to_f32, inverse_radical_inverse, radical_inverse_u32,
    scrambled_radical_inverse_u32, scrambled_radical_inverse_u32_with,
};

/// Modular inverse of `a` modulo `m` (`gcd(a, m) = 1`).
fn mod_inverse(a: i64, m: i64) -> i64 {
    let (mut old_r, mut r) = (a.rem_euclid(m), m);
    let (mut old_s, mut s) = (1i64, 0i64);
    while r != 0 {
        let q = old_r / r;
        (old_r, r) = (r, old_r - q * r);
        (old_s, s) = (s, old_s - q * s);
    }
    old_s.rem_euclid(m)
}

/// Bases whose digit permutation is stored as a table.
const STORED_PERMUTATIONS: usize = 256;

/// pbrt-v3-style global Halton pattern.
#[derive(Clone, Debug)]
pub struct HaltonPattern {
    spp: u32,
    seed: u64,
    perms: Arc<DigitPermutations>,
    exp2: u32,
    exp3: u32,
    scale2: u64,
    scale3: u64,
    stride: u64,
    mult_inv: [u64; 2],
    offset: u64,
    key: u64,
}

impl HaltonPattern {
    /// `spp` samples per pixel over an image of `resolution` pixels.
    pub fn new(spp: u32, resolution: [u32; 2], seed: u64) -> Self {
        let (mut exp2, mut scale2) = (0u32, 1u64);
        while scale2 < resolution[0].clamp(1, 128) as u64 {
            exp2 += 1;
            scale2 *= 2;
        }
        let (mut exp3, mut scale3) = (0u32, 1u64);
        while scale3 < resolution[1].clamp(1, 128) as u64 {
            exp3 += 1;
            scale3 *= 3;
        }
        let stride = scale2 * scale3;
        // g ≡ a (mod 2^j), g ≡ b (mod 3^k):  g = a·3^k·[3^k]⁻¹ + b·2^j·[2^j]⁻¹ (mod stride)
        let mult_inv = [
            mod_inverse(scale3 as i64, scale2 as i64) as u64,
            mod_inverse(scale2 as i64, scale3 as i64) as u64,
        ];
        HaltonPattern {
            spp: spp.max(1),
            seed,
            perms: Arc::new(DigitPermutations::new(seed, STORED_PERMUTATIONS)),
            exp2,
            exp3,
            scale2,
            scale3,
            stride,
            mult_inv,
            offset: 0,
            key: 0,
        }
    }

    /// The global index of sample number `i` of the current pixel.
    #[inline]
    pub fn global_index(&self, i: u64) -> u64 {
        self.offset + i * self.stride
    }

    #[inline]
    fn value(&self, g: u64, dim: u32) -> f32 {
        match dim {
            0 => bits_to_f32(radical_inverse_u32(0, g >> self.exp2)),
            1 => bits_to_f32(radical_inverse_u32(1, g / self.scale3)),
            d if (d as usize) < STORED_PERMUTATIONS => bits_to_f32(scrambled_radical_inverse_u32(
                d as usize,
                g,
                self.perms.get(d as usize),
            )),
            d if (d as usize) < PRIME_COUNT => {
                let b = PRIMES[d as usize];
                let key = (crate::rng::hash_keys(self.seed, &[0x0d16_17e5, d as u64]) >> 32) as u32;
                bits_to_f32(scrambled_radical_inverse_u32_with(d as usize, g, |digit| {
                    permutation_element(digit, b, key)
                }))
            }
            d => hashed_uniform(self.key, g as u32, d),
        }
    }
}

impl PixelPattern for HaltonPattern {
    fn name(&self) -> &'static str {
        "halton"
    }

    fn samples_per_pixel(&self) -> u32 {
        self.spp
    }

    fn start_pixel(&mut self, pixel: [i32; 2]) {
        self.key = pixel_key(self.seed, pixel);
        let px = (pixel[0] as i64).rem_euclid(self.scale2 as i64) as u64;
        let py = (pixel[1] as i64).rem_euclid(self.scale3 as i64) as u64;
        let a = inverse_radical_inverse(2, px, self.exp2);
        let b = inverse_radical_inverse(3, py, self.exp3);
        let s = self.stride as u128;
        let t = (a as u128 * self.scale3 as u128 % s * self.mult_inv[0] as u128
            + b as u128 * self.scale2 as u128 % s * self.mult_inv[1] as u128)
            % s;
        self.offset = t as u64;
    }

    fn value_1d(&mut self, index: u32, dim: u32) -> f32 {
        self.value(self.global_index(index as u64), dim)
    }

    fn value_2d(&mut self, index: u32, dim: u32) -> [f32; 2] {
        let g = self.global_index(index as u64);
        [self.value(g, dim), self.value(g, dim + 1)]
    }

    fn fill_array_1d(&mut self, index: u32, array: &ArrayLayout, out: &mut [f32]) {
        let n = out.len() as u64;
        for (t, v) in out.iter_mut().enumerate() {
            *v = self.value(
                self.global_index(index as u64 * n + t as u64),
                array.first_dim,
            );
        }
    }

    fn fill_array_2d(&mut self, index: u32, array: &ArrayLayout, out: &mut [[f32; 2]]) {
        let n = out.len() as u64;
        for (t, v) in out.iter_mut().enumerate() {
            let g = self.global_index(index as u64 * n + t as u64);
            *v = [
                self.value(g, array.first_dim),
                self.value(g, array.first_dim + 1),
            ];
        }
    }
}
