//! Integration-error convergence on the unit square.
//!
//! For a point source, a test integrand `f` with known integral `I`, and
//! sample counts `N`, the error of the estimate `Î = (1/N) Σ f(x_j)` is
//! measured over `M` randomisations: `RMSE(N) = ( (1/M) Σ_r (Î_r − I)² )^{1/2}`.
//! A least-squares line through `(ln N, ln RMSE)` gives the convergence
//! rate: slope −½ for independent random points, about −1 for jittered
//! points on a smooth integrand (−1/2 − 1/d with d = 2), −¾ for jittered
//! points on an integrand with a straight discontinuity (Mitchell 1996,
//! "Consequences of stratified sampling in graphics", SIGGRAPH).
//!
//! Sample counts: [`powers_of_two`] gives `N = 16, 32, … 4096`. Each sampler
//! takes N by the registry's rule (see [`crate::points::create_with_spp`]:
//! a grid sampler gets the most square grid, 32 → 8 × 4); the table reports
//! the count actually used and the fit uses it.

use std::fmt::Write as _;

use nyquist_sampling::rng::{Pcg32, hash_keys};

use crate::error::{Result, invalid};
use crate::source::PointSource;

/// A test integrand on `[0,1)²` with a closed-form integral.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Integrand {
    /// Indicator of the disk of radius 0.4 centred at (½, ½): `I = 0.16 π`.
    Disk,
    /// The same disk moved off the dyadic grid's centre, to
    /// [`SHIFTED_DISK_CENTRE`] ≈ (0.5354, 0.4711) (still inside the square):
    /// `I = 0.16 π`. Not in [`Integrand::all`]; parsed as `disk-shifted`.
    ShiftedDisk,
    /// Indicator of the triangle below the diagonal, `y < x`: `I = ½`.
    Triangle,
    /// `exp(−|x − (½,½)|² / (2σ²))` with `σ = 0.25`:
    /// `I = 2πσ² erf(1/(2√2 σ))²`.
    Gaussian,
    /// `f(x, y) = x y`: `I = ¼`.
    Bilinear,
    /// Indicators of `lines` random half-planes `(x − p)·n > 0` (point `p`
    /// uniform in the square, direction of `n` uniform in angle), each
    /// integral being the area of the square on the positive side; the MSE
    /// is averaged over all lines and randomisations.
    HalfPlanes {
        /// How many random half-planes.
        lines: u32,
    },
}

impl Integrand {
    /// All five integrands (32 half-planes).
    pub fn all() -> Vec<Integrand> {
        vec![
            Integrand::Disk,
            Integrand::Triangle,
            Integrand::Gaussian,
            Integrand::Bilinear,
            Integrand::HalfPlanes { lines: 32 },
        ]
    }

    /// Short name (`disk`, `triangle`, `gaussian`, `bilinear`, `halfplanes`).
    pub fn name(&self) -> &'static str {
        match self {
            Integrand::Disk => "disk",
            Integrand::ShiftedDisk => "disk-shifted",
            Integrand::Triangle => "triangle",
            Integrand::Gaussian => "gaussian",
            Integrand::Bilinear => "bilinear",
            Integrand::HalfPlanes { .. } => "halfplanes",
        }
    }

    /// Parses a name as printed by [`Integrand::name`] (half-planes: 32 lines).
    pub fn parse(name: &str) -> Result<Integrand> {
        Integrand::all()
            .into_iter()
            .chain([Integrand::ShiftedDisk])
            .find(|i| i.name() == name)
            .ok_or_else(|| {
                invalid(format!(
                    "unknown integrand \"{name}\" (known: disk, triangle, gaussian, bilinear, halfplanes, disk-shifted)"
                ))
            })
    }

    /// The exact integral (for half-planes, the mean over its lines).
    pub fn exact(&self) -> f64 {
        match self {
            Integrand::Disk | Integrand::ShiftedDisk => 0.16 * std::f64::consts::PI,
            Integrand::Triangle => 0.5,
            Integrand::Gaussian => {
                let s = GAUSS_SIGMA;
                std::f64::consts::TAU
                    * s
                    * s
                    * erf(1.0 / (2.0 * std::f64::consts::SQRT_2 * s)).powi(2)
            }
            Integrand::Bilinear => 0.25,
            Integrand::HalfPlanes { lines } => {
                let l = half_planes(*lines);
                l.iter().map(|h| h.area).sum::<f64>() / l.len().max(1) as f64
            }
        }
    }
}

