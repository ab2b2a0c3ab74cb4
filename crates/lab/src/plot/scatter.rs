//! Scatter plots of 2D projections, with strata, elementary intervals and
//! pixel boundaries.

use super::axes::{Axis, Frame};
use super::canvas::{Canvas, Color, Shape};
use crate::error::{Result, invalid};
use crate::points::{Coords, PointTable};

/// Reference lines drawn inside every unit cell (every pixel of a block).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Grid {
    /// No grid.
    None,
    /// The strata of an `nx` × `ny` jittered pattern.
    Strata {
        /// Columns.
        nx: u32,
        /// Rows.
        ny: u32,
    },
    /// The elementary intervals of a base-2 (0, m, 2)-net with split `k`:
    /// `2^k` columns × `2^(m−k)` rows.
    Elementary {
        /// `log2` of the number of points.
        m: u32,
        /// `log2` of the number of columns (`k ≤ m`).
        k: u32,
    },
}

impl std::str::FromStr for Grid {
    type Err = crate::LabError;

    /// `"none"`, `"strata:NXxNY"` (e.g. `strata:4x4`) or `"elementary:M,K"`
    /// (e.g. `elementary:6,2` for 2² columns × 2⁴ rows).
    fn from_str(text: &str) -> Result<Self> {
        let bad = || {
            invalid(format!(
                "grid \"{text}\": expected none, strata:NXxNY or elementary:M,K"
            ))
        };
        let t = text.trim().to_ascii_lowercase();
        if t == "none" {
            return Ok(Grid::None);
        }
        let (kind, arg) = t.split_once(':').ok_or_else(bad)?;
        match kind {
            "strata" => {
                let (a, b) = arg.split_once('x').ok_or_else(bad)?;
                Ok(Grid::Strata {
                    nx: a.parse().map_err(|_| bad())?,
                    ny: b.parse().map_err(|_| bad())?,
                })
            }
            "elementary" => {
                let (m, k) = arg.split_once(',').ok_or_else(bad)?;
                let (m, k): (u32, u32) =
                    (m.parse().map_err(|_| bad())?, k.parse().map_err(|_| bad())?);
                if k > m {
                    return Err(invalid(format!("grid \"{text}\": k must not exceed m")));
                }
                Ok(Grid::Elementary { m, k })
            }
            _ => Err(bad()),
        }
    }
}

/// A scatter plot of 2D points.
#[derive(Clone, Debug, PartialEq)]
pub struct ScatterPlot {
    /// The points, in axis coordinates.
    pub points: Vec<[f64; 2]>,
    /// Horizontal axis.
    pub x: Axis,
    /// Vertical axis.
    pub y: Axis,
    /// Title.
    pub title: String,
    /// Grid repeated in every unit cell of the axis ranges.
    pub grid: Grid,
    /// Draw the integer lines (pixel boundaries) more strongly.
    pub pixel_boundaries: bool,
    /// Side of the square plotting area in pixels.
    pub size: u32,
    /// Dot radius in pixels.
    pub radius: f64,
}

impl ScatterPlot {
    /// A plot of points in `[0, 1)²` with axes labelled `x_label`, `y_label`.
    pub fn unit(points: Vec<[f64; 2]>, x_label: &str, y_label: &str, title: &str) -> Self {
        ScatterPlot {
            points,
            x: Axis::linear(0.0, 1.0, x_label),
            y: Axis::linear(0.0, 1.0, y_label),
            title: title.to_string(),
            grid: Grid::None,
            pixel_boundaries: false,
            size: 500,
            radius: 2.5,
        }
    }

