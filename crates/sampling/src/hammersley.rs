//! The study's n-dimensional Hammersley sampler (`HammersleyLDSampler`).
//!
//! **Pattern.** All dimensions of a pixel sample come from one
//! n-dimensional point of a Hammersley point set of `N = spp` points
//! (Hammersley 1960):
//! `x(g) = (i/N, Φ_2(g), Φ_3(g), Φ_5(g), …)`: dimension 0 is `i/N` (`i` the
//! sample index in the pixel) and dimension `k ≥ 1` is the radical inverse of
//! `g` in the `k`-th prime (dim 1 base 2, dim 2 base 3, dim 3 base 5, …, dim 7
//! base 17, dim 8 base 19 — the pair whose correlation causes the study's
//! shadow artifacts).
//!
//! * `radicalinverse = regular` uses `Φ_b`; `folded` the Hammersley–Zaremba
//!   folded radical inverse `Ψ_b` (see [`crate::radical_inverse`]).
//! * `decorrelate = offset` (the study's first attempt): `g = p · N + i`, the
//!   index advancing by `N` from pixel to pixel, `p = y · width + x` the
//!   pixel's raster index (pixels outside the image wrap modulo 2^32).
//!   Deterministic: the seed is not used.
//! * `decorrelate = cranley-patterson` (the study's fix): `g = i`, the same
//!   `N` points in every pixel, each dimension `k` shifted toroidally by a
//!   random `r(pixel, k)`: `x'_k = (x_k + r) mod 1` (Cranley & Patterson
//!   1976), computed exactly in 32-bit fixed point.
//!
//! Sample indices `i ≥ spp` (progressive rendering) continue the radical
//! inverses with `i`, dimension 0 being `i/N mod 1`; with `offset` they run
//! into the next pixel's indices.
//!
//! **Dimension layout.** Film 0–1, time 2, lens 3–4, then every array
//! *element* gets its own dimensions: a 1D array of `n` values takes `n`
//! dimensions, a 2D array `2n` ([`crate::Sampler::array_dimensions`] reports
//! them). A direct-lighting render with one light's 16-sample 2D array puts
//! light sample `j` at dimensions `5 + 2j`, `6 + 2j` (bases `p_{5+2j}`,
//! `p_{6+2j}`): light sample 1 is on dims 7 and 8, bases 17 and 19. Further
//! `get_1d`/`get_2d` take the next dimensions. Dimensions beyond 1000 (the
//! prime table) fall back to a hashed uniform random value of (seed, pixel,
//! sample, dimension).

use crate::pattern::{ArrayLayout, PixelPattern, hashed_uniform, key2, pixel_key, shift_to_f32};
use crate::primes::PRIME_COUNT;
use crate::radical_inverse::{bits_to_f32, folded_radical_inverse_u32, radical_inverse_u32};

/// Which radical inverse the dimensions k ≥ 1 use.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RadicalInverseKind {
    /// `Φ_b`.
    Regular,
    /// Hammersley–Zaremba folded `Ψ_b`.
    Folded,
}

/// How pixels are decorrelated.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Decorrelation {
    /// The point index advances by `spp` from pixel to pixel.
    Offset,
    /// One point set for all pixels, randomly shifted per pixel and dimension.
    CranleyPatterson,
}

/// n-dimensional Hammersley points.
#[derive(Clone, Debug)]
pub struct HammersleyPattern {
    spp: u32,
    kind: RadicalInverseKind,
    decorrelate: Decorrelation,
    width: u32,
    seed: u64,
    key: u64,
    base_index: u64,
}

impl HammersleyPattern {
    /// `spp` points per pixel; `width` is the image width (for `Offset`).
    pub fn new(
        spp: u32,
        kind: RadicalInverseKind,
        decorrelate: Decorrelation,
        width: u32,
        seed: u64,
    ) -> Self {
        HammersleyPattern {
            spp: spp.max(1),
            kind,
            decorrelate,
            width: width.max(1),
            seed,
            key: 0,
            base_index: 0,
        }
    }

    /// Coordinate `k` of the point of sample `i` in the current pixel, as a
    /// 32-bit fraction before any shift (`None` beyond the prime table).
    #[inline]
    pub fn coordinate_bits(&self, i: u32, k: u32) -> Option<u32> {
        if k == 0 {
            return Some(((i as u64) << 32).checked_div(self.spp as u64).unwrap_or(0) as u32);
        }
        if k as usize > PRIME_COUNT {
            return None;
        }
        let g = self.base_index + i as u64;
        Some(match self.kind {
            RadicalInverseKind::Regular => radical_inverse_u32(k as usize - 1, g),
            RadicalInverseKind::Folded => folded_radical_inverse_u32(k as usize - 1, g),
        })
    }

    #[inline]
    fn value(&self, i: u32, k: u32) -> f32 {
        match self.coordinate_bits(i, k) {
            None => hashed_uniform(self.key, i, k),
            Some(x) => match self.decorrelate {
                Decorrelation::Offset => bits_to_f32(x),
                Decorrelation::CranleyPatterson => {
                    shift_to_f32(x, (key2(self.key, k as u64, 0xc9) >> 32) as u32)
                }
            },
        }
    }
}

impl PixelPattern for HammersleyPattern {
    fn name(&self) -> &'static str {
        "hammersley"
    }

    fn samples_per_pixel(&self) -> u32 {
        self.spp
    }

    fn array_width(&self, two_d: bool, n: u32) -> u32 {
        if two_d { 2 * n } else { n }
    }

    fn start_pixel(&mut self, pixel: [i32; 2]) {
        self.key = pixel_key(self.seed, pixel);
        self.base_index = match self.decorrelate {
            Decorrelation::CranleyPatterson => 0,
            Decorrelation::Offset => {
                let p = (pixel[1] as i64) * self.width as i64 + pixel[0] as i64;
                (p as u64 & 0xffff_ffff) * self.spp as u64
            }
        };
    }

    fn value_1d(&mut self, index: u32, dim: u32) -> f32 {
        self.value(index, dim)
    }

    fn value_2d(&mut self, index: u32, dim: u32) -> [f32; 2] {
        [self.value(index, dim), self.value(index, dim + 1)]
    }

    fn fill_array_1d(&mut self, index: u32, array: &ArrayLayout, out: &mut [f32]) {
        for (j, v) in out.iter_mut().enumerate() {
            *v = self.value(index, array.first_dim + j as u32);
        }
    }

    fn fill_array_2d(&mut self, index: u32, array: &ArrayLayout, out: &mut [[f32; 2]]) {
        for (j, v) in out.iter_mut().enumerate() {
            let d = array.first_dim + 2 * j as u32;
            *v = [self.value(index, d), self.value(index, d + 1)];
        }
    }
}
