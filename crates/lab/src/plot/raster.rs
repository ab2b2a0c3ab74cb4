//! Rasterising a [`Canvas`] into an RGB image with plotters' bitmap
//! backend; text in DejaVu Sans (the `dejavu` crate's font, drawn through
//! plotters' `ab_glyph` support), so PNG plots need no system fonts.

use std::sync::Once;

use plotters::prelude::{BitMapBackend, DrawingBackend};
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::{Color as _, FontStyle, FontTransform, IntoFont, RGBColor, TextStyle};

/// One 8-bit sRGB pixel.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Rgb(pub [u8; 3]);

impl std::ops::Index<usize> for Rgb {
    type Output = u8;
    fn index(&self, i: usize) -> &u8 {
        &self.0[i]
    }
}

/// An 8-bit RGB raster, rows top to bottom.
#[derive(Clone, Debug)]
pub struct RgbImage {
    width: u32,
    height: u32,
    pixels: Vec<Rgb>,
}

impl RgbImage {
    /// A `width × height` raster filled with `fill`.
    pub fn from_pixel(width: u32, height: u32, fill: Rgb) -> Self {
        Self {
            width,
            height,
            pixels: vec![fill; width as usize * height as usize],
        }
    }
    /// Width in pixels.
    pub fn width(&self) -> u32 {
        self.width
    }
    /// Height in pixels.
    pub fn height(&self) -> u32 {
        self.height
    }
    /// The pixel at column `x`, row `y` (from the top).
    pub fn get_pixel(&self, x: u32, y: u32) -> Rgb {
        self.pixels[y as usize * self.width as usize + x as usize]
    }
    /// A raster from 8-bit RGB bytes row by row (`None` unless there are
    /// exactly `3 × width × height`).
    pub fn from_raw(width: u32, height: u32, bytes: Vec<u8>) -> Option<Self> {
        if bytes.len() != 3 * width as usize * height as usize {
            return None;
        }
        let pixels = bytes
            .chunks_exact(3)
            .map(|c| Rgb([c[0], c[1], c[2]]))
            .collect();
        Some(Self {
            width,
            height,
            pixels,
        })
    }
    /// Every pixel, row by row.
    pub fn pixels(&self) -> impl Iterator<Item = &Rgb> {
        self.pixels.iter()
    }
    /// The raster as a PNG file's bytes (8-bit RGB, fast deflate, adaptive filter (the settings of the `image` crate nyquist used before: same bytes)).
    pub fn encode_png(&self) -> Result<Vec<u8>, png::EncodingError> {
        let mut out = Vec::new();
        let mut enc = png::Encoder::new(&mut out, self.width, self.height);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        enc.set_compression(png::Compression::Fast);
        enc.set_filter(png::Filter::Adaptive);
        let mut writer = enc.write_header()?;
        let bytes: Vec<u8> = self.pixels.iter().flat_map(|p| p.0).collect();
        writer.write_image_data(&bytes)?;
        writer.finish()?;
        Ok(out)
    }
}

use super::canvas::{Anchor, Canvas, Color, Shape};

/// The font family name the canvas's text is drawn with.
const FAMILY: &str = "sans-serif";

fn register() {
    static FONT: Once = Once::new();
    FONT.call_once(|| {
        // DejaVu Sans is a valid TrueType font; registration cannot fail.
        let _ = plotters::style::register_font(FAMILY, FontStyle::Normal, dejavu::sans::regular());
    });
}

fn rgb(c: Color) -> RGBColor {
    RGBColor(c.0, c.1, c.2)
}

fn pt(p: [f64; 2]) -> (i32, i32) {
    (p[0].round() as i32, p[1].round() as i32)
}

fn stroke(w: f64) -> u32 {
    w.round().max(1.0) as u32
}

/// A dashed segment: 6 pixels on, 4 off.
fn dashed(b: &mut BitMapBackend, a: [f64; 2], z: [f64; 2], c: Color, w: f64) {
    let d = [z[0] - a[0], z[1] - a[1]];
    let len = (d[0] * d[0] + d[1] * d[1]).sqrt();
    let mut t = 0.0;
    while t < len {
        let u = (t + 6.0).min(len);
        let p = |s: f64| [a[0] + d[0] * s / len, a[1] + d[1] * s / len];
        let _ = b.draw_line(pt(p(t)), pt(p(u)), &rgb(c).stroke_width(stroke(w)));
        t += 10.0;
    }
}

fn draw(b: &mut BitMapBackend, s: &Shape) {
    match s {
        Shape::Line {
            from,
            to,
            color,
            width,
            dashed: true,
        } => dashed(b, *from, *to, *color, *width),
        Shape::Line {
            from,
            to,
            color,
            width,
            ..
        } => {
            let _ = b.draw_line(
                pt(*from),
                pt(*to),
                &rgb(*color).stroke_width(stroke(*width)),
            );
        }
        Shape::Polyline {
            points,
            color,
            width,
        } => {
            let _ = b.draw_path(
                points.iter().map(|p| pt(*p)),
                &rgb(*color).stroke_width(stroke(*width)),
            );
        }
        Shape::Circle {
            center,
            radius,
            fill,
        } => {
            let _ = b.draw_circle(
                pt(*center),
                radius.round().max(1.0) as u32,
                &rgb(*fill).filled(),
                true,
            );
        }
        Shape::Polygon { points, fill } => {
            let _ = b.fill_polygon(points.iter().map(|p| pt(*p)), &rgb(*fill).filled());
        }
        Shape::Rect {
            min,
            size,
            fill,
            stroke: outline,
        } => {
            let ul = pt(*min);
            let br = pt([min[0] + size[0], min[1] + size[1]]);
            if let Some(f) = fill
                && br.0 > ul.0
                && br.1 > ul.1
            {
                // pixels whose centres are inside: [x0, x1) × [y0, y1)
                let _ = b.draw_rect(ul, (br.0 - 1, br.1 - 1), &rgb(*f).filled(), true);
            }
            if let Some((c, w)) = outline {
                let _ = b.draw_rect(ul, br, &rgb(*c).stroke_width(stroke(*w)), false);
            }
        }
        Shape::Text {
            at,
            text,
            size,
            anchor,
            vertical,
            color,
        } => {
            let h = match anchor {
                Anchor::Start => HPos::Left,
                Anchor::Middle => HPos::Center,
                Anchor::End => HPos::Right,
            };
            let c = rgb(*color);
            let mut style = TextStyle::from((FAMILY, *size).into_font())
                .color(&c)
                .pos(Pos::new(h, VPos::Bottom));
            if *vertical {
                style = style.transform(FontTransform::Rotate270);
            }
            let _ = b.draw_text(text, &style, pt(*at));
        }
    }
}

pub(crate) fn rasterise(canvas: &Canvas) -> RgbImage {
    register();
    let (w, h) = (canvas.width.max(1), canvas.height.max(1));
    let mut buf = vec![255u8; (w * h * 3) as usize];
    {
        let mut b = BitMapBackend::with_buffer(&mut buf, (w, h));
        for s in &canvas.shapes {
            draw(&mut b, s);
        }
        let _ = b.present();
    }
    RgbImage::from_raw(w, h, buf).expect("a w × h × 3 buffer")
}
