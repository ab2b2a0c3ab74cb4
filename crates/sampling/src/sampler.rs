//! The pixel-sampler contract shared by every sampler.
//!
//! A [`Sampler`] follows pbrt's protocol:
//! 1. it is created by name with pbrt's parameter names and a seed
//!    ([`crate::create_sampler`]);
//! 2. before rendering, the integrator *requests* arrays
//!    ([`Sampler::request_1d_array`], [`Sampler::request_2d_array`]), so a
//!    sampler that must know its total dimension count (the n-dimensional
//!    Hammersley sampler) knows it;
//! 3. per pixel: [`Sampler::start_pixel`], then for each sample index
//!    `0..`[`Sampler::pixel_sample_count`] (equal to `samples_per_pixel` for
//!    every sampler but `bestcandidate`, whose pixels receive it only on
//!    average) [`Sampler::start_sample`], the camera sample
//!    ([`Sampler::camera_sample`]), the requested arrays
//!    ([`Sampler::array_1d`], [`Sampler::array_2d`]), then further values
//!    dimension by dimension ([`Sampler::get_1d`], [`Sampler::get_2d`]).
//!
//! Values depend only on (seed, pixel, sample index, dimension), never on the
//! order in which pixels are visited or on which thread visits them: a clone
//! ([`Sampler::clone_box`]) may be handed to every tile.
//!
//! ## Dimension layout
//! Every sample is a point in a space of numbered dimensions, the same
//! numbering for every sampler (see [`dims`]):
//!
//! | dimensions | use |
//! |---|---|
//! | 0, 1 | position inside the pixel (film x, y) |
//! | 2 | time |
//! | 3, 4 | lens (u, v) |
//! | 5 … | the requested arrays, in request order: a 1D array takes one dimension, a 2D array two (its `n` values are `n` points in that projection). Samplers that give each array element its own dimensions (n-dimensional Hammersley) say so in their docs and in [`Sampler::array_dimensions`]. |
//! | after the arrays | [`Sampler::get_1d`] takes the next dimension, [`Sampler::get_2d`] the next two |
//!
//! [`Sampler::current_dimension`] tells which dimension the next
//! `get_1d`/`get_2d` will use, so a user can see, for example, that the
//! first area-light sample of a direct-lighting render uses dimensions 5 and 6.

/// Identifies an array requested with [`Sampler::request_1d_array`] or
/// [`Sampler::request_2d_array`]; pass it back to read the array.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct ArrayId(pub usize);

/// The fixed first dimensions of every sample.
pub mod dims {
    /// First of the two film-position dimensions (x, then y).
    pub const FILM: u32 = 0;
    /// The time dimension.
    pub const TIME: u32 = 2;
    /// First of the two lens dimensions (u, then v).
    pub const LENS: u32 = 3;
    /// Number of dimensions taken by the camera sample; arrays start here.
    pub const CAMERA: u32 = 5;
}

/// The position of a sample in its pixel: what [`Sampler::resume_sample`]
/// needs to continue it after the sampler took other samples.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct SampleCursor {
    /// The sample's index in the pixel.
    pub index: u32,
    /// The dimension its next value takes.
    pub dimension: u32,
}

/// The values a camera needs for one sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CameraSample {
    /// Offset inside the pixel, each coordinate in [0, 1).
    pub film: [f32; 2],
    /// Time in [0, 1).
    pub time: f32,
    /// Lens position, each coordinate in [0, 1).
    pub lens: [f32; 2],
}

/// A pixel sampler: the one interface between sample generation and
/// rendering. See the [module documentation](self) for the protocol and the
/// dimension layout.
pub trait Sampler: Send + Sync {
    /// The sampler's registry name (e.g. `"stratified"`).
    fn name(&self) -> &str;

    /// Samples taken in every pixel.
    fn samples_per_pixel(&self) -> u32;

    /// The array length this sampler prefers for a request of `n` values
    /// (e.g. a power of two for (0,2)-sequences); integrators should request
    /// `round_count(n)` values.
    fn round_count(&self, n: u32) -> u32 {
        n
    }

    /// Requests an array of `n` one-dimensional values per sample. Call before
    /// the first [`Sampler::start_pixel`].
    fn request_1d_array(&mut self, n: u32) -> ArrayId;

    /// Requests an array of `n` two-dimensional values per sample. Call before
    /// the first [`Sampler::start_pixel`].
    fn request_2d_array(&mut self, n: u32) -> ArrayId;

    /// The dimensions an array occupies, as `first..end`. Default: a 1D array
    /// takes one dimension and a 2D array two, in request order from
    /// [`dims::CAMERA`].
    fn array_dimensions(&self, id: ArrayId) -> std::ops::Range<u32>;

