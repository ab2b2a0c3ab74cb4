//! # nyquist-scene
//!
//! The scene as data and as geometry: the plain-data
//! [`scene_desc::SceneDescription`] that a scene reader produces, typed
//! parameter sets with source locations, transforms, shapes and meshes, the
//! BVH, and cameras. The renderer (`nyquist-render`) adds materials, lights,
//! integrators and film on top.
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod accel;
pub mod camera;
pub mod fp;
pub mod geometry;
pub mod info;
pub mod interaction;
pub mod mesh;
pub mod params;
pub mod scene_desc;
pub mod shapes;
pub mod shared_folder;
pub mod spectra;
pub mod spectrum;
pub mod warp;

/// "Did you mean" suggestions (shared with the sampler registry).
pub use nyquist_sampling::suggest;

pub use accel::{Bvh, MAX_PRIMITIVES, PrimitiveHit};
pub use camera::{Camera, SceneCamera, create_camera};
pub use geometry::{Bounds3, Ray, RayDifferential, Transform};
pub use interaction::{HitDetail, SurfaceInteraction};
pub use params::{ParamError, ParamSet, SourceLoc};
pub use scene_desc::SceneDescription;
pub use shapes::{BuiltShape, Shape, ShapeSample, TriangleMesh, create_shape};
pub use shared_folder::shared_folder;
pub use spectrum::Rgb;
