//! Minimal SVG plots written by hand: log-log convergence plots with fitted
//! slopes and scatter plots of sample patterns. (nyquist-lab's plotting API
//! did not exist when this was written; these keep the report standalone.)

use std::fmt::Write;

use crate::metrics::log_log_slope;

/// Distinguishable line colours (cycled).
pub const PALETTE: [&str; 8] = [
    "#1f6fb4", "#e0672a", "#2a9d4a", "#c62f3b", "#7b52ab", "#8c564b", "#d24fa8", "#5f6b6d",
];

/// One line of a convergence plot.
#[derive(Clone, Debug)]
pub struct Series {
    /// Legend label.
    pub label: String,
    /// (x, y) points, x ascending.
    pub points: Vec<(f64, f64)>,
}

/// Escapes text for XML/HTML.
pub fn escape(s: &str) -> String {
    let mut o = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => o.push_str("&amp;"),
            '<' => o.push_str("&lt;"),
            '>' => o.push_str("&gt;"),
            '"' => o.push_str("&quot;"),
            '\'' => o.push_str("&#39;"),
            _ => o.push(c),
        }
    }
    o
}

fn nice_decades(lo: f64, hi: f64) -> (f64, f64) {
    let a = lo.log10().floor();
    let mut b = hi.log10().ceil();
    if b <= a {
        b = a + 1.0;
    }
    (a, b)
}

