//! The machinery shared by the pixel samplers: a [`PixelPattern`] says what
//! value dimension `d` of sample `i` has in the current pixel; the generic
//! [`PatternSampler`] turns it into a [`Sampler`], keeping the dimension
//! counter, the requested arrays and their dimension layout.
//!
//! Every pattern computes its values from (seed, pixel, sample index,
//! dimension) alone — by hashing, never from a stream whose state depends on
//! earlier pixels — so the order of pixels and tiles cannot change a value.
//! `get_1d`/`get_2d` never allocate; arrays are filled into buffers allocated
//! when they are requested.
//!
//! Arrays are filled lazily: the first [`Sampler::array_1d`] /
//! [`Sampler::array_2d`] of an array in a sample computes it, so arrays that
//! an integrator never reads in a sample (the deeper bounces' light arrays
//! of a ray that left the scene) cost nothing. Since every value is a
//! function of (seed, pixel, sample index, dimension), when an array is
//! computed cannot change it. The arrays' reads take `&mut self`: each
//! array's buffer is stamped with the sample it was filled in, and
//! `start_sample` (or `start_pixel`) makes every stamp stale by advancing
//! the current one.

use crate::rng::{ONE_MINUS_EPSILON_F32, hash_keys};
use crate::sampler::{ArrayId, SampleCursor, Sampler, dims};
/// Where a requested array lives in the dimension numbering.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ArrayLayout {
    /// Whether the array holds 2D values.
    pub two_d: bool,
    /// Number of values per sample.
    pub len: u32,
    /// First dimension the array occupies.
    pub first_dim: u32,
    /// Number of dimensions it occupies (1 or 2 usually; `len` or `2 len` for
    /// samplers that give each element its own dimensions).
    pub width: u32,
}

/// A sample pattern: the values of every dimension of every sample of a pixel.
pub trait PixelPattern: Clone + Send + Sync + 'static {
    /// Registry name.
    fn name(&self) -> &'static str;
    /// Samples per pixel (nominal).
    fn samples_per_pixel(&self) -> u32;
    /// Preferred array length for a request of `n` values.
    fn round_count(&self, n: u32) -> u32 {
        n
    }
    /// See [`Sampler::builds_pixel_tables`].
    fn builds_pixel_tables(&self) -> bool {
        false
    }
    /// Dimensions an array of `n` values occupies (default 1 for 1D, 2 for 2D).
    fn array_width(&self, two_d: bool, n: u32) -> u32 {
        let _ = n;
        if two_d { 2 } else { 1 }
    }
    /// Called when arrays are requested (the layout so far, in request order).
    fn set_layout(&mut self, arrays: &[ArrayLayout]) {
        let _ = arrays;
    }
    /// Begins a pixel.
    fn start_pixel(&mut self, pixel: [i32; 2]);
    /// Samples the current pixel really receives.
    fn pixel_sample_count(&self) -> u32 {
        self.samples_per_pixel()
    }
    /// Value of dimension `dim` of sample `index`.
    fn value_1d(&mut self, index: u32, dim: u32) -> f32;
    /// Values of dimensions `dim`, `dim + 1` of sample `index`.
    fn value_2d(&mut self, index: u32, dim: u32) -> [f32; 2];
    /// Fills a 1D array of sample `index`.
    fn fill_array_1d(&mut self, index: u32, array: &ArrayLayout, out: &mut [f32]);
    /// Fills a 2D array of sample `index`.
    fn fill_array_2d(&mut self, index: u32, array: &ArrayLayout, out: &mut [[f32; 2]]);
}

/// A [`Sampler`] built from a [`PixelPattern`].
#[derive(Clone, Debug)]
pub struct PatternSampler<P> {
    pattern: P,
    arrays: Vec<ArrayLayout>,
    end_dim: u32,
    /// Array `k`'s values (empty for an array of the other kind).
    values_1d: Vec<Vec<f32>>,
    values_2d: Vec<Vec<[f32; 2]>>,
    /// The sample (`stamp`) in which array `k` was last filled.
    filled: Vec<u64>,
    /// Counts the samples begun; never 0 once a sample has begun.
    stamp: u64,
    index: u32,
    dimension: u32,
}

impl<P: PixelPattern> PatternSampler<P> {
    /// Wraps a pattern.
    pub fn new(pattern: P) -> Self {
        PatternSampler {
            pattern,
            arrays: Vec::new(),
            end_dim: dims::CAMERA,
            values_1d: Vec::new(),
            values_2d: Vec::new(),
            filled: Vec::new(),
            stamp: 1,
            index: 0,
            dimension: 0,
        }
    }

    /// The wrapped pattern.
    pub fn pattern(&self) -> &P {
        &self.pattern
    }

    fn request(&mut self, two_d: bool, n: u32) -> ArrayId {
        let width = self.pattern.array_width(two_d, n);
        self.arrays.push(ArrayLayout {
            two_d,
            len: n,
            first_dim: self.end_dim,
            width,
        });
        self.end_dim += width;
        self.pattern.set_layout(&self.arrays);
        let len = |wanted: bool| if wanted { n as usize } else { 0 };
        self.values_1d.push(vec![0.0; len(!two_d)]);
        self.values_2d.push(vec![[0.0; 2]; len(two_d)]);
        self.filled.push(0);
        ArrayId(self.arrays.len() - 1)
    }

    /// Fills array `k` for the current sample unless it already is.
    #[inline]
    fn fill(&mut self, k: usize) {
        if self.filled[k] == self.stamp {
            return;
        }
        self.filled[k] = self.stamp;
        let layout = &self.arrays[k];
        if layout.two_d {
            self.pattern
                .fill_array_2d(self.index, layout, &mut self.values_2d[k]);
        } else {
            self.pattern
                .fill_array_1d(self.index, layout, &mut self.values_1d[k]);
        }
    }

