//! Line plots: convergence curves on log-log axes, radial spectra.

use super::axes::{Axis, Frame, format_number};
use super::canvas::{Anchor, Canvas, Color, Shape};
use crate::convergence::{ConvergenceCurve, Integrand};
use crate::error::{Result, invalid};
use crate::metrics::{RadialFieldSpectrum, RadialSpectrum};

/// One curve of a line plot.
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    /// Legend text.
    pub label: String,
    /// Abscissae.
    pub x: Vec<f64>,
    /// Ordinates.
    pub y: Vec<f64>,
    /// Error bars: `(low, high)` per point, drawn as vertical bars with caps.
    pub err: Option<Vec<(f64, f64)>>,
    /// A fitted power law `y = e^intercept · x^slope` drawn dashed and
    /// named in the legend, as `(slope, intercept)`.
    pub fit: Option<(f64, f64)>,
    /// Legend text for the fit; default `slope {slope:.2}`.
    pub fit_label: Option<String>,
    /// Join the points with a line (false: markers only).
    pub joined: bool,
}

impl Series {
    /// A joined series without error bars or fit.
    pub fn new(label: impl Into<String>, x: Vec<f64>, y: Vec<f64>) -> Self {
        Series {
            label: label.into(),
            x,
            y,
            err: None,
            fit: None,
            fit_label: None,
            joined: true,
        }
    }

    /// The same series with a fitted power law `(slope, intercept)`.
    pub fn with_fit(mut self, fit: Option<(f64, f64)>) -> Self {
        self.fit = fit;
        self
    }
}

/// A reference line of a log-log plot: `y ∝ x^slope` through `through`,
/// drawn thin, grey and dashed across the plot, labelled at its right end.
#[derive(Clone, Debug, PartialEq)]
pub struct Guide {
    /// The power (−0.5, −1, …).
    pub slope: f64,
    /// A point `(x, y)` the line passes through.
    pub through: (f64, f64),
    /// Label (e.g. `N^-1/2`).
    pub label: String,
}

/// The marker drawn at the points of series `i`: seven shapes cycled at a
/// different period from the 12 colours of [`Color::series`], so that the
/// pair (colour, marker) of every series up to 84 is unique.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Marker {
    /// A filled disc.
    Circle,
    /// A filled square.
    Square,
    /// A filled triangle pointing up.
    TriangleUp,
    /// A filled diamond.
    Diamond,
    /// A filled triangle pointing down.
    TriangleDown,
    /// A diagonal cross.
    Cross,
    /// An upright plus.
    Plus,
}

impl Marker {
    /// The marker of series `i`.
    pub fn series(i: usize) -> Marker {
        use Marker::*;
        [
            Circle,
            Square,
            TriangleUp,
            Diamond,
            TriangleDown,
            Cross,
            Plus,
        ][i % 7]
    }

    /// Draws the marker centred at `c` with half-size `r`.
    pub fn draw(self, canvas: &mut Canvas, c: [f64; 2], r: f64, color: Color) {
        let poly = |pts: &[[f64; 2]]| Shape::Polygon {
            points: pts
                .iter()
                .map(|p| [c[0] + p[0] * r, c[1] + p[1] * r])
                .collect(),
            fill: color,
        };
        match self {
            Marker::Circle => canvas.push(Shape::Circle {
                center: c,
                radius: r,
                fill: color,
            }),
            Marker::Square => {
                let k = 0.85;
                canvas.push(poly(&[[-k, -k], [k, -k], [k, k], [-k, k]]))
            }
            Marker::TriangleUp => canvas.push(poly(&[[0.0, -1.2], [1.1, 0.8], [-1.1, 0.8]])),
            Marker::TriangleDown => canvas.push(poly(&[[0.0, 1.2], [1.1, -0.8], [-1.1, -0.8]])),
            Marker::Diamond => {
                canvas.push(poly(&[[0.0, -1.25], [1.0, 0.0], [0.0, 1.25], [-1.0, 0.0]]))
            }
            Marker::Cross | Marker::Plus => {
                let d = if self == Marker::Cross {
                    [[-1.0, -1.0], [1.0, 1.0], [-1.0, 1.0], [1.0, -1.0]]
                } else {
                    [[-1.2, 0.0], [1.2, 0.0], [0.0, -1.2], [0.0, 1.2]]
                };
                for k in [0, 2] {
                    canvas.line(
                        [c[0] + d[k][0] * r, c[1] + d[k][1] * r],
                        [c[0] + d[k + 1][0] * r, c[1] + d[k + 1][1] * r],
                        color,
                        2.0,
                    );
                }
            }
        }
    }
}

