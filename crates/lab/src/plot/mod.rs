//! The plots of the lab and of the study report: one small SVG module.
//!
//! Every plot function builds a [`Canvas`], a list of shapes in pixel
//! coordinates (y down); [`Canvas::to_svg`] writes it as SVG and
//! [`Canvas::to_png`] rasterises it with plotters' bitmap backend and the
//! DejaVu Sans font (crates `plotters`, `dejavu`). [`Canvas::save`] picks
//! the format from the file extension (PNG encoded by the `png` crate). Why this and not plotters' own
//! charts: see the crate README.

pub mod axes;
pub mod canvas;
pub mod heatmap;
pub mod lines;
pub mod raster;
pub mod scatter;

pub use axes::Axis;
pub use canvas::{Anchor, Canvas, Color, Shape};
pub use heatmap::{spectrum_figure, spectrum_heatmap};
pub use lines::{
    Guide, LinePlot, Marker, Series, convergence_figure, convergence_plot, error_spectrum_plot,
    radial_spectrum_plot,
};
pub use scatter::{Grid, ScatterPlot};
