//! # nyquist-study
//!
//! Rendering studies: a TOML file names scenes, sampler configurations, spp
//! lists, filters, seeds, a reference configuration per scene and crops; the
//! runner renders every image it needs with nyquist (cached on disk by a
//! hash of the whole configuration, so a study resumes where it stopped),
//! measures each against its reference over several seeds (RMSE, relative
//! MSE, MAE, FLIP, the worst-0.1 % share; means with 95 % t-intervals) and
//! writes an HTML report with computed findings and `results.json`.
//!
//! | module | job |
//! |---|---|
//! | [`spec`] | the study file: format, loading, validation, `--quick` |
//! | [`plan`] | job planning: the renders a study needs, with cache keys |
//! | [`listing`] | `--plan`: the jobs as a table or JSON |
//! | [`shard`] | splitting the jobs over machines (`--shard I/N`) |
//! | [`cache`] | the render cache (atomic writes, shareable by processes) |
//! | [`backend`] | rendering a job with nyquist |
//! | [`runner`] | render what the cache lacks, then report |
//! | [`metrics`] | per-image error metrics |
//! | [`stats`] | means, t-intervals, significance, ranks |
//! | [`findings`] | the report's computed findings |
//! | [`report`] | the report model, its template and files |
//!
//! Entry points: [`run_study`] with [`StudyOptions`] → [`StudyOutcome`];
//! [`Study::load`] and [`Study::quick`] to inspect a study file.
//!
//! ```
//! use nyquist_study::{Study, plan};
//! let text = r#"
//! [study]
//! name = "tiny"
//! title = "A tiny study"
//! seeds = 3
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
//! title = "Jittered at {{ spp }} spp"
//! scene = "board"
//! samplers = ["jittered"]
//! spp = [1, 4]
//! "#;
//! let study = Study::from_toml(std::path::Path::new("tiny.toml"), text).unwrap();
//! assert_eq!(plan::plan(&study).runs.len(), 2 * 3);
//! ```
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod backend;
pub mod cache;
pub mod colormap;
pub mod error;
pub mod findings;
pub mod hash;
pub mod job;
pub mod listing;
pub mod metrics;
pub mod params;
pub mod plan;
pub mod report;
pub mod runner;
pub mod shard;
pub mod spec;
pub mod stats;

pub use backend::{NyquistBackend, RenderBackend};
pub use error::StudyError;
pub use job::{Render, RenderJob};
pub use metrics::{ImageMetrics, RELMSE_EPSILON};
pub use params::{ParamValue, PluginConfig};
pub use report::ReportSummary;
pub use runner::{
    Progress, ShardOutcome, StudyOptions, StudyOutcome, report_from_cache, run_loaded_shard,
    run_loaded_study, run_report_only, run_shard, run_study, run_study_with,
};
pub use shard::Shard;
pub use spec::{Study, StudySpec};
