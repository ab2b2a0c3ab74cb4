//! An experiment's plots, drawn with nyquist-lab's SVG plots: error against
//! spp on log-log axes (RMSE and relative MSE, means over seeds with their
//! 95 % intervals as error bars, a least-squares slope with its standard
//! error per line, reference slopes), error against render time, and the
//! per-pixel error's spectrum at one spp level.

use nyquist_lab::convergence::fit_loglog;
use nyquist_lab::metrics::{RadialBin, RadialFieldSpectrum};
use nyquist_lab::plot::{Axis, Guide, LinePlot, Series, error_spectrum_plot};

use crate::report::measure::{ConfigResult, SeedResult};
use crate::stats::Interval;

/// Fewest spp levels a line needs to be drawn as a convergence curve.
pub const MIN_LEVELS: usize = 4;

/// The lines of a plot: configurations grouped by [`ConfigResult::series`],
/// ordered by spp.
pub fn lines(configs: &[ConfigResult]) -> Vec<(String, Vec<&ConfigResult>)> {
    let mut out: Vec<(String, Vec<&ConfigResult>)> = Vec::new();
    for c in configs {
        let s = c.series();
        match out.iter_mut().find(|l| l.0 == s) {
            Some(l) => l.1.push(c),
            None => out.push((s, vec![c])),
        }
    }
    for l in &mut out {
        l.1.sort_by_key(|c| c.spp);
    }
    out
}

/// True if every line of the experiment has at least [`MIN_LEVELS`] spp levels.
pub fn has_curves(configs: &[ConfigResult]) -> bool {
    let l = lines(configs);
    !l.is_empty() && l.iter().all(|(_, cs)| cs.len() >= MIN_LEVELS)
}

/// Which value a plot shows.
#[derive(Clone, Copy, Debug)]
pub enum Quantity {
    /// RMSE.
    Rmse,
    /// Relative MSE.
    RelMse,
    /// Relative MSE without the worst 0.1 % of pixels.
    RelMseTrimmed,
}

impl Quantity {
    fn interval(self, c: &ConfigResult) -> Option<Interval> {
        match self {
            Quantity::Rmse => c.summary.rmse,
            Quantity::RelMse => c.summary.rel_mse,
            Quantity::RelMseTrimmed => c.summary.rel_mse_trimmed,
        }
    }

    fn seed(self, s: &SeedResult) -> Option<f64> {
        match self {
            Quantity::Rmse => s.rmse,
            Quantity::RelMse => s.rel_mse,
            Quantity::RelMseTrimmed => s.rel_mse_trimmed,
        }
    }

    /// Axis label.
    pub fn label(self) -> &'static str {
        match self {
            Quantity::Rmse => "RMSE",
            Quantity::RelMse => "relative MSE (ε = 0.01)",
            Quantity::RelMseTrimmed => "relMSE without the worst 0.1 % of pixels",
        }
    }

    /// The reference slopes: Monte Carlo and the best a smooth integrand
    /// gives in 2D for stratified points (−½ and −1 for RMSE; the squares
    /// for an MSE-like figure).
    fn guides(self) -> [f64; 2] {
        match self {
            Quantity::Rmse => [-0.5, -1.0],
            Quantity::RelMse | Quantity::RelMseTrimmed => [-1.0, -2.0],
        }
    }
}

fn y_axis(label: &str, values: impl Iterator<Item = f64>) -> Axis {
    let mut y = Axis::log_fit(values, label);
    y.min = 10f64.powf(y.min.log10().floor());
    y.max = 10f64.powf(y.max.log10().ceil());
    y.padded(0.03)
}

fn error_bars(cs: &[&ConfigResult], q: Quantity) -> Vec<(f64, f64)> {
    cs.iter()
        .map(|c| {
            q.interval(c)
                .map_or((f64::NAN, f64::NAN), |i| (i.lo(), i.hi()))
        })
        .collect()
}

