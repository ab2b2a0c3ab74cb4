//! # nyquist-render
//!
//! A physically based renderer in the pbrt tradition, built to compare image
//! sampling and reconstruction. It turns a [`nyquist_scene::SceneDescription`]
//! into a renderable scene and renders it with any sampler of
//! `nyquist-sampling` and any reconstruction filter.
#![warn(missing_docs)]

pub use nyquist_scene;

pub mod builder;
pub mod bxdf;
pub mod differentials;
pub mod error;
pub mod film;
pub mod filter;
pub mod image_io;
pub mod integrators;
pub mod lights;
pub mod materials;
pub mod render;
pub mod sampler_params;
pub mod scene;
pub mod textures;

pub use error::RenderError;
pub use film::{Film, FilmLimits, FilmSettings};
pub use filter::{Filter, create_filter, filter_infos};
pub use image_io::{Image, read_image, write_image};
pub use integrators::{Integrator, create_integrator, integrator_infos};
pub use lights::light_infos;
pub use materials::material_infos;
pub use render::{RenderOptions, RenderResult, RenderStats, render};
pub use scene::Scene;
pub use textures::texture_infos;
