//! # nyquist-lab
//!
//! Look at and measure the samples of any nyquist sampler:
//! - [`points`]: drive a sampler over a pixel or a block of pixels and
//!   record every dimension, exported as exact CSV/JSON;
//! - [`metrics`]: discrepancies (L2-star, star, centred, wrap-around,
//!   symmetric), minimum distances, the (t, m, 2)-net check, correlation,
//!   power spectra;
//! - [`convergence`]: integration error (RMSE over randomisations) on test
//!   integrands, with fitted log-log slopes;
//! - [`plot`]: SVG and PNG figures (scatter plots with strata or elementary
//!   intervals, log-log plots, spectrum heat maps).
//!
//! [`source`] turns a sampler name into point sets for a given `N` and
//! randomisation, the common input of convergence and spectrum studies.
#![warn(missing_docs)]

pub mod convergence;
pub mod error;
pub mod metrics;
pub mod plot;
pub mod points;
pub mod pointset;
pub mod reference;
pub mod source;

pub use error::{LabError, Result};
pub use pointset::PointSet;
