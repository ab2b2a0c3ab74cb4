//! # nyquist-render
//!
//! A physically based renderer in the pbrt tradition, built to compare image
//! sampling and reconstruction. The scene reader (`nyquist-pbrt`) produces a
//! plain-data [`scene_desc::SceneDescription`]; this crate turns it into a
//! renderable scene and renders it with any sampler of `nyquist-sampling`
//! and any reconstruction filter.

pub mod geometry;
pub mod params;
pub mod scene_desc;
pub mod spectrum;

pub use geometry::{Bounds3, Ray, Transform};
pub use params::{ParamError, ParamSet, SourceLoc};
pub use scene_desc::SceneDescription;
pub use spectrum::Rgb;
