//! Line plots: convergence curves on log-log axes, radial spectra.

use super::axes::{Axis, Frame, format_number};
use super::canvas::{Anchor, Canvas, Color, Shape};
use crate::convergence::{ConvergenceCurve, Integrand};
use crate::error::{Result, invalid};
use crate::metrics::RadialSpectrum;

/// One curve of a line plot.
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    /// Legend text.
    pub label: String,
    /// Abscissae.
    pub x: Vec<f64>,
    /// Ordinates.
    pub y: Vec<f64>,
    /// A fitted power law `y = e^intercept · x^slope` drawn dashed and
    /// named in the legend, as `(slope, intercept)`.
    pub fit: Option<(f64, f64)>,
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
}

impl LinePlot {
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
        let legend_w = 300.0;
        let mut c = Canvas::new(
            (f.left + f.width + legend_w) as u32,
            (f.top + f.height + 70.0) as u32,
        );
        let inside = |a: &Axis, v: f64| {
            let t = a.fraction(v);
            v.is_finite() && (!a.log || v > 0.0) && (-1e-9..=1.0 + 1e-9).contains(&t)
        };
        if let Some(r) = self.reference {
            if inside(&self.y, r) {
                let p = f.py(&self.y, r);
                c.push(Shape::Line {
                    from: [f.left, p],
                    to: [f.left + f.width, p],
                    color: Color::GRID,
                    width: 1.0,
                    dashed: true,
                });
            }
        }
        for (i, s) in self.series.iter().enumerate() {
            let color = Color::series(i);
            let pts: Vec<[f64; 2]> =
                s.x.iter()
                    .zip(&s.y)
                    .filter(|(x, y)| inside(&self.x, **x) && inside(&self.y, **y))
                    .map(|(x, y)| [f.px(&self.x, *x), f.py(&self.y, *y)])
                    .collect();
            c.push(Shape::Polyline {
                points: pts.clone(),
                color,
                width: 2.0,
            });
            for p in &pts {
                c.push(Shape::Circle {
                    center: *p,
                    radius: 3.0,
                    fill: color,
                });
            }
            if let Some((slope, icpt)) = s.fit {
                let (x0, x1) = (self.x.min, self.x.max);
                let y = |x: f64| (icpt + slope * x.ln()).exp();
                let (y0, y1) = (y(x0), y(x1));
                if y0.is_finite() && y1.is_finite() && y0 > 0.0 && y1 > 0.0 {
                    // Clip the line to the frame vertically by sampling.
                    let steps = 64;
                    let mut seg: Vec<[f64; 2]> = Vec::new();
                    for k in 0..=steps {
                        let x = (x0.ln() + (x1.ln() - x0.ln()) * k as f64 / steps as f64).exp();
                        let yy = y(x);
                        if inside(&self.y, yy) {
                            seg.push([f.px(&self.x, x), f.py(&self.y, yy)]);
                        }
                    }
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
            }
            // Legend entry.
            let ly = f.top + 10.0 + 22.0 * i as f64;
            let lx = f.left + f.width + 15.0;
            c.line([lx, ly], [lx + 25.0, ly], color, 2.0);
            let text = match s.fit {
                Some((slope, _)) => format!("{} (slope {:.2})", s.label, slope),
                None => s.label.clone(),
            };
            c.text([lx + 32.0, ly + 4.0], text, 12.0, Anchor::Start);
        }
        f.draw_axes(&mut c, &self.x, &self.y, &self.title);
        Ok(c)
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
        .map(|c| Series {
            label: c.source.clone(),
            x: c.rows.iter().map(|r| r.n).collect(),
            y: c.rows.iter().map(|r| r.rmse).collect(),
            fit: c.fit.map(|f| (f.slope, f.intercept)),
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
            .map(|(l, s)| Series {
                label: l.clone(),
                x: s.radius.clone(),
                y: s.power.clone(),
                fit: None,
            })
            .collect(),
        x: Axis::linear(0.0, kmax, "frequency |k|"),
        y: Axis::linear(
            0.0,
            (pmax * 1.1).min(pmax + 10.0).max(1.5),
            "power (radial mean)",
        ),
        title: title.to_string(),
        reference: Some(1.0),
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
        assert!(convergence_plot(&[], Integrand::Disk).is_err());
    }
}
