//! Point-set metrics, each with its exact definition and a source.
//!
//! All metrics take points in the unit cube (a [`crate::PointSet`] or 2D
//! pairs) and compute in `f64`.

pub mod correlation;
pub mod discrepancy;
pub mod distance;
pub mod error_spectrum;
pub mod net;
pub mod report;
pub mod spectrum;
pub mod star;

pub use correlation::{correlation_matrix, pearson};
pub use discrepancy::{centered_l2, l2_star, symmetric_l2, wrap_around_l2};
pub use distance::{max_min_distance_2d, min_distance, min_distance_toroidal};
pub use error_spectrum::{
    FieldSpectrum, RadialBin, RadialFieldSpectrum, field_spectrum, neighbour_correlation,
};
pub use net::{ElementaryInterval, check_net_base2, check_strata, check_tnet_base2, t_value_base2};
pub use report::{
    MetricOptions, MetricReport, NetVerdict, StarValue, mean_report, measure, reports_csv,
    reports_markdown,
};
pub use spectrum::{RadialSpectrum, Spectrum2d, average_periodogram, periodogram};
pub use star::{StarBounds, star_discrepancy_1d, star_discrepancy_2d, star_discrepancy_bounds};