const GAUSS_SIGMA: f64 = 0.25;

/// Centre of [`Integrand::ShiftedDisk`]: `(½ + √2/40, ½ − √3/60)`, no dyadic
/// fraction.
pub const SHIFTED_DISK_CENTRE: [f64; 2] = [
    0.5 + std::f64::consts::SQRT_2 / 40.0,
    0.5 - 1.732_050_807_568_877_2 / 60.0,
];

/// The error function, `erf(z) = 2/√π ∫_0^z e^{−t²} dt`, by its Maclaurin
/// series `2/√π Σ_n (−1)^n z^{2n+1} / (n! (2n+1))` (accurate to ~1e-15 for
/// `|z| ≤ 3`, the range used here).
pub fn erf(z: f64) -> f64 {
    let mut term = z; // (−1)^n z^{2n+1} / n!
    let mut sum = z;
    let z2 = z * z;
    for n in 1..200 {
        term *= -z2 / n as f64;
        let add = term / (2 * n + 1) as f64;
        sum += add;
        if add.abs() < 1e-17 * sum.abs() {
            break;
        }
    }
    sum * 2.0 / std::f64::consts::PI.sqrt()
}

/// One random half-plane `(x − p)·n > 0` and its area inside the square.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HalfPlane {
    /// A point on the boundary line.
    pub p: [f64; 2],
    /// The unit normal pointing into the half-plane.
    pub n: [f64; 2],
    /// Area of `{x ∈ [0,1]² : (x − p)·n > 0}`.
    pub area: f64,
}

/// The fixed set of `count` random half-planes used by
/// [`Integrand::HalfPlanes`] (always the same lines for the same count).
pub fn half_planes(count: u32) -> Vec<HalfPlane> {
    let mut rng = Pcg32::new(hash_keys(0x4a1f, &[count as u64]), 7);
    (0..count)
        .map(|_| {
            let p = [rng.uniform_f64(), rng.uniform_f64()];
            let a = std::f64::consts::TAU * rng.uniform_f64();
            let n = [a.cos(), a.sin()];
            HalfPlane {
                p,
                n,
                area: clipped_area(p, n),
            }
        })
        .collect()
}

/// Area of the unit square on the positive side of the line through `p`
/// with normal `n`: the square clipped by the half-plane (one
/// Sutherland–Hodgman step), then the shoelace formula.
fn clipped_area(p: [f64; 2], n: [f64; 2]) -> f64 {
    let sq = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
    let side = |q: [f64; 2]| (q[0] - p[0]) * n[0] + (q[1] - p[1]) * n[1];
    let mut poly: Vec<[f64; 2]> = Vec::with_capacity(5);
    for i in 0..4 {
        let a = sq[i];
        let b = sq[(i + 1) % 4];
        let (da, db) = (side(a), side(b));
        if da > 0.0 {
            poly.push(a);
        }
        if (da > 0.0) != (db > 0.0) {
            let t = da / (da - db);
            poly.push([a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])]);
        }
    }
    let mut area = 0.0;
    for i in 0..poly.len() {
        let a = poly[i];
        let b = poly[(i + 1) % poly.len()];
        area += a[0] * b[1] - b[0] * a[1];
    }
    (area / 2.0).abs()
}

/// Sample counts `lo, 2·lo, 4·lo, … ≤ hi` (`lo` rounded up to a power of two).
pub fn powers_of_two(lo: u32, hi: u32) -> Vec<u32> {
    let mut n = lo.max(1).next_power_of_two();
    let mut v = Vec::new();
    while n <= hi {
        v.push(n);
        match n.checked_mul(2) {
            Some(m) => n = m,
            None => break,
        }
    }
    v
}

