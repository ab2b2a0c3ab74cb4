//! # nyquist-sampling
//!
//! Sample generators for Monte Carlo rendering, standing alone (no renderer
//! dependency): building blocks — exact radical inverses ([`radical_inverse`],
//! [`primes`]), base-2 generators and the (0,2)-sequence ([`base2`]), Joe–Kuo
//! Sobol' matrices ([`sobol`]), Owen scrambling ([`owen`]), hashed
//! permutations ([`permute`]) — and pixel samplers behind the one [`Sampler`]
//! trait that nyquist's renderer, its lab and your own code share.
//!
//! Create a sampler by its pbrt name with [`create_sampler`] (the list, with
//! parameters, is [`sampler_infos`]); [`sampler`] documents the protocol and
//! the fixed dimension layout, and each sampler's module says which
//! dimensions its values (e.g. the area-light samples) land on:
//!
//! | name | module |
//! |---|---|
//! | `random` | [`random`] |
//! | `stratified`, `uniform` | [`stratified`] |
//! | `bestcandidate` | [`best_candidate`] |
//! | `lowdiscrepancy` (`02sequence`), `maxmindist` | [`low_discrepancy`] |
//! | `hammersley` | [`hammersley`] |
//! | `halton` | [`halton`] |
//! | `sobol` | [`sobol_sampler`] |
//! | `zsobol` | [`zsobol`] |
//! | `paddedsobol` | [`padded_sobol`] |
//! | `pmj02` | [`pmj02`] |
//! | `pmj02bn` | [`pmj02bn`] |
//! | `bluenoisesobol` | [`bluenoise_sobol`] (keys: [`bluenoise_keys`]) |
//!
//! ```
//! use nyquist_sampling::{create_sampler, ParamValue, SamplerContext, SamplerParams};
//! let params = SamplerParams::new()
//!     .with("pixelsamples", ParamValue::Int(4))
//!     .with("decorrelate", ParamValue::Str("cranley-patterson".into()));
//! let ctx = SamplerContext { resolution: [640, 480], seed: 1 };
//! let mut sampler = create_sampler("hammersley", &params, ctx).unwrap();
//! let light = sampler.request_2d_array(16);
//! // n-dimensional Hammersley gives each array element its own dimensions:
//! assert_eq!(sampler.array_dimensions(light), 5..37);
//! sampler.start_pixel([10, 20]);
//! for i in 0..sampler.pixel_sample_count() {
//!     sampler.start_sample(i);
//!     let camera = sampler.camera_sample();
//!     assert!(camera.film[0] < 1.0 && camera.lens[1] < 1.0);
//!     for u in sampler.array_2d(light) {
//!         assert!(u[0] < 1.0 && u[1] < 1.0);
//!     }
//!     let _bsdf_choice = sampler.get_1d(); // dimension 37
//! }
//! ```
#![forbid(unsafe_code)]
#![warn(missing_docs)]
#![allow(clippy::needless_range_loop)]

pub mod base2;
pub mod best_candidate;
pub mod bluenoise_keys;
pub mod bluenoise_sobol;
pub mod halton;
pub mod hammersley;
pub mod low_discrepancy;
pub mod owen;
pub mod padded_sobol;
pub mod param_info;
pub mod params;
pub mod pattern;
pub mod permute;
pub mod pixel_cache;
pub mod pmj02;
pub mod pmj02bn;
pub mod points;
pub mod primes;
pub mod radical_inverse;
pub mod random;
pub mod registry;
pub mod rng;
pub mod sampler;
pub mod sobol;
pub mod sobol_sampler;
pub mod stratified;
pub mod suggest;
pub mod table_pattern;
pub mod zsobol;

pub use param_info::{ParamDefault, ParamInfo};
pub use params::{ParamValue, SamplerParams};
pub use registry::{
    SampleCountRule, SampleLayout, SamplerContext, SamplerError, SamplerInfo, create_sampler,
    find_sampler, most_square_grid, sampler_infos, set_spp,
};
pub use sampler::{ArrayId, CameraSample, SampleCursor, Sampler, dims};

/// The crate README's examples, compiled and run as doctests.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
