//! # nyquist-render
//!
//! A physically based renderer in the pbrt tradition, built to compare image
//! sampling and reconstruction. It turns a [`nyquist_scene::SceneDescription`]
//! into a renderable scene and renders it with any sampler of
//! `nyquist-sampling` and any reconstruction filter.
//!
//! ## Entry points
//! - [`Scene::build`]: a [`nyquist_scene::SceneDescription`] (from the pbrt
//!   reader, or [`builder::SceneBuilder`] in code) to a renderable scene:
//!   textures, materials, shapes (instances flattened), area lights (one per
//!   shape part), lights and the BVH. Errors carry file:line:column.
//! - [`render()`] with [`RenderOptions`] (overrides of sampler, spp, filter,
//!   integrator, seed, resolution, crop window; threads; a cancellation flag;
//!   a progress bar; resolution limits) returns a [`RenderResult`] (the image,
//!   whether it is partial, [`RenderStats`], the sample-array dimensions).
//! - [`write_image`] (`.exr` linear float, `.png` sRGB 8-bit; atomic;
//!   [`write_image_in`] for a crop, whose EXR data window sits inside the
//!   full display window, [`RenderResult::window`]) and
//!   [`read_image`] (EXR, PNG); [`image_io::partial_output_path`] names the
//!   image of an interrupted render.
//! - Component lists for `nyquist list`: [`filter_infos`],
//!   [`material_infos`], [`light_infos`], [`integrator_infos`],
//!   [`texture_infos`], [`film::film_infos`], [`media::medium_infos`]
//!   (shapes and cameras are in `nyquist-scene`).
//! - [`compare::compare_blocks`]: a render against a reference (whole-image
//!   mean, block-mean relative L1, clipped), as `nyquist compare --block`.
//!
//! ## pbrt-v4
//! pbrt-v4's materials (`diffuse`, `dielectric`, `thindielectric`,
//! `conductor`, `coateddiffuse`, `coatedconductor`, `diffusetransmission`,
//! `mix`), lobes ([`bxdf`]: Trowbridge–Reitz with visible-normal sampling,
//! rough dielectric, conductor, the stochastic layered BSDF), lights
//! (photometric units are applied by the reader; equal-area environment
//! maps), `Film "rgb"` and homogeneous [`media`] with `volpath` live in
//! their own modules.
//!
//! ## Determinism
//! Images depend on the scene, the options and the seed only: tiles are
//! rendered with per-tile sampler clones whose values depend on (seed,
//! pixel, sample index), and tile sums are merged in tile order, so 1, 2 or
//! 4 threads give bit-identical images (tested).
//!
//! ## Sample dimensions
//! See [`integrators`] for the arrays each integrator requests; with
//! `directlighting` (strategy `all`) the first light's samples use
//! dimensions 5–6 (position on the light) and 7–8 (BSDF), reported per
//! render in [`RenderResult::array_dimensions`].
#![deny(unsafe_code)]
#![warn(missing_docs)]

pub use nyquist_scene;

pub mod builder;
pub mod bxdf;
pub mod compare;
pub mod differentials;
pub mod error;
pub mod film;
pub mod filter;
pub mod image_io;
pub mod integrators;
pub mod lights;
pub mod materials;
pub mod media;
pub mod render;
pub mod sampler_params;
pub mod scene;
pub mod textures;
pub mod tile_loop;

pub use error::RenderError;
pub use film::{Film, FilmLimits, FilmSettings};
pub use filter::{Filter, create_filter, filter_infos};
pub use image_io::{Image, ImageWindow, read_image, write_image, write_image_in};
pub use integrators::{Integrator, create_integrator, integrator_infos};
pub use lights::light_infos;
pub use materials::material_infos;
pub use render::{RenderOptions, RenderResult, RenderStats, render};
pub use scene::Scene;
pub use textures::texture_infos;
