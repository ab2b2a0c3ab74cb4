//! Axes: value-to-pixel mapping, tick positions and labels, frames.

use super::canvas::{Anchor, Canvas, Color, Shape};

/// One axis of a plot: its range, scale and label.
#[derive(Clone, Debug, PartialEq)]
pub struct Axis {
    /// Smallest value shown.
    pub min: f64,
    /// Largest value shown.
    pub max: f64,
    /// Logarithmic scale (requires `min > 0`).
    pub log: bool,
    /// Axis label.
    pub label: String,
}

impl Axis {
    /// A linear axis.
    pub fn linear(min: f64, max: f64, label: &str) -> Self {
        Axis {
            min,
            max,
            log: false,
            label: label.to_string(),
        }
    }

    /// A logarithmic axis.
    pub fn log(min: f64, max: f64, label: &str) -> Self {
        Axis {
            min,
            max,
            log: true,
            label: label.to_string(),
        }
    }

    /// A log axis covering `values` (positive ones), padded to whole powers
    /// of two at the ends.
    pub fn log_fit(values: impl Iterator<Item = f64>, label: &str) -> Self {
        let (mut lo, mut hi) = (f64::INFINITY, 0.0f64);
        for v in values.filter(|v| *v > 0.0 && v.is_finite()) {
            lo = lo.min(v);
            hi = hi.max(v);
        }
        if !lo.is_finite() {
            return Axis::log(1.0, 10.0, label);
        }
        let lo = 2f64.powf(lo.log2().floor());
        let mut hi = 2f64.powf(hi.log2().ceil());
        if hi <= lo {
            hi = lo * 2.0;
        }
        Axis::log(lo, hi, label)
    }

    /// The same axis widened by `frac` of its span at each end (of the
    /// log span on a log axis), so that points at the ends of the data do
    /// not sit on the frame.
    pub fn padded(mut self, frac: f64) -> Self {
        if self.log {
            let k = (self.max / self.min).powf(frac);
            self.min /= k;
            self.max *= k;
        } else {
            let d = (self.max - self.min) * frac;
            self.min -= d;
            self.max += d;
        }
        self
    }

    /// Position of `v` in `[0, 1]` along the axis (outside for values out of range).
    pub fn fraction(&self, v: f64) -> f64 {
        if self.log {
            (v.ln() - self.min.ln()) / (self.max.ln() - self.min.ln())
        } else {
            (v - self.min) / (self.max - self.min)
        }
    }

    /// Tick values and their labels: 1-2-5 steps on linear axes, powers of
    /// ten on log axes (powers of two when the range spans less than two
    /// decades).
    pub fn ticks(&self) -> Vec<(f64, String)> {
        if self.log {
            let (a, b) = (self.min.log10(), self.max.log10());
            let decades: Vec<i32> = (a.ceil() as i32..=b.floor() as i32).collect();
            if decades.len() >= 3 {
                return decades
                    .into_iter()
                    .map(|e| (10f64.powi(e), format!("1e{e}")))
                    .collect();
            }
            let (a, b) = (self.min.log2(), self.max.log2());
            let step = (((b - a) / 8.0).ceil() as i32).max(1);
            let mut e = a.ceil() as i32;
            let mut out = Vec::new();
            while e as f64 <= b + 1e-9 {
                let v = 2f64.powi(e);
                out.push((v, format_number(v)));
                e += step;
            }
            return out;
        }
        let span = self.max - self.min;
        if span <= 0.0 || !span.is_finite() {
            return vec![(self.min, format_number(self.min))];
        }
        let raw = span / 6.0;
        let mag = 10f64.powf(raw.log10().floor());
        let step = [1.0, 2.0, 5.0, 10.0]
            .iter()
            .map(|m| m * mag)
            .find(|s| *s >= raw)
            .unwrap_or(10.0 * mag);
        let mut v = (self.min / step).ceil() * step;
        let mut out = Vec::new();
        while v <= self.max + step * 1e-9 {
            let clean = if v.abs() < step * 1e-9 { 0.0 } else { v };
            out.push((clean, format_number(clean)));
            v += step;
        }
        out
    }
}

/// A number printed compactly for tick labels.
pub fn format_number(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if (1e-3..1e5).contains(&a) {
        let s = format!("{v:.4}");
        let s = s.trim_end_matches('0').trim_end_matches('.');
        s.to_string()
    } else {
        format!("{v:.0e}")
    }
}

/// The plotting area inside a canvas, in pixels.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame {
    /// Left edge.
    pub left: f64,
    /// Top edge.
    pub top: f64,
    /// Width.
    pub width: f64,
    /// Height.
    pub height: f64,
}

