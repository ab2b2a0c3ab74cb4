//! A point-set metric as a function of N: "discrepancy against sample
//! count" curves with fitted log-log slopes, for the `discrepancy` plots.

use std::fmt::Write as _;

use crate::convergence::{LogLogFit, fit_loglog};
use crate::error::{Result, invalid};
use crate::metrics::{
    centered_l2, l2_star, min_distance_toroidal, star_discrepancy_2d, symmetric_l2, wrap_around_l2,
};
use crate::plot::{Axis, Canvas, LinePlot, Series};
use crate::pointset::PointSet;
use crate::source::PointSource;

/// A metric that can be tracked against N.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Metric {
    /// [`l2_star`].
    L2Star,
    /// [`star_discrepancy_2d`] (exact, `O(N²)`).
    Star,
    /// [`centered_l2`].
    CenteredL2,
    /// [`wrap_around_l2`].
    WrapAroundL2,
    /// [`symmetric_l2`].
    SymmetricL2,
    /// [`min_distance_toroidal`] times `√N` (constant for well-spaced sets).
    ScaledMinDistance,
}

impl Metric {
    /// Every metric.
    pub fn all() -> [Metric; 6] {
        [
            Metric::L2Star,
            Metric::Star,
            Metric::CenteredL2,
            Metric::WrapAroundL2,
            Metric::SymmetricL2,
            Metric::ScaledMinDistance,
        ]
    }

    /// Short name (`l2star`, `star`, `centered`, `wraparound`, `symmetric`,
    /// `mindist`).
    pub fn name(&self) -> &'static str {
        match self {
            Metric::L2Star => "l2star",
            Metric::Star => "star",
            Metric::CenteredL2 => "centered",
            Metric::WrapAroundL2 => "wraparound",
            Metric::SymmetricL2 => "symmetric",
            Metric::ScaledMinDistance => "mindist",
        }
    }

    /// Parses [`Metric::name`].
    pub fn parse(s: &str) -> Result<Metric> {
        Metric::all().into_iter().find(|m| m.name() == s).ok_or_else(|| {
            invalid(format!(
                "unknown metric \"{s}\" (known: l2star, star, centered, wraparound, symmetric, mindist)"
            ))
        })
    }

    /// The metric of a 2D point set.
    pub fn eval(&self, pts: &[[f64; 2]]) -> Result<f64> {
        let p = PointSet::from_2d(pts)?;
        Ok(match self {
            Metric::L2Star => l2_star(&p),
            Metric::Star => star_discrepancy_2d(pts),
            Metric::CenteredL2 => centered_l2(&p),
            Metric::WrapAroundL2 => wrap_around_l2(&p),
            Metric::SymmetricL2 => symmetric_l2(&p),
            Metric::ScaledMinDistance => min_distance_toroidal(&p) * (pts.len() as f64).sqrt(),
        })
    }

    fn label(&self) -> &'static str {
        match self {
            Metric::L2Star => "L2-star discrepancy",
            Metric::Star => "star discrepancy",
            Metric::CenteredL2 => "centred L2 discrepancy",
            Metric::WrapAroundL2 => "wrap-around L2 discrepancy",
            Metric::SymmetricL2 => "symmetric L2 discrepancy",
            Metric::ScaledMinDistance => "toroidal min. distance × √N",
        }
    }
}

/// The mean of a metric over randomisations, against N, for one source.
#[derive(Clone, Debug, PartialEq)]
pub struct MetricCurve {
    /// The source's label.
    pub source: String,
    /// The metric.
    pub metric: Metric,
    /// Mean delivered point count per requested size.
    pub n: Vec<f64>,
    /// Mean metric value per requested size.
    pub value: Vec<f64>,
    /// Least-squares fit of `ln value` against `ln n`.
    pub fit: Option<LogLogFit>,
}

/// Measures `metric` for every source at every size, averaged over `m`
/// randomisations.
pub fn metric_curves(
    sources: &[&dyn PointSource],
    sizes: &[u32],
    m: u32,
    metric: Metric,
) -> Result<Vec<MetricCurve>> {
    if m == 0 || sizes.is_empty() {
        return Err(invalid(
            "metric curves need at least one size and one randomisation",
        ));
    }
    let mut out = Vec::new();
    for src in sources {
        let (mut n, mut value) = (Vec::new(), Vec::new());
        for &size in sizes {
            let (mut sn, mut sv) = (0.0, 0.0);
            for r in 0..m {
                let pts = src.points(size, r)?;
                sn += pts.len() as f64;
                sv += metric.eval(&pts)?;
            }
            n.push(sn / m as f64);
            value.push(sv / m as f64);
        }
        out.push(MetricCurve {
            source: src.label(),
            metric,
            fit: fit_loglog(&n, &value),
            n,
            value,
        });
    }
    Ok(out)
}

