//! The integration tests of this crate, one module each, linked into one test binary
//! (one link step instead of one per file).
#[path = "../common/mod.rs"]
mod common;
mod analytic;
mod differentials;
mod references;
mod reliability;
mod shared_scenes;
mod media;
mod pbrt_v4;