impl Frame {
    /// Pixel x of value `v` on axis `a`.
    pub fn px(&self, a: &Axis, v: f64) -> f64 {
        self.left + a.fraction(v) * self.width
    }

    /// Pixel y of value `v` on axis `a` (up is larger).
    pub fn py(&self, a: &Axis, v: f64) -> f64 {
        self.top + (1.0 - a.fraction(v)) * self.height
    }

    /// Draws the frame, ticks, tick labels, axis labels and the title.
    pub fn draw_axes(&self, c: &mut Canvas, x: &Axis, y: &Axis, title: &str) {
        c.push(Shape::Rect {
            min: [self.left, self.top],
            size: [self.width, self.height],
            fill: None,
            stroke: Some((Color::BLACK, 1.0)),
        });
        let bottom = self.top + self.height;
        for (v, l) in x.ticks() {
            let p = self.px(x, v);
            c.line([p, bottom], [p, bottom + 5.0], Color::BLACK, 1.0);
            c.text([p, bottom + 18.0], l, 12.0, Anchor::Middle);
        }
        for (v, l) in y.ticks() {
            let p = self.py(y, v);
            c.line([self.left - 5.0, p], [self.left, p], Color::BLACK, 1.0);
            c.text([self.left - 8.0, p + 4.0], l, 12.0, Anchor::End);
        }
        c.text(
            [self.left + self.width / 2.0, bottom + 38.0],
            x.label.clone(),
            14.0,
            Anchor::Middle,
        );
        c.push(Shape::Text {
            at: [self.left - 52.0, self.top + self.height / 2.0],
            text: y.label.clone(),
            size: 14.0,
            anchor: Anchor::Middle,
            vertical: true,
            color: Color::BLACK,
        });
        let cx = self.left + self.width / 2.0;
        let room = 2.0 * cx.min(c.width as f64 - cx) - 10.0;
        let (lines, size) = fit_title(title, room);
        let step = size + 3.0;
        for (k, l) in lines.iter().enumerate() {
            let y = self.top - 10.0 - step * (lines.len() - 1 - k) as f64;
            c.text([cx, y], l.clone(), size, Anchor::Middle);
        }
    }
}

/// Width allowed per character at `size` when fitting a title: 6 pixels
/// per 9 pixels of size (rounded, at least 6), a little above the mean
/// advance of DejaVu Sans and Helvetica-like SVG fonts at 12 pixels. (The
/// widths of the former 5 × 7 bitmap font, kept so that existing plots
/// keep their layout.)
fn char_width(size: f64) -> f64 {
    6.0 * ((size / 9.0).round()).max(1.0)
}

/// Splits a title into at most two lines and picks a font size (16 or 12)
/// so that it fits in `room` pixels.
fn fit_title(title: &str, room: f64) -> (Vec<String>, f64) {
    let n = title.chars().count() as f64;
    for size in [16.0, 12.0] {
        if n * char_width(size) <= room {
            return (vec![title.to_string()], size);
        }
    }
    // Break at the space nearest the middle.
    let chars: Vec<char> = title.chars().collect();
    let mid = chars.len() / 2;
    let split = (0..chars.len())
        .filter(|&i| chars[i] == ' ')
        .min_by_key(|&i| (i as i64 - mid as i64).abs());
    match split {
        Some(i) => (
            vec![chars[..i].iter().collect(), chars[i + 1..].iter().collect()],
            12.0,
        ),
        None => (vec![title.to_string()], 12.0),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_round_numbers_inside_the_range() {
        let t = Axis::linear(0.0, 1.0, "x").ticks();
        let v: Vec<f64> = t.iter().map(|t| t.0).collect();
        assert_eq!(v.len(), 6);
        assert!((v[1] - 0.2).abs() < 1e-12 && (v[5] - 1.0).abs() < 1e-12);
        assert_eq!(t[1].1, "0.2");
        let l = Axis::log(1e-5, 1.0, "e").ticks();
        assert_eq!(l.len(), 6);
        assert_eq!(l[0].1, "1e-5");
        let p = Axis::log(16.0, 4096.0, "N").ticks();
        assert_eq!(p.first().unwrap().0, 16.0);
        assert_eq!(p.last().unwrap().0, 4096.0);
        assert_eq!(p[1].1, "32");
        assert!((Axis::log(1.0, 100.0, "").fraction(10.0) - 0.5).abs() < 1e-12);
        assert_eq!(fit_title("short", 400.0), (vec!["short".to_string()], 16.0));
        let (l, s) = fit_title("a fairly long title that cannot fit at all", 200.0);
        assert_eq!((l.len(), s), (2, 12.0));
    }
}
