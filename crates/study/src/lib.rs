//! # nyquist-study
//!
//! Rendering studies: a TOML file names scenes, sampler configurations, spp
//! lists, filters, seeds, a reference configuration per scene and crops; the
//! runner renders every image it needs (cached on disk by a hash of the whole
//! configuration, so a study resumes where it stopped), measures each against
//! its reference (RMSE and relative MSE, whole image and per crop, see
//! [`metrics`]) and writes a self-contained HTML report ([`report`]).
//!
//! The renderer is reached through the small [`RenderBackend`] trait: the
//! real one (`backend_nyquist`, feature `nyquist`, on by default) and a
//! deterministic synthetic one ([`SyntheticBackend`]) for tests.
//!
//! Entry points for the command line:
//! - [`run_study`] (real renderer) / [`run_study_with`] (any backend) with
//!   [`StudyOptions`] → [`StudyOutcome`];
//! - [`Study::load`] and [`Study::quick`] to inspect a study file.
//!
//! ```
//! use nyquist_study::{Study, plan};
//! let text = r#"
//! [study]
//! name = "tiny"
//! title = "A tiny study"
//! [[sampler]]
//! label = "jittered"
//! name = "stratified"
//! params = { jitter = true }
//! [[scene]]
//! id = "board"
//! path = "board.pbrt"
//! pbrt_version = 1
//! reference = { sampler = "jittered", spp = 256 }
//! [[experiment]]
//! id = "a"
//! title = "Jittered"
//! scene = "board"
//! samplers = ["jittered"]
//! spp = [1, 4]
//! "#;
//! let study = Study::from_toml(std::path::Path::new("tiny.toml"), text).unwrap();
//! assert_eq!(plan::plan(&study).runs.len(), 2);
//! ```
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod backend;
#[cfg(feature = "nyquist")]
pub mod backend_nyquist;
pub mod backend_synthetic;
pub mod cache;
pub mod colormap;
pub mod error;
pub mod hash;
pub mod image_io;
pub mod job;
pub mod metrics;
pub mod plan;
pub mod plots;
pub mod report;
pub mod runner;
pub mod spec;

pub use backend::{PatternRequest, RenderBackend};
#[cfg(feature = "nyquist")]
pub use backend_nyquist::NyquistBackend;
pub use backend_synthetic::SyntheticBackend;
pub use error::StudyError;
pub use job::{ParamValue, PluginConfig, RenderJob, RenderedImage};
pub use metrics::{ErrorMetrics, RELMSE_EPSILON};
pub use report::ReportSummary;
#[cfg(feature = "nyquist")]
pub use runner::run_study;
pub use runner::{Progress, StudyOptions, StudyOutcome, run_loaded_study, run_study_with};
pub use spec::{Study, StudySpec};