/// A plot of several series with a legend.
#[derive(Clone, Debug, PartialEq)]
pub struct LinePlot {
    /// The curves.
    pub series: Vec<Series>,
    /// Horizontal axis.
    pub x: Axis,
    /// Vertical axis.
    pub y: Axis,
    /// Title.
    pub title: String,
    /// Optional horizontal reference line (e.g. 1 for a flat spectrum).
    pub reference: Option<f64>,
    /// Reference slopes (log-log plots).
    pub guides: Vec<Guide>,
}

impl LinePlot {
    /// A plot of `series` on the given axes, without reference lines.
    pub fn new(series: Vec<Series>, x: Axis, y: Axis, title: impl Into<String>) -> Self {
        LinePlot {
            series,
            x,
            y,
            title: title.into(),
            reference: None,
            guides: Vec::new(),
        }
    }

    /// Draws the plot (640 × 440 area plus a legend on the right).
    pub fn render(&self) -> Result<Canvas> {
        if self.series.is_empty() {
            return Err(invalid("a line plot needs at least one series"));
        }
        if (self.x.log && self.x.min <= 0.0) || (self.y.log && self.y.min <= 0.0) {
            return Err(invalid("log axes need positive ranges"));
        }
        let f = Frame {
            left: 85.0,
            top: 40.0,
            width: 640.0,
            height: 440.0,
        };
        let legend_w = 330.0;
        let legend_h = 22.0 * self.series.len() as f64 + 20.0;
        let mut c = Canvas::new(
            (f.left + f.width + legend_w) as u32,
            (f.top + f.height.max(legend_h) + 70.0) as u32,
        );
        let inside = |a: &Axis, v: f64| {
            let t = a.fraction(v);
            v.is_finite() && (!a.log || v > 0.0) && (-1e-9..=1.0 + 1e-9).contains(&t)
        };
        if let Some(r) = self.reference
            && inside(&self.y, r)
        {
            let p = f.py(&self.y, r);
            c.push(Shape::Line {
                from: [f.left, p],
                to: [f.left + f.width, p],
                color: Color::GRID,
                width: 1.0,
                dashed: true,
            });
        }
        for g in &self.guides {
            let (x0, y0) = g.through;
            let y = |x: f64| y0 * (x / x0).powf(g.slope);
            let seg = self.clipped(&f, y, &inside);
            for w in seg.windows(2) {
                c.push(Shape::Line {
                    from: w[0],
                    to: w[1],
                    color: Color::GREY,
                    width: 1.0,
                    dashed: true,
                });
            }
            if let Some(end) = seg.last() {
                c.push(Shape::Text {
                    at: [end[0] - 4.0, end[1] - 6.0],
                    text: g.label.clone(),
                    size: 11.0,
                    anchor: Anchor::End,
                    vertical: false,
                    color: Color::GREY,
                });
            }
        }
        for (i, s) in self.series.iter().enumerate() {
            let color = Color::series(i);
            let marker = Marker::series(i);
            let ok: Vec<usize> = (0..s.x.len().min(s.y.len()))
                .filter(|&k| inside(&self.x, s.x[k]) && inside(&self.y, s.y[k]))
                .collect();
            let pts: Vec<[f64; 2]> = ok
                .iter()
                .map(|&k| [f.px(&self.x, s.x[k]), f.py(&self.y, s.y[k])])
                .collect();
            if let Some(err) = &s.err {
                for (&k, p) in ok.iter().zip(&pts) {
                    let Some(&(lo, hi)) = err.get(k) else {
                        continue;
                    };
                    let clamp = |v: f64| {
                        let v = if self.y.log { v.max(self.y.min) } else { v };
                        f.py(&self.y, v.clamp(self.y.min, self.y.max))
                    };
                    let (a, b) = (clamp(lo), clamp(hi));
                    c.line([p[0], a], [p[0], b], color, 1.2);
                    for e in [a, b] {
                        c.line([p[0] - 4.0, e], [p[0] + 4.0, e], color, 1.2);
                    }
                }
            }
            if s.joined && pts.len() > 1 {
                c.push(Shape::Polyline {
                    points: pts.clone(),
                    color,
                    width: 2.0,
                });
            }
            for p in &pts {
                marker.draw(&mut c, *p, 4.0, color);
            }
            if let Some((slope, icpt)) = s.fit {
                let seg = self.clipped(&f, |x| (icpt + slope * x.ln()).exp(), &inside);
                for w in seg.windows(2) {
                    c.push(Shape::Line {
                        from: w[0],
                        to: w[1],
                        color,
                        width: 1.0,
                        dashed: true,
                    });
                }
            }
            // Legend entry.
            let ly = f.top + 10.0 + 22.0 * i as f64;
            let lx = f.left + f.width + 15.0;
            c.line([lx, ly], [lx + 25.0, ly], color, 2.0);
            marker.draw(&mut c, [lx + 12.5, ly], 4.0, color);
            let text = match (s.fit, &s.fit_label) {
                (Some(_), Some(l)) => format!("{} ({l})", s.label),
                (Some((slope, _)), None) => format!("{} (slope {:.2})", s.label, slope),
                _ => s.label.clone(),
            };
            c.text([lx + 32.0, ly + 4.0], text, 12.0, Anchor::Start);
        }
        f.draw_axes(&mut c, &self.x, &self.y, &self.title);
        Ok(c)
    }

