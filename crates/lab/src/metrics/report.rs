//! Every metric of a point set at once, as a printable report.

use std::fmt::Write as _;

use super::correlation::pearson;
use super::discrepancy::{centered_l2, l2_star, symmetric_l2, wrap_around_l2};
use super::distance::{max_min_distance_2d, min_distance, min_distance_toroidal};
use super::net::{ElementaryInterval, check_net_base2, t_value_base2};
use super::star::{StarBounds, star_discrepancy_1d, star_discrepancy_2d, star_discrepancy_bounds};
use crate::error::Result;
use crate::pointset::PointSet;

/// Limits that keep [`measure`] fast on large sets.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MetricOptions {
    /// Largest N for the exact 2D star discrepancy (`O(N²)`); above it,
    /// bounds are computed.
    pub exact_star_limit: usize,
    /// Largest number of grid corners for the star-discrepancy bounds (the
    /// grid has `m` cells per axis with `(m+1)^s` ≤ this).
    pub star_corners: usize,
}

impl Default for MetricOptions {
    /// Exact star discrepancy up to 16 384 points; 2²² grid corners (in 2D
    /// 2047 cells per axis, so the bounds are at most 2/2047 apart).
    fn default() -> Self {
        MetricOptions {
            exact_star_limit: 16_384,
            star_corners: 1 << 22,
        }
    }
}

/// The star discrepancy as computed: exact or bracketed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum StarValue {
    /// The exact value.
    Exact(f64),
    /// Lower and upper bounds.
    Bounds(StarBounds),
}

impl std::fmt::Display for StarValue {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            StarValue::Exact(v) => write!(f, "{v:.6}"),
            StarValue::Bounds(b) => write!(f, "[{:.6}, {:.6}]", b.lower, b.upper),
        }
    }
}

/// The (0, m, 2)-net verdict of a 2D set of `2^m` points.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NetVerdict {
    /// `log2 N`.
    pub m: u32,
    /// The first elementary interval of area `1/N` with a wrong count (None:
    /// a (0, m, 2)-net).
    pub violation: Option<ElementaryInterval>,
    /// The smallest `t` making it a (t, m, 2)-net.
    pub t: u32,
}

/// All metrics of one point set.
#[derive(Clone, Debug, PartialEq)]
pub struct MetricReport {
    /// Number of points.
    pub n: usize,
    /// Dimension.
    pub dim: usize,
    /// [`l2_star`].
    pub l2_star: f64,
    /// [`centered_l2`].
    pub centered_l2: f64,
    /// [`wrap_around_l2`].
    pub wrap_around_l2: f64,
    /// [`symmetric_l2`].
    pub symmetric_l2: f64,
    /// Star discrepancy (exact in 1D, in 2D up to the limit; bounds otherwise).
    pub star: StarValue,
    /// [`min_distance`].
    pub min_distance: f64,
    /// [`min_distance_toroidal`].
    pub min_distance_toroidal: f64,
    /// Toroidal minimum distance over [`max_min_distance_2d`] (2D only).
    pub relative_radius: Option<f64>,
    /// Net verdict (2D with N a power of two only).
    pub net: Option<NetVerdict>,
    /// Pearson correlation of the two coordinates (2D only).
    pub correlation: Option<f64>,
}

/// Computes every metric of `p`.
pub fn measure(p: &PointSet, opts: &MetricOptions) -> Result<MetricReport> {
    let n = p.len();
    let dim = p.dim();
    let star = if dim == 1 {
        StarValue::Exact(star_discrepancy_1d(&p.column(0).collect::<Vec<_>>()))
    } else if dim == 2 && n <= opts.exact_star_limit {
        StarValue::Exact(star_discrepancy_2d(&p.to_2d()?))
    } else {
        let m = ((opts.star_corners as f64).powf(1.0 / dim as f64).floor() as u32)
            .saturating_sub(1)
            .max(1);
        StarValue::Bounds(star_discrepancy_bounds(p, m)?)
    };
    let (net, correlation, relative_radius) = if dim == 2 {
        let pts = p.to_2d()?;
        let net = if n.is_power_of_two() && pts.iter().all(|q| q[0] < 1.0 && q[1] < 1.0) {
            Some(NetVerdict {
                m: n.trailing_zeros(),
                violation: check_net_base2(&pts)?,
                t: t_value_base2(&pts)?,
            })
        } else {
            None
        };
        let r = pearson(p, 0, 1).ok();
        let rel = if n >= 2 {
            Some(min_distance_toroidal(p) / max_min_distance_2d(n))
        } else {
            None
        };
        (net, r, rel)
    } else {
        (None, None, None)
    };
    Ok(MetricReport {
        n,
        dim,
        l2_star: l2_star(p),
        centered_l2: centered_l2(p),
        wrap_around_l2: wrap_around_l2(p),
        symmetric_l2: symmetric_l2(p),
        star,
        min_distance: min_distance(p),
        min_distance_toroidal: min_distance_toroidal(p),
        relative_radius,
        net,
        correlation,
    })
}