/// A log-log plot of `series` (e.g. RMSE against spp), one polyline with
/// markers per series, the least-squares slope of each in the legend.
/// Points with non-positive coordinates are skipped.
pub fn convergence_svg(title: &str, x_label: &str, y_label: &str, series: &[Series]) -> String {
    let (w, h) = (760.0, 420.0);
    let (ml, mr, mt, mb) = (70.0, 330.0, 36.0, 50.0);
    let pw = w - ml - mr;
    let ph = h - mt - mb;
    let pts = || {
        series
            .iter()
            .flat_map(|s| s.points.iter())
            .filter(|p| p.0 > 0.0 && p.1 > 0.0 && p.0.is_finite() && p.1.is_finite())
    };
    let mut svg = String::new();
    let _ = write!(
        svg,
        r#"<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 {w} {h}" width="{w}" height="{h}" font-family="sans-serif" font-size="12">"#
    );
    let _ = write!(svg, r#"<rect width="{w}" height="{h}" fill="white"/>"#);
    let _ = write!(
        svg,
        r#"<text x="{}" y="22" text-anchor="middle" font-size="14">{}</text>"#,
        ml + pw / 2.0,
        escape(title)
    );
    if pts().next().is_none() {
        let _ = write!(
            svg,
            r#"<text x="{}" y="{}" text-anchor="middle">no data</text></svg>"#,
            ml + pw / 2.0,
            mt + ph / 2.0
        );
        return svg;
    }
    let xmin = pts().map(|p| p.0).fold(f64::INFINITY, f64::min);
    let xmax = pts().map(|p| p.0).fold(f64::NEG_INFINITY, f64::max);
    let ymin = pts().map(|p| p.1).fold(f64::INFINITY, f64::min);
    let ymax = pts().map(|p| p.1).fold(f64::NEG_INFINITY, f64::max);
    // x: powers of two around the data; y: whole decades.
    let xa = xmin.log2().floor();
    let mut xb = xmax.log2().ceil();
    if xb <= xa {
        xb = xa + 1.0;
    }
    let (ya, yb) = nice_decades(ymin, ymax);
    let px = |x: f64| ml + (x.log2() - xa) / (xb - xa) * pw;
    let py = |y: f64| mt + ph - (y.log10() - ya) / (yb - ya) * ph;
    // frame and grid
    let _ = write!(
        svg,
        r##"<rect x="{ml}" y="{mt}" width="{pw}" height="{ph}" fill="none" stroke="#444"/>"##
    );
    let mut e = xa as i32;
    while e as f64 <= xb {
        let x = 2f64.powi(e);
        let sx = px(x);
        let _ = write!(
            svg,
            r##"<line x1="{sx:.1}" y1="{mt}" x2="{sx:.1}" y2="{}" stroke="#ddd"/><text x="{sx:.1}" y="{}" text-anchor="middle">{}</text>"##,
            mt + ph,
            mt + ph + 16.0,
            x
        );
        e += 1;
    }
    let mut d = ya as i32;
    while d as f64 <= yb {
        for m in [1.0, 2.0, 5.0] {
            let y = m * 10f64.powi(d);
            if y.log10() > yb + 1e-9 {
                break;
            }
            let sy = py(y);
            let (stroke, label) = if m == 1.0 {
                ("#ccc", format!("1e{d}"))
            } else {
                ("#eee", String::new())
            };
            let _ = write!(
                svg,
                r##"<line x1="{ml}" y1="{sy:.1}" x2="{}" y2="{sy:.1}" stroke="{stroke}"/>"##,
                ml + pw
            );
            if !label.is_empty() {
                let _ = write!(
                    svg,
                    r#"<text x="{}" y="{:.1}" text-anchor="end">{label}</text>"#,
                    ml - 6.0,
                    sy + 4.0
                );
            }
        }
        d += 1;
    }
    let _ = write!(
        svg,
        r#"<text x="{}" y="{}" text-anchor="middle">{}</text>"#,
        ml + pw / 2.0,
        h - 12.0,
        escape(x_label)
    );
    let _ = write!(
        svg,
        r#"<text transform="translate(18 {}) rotate(-90)" text-anchor="middle">{}</text>"#,
        mt + ph / 2.0,
        escape(y_label)
    );
    // series
    for (i, s) in series.iter().enumerate() {
        let colour = PALETTE[i % PALETTE.len()];
        let good: Vec<(f64, f64)> = s
            .points
            .iter()
            .copied()
            .filter(|p| p.0 > 0.0 && p.1 > 0.0 && p.0.is_finite() && p.1.is_finite())
            .collect();
        if good.len() > 1 {
            let path: Vec<String> = good
                .iter()
                .map(|&(x, y)| format!("{:.1},{:.1}", px(x), py(y)))
                .collect();
            let _ = write!(
                svg,
                r#"<polyline points="{}" fill="none" stroke="{colour}" stroke-width="2"/>"#,
                path.join(" ")
            );
        }
        for &(x, y) in &good {
            let _ = write!(
                svg,
                r#"<circle cx="{:.1}" cy="{:.1}" r="3.5" fill="{colour}"/>"#,
                px(x),
                py(y)
            );
        }
        let slope = log_log_slope(&good)
            .map(|k| format!(" (slope {k:.2})"))
            .unwrap_or_default();
        let ly = mt + 10.0 + i as f64 * 18.0;
        let lx = ml + pw + 14.0;
        let _ = write!(
            svg,
            r#"<line x1="{lx}" y1="{ly}" x2="{}" y2="{ly}" stroke="{colour}" stroke-width="3"/><text x="{}" y="{}">{}{}</text>"#,
            lx + 18.0,
            lx + 24.0,
            ly + 4.0,
            escape(&s.label),
            escape(&slope)
        );
    }
    svg.push_str("</svg>");
    svg
}

/// A scatter plot of points in `[0, nx] × [0, ny]` (a block of nx × ny
/// pixels), with the pixel boundaries drawn.
pub fn scatter_svg(title: &str, points: &[[f32; 2]], nx: u32, ny: u32) -> String {
    let size = 260.0;
    let m = 10.0;
    let top = 28.0;
    let cell = size / nx.max(ny) as f64;
    let (pw, ph) = (cell * nx as f64, cell * ny as f64);
    let (w, h) = (pw + 2.0 * m, ph + top + m);
    let mut svg = String::new();
    let _ = write!(
        svg,
        r#"<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 {w} {h}" width="{w}" height="{h}" font-family="sans-serif" font-size="12">"#
    );
    let _ = write!(svg, r#"<rect width="{w}" height="{h}" fill="white"/>"#);
    let _ = write!(
        svg,
        r#"<text x="{}" y="18" text-anchor="middle">{}</text>"#,
        w / 2.0,
        escape(title)
    );
    for i in 1..nx {
        let x = m + i as f64 * cell;
        let _ = write!(
            svg,
            r##"<line x1="{x}" y1="{top}" x2="{x}" y2="{}" stroke="#bbb"/>"##,
            top + ph
        );
    }
    for j in 1..ny {
        let y = top + j as f64 * cell;
        let _ = write!(
            svg,
            r##"<line x1="{m}" y1="{y}" x2="{}" y2="{y}" stroke="#bbb"/>"##,
            m + pw
        );
    }
    let _ = write!(
        svg,
        r##"<rect x="{m}" y="{top}" width="{pw}" height="{ph}" fill="none" stroke="#333"/>"##
    );
    for p in points {
        let _ = write!(
            svg,
            r##"<circle cx="{:.2}" cy="{:.2}" r="2" fill="#1f6fb4"/>"##,
            m + p[0] as f64 * cell,
            top + p[1] as f64 * cell
        );
    }
    svg.push_str("</svg>");
    svg
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn convergence_plot_lists_slopes_and_points() {
        let s = vec![Series {
            label: "a<b".into(),
            points: vec![(1.0, 1.0), (4.0, 0.5), (16.0, 0.25)],
        }];
        let svg = convergence_svg("t", "spp", "RMSE", &s);
        assert!(svg.starts_with("<svg") && svg.ends_with("</svg>"));
        assert!(svg.contains("a&lt;b (slope -0.50)"));
        assert_eq!(svg.matches("<circle").count(), 3);
    }

    #[test]
    fn scatter_has_one_dot_per_point_and_pixel_lines() {
        let svg = scatter_svg("x", &[[0.5, 0.5], [1.5, 0.25]], 2, 1);
        assert_eq!(svg.matches("<circle").count(), 2);
        assert_eq!(svg.matches("<line").count(), 1);
    }
}