    /// The curve `y(x)` across the x range as pixel points, sampled
    /// (log-spaced on a log axis) and cut where it leaves the frame.
    fn clipped(
        &self,
        f: &Frame,
        y: impl Fn(f64) -> f64,
        inside: &dyn Fn(&Axis, f64) -> bool,
    ) -> Vec<[f64; 2]> {
        let (x0, x1) = (self.x.min, self.x.max);
        let steps = 64;
        let mut seg = Vec::new();
        for k in 0..=steps {
            let t = k as f64 / steps as f64;
            let x = if self.x.log {
                (x0.ln() + (x1.ln() - x0.ln()) * t).exp()
            } else {
                x0 + (x1 - x0) * t
            };
            let yy = y(x);
            if inside(&self.y, yy) {
                seg.push([f.px(&self.x, x), f.py(&self.y, yy)]);
            }
        }
        seg
    }
}

/// The log-log RMSE plot of every curve for `integrand`, with fitted slopes.
pub fn convergence_plot(curves: &[ConvergenceCurve], integrand: Integrand) -> Result<Canvas> {
    let cs: Vec<&ConvergenceCurve> = curves.iter().filter(|c| c.integrand == integrand).collect();
    if cs.is_empty() {
        return Err(invalid(format!(
            "no curve for integrand {}",
            integrand.name()
        )));
    }
    let series: Vec<Series> = cs
        .iter()
        .map(|c| {
            Series::new(
                c.source.clone(),
                c.rows.iter().map(|r| r.n).collect(),
                c.rows.iter().map(|r| r.rmse).collect(),
            )
            .with_fit(c.fit.map(|f| (f.slope, f.intercept)))
        })
        .collect();
    let x = Axis::log_fit(series.iter().flat_map(|s| s.x.iter().copied()), "samples N");
    let mut y = Axis::log_fit(series.iter().flat_map(|s| s.y.iter().copied()), "RMSE");
    // Whole decades read better for errors.
    y.min = 10f64.powf(y.min.log10().floor());
    y.max = 10f64.powf(y.max.log10().ceil());
    LinePlot {
        series,
        x,
        y,
        title: format!(
            "Integration error, {} (exact {})",
            integrand.name(),
            format_number(integrand.exact())
        ),
        reference: None,
        guides: Vec::new(),
    }
    .render()
}