/// The convergence plot of `q` (SVG), or `None` if no line has points.
pub fn convergence_svg(title: &str, configs: &[ConfigResult], q: Quantity) -> Option<String> {
    let mut series = Vec::new();
    for (label, cs) in lines(configs) {
        let x: Vec<f64> = cs.iter().map(|c| c.spp as f64).collect();
        let y: Vec<f64> = cs
            .iter()
            .map(|c| q.interval(c).map_or(f64::NAN, |i| i.mean))
            .collect();
        // The fit runs over every seed's value, not the means, so that its
        // standard error reflects the spread over seeds.
        let (fx, fy): (Vec<f64>, Vec<f64>) = cs
            .iter()
            .flat_map(|c| {
                c.seeds
                    .iter()
                    .filter_map(move |s| q.seed(s).map(|v| (c.spp as f64, v)))
            })
            .unzip();
        let fit = fit_loglog(&fx, &fy);
        let mut s = Series::new(label, x, y).with_fit(fit.map(|f| (f.slope, f.intercept)));
        s.fit_label = fit.map(|f| match f.slope_se {
            Some(se) => format!("slope {:.2} ± {:.2}", f.slope, se),
            None => format!("slope {:.2}", f.slope),
        });
        s.err = Some(error_bars(&cs, q));
        series.push(s);
    }
    let xs: Vec<f64> = series.iter().flat_map(|s| s.x.clone()).collect();
    let ys: Vec<f64> = series
        .iter()
        .flat_map(|s| {
            s.err
                .iter()
                .flatten()
                .flat_map(|e| [e.0, e.1])
                .chain(s.y.clone())
        })
        .filter(|v| *v > 0.0)
        .collect();
    if ys.is_empty() {
        return None;
    }
    let x = Axis::log_fit(xs.iter().copied(), "samples per pixel").padded(0.04);
    let y = y_axis(q.label(), ys.iter().copied());
    // Reference slopes through the geometric mean of the first level's values.
    let first = xs.iter().copied().fold(f64::INFINITY, f64::min);
    let at_first: Vec<f64> = series
        .iter()
        .filter(|s| s.x.first() == Some(&first))
        .filter_map(|s| s.y.first().copied())
        .filter(|v| *v > 0.0)
        .collect();
    let anchor =
        (at_first.iter().map(|v| v.ln()).sum::<f64>() / at_first.len().max(1) as f64).exp();
    let mut plot = LinePlot::new(series, x, y, title);
    for slope in q.guides() {
        plot.guides.push(Guide {
            slope,
            through: (first, anchor),
            label: format!("slope {slope}"),
        });
    }
    plot.render().ok().map(|c| c.to_svg())
}

/// Error (`q`) against mean render seconds, one line per configuration
/// series joined along spp, with error bars; `None` without times.
pub fn time_svg(title: &str, configs: &[ConfigResult], q: Quantity) -> Option<String> {
    let mut series = Vec::new();
    for (label, cs) in lines(configs) {
        let pts: Vec<&ConfigResult> = cs
            .into_iter()
            .filter(|c| c.summary.seconds.is_some_and(|t| t.mean > 0.0))
            .collect();
        let x: Vec<f64> = pts
            .iter()
            .map(|c| c.summary.seconds.map_or(f64::NAN, |t| t.mean))
            .collect();
        let y: Vec<f64> = pts
            .iter()
            .map(|c| q.interval(c).map_or(f64::NAN, |i| i.mean))
            .collect();
        let mut s = Series::new(label, x, y);
        s.err = Some(error_bars(&pts, q));
        series.push(s);
    }
    let xs: Vec<f64> = series
        .iter()
        .flat_map(|s| s.x.clone())
        .filter(|v| *v > 0.0)
        .collect();
    let ys: Vec<f64> = series
        .iter()
        .flat_map(|s| {
            s.err
                .iter()
                .flatten()
                .flat_map(|e| [e.0, e.1])
                .chain(s.y.clone())
        })
        .filter(|v| *v > 0.0)
        .collect();
    if xs.is_empty() || ys.is_empty() {
        return None;
    }
    let mut x = Axis::log_fit(xs.iter().copied(), "render seconds (mean over seeds)");
    x.min = 10f64.powf(x.min.log10().floor());
    x.max = 10f64.powf(x.max.log10().ceil());
    let plot = LinePlot::new(
        series,
        x.padded(0.03),
        y_axis(q.label(), ys.iter().copied()),
        title,
    );
    plot.render().ok().map(|c| c.to_svg())
}

/// The seeds' mean of a configuration's normalised error spectra
/// ([`crate::report::measure::SeedResult::error_spectrum`]); `None` if no
/// seed has one or their annuli differ (images of different sizes).
pub fn mean_error_spectrum(c: &ConfigResult) -> Option<RadialFieldSpectrum> {
    let spectra: Vec<&Vec<(f64, f64)>> = c
        .seeds
        .iter()
        .map(|s| &s.error_spectrum)
        .filter(|s| !s.is_empty())
        .collect();
    let first = spectra.first()?;
    let same = |s: &&Vec<(f64, f64)>| {
        s.len() == first.len() && s.iter().zip(first.iter()).all(|(a, b)| a.0 == b.0)
    };
    if !spectra.iter().all(same) {
        return None;
    }
    let n = spectra.len() as f64;
    let bins = (0..first.len())
        .map(|i| {
            let mean = spectra.iter().map(|s| s[i].1).sum::<f64>() / n;
            RadialBin {
                frequency: first[i].0,
                power: mean,
                normalized: mean,
                count: spectra.len(),
            }
        })
        .collect();
    Some(RadialFieldSpectrum {
        bins,
        mean_square: 1.0,
    })
}

/// The error-spectrum plot (SVG) of the configurations at one spp level,
/// one line per configuration series; `None` with fewer than two lines.
pub fn error_spectrum_svg(title: &str, configs: &[&ConfigResult]) -> Option<String> {
    let spectra: Vec<(String, RadialFieldSpectrum)> = configs
        .iter()
        .filter_map(|c| mean_error_spectrum(c).map(|s| (c.series(), s)))
        .collect();
    if spectra.len() < 2 {
        return None;
    }
    error_spectrum_plot(&spectra, title)
        .ok()
        .map(|c| c.to_svg())
}
