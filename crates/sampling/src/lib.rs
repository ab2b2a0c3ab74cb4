//! # nyquist-sampling
//!
//! Sample generators for Monte Carlo rendering, standing alone (no renderer
//! dependency): low-level building blocks (radical inverses, base-2
//! generator matrices, scramblers) and pixel samplers behind the one
//! [`Sampler`] trait that nyquist's renderer, its lab, and your own code share.
//!
//! See [`sampler`] for the contract and the fixed dimension layout, and
//! [`registry`] to create a sampler by its pbrt name.
#![warn(missing_docs)]
#![allow(clippy::needless_range_loop)]

pub mod base2;
pub mod best_candidate;
pub mod halton;
pub mod hammersley;
pub mod low_discrepancy;
pub mod owen;
pub mod padded_sobol;
pub mod params;
pub mod pattern;
pub mod permute;
pub mod pmj02;
pub mod primes;
pub mod radical_inverse;
pub mod random;
pub mod registry;
pub mod rng;
pub mod sampler;
pub mod sobol;
pub mod sobol_sampler;
pub mod stratified;
pub mod zsobol;

pub use params::{ParamValue, SamplerParams};
pub use registry::{SamplerContext, SamplerError, SamplerInfo, create_sampler, sampler_infos};
pub use sampler::{ArrayId, CameraSample, Sampler, dims};
