//! The integration tests of this crate, one module each, linked into one test binary
//! (one link step instead of one per file).
mod bluenoise;
#[path = "../common/mod.rs"]
mod common;
mod digests;
mod patterns;
mod pmj02bn;
mod samplers;