    /// The projection of a [`PointTable`] onto dimensions `i`, `j`: film
    /// dimensions in raster coordinates with pixel boundaries when the table
    /// covers more than one pixel, otherwise the unit square.
    pub fn from_table(t: &PointTable, i: u32, j: u32) -> Result<Self> {
        let block = t.block.count() > 1;
        let coords = if block { Coords::Raster } else { Coords::Unit };
        let pts = t.projection(i, j, coords)?;
        let range = |d: u32| -> (f64, f64) {
            if block && d < 2 {
                let k = d as usize;
                let lo = t.block.origin[k] as f64;
                (lo, lo + t.block.size[k] as f64)
            } else {
                (0.0, 1.0)
            }
        };
        let (x0, x1) = range(i);
        let (y0, y1) = range(j);
        let label = |d: u32| {
            let what = match d {
                0 if block => "film x (raster)",
                1 if block => "film y (raster)",
                0 => "film x",
                1 => "film y",
                2 => "time",
                3 => "lens u",
                4 => "lens v",
                _ => "",
            };
            if what.is_empty() {
                format!("dimension {d}")
            } else {
                format!("dimension {d} ({what})")
            }
        };
        let pixels = if block {
            format!(
                "{}×{} pixels from ({}, {})",
                t.block.size[0], t.block.size[1], t.block.origin[0], t.block.origin[1]
            )
        } else {
            format!("pixel ({}, {})", t.block.origin[0], t.block.origin[1])
        };
        let n = pts.len();
        Ok(ScatterPlot {
            points: pts,
            x: Axis::linear(x0, x1, &label(i)),
            y: Axis::linear(y0, y1, &label(j)),
            title: format!(
                "{}: dimensions {i}, {j} — {} spp, {pixels}",
                t.sampler, t.spp
            ),
            grid: Grid::None,
            pixel_boundaries: block,
            size: 500,
            radius: if n > 2000 {
                1.2
            } else if n > 300 {
                1.8
            } else {
                2.5
            },
        })
    }

    /// The same plot with a grid.
    pub fn with_grid(mut self, g: Grid) -> Self {
        self.grid = g;
        self
    }

