//! Figures written by hand: SVG, and PNG rasterised by this crate (shapes
//! plus text in a small bitmap font).
//!
//! Every plot function builds a [`Canvas`], a list of shapes in pixel
//! coordinates (y down); [`Canvas::to_svg`] writes it as SVG and
//! [`Canvas::to_png`] rasterises it with the `image` crate.
//! [`Canvas::save`] picks the format from the file extension.

pub mod axes;
pub mod canvas;
pub mod font;
pub mod heatmap;
pub mod lines;
mod raster;
pub mod scatter;

pub use axes::Axis;
pub use canvas::{Anchor, Canvas, Color, Shape};
pub use heatmap::{spectrum_figure, spectrum_heatmap};
pub use lines::{LinePlot, Series, convergence_figure, convergence_plot, radial_spectrum_plot};
pub use scatter::{Grid, ScatterPlot};
