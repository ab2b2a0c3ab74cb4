//! The integration tests of this crate, one module each, linked into one test binary
//! (one link step instead of one per file).
mod analytic;
#[path = "../common/mod.rs"]
mod common;
mod declarations;
mod differentials;
mod lanes;
mod light_selection;
mod media;
mod pbrt_v4;
mod references;
mod reliability;
mod shared_scenes;
mod texture_filtering;