    /// Begins pixel `pixel` (integer raster coordinates).
    fn start_pixel(&mut self, pixel: [i32; 2]);

    /// How many samples the current pixel really receives (call after
    /// [`Sampler::start_pixel`]). Equal to [`Sampler::samples_per_pixel`]
    /// except for samplers whose pattern is not tied to pixels (the
    /// best-candidate sampler tiles the image with a precomputed pattern, so a
    /// pixel receives `samples_per_pixel` only on average). Loop
    /// `0..pixel_sample_count()` to get exactly the sampler's pattern.
    fn pixel_sample_count(&self) -> u32 {
        self.samples_per_pixel()
    }

    /// True if the sampler builds tables for each pixel (the pixel's
    /// pattern, or a shuffle or cache per dimension on its first use), work
    /// that several copies started on the same pixel would each repeat. The
    /// lane path tracer, which traces several samples of a pixel at once,
    /// gives each lane its own copy of a sampler without tables; a sampler
    /// with tables it shares among the lanes, switching between their
    /// samples with [`Sampler::sample_cursor`] and [`Sampler::resume_sample`]
    /// (or, if it cannot resume samples, leaves it to the one-sample loop).
    fn builds_pixel_tables(&self) -> bool {
        false
    }

    /// Where the current sample stands, for [`Sampler::resume_sample`]:
    /// `None` if this sampler cannot resume samples (the default).
    fn sample_cursor(&self) -> Option<SampleCursor> {
        None
    }

    /// Continues, in the current pixel, the sample `cursor` was taken from
    /// (by [`Sampler::sample_cursor`] of this sampler), as if no other
    /// sample had begun since: the next values are the ones it would have
    /// given then. Only called on samplers that give cursors; the default
    /// begins the sample again and steps over its used dimensions, which is
    /// right for samplers whose values depend only on (pixel, sample,
    /// dimension).
    fn resume_sample(&mut self, cursor: &SampleCursor) {
        self.start_sample(cursor.index);
        while self.current_dimension() < cursor.dimension {
            self.get_1d();
        }
    }

    /// Begins sample `index` (0 ≤ index < samples_per_pixel) of the current
    /// pixel and resets the dimension counter to 0.
    fn start_sample(&mut self, index: u32);

    /// Next one-dimensional value in [0, 1).
    fn get_1d(&mut self) -> f32;

    /// Next two-dimensional value in [0, 1)².
    fn get_2d(&mut self) -> [f32; 2];

    /// The current sample's values of a requested 1D array (empty for a 2D
    /// array). Samplers may compute an array on its first read in a sample,
    /// hence `&mut self`; the values do not depend on when it is read.
    fn array_1d(&mut self, id: ArrayId) -> &[f32];

    /// The current sample's values of a requested 2D array (empty for a 1D
    /// array); see [`Sampler::array_1d`].
    fn array_2d(&mut self, id: ArrayId) -> &[[f32; 2]];

    /// The dimension the next `get_1d`/`get_2d` will use.
    fn current_dimension(&self) -> u32;

    /// A copy in the same state (same seed and requested arrays), for another
    /// tile or thread.
    fn clone_box(&self) -> Box<dyn Sampler>;

    /// This sampler as the independent [`RandomSampler`], if it is one: a
    /// caller that draws many values (the render crate's lane tracer) then
    /// calls the concrete type's methods, inlined, instead of one dynamic
    /// call per value. The values are the same either way.
    ///
    /// [`RandomSampler`]: crate::random::RandomSampler
    fn as_random(&self) -> Option<&crate::random::RandomSampler> {
        None
    }

    /// The camera sample: film offset (dims 0–1), time (dim 2), lens
    /// (dims 3–4). Call right after [`Sampler::start_sample`].
    fn camera_sample(&mut self) -> CameraSample {
        CameraSample::by_calls(self)
    }
}

impl CameraSample {
    /// The camera sample as [`Sampler::camera_sample`] defines it: the
    /// sampler's `get_2d` (film), `get_1d` (time) and `get_2d` (lens), in
    /// that order. What an override falls back to where its shortcut does
    /// not apply.
    pub(crate) fn by_calls<S: Sampler + ?Sized>(s: &mut S) -> CameraSample {
        let film = s.get_2d();
        let time = s.get_1d();
        let lens = s.get_2d();
        CameraSample { film, time, lens }
    }
}

impl Clone for Box<dyn Sampler> {
    fn clone(&self) -> Self {
        self.clone_box()
    }
}
