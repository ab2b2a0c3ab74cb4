//! Heat-map image of a 2D power spectrum.

use super::axes::{Axis, Frame, format_number};
use super::canvas::{Anchor, Canvas, Color, Shape};
use crate::metrics::Spectrum2d;

/// A colour map from black through purple, red and orange to pale yellow,
/// `t` in `[0, 1]` (piecewise linear between five stops chosen by hand).
pub fn heat_color(t: f64) -> Color {
    const STOPS: [(f64, [f64; 3]); 5] = [
        (0.0, [0.0, 0.0, 0.0]),
        (0.25, [80.0, 18.0, 123.0]),
        (0.5, [182.0, 54.0, 121.0]),
        (0.75, [251.0, 136.0, 97.0]),
        (1.0, [252.0, 253.0, 191.0]),
    ];
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        1.0
    };
    for w in STOPS.windows(2) {
        let (a, b) = (w[0], w[1]);
        if t <= b.0 {
            let u = (t - a.0) / (b.0 - a.0);
            let c = |k: usize| (a.1[k] + u * (b.1[k] - a.1[k])).round() as u8;
            return Color(c(0), c(1), c(2));
        }
    }
    Color(252, 253, 191)
}

/// The spectrum as an image: frequency `(k_x, k_y)` at column `k_x`, row
/// `k_y` (up), colour scaled linearly from 0 to `max_power` (values above,
/// like the zero-frequency peak `P(0) = N`, saturate). `max_power = None`
/// uses 2 × the mean over the non-zero frequencies, so a flat spectrum
/// (independent points, power 1) shows mid-tones.
pub fn spectrum_heatmap(s: &Spectrum2d, title: &str, max_power: Option<f64>) -> Canvas {
    let side = s.side();
    let k = s.k_max as f64;
    let top = max_power.unwrap_or_else(|| auto_top(s)).max(1e-12);
    let size = 480.0;
    let f = Frame {
        left: 80.0,
        top: 40.0,
        width: size,
        height: size,
    };
    let mut c = Canvas::new((f.left + size + 120.0) as u32, (f.top + size + 70.0) as u32);
    let cell = size / side as f64;
    for iy in 0..side {
        for ix in 0..side {
            let v = s.power[iy * side + ix];
            c.push(Shape::Rect {
                // Row iy (k_y = iy − K) goes up from the bottom.
                min: [
                    f.left + ix as f64 * cell,
                    f.top + (side - 1 - iy) as f64 * cell,
                ],
                size: [cell + 0.05, cell + 0.05],
                fill: Some(heat_color(v / top)),
                stroke: None,
            });
        }
    }
    // Axes in frequency units: cell centres at integer k.
    let x = Axis::linear(-k - 0.5, k + 0.5, "frequency k_x");
    let y = Axis::linear(-k - 0.5, k + 0.5, "frequency k_y");
    let subtitle = format!(
        "{title} (mean of {} set{}, {} points each)",
        s.sets,
        if s.sets == 1 { "" } else { "s" },
        format_number(s.points)
    );
    f.draw_axes(&mut c, &x, &y, &subtitle);
    // Colour bar.
    let bx = f.left + size + 30.0;
    let steps = 64;
    for i in 0..steps {
        let t = (i as f64 + 0.5) / steps as f64;
        c.push(Shape::Rect {
            min: [bx, f.top + size * (1.0 - (i + 1) as f64 / steps as f64)],
            size: [18.0, size / steps as f64 + 0.05],
            fill: Some(heat_color(t)),
            stroke: None,
        });
    }
    c.push(Shape::Rect {
        min: [bx, f.top],
        size: [18.0, size],
        fill: None,
        stroke: Some((Color::BLACK, 1.0)),
    });
    for t in [0.0, 0.25, 0.5, 0.75, 1.0] {
        let y = f.top + size * (1.0 - t);
        c.text(
            [bx + 24.0, y + 4.0],
            format_number(t * top),
            11.0,
            Anchor::Start,
        );
    }
    c.text([bx + 9.0, f.top - 8.0], "power", 12.0, Anchor::Middle);
    c
}

/// 2 × the mean power over the non-zero frequencies: the top of the colour
/// scale when none is given.
fn auto_top(s: &Spectrum2d) -> f64 {
    let nonzero: Vec<f64> = (0..s.power.len())
        .filter(|&i| i != s.power.len() / 2)
        .map(|i| s.power[i])
        .collect();
    2.0 * nonzero.iter().sum::<f64>() / nonzero.len().max(1) as f64
}

/// One figure with a [`spectrum_heatmap`] panel per spectrum, titled by
/// its label, up to three per row, all on one colour scale (the largest of
/// their automatic scales) so that the panels compare.
pub fn spectrum_figure(spectra: &[(String, Spectrum2d)]) -> Canvas {
    let top = spectra
        .iter()
        .map(|(_, s)| auto_top(s))
        .fold(1e-12, f64::max);
    let panels: Vec<Canvas> = spectra
        .iter()
        .map(|(label, s)| spectrum_heatmap(s, label, Some(top)))
        .collect();
    Canvas::panels(&panels, 3, None)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::metrics::periodogram;

    #[test]
    fn grid_spectrum_heatmap_marks_the_peaks() {
        let s = periodogram(&crate::reference::regular_grid(4, 4), 8);
        let c = spectrum_heatmap(&s, "grid", Some(16.0));
        let img = c.to_png();
        // Cell of frequency (4, 4): column 12, row 12 from the bottom, brightest colour.
        let cell = 480.0 / 17.0;
        let px = (80.0 + 12.5 * cell) as u32;
        let py = (40.0 + (16 - 12) as f64 * cell + cell / 2.0) as u32;
        assert_eq!(img.get_pixel(px, py).0, [252, 253, 191]);
        // Frequency (1, 0): power 0, black.
        let px = (80.0 + 9.5 * cell) as u32;
        let py = (40.0 + 8.5 * cell) as u32;
        assert_eq!(img.get_pixel(px, py).0, [0, 0, 0]);
        assert!(c.to_svg().contains(">frequency k_x</text>"));
    }
}
