//! # nyquist-lab
//!
//! Look at and measure the samples of any nyquist sampler.
//!
//! | module | what |
//! |---|---|
//! | [`points`] | drive a sampler over a pixel or a block of pixels ([`points::collect_points`]) with a [`points::RequestPattern`] of `get_1d`/`get_2d`/array requests, record every dimension, export exact CSV/JSON |
//! | [`metrics`] | L2-star (Warnock), star (exact 1D/2D, bounds beyond), centred, wrap-around and symmetric L2 discrepancies, minimum distances, the (t, m, 2)-net check, Pearson correlation, periodograms; [`metrics::measure`] computes all of them |
//! | [`convergence`] | RMSE over randomisations on five test integrands with fitted log-log slopes; Markdown/CSV tables |
//! | [`curves`] | any metric (discrepancies, scaled minimum distance) against N, with fitted slopes and a log-log plot |
//! | [`plot`] | one small SVG module (PNG through plotters' bitmap backend): scatter plots with strata / elementary intervals / pixel boundaries, log-log plots, spectrum heat maps, radial spectra |
//! | [`source`] | "N points of randomisation r" from a registry sampler or a closure |
//! | [`reference`](mod@reference) | point sets from first principles (Hammersley, Sobol' net, jittered, grid) |
//!
//! ## The `points` command in a few calls
//! ```
//! use nyquist_lab::points::{collect_points, create_with_spp, CollectSpec, PixelBlock, RequestPattern};
//! use nyquist_lab::plot::{Grid, ScatterPlot};
//! use nyquist_sampling::{SamplerContext, SamplerParams};
//!
//! let block: PixelBlock = "2x2".parse()?; // or "x,y" for one pixel
//! // The context's film resolution covers the block (samplers index pixels by it).
//! let mut s = create_with_spp("random", &SamplerParams::new(), 16, block.context(0))?;
//! let table = collect_points(s.as_mut(), &CollectSpec {
//!     pixels: block,
//!     dims: 9,
//!     pattern: RequestPattern::parse("2,1")?,
//! })?;
//! let csv = table.to_csv(); // or table.to_json()
//! assert_eq!(csv.lines().count(), 1 + 4 * 16);
//! let svg = ScatterPlot::from_table(&table, 0, 1)?
//!     .with_grid(Grid::Strata { nx: 4, ny: 4 })
//!     .render()?
//!     .to_svg(); // or .save(Path::new("points.png"))
//! assert!(svg.contains("<circle"));
//! # Ok::<(), nyquist_lab::LabError>(())
//! ```
//!
//! ## Metrics, spectrum and convergence
//! ```
//! use nyquist_lab::convergence::{run_convergence, table_markdown, ConvergenceConfig, Integrand};
//! use nyquist_lab::metrics::{measure, MetricOptions};
//! use nyquist_lab::source::{source_spectrum, PointSource, SamplerSource};
//! use nyquist_lab::PointSet;
//! use nyquist_sampling::SamplerParams;
//!
//! let src = SamplerSource::new("random", SamplerParams::new())?;
//! let report = measure(&PointSet::from_2d(&src.points(64, 0)?)?, &MetricOptions::default())?;
//! println!("{}", report.to_markdown());
//! let spectrum = source_spectrum(&src, 64, 8, 16)?; // 8 randomisations, |k| ≤ 16
//! let radial = spectrum.radial_average();
//! assert_eq!(radial.power.len(), 16);
//! let cfg = ConvergenceConfig { sizes: vec![16, 64], randomisations: 4, integrands: vec![Integrand::Disk] };
//! let curves = run_convergence(&[&src], &cfg)?;
//! assert!(table_markdown(&curves).contains("| slope |"));
//! # Ok::<(), nyquist_lab::LabError>(())
//! ```
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod convergence;
pub mod curves;
pub mod error;
pub mod metrics;
pub mod plot;
pub mod points;
pub mod pointset;
pub mod reference;
pub mod source;

pub use error::{LabError, Result};
pub use pointset::PointSet;