/// A least-squares line `ln RMSE = intercept + slope · ln N`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LogLogFit {
    /// The convergence rate.
    pub slope: f64,
    /// `ln RMSE` at `N = 1`.
    pub intercept: f64,
    /// Coefficient of determination of the fit.
    pub r2: f64,
    /// Points used (rows with zero error are left out).
    pub points: usize,
    /// Standard error of the slope, `√(Σ r² / (n − 2) / Σ (u − ū)²)` over the
    /// residuals `r` of the fit in log space; `None` with two points.
    pub slope_se: Option<f64>,
}

/// Fits `ln y = a + b ln x` by ordinary least squares over the pairs with
/// `x > 0` and `y > 0`; `None` with fewer than two such pairs.
pub fn fit_loglog(x: &[f64], y: &[f64]) -> Option<LogLogFit> {
    let pts: Vec<(f64, f64)> = x
        .iter()
        .zip(y)
        .filter(|(a, b)| **a > 0.0 && **b > 0.0 && a.is_finite() && b.is_finite())
        .map(|(a, b)| (a.ln(), b.ln()))
        .collect();
    if pts.len() < 2 {
        return None;
    }
    let n = pts.len() as f64;
    let mu = pts.iter().map(|p| p.0).sum::<f64>() / n;
    let mv = pts.iter().map(|p| p.1).sum::<f64>() / n;
    let suu: f64 = pts.iter().map(|p| (p.0 - mu).powi(2)).sum();
    let suv: f64 = pts.iter().map(|p| (p.0 - mu) * (p.1 - mv)).sum();
    let svv: f64 = pts.iter().map(|p| (p.1 - mv).powi(2)).sum();
    if suu == 0.0 {
        return None;
    }
    let slope = suv / suu;
    let intercept = mv - slope * mu;
    let slope_se = (pts.len() > 2).then(|| {
        let rss: f64 = pts
            .iter()
            .map(|p| (p.1 - intercept - slope * p.0).powi(2))
            .sum();
        (rss / (n - 2.0) / suu).sqrt()
    });
    let r2 = if svv == 0.0 {
        1.0
    } else {
        suv * suv / (suu * svv)
    };
    Some(LogLogFit {
        slope,
        intercept,
        r2,
        points: pts.len(),
        slope_se,
    })
}

/// What to measure.
#[derive(Clone, Debug, PartialEq)]
pub struct ConvergenceConfig {
    /// Requested sample counts.
    pub sizes: Vec<u32>,
    /// Randomisations `M` per count.
    pub randomisations: u32,
    /// The integrands.
    pub integrands: Vec<Integrand>,
}

impl Default for ConvergenceConfig {
    /// `N = 16 … 4096`, `M = 64`, all integrands.
    fn default() -> Self {
        ConvergenceConfig {
            sizes: powers_of_two(16, 4096),
            randomisations: 64,
            integrands: Integrand::all(),
        }
    }
}

/// One measured point of a curve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ConvergenceRow {
    /// The count asked for.
    pub requested: u32,
    /// The count the source delivered (mean over randomisations).
    pub n: f64,
    /// Root mean squared error over the randomisations (and lines).
    pub rmse: f64,
}

/// The error curve of one source on one integrand.
#[derive(Clone, Debug, PartialEq)]
pub struct ConvergenceCurve {
    /// The source's label.
    pub source: String,
    /// The integrand.
    pub integrand: Integrand,
    /// One row per requested count.
    pub rows: Vec<ConvergenceRow>,
    /// Fit of `ln RMSE` against `ln n`.
    pub fit: Option<LogLogFit>,
}

enum Eval {
    Plain(fn(f64, f64) -> f64),
    Lines(Vec<HalfPlane>),
}