/// The mean report of several point sets (e.g. `M` randomisations of one
/// sampler): every metric averaged (star bounds bound by bound; an exact
/// star value stays exact only if all are exact), the net `t` the largest
/// seen, its violation the first one seen. `None` for an empty slice.
pub fn mean_report(reports: &[MetricReport]) -> Option<MetricReport> {
    let first = reports.first()?;
    let m = reports.len() as f64;
    let mean = |f: &dyn Fn(&MetricReport) -> f64| reports.iter().map(f).sum::<f64>() / m;
    let mean_opt = |f: &dyn Fn(&MetricReport) -> Option<f64>| {
        let v: Vec<f64> = reports.iter().filter_map(f).collect();
        (v.len() == reports.len()).then(|| v.iter().sum::<f64>() / m)
    };
    let exact: Option<Vec<f64>> = reports
        .iter()
        .map(|r| match r.star {
            StarValue::Exact(v) => Some(v),
            StarValue::Bounds(_) => None,
        })
        .collect();
    let star = match exact {
        Some(v) => StarValue::Exact(v.iter().sum::<f64>() / m),
        None => {
            let lu = |r: &MetricReport| match r.star {
                StarValue::Exact(v) => (v, v, 0),
                StarValue::Bounds(b) => (b.lower, b.upper, b.cells),
            };
            StarValue::Bounds(StarBounds {
                lower: mean(&|r| lu(r).0),
                upper: mean(&|r| lu(r).1),
                cells: reports.iter().map(|r| lu(r).2).max().unwrap_or(0),
            })
        }
    };
    let net = if reports.iter().all(|r| r.net.is_some()) {
        first.net.map(|n0| NetVerdict {
            m: n0.m,
            violation: reports.iter().find_map(|r| r.net.and_then(|n| n.violation)),
            t: reports
                .iter()
                .filter_map(|r| r.net.map(|n| n.t))
                .max()
                .unwrap_or(0),
        })
    } else {
        None
    };
    Some(MetricReport {
        n: (mean(&|r| r.n as f64)).round() as usize,
        dim: first.dim,
        l2_star: mean(&|r| r.l2_star),
        centered_l2: mean(&|r| r.centered_l2),
        wrap_around_l2: mean(&|r| r.wrap_around_l2),
        symmetric_l2: mean(&|r| r.symmetric_l2),
        star,
        min_distance: mean(&|r| r.min_distance),
        min_distance_toroidal: mean(&|r| r.min_distance_toroidal),
        relative_radius: mean_opt(&|r| r.relative_radius),
        net,
        correlation: mean_opt(&|r| r.correlation),
    })
}

fn opt(v: Option<f64>) -> String {
    v.map_or("–".into(), |v| format!("{v:.4}"))
}

fn net_text(n: &Option<NetVerdict>) -> String {
    match n {
        None => "–".into(),
        Some(NetVerdict {
            m, violation: None, ..
        }) => format!("(0,{m},2)-net"),
        Some(NetVerdict {
            m,
            violation: Some(v),
            t,
        }) => format!(
            "not a (0,{m},2)-net: [{}/2^{}, {}/2^{}) × [{}/2^{}, {}/2^{}) holds {} (t = {t})",
            v.x,
            v.k,
            v.x + 1,
            v.k,
            v.y,
            m - v.k,
            v.y + 1,
            m - v.k,
            v.count
        ),
    }
}

impl MetricReport {
    /// A two-column Markdown table: metric, value.
    pub fn to_markdown(&self) -> String {
        let mut s = String::from("| metric | value |\n|---|---:|\n");
        let rows = [
            ("points N", self.n.to_string()),
            ("dimension", self.dim.to_string()),
            (
                "L2-star discrepancy (Warnock)",
                format!("{:.6e}", self.l2_star),
            ),
            ("star discrepancy D*", self.star.to_string()),
            (
                "centred L2 discrepancy",
                format!("{:.6e}", self.centered_l2),
            ),
            (
                "wrap-around L2 discrepancy",
                format!("{:.6e}", self.wrap_around_l2),
            ),
            (
                "symmetric L2 discrepancy",
                format!("{:.6e}", self.symmetric_l2),
            ),
            ("minimum distance", format!("{:.6}", self.min_distance)),
            (
                "minimum toroidal distance",
                format!("{:.6}", self.min_distance_toroidal),
            ),
            (
                "relative radius (toroidal / hexagonal)",
                opt(self.relative_radius),
            ),
            ("Pearson correlation", opt(self.correlation)),
            ("base-2 net", net_text(&self.net)),
        ];
        for (k, v) in rows {
            let _ = writeln!(s, "| {k} | {v} |");
        }
        s
    }
}