/// The curves as CSV: `source,metric,n,value`.
pub fn metric_curves_csv(curves: &[MetricCurve]) -> String {
    let mut s = String::from("source,metric,n,value\n");
    for c in curves {
        for (n, v) in c.n.iter().zip(&c.value) {
            let _ = writeln!(
                s,
                "{},{},{},{:e}",
                c.source.replace(',', ";"),
                c.metric.name(),
                n,
                v
            );
        }
    }
    s
}

/// The curves as a Markdown table: one row per size (the mean delivered
/// N of the first curve), one column per source, and the fitted slopes.
pub fn metric_curves_markdown(curves: &[MetricCurve]) -> String {
    let Some(first) = curves.first() else {
        return String::new();
    };
    let mut s = format!("### {}\n\n| N |", first.metric.label());
    for c in curves {
        let _ = write!(s, " {} |", c.source.replace('|', "\\|"));
    }
    s.push_str("\n|---:|");
    s.push_str(&"---:|".repeat(curves.len()));
    s.push('\n');
    for (k, n) in first.n.iter().enumerate() {
        let _ = write!(s, "| {} |", n.round());
        for c in curves {
            match c.value.get(k) {
                Some(v) => {
                    let _ = write!(s, " {v:.4e} |");
                }
                None => s.push_str(" |"),
            }
        }
        s.push('\n');
    }
    s.push_str("| slope |");
    for c in curves {
        match c.fit {
            Some(f) => {
                let _ = write!(s, " {:.3} |", f.slope);
            }
            None => s.push_str(" – |"),
        }
    }
    s.push('\n');
    s
}

/// A log-log plot of the curves with fitted slopes in the legend.
pub fn metric_plot(curves: &[MetricCurve]) -> Result<Canvas> {
    let first = curves.first().ok_or_else(|| invalid("no curve to plot"))?;
    let series: Vec<Series> = curves
        .iter()
        .map(|c| {
            Series::new(c.source.clone(), c.n.clone(), c.value.clone())
                .with_fit(c.fit.map(|f| (f.slope, f.intercept)))
        })
        .collect();
    let x = Axis::log_fit(series.iter().flat_map(|s| s.x.iter().copied()), "samples N");
    let mut y = Axis::log_fit(
        series.iter().flat_map(|s| s.y.iter().copied()),
        first.metric.label(),
    );
    y.min = 10f64.powf(y.min.log10().floor());
    y.max = 10f64.powf(y.max.log10().ceil());
    LinePlot {
        series,
        x,
        y,
        title: format!(
            "{} against N (mean over randomisations)",
            first.metric.label()
        ),
        reference: None,
        guides: Vec::new(),
    }
    .render()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reference::{random_points, sobol_2d};
    use crate::source::FnSource;

    #[test]
    fn random_l2_star_falls_as_one_over_root_n_and_nets_faster() {
        let rnd = FnSource::new("random", |n, r| random_points(n as usize, 40 + r as u64));
        // A Sobol' net with a random Cranley–Patterson shift per randomisation.
        let net = FnSource::new("sobol+cp", |n, r| {
            let shift = random_points(1, 900 + r as u64)[0];
            crate::reference::cranley_patterson(&sobol_2d(n.trailing_zeros()), shift)
        });
        let sizes = [16, 64, 256, 1024];
        let c = metric_curves(&[&rnd, &net], &sizes, 32, Metric::L2Star).unwrap();
        let s_rnd = c[0].fit.unwrap().slope;
        let s_net = c[1].fit.unwrap().slope;
        println!("L2* slopes: random {s_rnd:.3}, shifted Sobol net {s_net:.3}");
        // E[T²] = 5/(36N): slope of the root mean is −½; nets reach about −1 (log factor).
        assert!((s_rnd + 0.5).abs() < 0.08, "{s_rnd}");
        assert!(s_net < -0.8, "{s_net}");
        let svg = metric_plot(&c).unwrap().to_svg();
        assert!(svg.contains("random (slope"));
        assert_eq!(metric_curves_csv(&c).lines().count(), 1 + 8);
        let md = metric_curves_markdown(&c);
        assert_eq!(md.lines().count(), 2 + 2 + 4 + 1);
        assert!(md.contains("| 1024 |") && md.contains("| slope |"));
        assert_eq!(Metric::parse("star").unwrap(), Metric::Star);
        assert_eq!(
            Metric::parse("nope").unwrap_err().to_string(),
            "unknown metric \"nope\" (known: l2star, star, centered, wraparound, symmetric, mindist)"
        );
    }
}
