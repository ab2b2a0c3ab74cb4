//! The integration tests of this crate, one module each, linked into one test binary
//! (one link step instead of one per file).
mod cache;
mod common;
mod failures;
mod report;
mod shard;
mod study_file;