    /// Draws the plot. Errors for an empty axis range or an elementary grid
    /// with `k > m` or more than 2¹² lines per unit.
    pub fn render(&self) -> Result<Canvas> {
        if self.x.max <= self.x.min || self.y.max <= self.y.min {
            return Err(invalid("scatter plot: empty axis range"));
        }
        let (cols, rows) = match self.grid {
            Grid::None => (1, 1),
            Grid::Strata { nx, ny } => (nx.max(1), ny.max(1)),
            Grid::Elementary { m, k } => {
                if k > m || m > 24 {
                    return Err(invalid(format!(
                        "elementary intervals need k ≤ m ≤ 24 (got m = {m}, k = {k})"
                    )));
                }
                (1u32 << k, 1u32 << (m - k))
            }
        };
        if cols > 4096 || rows > 4096 {
            return Err(invalid(
                "grid too fine to draw (more than 4096 lines per unit)",
            ));
        }
        let s = self.size as f64;
        let ax = (self.x.max - self.x.min).max(1e-12);
        let ay = (self.y.max - self.y.min).max(1e-12);
        // Keep the aspect ratio of the data.
        let (w, h) = if ax >= ay {
            (s, s * ay / ax)
        } else {
            (s * ax / ay, s)
        };
        let f = Frame {
            left: 80.0,
            top: 40.0,
            width: w,
            height: h,
        };
        let mut c = Canvas::new((w + 110.0) as u32, (h + 100.0) as u32);
        let grid_lines =
            |c: &mut Canvas, per_unit: u32, axis: &Axis, vertical: bool, strong: bool| {
                let lo = axis.min.floor() as i64;
                let hi = axis.max.ceil() as i64;
                for u in lo..hi {
                    for q in 0..per_unit {
                        if q == 0 && !strong && per_unit > 1 && u as f64 == axis.min {
                            continue;
                        }
                        let v = u as f64 + q as f64 / per_unit as f64;
                        if v <= axis.min || v >= axis.max {
                            continue;
                        }
                        let (color, width) = if q == 0 && strong {
                            (Color::GREY, 1.5)
                        } else {
                            (Color::GRID, 0.75)
                        };
                        if vertical {
                            let p = f.px(axis, v);
                            c.line([p, f.top], [p, f.top + f.height], color, width);
                        } else {
                            let p = f.py(axis, v);
                            c.line([f.left, p], [f.left + f.width, p], color, width);
                        }
                    }
                }
            };
        if self.grid != Grid::None || self.pixel_boundaries {
            grid_lines(&mut c, cols, &self.x, true, self.pixel_boundaries);
            grid_lines(&mut c, rows, &self.y, false, self.pixel_boundaries);
        }
        for p in &self.points {
            c.push(Shape::Circle {
                center: [f.px(&self.x, p[0]), f.py(&self.y, p[1])],
                radius: self.radius,
                fill: Color::series(0),
            });
        }
        let mut title = self.title.clone();
        match self.grid {
            Grid::Strata { nx, ny } => title.push_str(&format!(" [strata {nx}×{ny}]")),
            Grid::Elementary { m, k } => {
                title.push_str(&format!(" [elementary intervals 2^{k}×2^{}]", m - k))
            }
            Grid::None => {}
        }
        f.draw_axes(&mut c, &self.x, &self.y, &title);
        Ok(c)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::points::{CollectSpec, PixelBlock, RequestPattern, collect_points, create_with_spp};
    use nyquist_sampling::{SamplerContext, SamplerParams};

    #[test]
    fn svg_has_one_dot_per_point_grid_lines_and_text() {
        let pts = crate::reference::sobol_2d(4);
        let p =
            ScatterPlot::unit(pts, "u", "v", "Sobol").with_grid(Grid::Elementary { m: 4, k: 1 });
        let c = p.render().unwrap();
        let svg = c.to_svg();
        assert_eq!(svg.matches("<circle").count(), 16);
        // 2 columns → 1 inner vertical line; 8 rows → 7 inner horizontal lines;
        // plus tick marks (6 + 6).
        let grid_lines = c
            .shapes
            .iter()
            .filter(|s| matches!(s, Shape::Line { color, .. } if *color == Color::GRID))
            .count();
        assert_eq!(grid_lines, 1 + 7);
        assert!(svg.contains(">Sobol [elementary intervals 2^1×2^3]</text>"));
        assert!(svg.starts_with("<svg xmlns=\"http://www.w3.org/2000/svg\""));
        assert!(
            ScatterPlot::unit(vec![], "", "", "")
                .with_grid(Grid::Elementary { m: 2, k: 3 })
                .render()
                .is_err()
        );
    }

    #[test]
    fn grid_parsing() {
        assert_eq!(
            "strata:4x2".parse::<Grid>().unwrap(),
            Grid::Strata { nx: 4, ny: 2 }
        );
        assert_eq!(
            "elementary:6,2".parse::<Grid>().unwrap(),
            Grid::Elementary { m: 6, k: 2 }
        );
        assert_eq!("none".parse::<Grid>().unwrap(), Grid::None);
        assert_eq!(
            "elementary:2,6".parse::<Grid>().unwrap_err().to_string(),
            "grid \"elementary:2,6\": k must not exceed m"
        );
        assert_eq!(
            "lines:3".parse::<Grid>().unwrap_err().to_string(),
            "grid \"lines:3\": expected none, strata:NXxNY or elementary:M,K"
        );
    }

    #[test]
    fn block_plot_uses_raster_coordinates_and_pixel_boundaries() {
        let mut s = create_with_spp(
            "random",
            &SamplerParams::new(),
            4,
            SamplerContext::default(),
        )
        .unwrap();
        let t = collect_points(
            s.as_mut(),
            &CollectSpec {
                pixels: PixelBlock {
                    origin: [10, 20],
                    size: [3, 2],
                },
                dims: 2,
                pattern: RequestPattern::pairs(),
            },
        )
        .unwrap();
        let p = ScatterPlot::from_table(&t, 0, 1)
            .unwrap()
            .with_grid(Grid::Strata { nx: 2, ny: 2 });
        assert_eq!(
            (p.x.min, p.x.max, p.y.min, p.y.max),
            (10.0, 13.0, 20.0, 22.0)
        );
        let c = p.render().unwrap();
        // Pixel boundaries inside the block: x = 11, 12 and y = 21 (strong);
        // strata midlines: 3 vertical + 2 horizontal.
        let strong = c
            .shapes
            .iter()
            .filter(|s| matches!(s, Shape::Line { color, .. } if *color == Color::GREY))
            .count();
        let weak = c
            .shapes
            .iter()
            .filter(|s| matches!(s, Shape::Line { color, .. } if *color == Color::GRID))
            .count();
        assert_eq!((strong, weak), (3, 5));
        let img = c.to_png();
        assert_eq!(img.width(), c.width);
        // Some pixels are drawn in the dot colour.
        let dot = Color::series(0);
        assert!(img.pixels().any(|p| p.0 == [dot.0, dot.1, dot.2]));
    }
}
