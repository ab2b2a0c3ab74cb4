//! Rasterising a [`Canvas`] into an RGB image: anti-aliased discs and
//! lines by distance coverage, rectangles by pixel centres, text in the
//! crate's 5 × 7 bitmap font ([`super::font`]).

use image::{Rgb, RgbImage};

use super::canvas::{Anchor, Canvas, Color, Shape};
use super::font::{glyph, scale_for, text_width};

/// Draws `text` with its baseline at `at` (rotated to read upwards when
/// `vertical`).
fn text(
    img: &mut RgbImage,
    at: [f64; 2],
    s: &str,
    size: f64,
    anchor: Anchor,
    vertical: bool,
    c: Color,
) {
    let k = scale_for(size) as i64;
    let w = text_width(s, k as u32) as f64;
    let shift = match anchor {
        Anchor::Start => 0.0,
        Anchor::Middle => -w / 2.0,
        Anchor::End => -w,
    };
    let (x0, y0) = (at[0].round() as i64, at[1].round() as i64);
    let shift = shift.round() as i64;
    for (ci, ch) in s.chars().enumerate() {
        let g = glyph(ch);
        for (row, bits) in g.iter().enumerate() {
            for col in 0..5 {
                if bits >> (4 - col) & 1 == 0 {
                    continue;
                }
                // Glyph pixel (u along the text, v up from the baseline).
                let u = shift + (ci as i64 * 6 + col) * k;
                let v = (7 - row as i64) * k;
                for dy in 0..k {
                    for dx in 0..k {
                        let (x, y) = if vertical {
                            (x0 - v + dy, y0 - u - dx)
                        } else {
                            (x0 + u + dx, y0 - v + dy)
                        };
                        blend(img, x, y, c, 1.0);
                    }
                }
            }
        }
    }
}

fn blend(img: &mut RgbImage, x: i64, y: i64, c: Color, alpha: f64) {
    if x < 0 || y < 0 || x >= img.width() as i64 || y >= img.height() as i64 || alpha <= 0.0 {
        return;
    }
    let a = alpha.min(1.0);
    let p = img.get_pixel_mut(x as u32, y as u32);
    let mix = |old: u8, new: u8| (old as f64 * (1.0 - a) + new as f64 * a).round() as u8;
    *p = Rgb([mix(p[0], c.0), mix(p[1], c.1), mix(p[2], c.2)]);
}

fn segment(img: &mut RgbImage, a: [f64; 2], b: [f64; 2], c: Color, width: f64, dashed: bool) {
    let half = (width / 2.0).max(0.5);
    let (x0, x1) = (a[0].min(b[0]) - half - 1.0, a[0].max(b[0]) + half + 1.0);
    let (y0, y1) = (a[1].min(b[1]) - half - 1.0, a[1].max(b[1]) + half + 1.0);
    let d = [b[0] - a[0], b[1] - a[1]];
    let len2 = d[0] * d[0] + d[1] * d[1];
    let len = len2.sqrt();
    for y in y0.floor() as i64..=y1.ceil() as i64 {
        for x in x0.floor() as i64..=x1.ceil() as i64 {
            let p = [x as f64 + 0.5, y as f64 + 0.5];
            let t = if len2 > 0.0 {
                (((p[0] - a[0]) * d[0] + (p[1] - a[1]) * d[1]) / len2).clamp(0.0, 1.0)
            } else {
                0.0
            };
            if dashed && (t * len / 5.0).floor() as i64 % 2 == 1 {
                continue;
            }
            let q = [a[0] + t * d[0] - p[0], a[1] + t * d[1] - p[1]];
            let dist = (q[0] * q[0] + q[1] * q[1]).sqrt();
            blend(img, x, y, c, half + 0.5 - dist);
        }
    }
}

/// Fills a polygon: every pixel whose centre is inside (even–odd rule).
fn polygon(img: &mut RgbImage, pts: &[[f64; 2]], c: Color) {
    if pts.len() < 3 {
        return;
    }
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for p in pts {
        x0 = x0.min(p[0]);
        x1 = x1.max(p[0]);
        y0 = y0.min(p[1]);
        y1 = y1.max(p[1]);
    }
    for y in y0.floor() as i64..=y1.ceil() as i64 {
        for x in x0.floor() as i64..=x1.ceil() as i64 {
            let (px, py) = (x as f64 + 0.5, y as f64 + 0.5);
            let mut inside = false;
            let mut j = pts.len() - 1;
            for i in 0..pts.len() {
                let (a, b) = (pts[i], pts[j]);
                if (a[1] > py) != (b[1] > py) && px < (b[0] - a[0]) * (py - a[1]) / (b[1] - a[1]) + a[0] {
                    inside = !inside;
                }
                j = i;
            }
            if inside {
                blend(img, x, y, c, 1.0);
            }
        }
    }
}

pub(crate) fn rasterise(canvas: &Canvas) -> RgbImage {
    let mut img = RgbImage::from_pixel(
        canvas.width.max(1),
        canvas.height.max(1),
        Rgb([255, 255, 255]),
    );
    for s in &canvas.shapes {
        match s {
            Shape::Line {
                from,
                to,
                color,
                width,
                dashed,
            } => segment(&mut img, *from, *to, *color, *width, *dashed),
            Shape::Polyline {
                points,
                color,
                width,
            } => {
                for w in points.windows(2) {
                    segment(&mut img, w[0], w[1], *color, *width, false);
                }
            }
            Shape::Circle {
                center,
                radius,
                fill,
            } => {
                let r = *radius;
                for y in (center[1] - r - 1.0).floor() as i64..=(center[1] + r + 1.0).ceil() as i64
                {
                    for x in
                        (center[0] - r - 1.0).floor() as i64..=(center[0] + r + 1.0).ceil() as i64
                    {
                        let dx = x as f64 + 0.5 - center[0];
                        let dy = y as f64 + 0.5 - center[1];
                        blend(&mut img, x, y, *fill, r + 0.5 - (dx * dx + dy * dy).sqrt());
                    }
                }
            }
            Shape::Polygon { points, fill } => polygon(&mut img, points, *fill),
            Shape::Rect {
                min,
                size,
                fill,
                stroke,
            } => {
                if let Some(f) = fill {
                    let (x0, y0) = (min[0].round() as i64, min[1].round() as i64);
                    let (x1, y1) = (
                        (min[0] + size[0]).round() as i64,
                        (min[1] + size[1]).round() as i64,
                    );
                    for y in y0..y1 {
                        for x in x0..x1 {
                            blend(&mut img, x, y, *f, 1.0);
                        }
                    }
                }
                if let Some((c, w)) = stroke {
                    let (a, b) = (*min, [min[0] + size[0], min[1] + size[1]]);
                    segment(&mut img, a, [b[0], a[1]], *c, *w, false);
                    segment(&mut img, [b[0], a[1]], b, *c, *w, false);
                    segment(&mut img, b, [a[0], b[1]], *c, *w, false);
                    segment(&mut img, [a[0], b[1]], a, *c, *w, false);
                }
            }
            Shape::Text {
                at,
                text: t,
                size,
                anchor,
                vertical,
                color,
            } => text(&mut img, *at, t, *size, *anchor, *vertical, *color),
        }
    }
    img
}
