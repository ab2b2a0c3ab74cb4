//! # nyquist-scene
//!
//! The scene as data and as geometry: the plain-data
//! [`scene_desc::SceneDescription`] that a scene reader produces, typed
//! parameter sets with source locations, transforms, shapes and meshes, the
//! BVH, and cameras. The renderer (`nyquist-render`) adds materials, lights,
//! integrators and film on top.

pub mod geometry;
pub mod interaction;
pub mod params;
pub mod scene_desc;
pub mod spectrum;

pub use geometry::{Bounds3, Ray, Transform};
pub use interaction::SurfaceInteraction;
pub use params::{ParamError, ParamSet, SourceLoc};
pub use scene_desc::SceneDescription;
pub use spectrum::Rgb;
