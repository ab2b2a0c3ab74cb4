//! The integration tests of this crate, one module each, linked into one test binary
//! (one link step instead of one per file).
mod bad_input;
mod bench;
mod cluster;
mod crop;
mod determinism;
mod first_contact;
mod interrupt;
mod lab_commands;
mod sample_counts;
mod scenes_render;
mod study_files;