/// One figure with a [`convergence_plot`] panel for every integrand of
/// `curves` (in order of first appearance), two panels per row.
pub fn convergence_figure(curves: &[ConvergenceCurve]) -> Result<Canvas> {
    let mut integrands: Vec<Integrand> = Vec::new();
    for c in curves {
        if !integrands.contains(&c.integrand) {
            integrands.push(c.integrand);
        }
    }
    if integrands.is_empty() {
        return Err(invalid("no convergence curve to plot"));
    }
    let panels = integrands
        .iter()
        .map(|&i| convergence_plot(curves, i))
        .collect::<Result<Vec<_>>>()?;
    Ok(Canvas::panels(&panels, 2, None))
}

/// Radially averaged spectra of several sources on linear axes, with the
/// flat spectrum of independent points (power 1) as a dashed reference.
pub fn radial_spectrum_plot(spectra: &[(String, RadialSpectrum)], title: &str) -> Result<Canvas> {
    if spectra.is_empty() {
        return Err(invalid("no spectrum to plot"));
    }
    let kmax = spectra
        .iter()
        .flat_map(|s| s.1.radius.iter().copied())
        .fold(1.0, f64::max);
    let pmax = spectra
        .iter()
        .flat_map(|s| s.1.power.iter().copied())
        .filter(|v| v.is_finite())
        .fold(1.0f64, f64::max);
    LinePlot {
        series: spectra
            .iter()
            .map(|(l, s)| Series::new(l.clone(), s.radius.clone(), s.power.clone()))
            .collect(),
        x: Axis::linear(0.0, kmax, "frequency |k|"),
        y: Axis::linear(
            0.0,
            (pmax * 1.1).min(pmax + 10.0).max(1.5),
            "power (radial mean)",
        ),
        title: title.to_string(),
        reference: Some(1.0),
        guides: Vec::new(),
    }
    .render()
}

/// Radially averaged power spectra of per-pixel error fields
/// ([`crate::metrics::error_spectrum`]), normalised by each field's mean
/// square (white noise: 1, the dashed line), against frequency in cycles per
/// pixel.
pub fn error_spectrum_plot(
    spectra: &[(String, RadialFieldSpectrum)],
    title: &str,
) -> Result<Canvas> {
    if spectra.is_empty() {
        return Err(invalid("no spectrum to plot"));
    }
    let pmax = spectra
        .iter()
        .flat_map(|s| s.1.bins.iter().map(|b| b.normalized))
        .filter(|v| v.is_finite())
        .fold(1.0f64, f64::max);
    LinePlot {
        series: spectra
            .iter()
            .map(|(l, s)| {
                Series::new(
                    l.clone(),
                    s.bins.iter().map(|b| b.frequency).collect(),
                    s.bins.iter().map(|b| b.normalized).collect(),
                )
            })
            .collect(),
        x: Axis::linear(0.0, 0.5, "frequency (cycles per pixel)"),
        y: Axis::linear(0.0, pmax * 1.1, "power / mean square (radial mean)"),
        title: title.to_string(),
        reference: Some(1.0),
        guides: Vec::new(),
    }
    .render()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::convergence::{ConvergenceRow, LogLogFit};

    #[test]
    fn convergence_plot_has_legend_with_slopes() {
        let curve = |name: &str, s: f64| ConvergenceCurve {
            source: name.into(),
            integrand: Integrand::Bilinear,
            rows: [16.0, 64.0, 256.0]
                .iter()
                .map(|&n: &f64| ConvergenceRow {
                    requested: n as u32,
                    n,
                    rmse: 0.3 * n.powf(s),
                })
                .collect(),
            fit: Some(LogLogFit {
                slope: s,
                intercept: 0.3f64.ln(),
                r2: 1.0,
                points: 3,
                slope_se: Some(0.0),
            }),
        };
        let c = convergence_plot(
            &[curve("random", -0.5), curve("jittered", -1.0)],
            Integrand::Bilinear,
        )
        .unwrap();
        let svg = c.to_svg();
        assert!(svg.contains(">random (slope -0.50)</text>"));
        assert!(svg.contains(">jittered (slope -1.00)</text>"));
        assert!(svg.contains(">samples N</text>") && svg.contains(">RMSE</text>"));
        assert_eq!(svg.matches("<polyline").count(), 2);
        assert_eq!(
            convergence_plot(&[], Integrand::Disk)
                .unwrap_err()
                .to_string(),
            "no curve for integrand disk"
        );
    }
}