const HEADER: [&str; 12] = [
    "N",
    "L2*",
    "D*",
    "CD2",
    "WD2",
    "SD2",
    "min dist",
    "min dist (torus)",
    "rel. radius",
    "r",
    "net t",
    "",
];

/// A comparison table (Markdown), one row per labelled report.
pub fn reports_markdown(rows: &[(String, MetricReport)]) -> String {
    let mut s = String::from("| source |");
    for h in &HEADER[..11] {
        let _ = write!(s, " {h} |");
    }
    s.push_str("\n|---|");
    s.push_str(&"---:|".repeat(11));
    s.push('\n');
    for (label, r) in rows {
        let _ = writeln!(
            s,
            "| {} | {} | {:.4e} | {} | {:.4e} | {:.4e} | {:.4e} | {:.5} | {:.5} | {} | {} | {} |",
            label.replace('|', "\\|"),
            r.n,
            r.l2_star,
            r.star,
            r.centered_l2,
            r.wrap_around_l2,
            r.symmetric_l2,
            r.min_distance,
            r.min_distance_toroidal,
            opt(r.relative_radius),
            opt(r.correlation),
            r.net.map_or("–".into(), |v| v.t.to_string())
        );
    }
    s
}

/// The same table as CSV (star discrepancy as `star_lower,star_upper`,
/// equal when exact; empty fields where a metric does not apply).
pub fn reports_csv(rows: &[(String, MetricReport)]) -> String {
    let mut s = String::from(
        "source,n,dim,l2_star,star_lower,star_upper,centered_l2,wrap_around_l2,symmetric_l2,min_distance,min_distance_toroidal,relative_radius,correlation,net_t\n",
    );
    let o = |v: Option<f64>| v.map_or(String::new(), |v| format!("{v:e}"));
    for (label, r) in rows {
        let (lo, hi) = match r.star {
            StarValue::Exact(v) => (v, v),
            StarValue::Bounds(b) => (b.lower, b.upper),
        };
        let _ = writeln!(
            s,
            "{},{},{},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{},{},{}",
            if label.contains([',', '"']) {
                format!("\"{}\"", label.replace('"', "\"\""))
            } else {
                label.clone()
            },
            r.n,
            r.dim,
            r.l2_star,
            lo,
            hi,
            r.centered_l2,
            r.wrap_around_l2,
            r.symmetric_l2,
            r.min_distance,
            r.min_distance_toroidal,
            o(r.relative_radius),
            o(r.correlation),
            r.net.map_or(String::new(), |v| v.t.to_string())
        );
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reference::{hammersley_2d, regular_grid};

    #[test]
    fn report_of_a_hammersley_net() {
        let p = PointSet::from_2d(&hammersley_2d(4)).unwrap();
        let r = measure(&p, &MetricOptions::default()).unwrap();
        assert_eq!(r.n, 16);
        // De Clerck's formula at m = 4: N D* = 4/3 + 13/9 − 4/(9·16) = 2.75.
        assert_eq!(r.star, StarValue::Exact(2.75 / 16.0));
        assert_eq!(r.net.unwrap().violation, None);
        assert_eq!(r.net.unwrap().t, 0);
        let md = r.to_markdown();
        assert!(md.contains("| base-2 net | (0,4,2)-net |"));
        let g = PointSet::from_2d(&regular_grid(4, 4)).unwrap();
        let rg = measure(&g, &MetricOptions::default()).unwrap();
        assert!(rg.to_markdown().contains("not a (0,4,2)-net"));
        assert!((rg.min_distance - 0.25).abs() < 1e-15);
        let mean = mean_report(&[r.clone(), rg.clone()]).unwrap();
        assert!((mean.l2_star - (r.l2_star + rg.l2_star) / 2.0).abs() < 1e-15);
        assert_eq!(mean.net.unwrap().t, rg.net.unwrap().t);
        assert!(mean.net.unwrap().violation.is_some());
        assert!(mean_report(&[]).is_none());
        let rows = vec![("hammersley".to_string(), r), ("grid".to_string(), rg)];
        assert_eq!(reports_markdown(&rows).lines().count(), 4);
        assert_eq!(reports_csv(&rows).lines().count(), 3);
        // Beyond the exact limit: bounds bracket the exact value.
        let opts = MetricOptions {
            exact_star_limit: 4,
            ..MetricOptions::default()
        };
        let b = measure(&p, &opts).unwrap();
        let StarValue::Bounds(b) = b.star else {
            panic!("expected bounds")
        };
        assert!(b.lower <= 2.75 / 16.0 + 1e-12 && 2.75 / 16.0 <= b.upper + 1e-12);
    }
}