fn evaluator(i: Integrand) -> Eval {
    match i {
        Integrand::Disk => Eval::Plain(|x, y| {
            let (dx, dy) = (x - 0.5, y - 0.5);
            if dx * dx + dy * dy < 0.16 { 1.0 } else { 0.0 }
        }),
        Integrand::ShiftedDisk => Eval::Plain(|x, y| {
            let (dx, dy) = (x - SHIFTED_DISK_CENTRE[0], y - SHIFTED_DISK_CENTRE[1]);
            if dx * dx + dy * dy < 0.16 { 1.0 } else { 0.0 }
        }),
        Integrand::Triangle => Eval::Plain(|x, y| if y < x { 1.0 } else { 0.0 }),
        Integrand::Gaussian => Eval::Plain(|x, y| {
            let (dx, dy) = (x - 0.5, y - 0.5);
            (-(dx * dx + dy * dy) / (2.0 * GAUSS_SIGMA * GAUSS_SIGMA)).exp()
        }),
        Integrand::Bilinear => Eval::Plain(|x, y| x * y),
        Integrand::HalfPlanes { lines } => Eval::Lines(half_planes(lines)),
    }
}

/// Squared errors of one point set for one integrand: (sum, terms).
fn squared_error(e: &Eval, exact: f64, pts: &[[f64; 2]]) -> (f64, f64) {
    let n = pts.len() as f64;
    match e {
        Eval::Plain(f) => {
            let est = pts.iter().map(|p| f(p[0], p[1])).sum::<f64>() / n;
            ((est - exact).powi(2), 1.0)
        }
        Eval::Lines(lines) => {
            let mut s = 0.0;
            for h in lines {
                let inside = pts
                    .iter()
                    .filter(|p| (p[0] - h.p[0]) * h.n[0] + (p[1] - h.p[1]) * h.n[1] > 0.0)
                    .count() as f64;
                s += (inside / n - h.area).powi(2);
            }
            (s, lines.len() as f64)
        }
    }
}

/// Measures the RMSE curves of every source on every integrand of `cfg`.
/// Each point set is shared by all integrands. Deterministic: results
/// depend only on the sources and `cfg`.
pub fn run_convergence(
    sources: &[&dyn PointSource],
    cfg: &ConvergenceConfig,
) -> Result<Vec<ConvergenceCurve>> {
    if cfg.randomisations == 0 || cfg.sizes.is_empty() || cfg.integrands.is_empty() {
        return Err(invalid(
            "convergence needs at least one size, one randomisation and one integrand",
        ));
    }
    let evals: Vec<(Eval, f64)> = cfg
        .integrands
        .iter()
        .map(|&i| (evaluator(i), i.exact()))
        .collect();
    let mut out = Vec::new();
    for src in sources {
        let mut rows: Vec<Vec<ConvergenceRow>> = vec![Vec::new(); evals.len()];
        for &n in &cfg.sizes {
            let mut sums = vec![(0.0, 0.0); evals.len()];
            let mut count = 0.0;
            for r in 0..cfg.randomisations {
                let pts = src.points(n, r)?;
                count += pts.len() as f64;
                for (k, (e, exact)) in evals.iter().enumerate() {
                    let (s, t) = squared_error(e, *exact, &pts);
                    sums[k].0 += s;
                    sums[k].1 += t;
                }
            }
            for k in 0..evals.len() {
                rows[k].push(ConvergenceRow {
                    requested: n,
                    n: count / cfg.randomisations as f64,
                    rmse: (sums[k].0 / sums[k].1).sqrt(),
                });
            }
        }
        for (k, rows) in rows.into_iter().enumerate() {
            let x: Vec<f64> = rows.iter().map(|r| r.n).collect();
            let y: Vec<f64> = rows.iter().map(|r| r.rmse).collect();
            out.push(ConvergenceCurve {
                source: src.label(),
                integrand: cfg.integrands[k],
                fit: fit_loglog(&x, &y),
                rows,
            });
        }
    }
    Ok(out)
}

