//! The integration tests of this crate, one module each, linked into one test binary
//! (one link step instead of one per file).
mod bvh;
mod camera;
#[path = "../common/mod.rs"]
mod common;
mod declarations;
mod meshes;
mod shapes;
