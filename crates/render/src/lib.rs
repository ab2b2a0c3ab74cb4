//! # nyquist-render
//!
//! A physically based renderer in the pbrt tradition, built to compare image
//! sampling and reconstruction. It turns a [`nyquist_scene::SceneDescription`]
//! into a renderable scene and renders it with any sampler of
//! `nyquist-sampling` and any reconstruction filter.

pub use nyquist_scene as scene;
