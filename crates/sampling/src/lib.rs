//! # nyquist-sampling
//!
//! Sample generators for Monte Carlo rendering, standing alone (no renderer
//! dependency): low-level building blocks (radical inverses, base-2
//! generator matrices, scramblers) and pixel samplers behind the one
//! [`Sampler`] trait that nyquist's renderer, its lab, and your own code share.
//!
//! See [`sampler`] for the contract and the fixed dimension layout, and
//! [`registry`] to create a sampler by its pbrt name.

pub mod params;
pub mod random;
pub mod registry;
pub mod rng;
pub mod sampler;

pub use params::{ParamValue, SamplerParams};
pub use registry::{SamplerContext, SamplerError, SamplerInfo, create_sampler, sampler_infos};
pub use sampler::{ArrayId, CameraSample, Sampler, dims};
