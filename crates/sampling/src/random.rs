//! The independent ("random") sampler: every value uniform and independent,
//! from a PCG32 stream seeded by (seed, pixel, sample index).

use crate::rng::{Pcg32, hash_extend, hash_keys};
use crate::sampler::{ArrayId, CameraSample, Sampler, dims};

/// Bookkeeping shared by samplers for requested arrays: sizes, request
/// order, and the dimensions each array occupies in the default layout.
#[derive(Clone, Debug, Default)]
pub struct ArrayRequests {
    /// (is_2d, length) of each request, in request order.
    pub requests: Vec<(bool, u32)>,
}

impl ArrayRequests {
    /// Records a request and returns its id.
    pub fn push(&mut self, two_d: bool, n: u32) -> ArrayId {
        self.requests.push((two_d, n));
        ArrayId(self.requests.len() - 1)
    }

    /// Dimensions of array `id` in the default layout (1 for 1D, 2 for 2D,
    /// consecutively from [`dims::CAMERA`]).
    pub fn dimensions(&self, id: ArrayId) -> std::ops::Range<u32> {
        let mut d = dims::CAMERA;
        for (i, &(two_d, _)) in self.requests.iter().enumerate() {
            let w = if two_d { 2 } else { 1 };
            if i == id.0 {
                return d..d + w;
            }
            d += w;
        }
        panic!("array id {} was never requested", id.0)
    }

    /// First dimension after all arrays.
    pub fn end_dimension(&self) -> u32 {
        dims::CAMERA
            + self
                .requests
                .iter()
                .map(|&(two_d, _)| if two_d { 2 } else { 1 })
                .sum::<u32>()
    }
}

/// Independent uniform random samples (pbrt-v3's `random` sampler).
#[derive(Clone, Debug)]
pub struct RandomSampler {
    spp: u32,
    seed: u64,
    arrays: ArrayRequests,
    /// `hash_keys(seed, [x, y])` of the current pixel.
    pixel_key: u64,
    rng: Pcg32,
    dimension: u32,
    values_1d: Vec<Vec<f32>>,
    values_2d: Vec<Vec<[f32; 2]>>,
}

impl RandomSampler {
    /// A random sampler taking `spp` samples per pixel.
    pub fn new(spp: u32, seed: u64) -> Self {
        RandomSampler {
            spp,
            seed,
            arrays: ArrayRequests::default(),
            pixel_key: hash_keys(seed, &[0, 0]),
            rng: Pcg32::new(seed, 0),
            dimension: 0,
            values_1d: Vec::new(),
            values_2d: Vec::new(),
        }
    }

    /// [`Sampler::get_1d`] then [`Sampler::get_2d`] (the same values and
    /// state after) in one call: the random sampler's draws per path vertex,
    /// for a caller that holds the concrete type (the render crate's lanes).
    #[inline(always)]
    pub fn get_1d_2d(&mut self) -> (f32, [f32; 2]) {
        self.skip_arrays();
        self.dimension += 3;
        let u = self.rng.uniform_f32();
        (u, [self.rng.uniform_f32(), self.rng.uniform_f32()])
    }

    fn skip_arrays(&mut self) {
        if self.dimension == dims::CAMERA {
            self.dimension = self.arrays.end_dimension();
        }
    }
}

impl Sampler for RandomSampler {
    fn name(&self) -> &str {
        "random"
    }

    fn samples_per_pixel(&self) -> u32 {
        self.spp
    }

    fn request_1d_array(&mut self, n: u32) -> ArrayId {
        self.values_1d.push(vec![0.0; n as usize]);
        self.values_2d.push(Vec::new());
        self.arrays.push(false, n)
    }

    fn request_2d_array(&mut self, n: u32) -> ArrayId {
        self.values_1d.push(Vec::new());
        self.values_2d.push(vec![[0.0; 2]; n as usize]);
        self.arrays.push(true, n)
    }

    fn array_dimensions(&self, id: ArrayId) -> std::ops::Range<u32> {
        self.arrays.dimensions(id)
    }

    fn start_pixel(&mut self, pixel: [i32; 2]) {
        self.pixel_key = hash_keys(self.seed, &[pixel[0] as u32 as u64, pixel[1] as u32 as u64]);
    }

    #[inline(always)]
    fn start_sample(&mut self, index: u32) {
        // hash_keys(seed, [x, y, index]), the pixel's part hashed once.
        let key = hash_extend(self.pixel_key, index as u64);
        self.rng = Pcg32::new(key, 0);
        self.dimension = 0;
        for v in self.values_1d.iter_mut().flatten() {
            *v = self.rng.uniform_f32();
        }
        for v in self.values_2d.iter_mut().flatten() {
            *v = [self.rng.uniform_f32(), self.rng.uniform_f32()];
        }
    }

    #[inline]
    fn get_1d(&mut self) -> f32 {
        self.skip_arrays();
        self.dimension += 1;
        self.rng.uniform_f32()
    }

    #[inline]
    fn get_2d(&mut self) -> [f32; 2] {
        self.skip_arrays();
        self.dimension += 2;
        [self.rng.uniform_f32(), self.rng.uniform_f32()]
    }

    /// The five camera values from the stream in one pass (the default's
    /// values and order: film, time, lens), where the sample starts; else
    /// the default's calls.
    #[inline(always)]
    fn camera_sample(&mut self) -> CameraSample {
        if self.dimension != dims::FILM {
            return CameraSample::by_calls(self);
        }
        let mut rng = self.rng.clone();
        let mut u = || rng.uniform_f32();
        let film = [u(), u()];
        let time = u();
        let lens = [u(), u()];
        self.rng = rng;
        self.dimension = dims::CAMERA;
        CameraSample { film, time, lens }
    }

    fn array_1d(&mut self, id: ArrayId) -> &[f32] {
        &self.values_1d[id.0]
    }

    fn array_2d(&mut self, id: ArrayId) -> &[[f32; 2]] {
        &self.values_2d[id.0]
    }

    fn as_random(&self) -> Option<&RandomSampler> {
        Some(self)
    }

    fn current_dimension(&self) -> u32 {
        if self.dimension == dims::CAMERA {
            self.arrays.end_dimension()
        } else {
            self.dimension
        }
    }

    fn clone_box(&self) -> Box<dyn Sampler> {
        Box::new(self.clone())
    }
}
