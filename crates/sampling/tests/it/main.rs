//! The integration tests of this crate, one module each, linked into one test binary
//! (one link step instead of one per file).
mod best_candidate_table;
mod bluenoise;
#[path = "../common/mod.rs"]
mod common;
mod coverage;
mod declarations;
mod digests;
mod patterns;
mod pmj02bn;
mod sample_counts;
mod samplers;
mod sobol_reference;