    #[inline]
    fn next_dims(&mut self, n: u32) -> u32 {
        if self.dimension == dims::CAMERA {
            self.dimension = self.end_dim;
        }
        let d = self.dimension;
        self.dimension += n;
        d
    }
}

impl<P: PixelPattern> Sampler for PatternSampler<P> {
    fn name(&self) -> &str {
        self.pattern.name()
    }

    fn samples_per_pixel(&self) -> u32 {
        self.pattern.samples_per_pixel()
    }

    fn round_count(&self, n: u32) -> u32 {
        self.pattern.round_count(n)
    }

    fn request_1d_array(&mut self, n: u32) -> ArrayId {
        self.request(false, n)
    }

    fn request_2d_array(&mut self, n: u32) -> ArrayId {
        self.request(true, n)
    }

    fn array_dimensions(&self, id: ArrayId) -> std::ops::Range<u32> {
        let a = &self.arrays[id.0];
        a.first_dim..a.first_dim + a.width
    }

    fn start_pixel(&mut self, pixel: [i32; 2]) {
        self.pattern.start_pixel(pixel);
        self.stamp += 1;
    }

    fn pixel_sample_count(&self) -> u32 {
        self.pattern.pixel_sample_count()
    }

    fn builds_pixel_tables(&self) -> bool {
        self.pattern.builds_pixel_tables()
    }

    fn start_sample(&mut self, index: u32) {
        self.index = index;
        self.dimension = 0;
        self.stamp += 1;
    }

    /// A pattern's values depend only on (pixel, sample, dimension): the
    /// index and the next dimension are the whole position.
    fn sample_cursor(&self) -> Option<SampleCursor> {
        Some(SampleCursor {
            index: self.index,
            dimension: self.dimension,
        })
    }

    fn resume_sample(&mut self, cursor: &SampleCursor) {
        self.index = cursor.index;
        self.dimension = cursor.dimension;
        // The arrays are those of another sample now: refilled when read.
        self.stamp += 1;
    }

    #[inline]
    fn get_1d(&mut self) -> f32 {
        let d = self.next_dims(1);
        self.pattern.value_1d(self.index, d)
    }

    #[inline]
    fn get_2d(&mut self) -> [f32; 2] {
        let d = self.next_dims(2);
        self.pattern.value_2d(self.index, d)
    }

    fn array_1d(&mut self, id: ArrayId) -> &[f32] {
        self.fill(id.0);
        &self.values_1d[id.0]
    }

    fn array_2d(&mut self, id: ArrayId) -> &[[f32; 2]] {
        self.fill(id.0);
        &self.values_2d[id.0]
    }

    fn current_dimension(&self) -> u32 {
        if self.dimension == dims::CAMERA {
            self.end_dim
        } else {
            self.dimension
        }
    }

    fn clone_box(&self) -> Box<dyn Sampler> {
        Box::new(self.clone())
    }
}

/// A 64-bit key of (seed, pixel): the root of every per-pixel hash.
#[inline]
pub fn pixel_key(seed: u64, pixel: [i32; 2]) -> u64 {
    hash_keys(seed, &[pixel[0] as u32 as u64, pixel[1] as u32 as u64])
}

/// A 64-bit hash of a (random) key and two integers: one SplitMix64
/// finaliser of the key mixed with the integers by odd multipliers.
#[inline]
pub fn key2(key: u64, a: u64, b: u64) -> u64 {
    crate::rng::mix64(
        key ^ a.wrapping_mul(0x9e37_79b9_7f4a_7c15)
            ^ b.wrapping_mul(0xc2b2_ae3d_27d4_eb4f).rotate_left(31),
    )
}

/// `(stratum + u) / n` as `f32` in [0, 1), with `u = jitter / 2^32`.
#[inline]
pub fn stratum_value(stratum: u32, n: u32, jitter: u32) -> f32 {
    let v = (stratum as f64 + jitter as f64 * (1.0 / 4_294_967_296.0)) / n as f64;
    (v as f32).min(ONE_MINUS_EPSILON_F32)
}

/// A hashed uniform value in [0, 1): the fallback for dimensions beyond a
/// sampler's precomputed ones.
#[inline]
pub fn hashed_uniform(key: u64, index: u32, dim: u32) -> f32 {
    let h = hash_keys(key ^ 0x6a09_e667_f3bc_c909, &[index as u64, dim as u64]);
    crate::radical_inverse::bits_to_f32((h >> 32) as u32)
}

/// Adds a 32-bit toroidal shift to a 32-bit fraction (Cranley–Patterson
/// rotation, exact modulo 1) and converts to `f32`.
#[inline]
pub fn shift_to_f32(x: u32, shift: u32) -> f32 {
    crate::radical_inverse::bits_to_f32(x.wrapping_add(shift))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn conversions_stay_below_one_at_the_top() {
        for n in [1u32, 2, 3, 7, 16, 1000, 4096, 1 << 20, u32::MAX] {
            let v = stratum_value(n - 1, n, u32::MAX);
            assert!(v < 1.0, "n {n}: {v}");
            assert!(v >= ((n - 1) as f64 / n as f64) as f32 - f32::EPSILON);
        }
        assert!(shift_to_f32(u32::MAX, 0) < 1.0);
        assert!(shift_to_f32(u32::MAX - 5, 3) < 1.0);
        assert_eq!(shift_to_f32(u32::MAX, 1), 0.0); // exact wrap-around
        assert_eq!(shift_to_f32(1 << 31, 1 << 31), 0.0);
        for k in 0..1000 {
            let v = hashed_uniform(k, 3, 4);
            assert!((0.0..1.0).contains(&v));
        }
    }
}