/// The curves as CSV, one line per measured point:
/// `source,integrand,requested_n,n,rmse` (then one `slope` line per curve:
/// `source,integrand,slope,,<slope>`).
pub fn table_csv(curves: &[ConvergenceCurve]) -> String {
    let mut s = String::from("source,integrand,requested_n,n,rmse\n");
    for c in curves {
        for r in &c.rows {
            let _ = writeln!(
                s,
                "{},{},{},{},{:e}",
                csv_field(&c.source),
                c.integrand.name(),
                r.requested,
                r.n,
                r.rmse
            );
        }
    }
    for c in curves {
        if let Some(f) = c.fit {
            let _ = writeln!(
                s,
                "{},{},slope,,{:.4}",
                csv_field(&c.source),
                c.integrand.name(),
                f.slope
            );
        }
    }
    s
}

fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// The curves as Markdown: one table per integrand, one row per requested
/// `N`, one column per source (the delivered count in parentheses when it
/// differs from the request), and a last row with the fitted slopes.
pub fn table_markdown(curves: &[ConvergenceCurve]) -> String {
    let mut s = String::new();
    let mut integrands: Vec<Integrand> = Vec::new();
    for c in curves {
        if !integrands.contains(&c.integrand) {
            integrands.push(c.integrand);
        }
    }
    for i in integrands {
        let cs: Vec<&ConvergenceCurve> = curves.iter().filter(|c| c.integrand == i).collect();
        let _ = writeln!(s, "### {} (exact integral {:.10})\n", i.name(), i.exact());
        s.push_str("| N |");
        for c in &cs {
            let _ = write!(s, " {} |", c.source.replace('|', "\\|"));
        }
        s.push_str("\n|---:|");
        for _ in &cs {
            s.push_str("---:|");
        }
        s.push('\n');
        let mut sizes: Vec<u32> = cs
            .iter()
            .flat_map(|c| c.rows.iter().map(|r| r.requested))
            .collect();
        sizes.sort_unstable();
        sizes.dedup();
        for n in sizes {
            let _ = write!(s, "| {n} |");
            for c in &cs {
                match c.rows.iter().find(|r| r.requested == n) {
                    Some(r) if (r.n - n as f64).abs() > 0.5 => {
                        let _ = write!(s, " {:.3e} (N={}) |", r.rmse, r.n.round());
                    }
                    Some(r) => {
                        let _ = write!(s, " {:.3e} |", r.rmse);
                    }
                    None => s.push_str(" |"),
                }
            }
            s.push('\n');
        }
        s.push_str("| slope |");
        for c in &cs {
            match c.fit {
                Some(f) => {
                    let _ = write!(s, " {:.3} |", f.slope);
                }
                None => s.push_str(" – |"),
            }
        }
        s.push_str("\n\n");
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reference::random_points;
    use crate::source::FnSource;

    #[test]
    fn slope_standard_error_of_known_residuals() {
        // ln y = −0.5 ln x + e with residuals e = ±0.1 orthogonal to ln x:
        // slope exactly −0.5, RSS = 0.04, SE = √(0.04 / 2 / 5) = √0.004.
        let u = [0.0f64, 1.0, 2.0, 3.0];
        let e = [0.1, -0.1, -0.1, 0.1];
        let x: Vec<f64> = u.iter().map(|v| v.exp()).collect();
        let y: Vec<f64> = u
            .iter()
            .zip(&e)
            .map(|(v, r)| (-0.5 * v + r).exp())
            .collect();
        let f = fit_loglog(&x, &y).unwrap();
        assert!((f.slope + 0.5).abs() < 1e-12, "{}", f.slope);
        assert!((f.slope_se.unwrap() - 0.004f64.sqrt()).abs() < 1e-12);
        assert_eq!(fit_loglog(&x[..2], &y[..2]).unwrap().slope_se, None);
    }

    #[test]
    fn erf_known_values() {
        // erf(1) = 0.8427007929497148693… (Abramowitz & Stegun, Table 7.1).
        assert!((erf(1.0) - 0.842_700_792_949_714_9).abs() < 1e-15);
        assert!((erf(0.5) - 0.520_499_877_813_046_5).abs() < 1e-15);
        assert_eq!(erf(0.0), 0.0);
    }

    #[test]
    fn exact_integrals_agree_with_fine_midpoint_rule() {
        let m = 2000;
        for i in [
            Integrand::Gaussian,
            Integrand::Bilinear,
            Integrand::Disk,
            Integrand::Triangle,
        ] {
            let e = evaluator(i);
            let Eval::Plain(f) = e else { unreachable!() };
            let mut s = 0.0;
            for a in 0..m {
                for b in 0..m {
                    s += f((a as f64 + 0.5) / m as f64, (b as f64 + 0.5) / m as f64);
                }
            }
            let est = s / (m * m) as f64;
            // Midpoint rule: O(h²) for smooth integrands, O(h) at a discontinuity.
            let tol = match i {
                Integrand::Gaussian | Integrand::Bilinear => 1e-6,
                _ => 1e-3,
            };
            assert!(
                (est - i.exact()).abs() < tol,
                "{}: {est} vs {}",
                i.name(),
                i.exact()
            );
        }
    }

    #[test]
    fn half_plane_areas() {
        // Vertical line x = 0.3, normal +x: area 0.7.
        assert!((clipped_area([0.3, 0.9], [1.0, 0.0]) - 0.7).abs() < 1e-15);
        // Diagonal through the centre: half the square.
        let d = std::f64::consts::FRAC_1_SQRT_2;
        assert!((clipped_area([0.5, 0.5], [d, -d]) - 0.5).abs() < 1e-15);
        // Line missing the square: all or nothing.
        assert_eq!(clipped_area([2.0, 0.0], [1.0, 0.0]), 0.0);
        assert!((clipped_area([-1.0, 0.0], [1.0, 0.0]) - 1.0).abs() < 1e-15);
        // Corner cut: x + y > 1.5 has area 1/8.
        assert!((clipped_area([0.75, 0.75], [d, d]) - 0.125).abs() < 1e-14);
        for h in half_planes(16) {
            let pts = random_points(20000, 9);
            let inside = pts
                .iter()
                .filter(|p| (p[0] - h.p[0]) * h.n[0] + (p[1] - h.p[1]) * h.n[1] > 0.0)
                .count() as f64
                / 20000.0;
            assert!((inside - h.area).abs() < 0.015);
        }
    }

    #[test]
    fn fit_recovers_a_power_law() {
        let x: Vec<f64> = powers_of_two(16, 4096).iter().map(|&n| n as f64).collect();
        let y: Vec<f64> = x.iter().map(|n| 3.0 * n.powf(-0.75)).collect();
        let f = fit_loglog(&x, &y).unwrap();
        assert!((f.slope + 0.75).abs() < 1e-12 && (f.intercept - 3f64.ln()).abs() < 1e-12);
        assert!((f.r2 - 1.0).abs() < 1e-12);
        assert_eq!(powers_of_two(16, 4096).len(), 9);
        assert!(fit_loglog(&[1.0], &[1.0]).is_none());
    }

    #[test]
    fn tables_list_every_row_and_slope() {
        let src = FnSource::new("rnd", |n, r| random_points(n as usize, r as u64));
        let cfg = ConvergenceConfig {
            sizes: vec![16, 64],
            randomisations: 4,
            integrands: vec![Integrand::Bilinear, Integrand::HalfPlanes { lines: 4 }],
        };
        let c = run_convergence(&[&src], &cfg).unwrap();
        assert_eq!(c.len(), 2);
        let csv = table_csv(&c);
        assert_eq!(csv.lines().count(), 1 + 4 + 2);
        assert!(csv.contains("rnd,bilinear,64,64,"));
        let md = table_markdown(&c);
        assert!(md.contains("### bilinear") && md.contains("| slope |") && md.contains("| 64 |"));
    }
}
