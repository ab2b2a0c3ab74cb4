//! Shapes in pixel coordinates and their SVG form.

use std::fmt::Write as _;
use std::path::Path;

use crate::error::{LabError, Result};

/// An sRGB colour.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Color(pub u8, pub u8, pub u8);

impl Color {
    /// Black.
    pub const BLACK: Color = Color(0, 0, 0);
    /// White.
    pub const WHITE: Color = Color(255, 255, 255);
    /// Light grey for grids.
    pub const GRID: Color = Color(200, 200, 200);
    /// Mid grey.
    pub const GREY: Color = Color(120, 120, 120);

    /// The `i`-th colour of a qualitative palette for series (repeats after
    /// 12): matplotlib's "tab10" colours in the order blue, red, green,
    /// orange, purple, brown, pink, cyan, grey, olive, then black and navy.
    pub fn series(i: usize) -> Color {
        const P: [Color; 12] = [
            Color(31, 119, 180),
            Color(214, 39, 40),
            Color(44, 160, 44),
            Color(255, 127, 14),
            Color(148, 103, 189),
            Color(140, 86, 75),
            Color(227, 119, 194),
            Color(23, 190, 207),
            Color(127, 127, 127),
            Color(188, 189, 34),
            Color(0, 0, 0),
            Color(0, 0, 128),
        ];
        P[i % P.len()]
    }

    fn hex(&self) -> String {
        format!("#{:02x}{:02x}{:02x}", self.0, self.1, self.2)
    }
}

/// Horizontal alignment of text relative to its anchor point.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Anchor {
    /// Text starts at the point.
    Start,
    /// Text is centred on the point.
    Middle,
    /// Text ends at the point.
    End,
}

/// One drawing primitive (pixel coordinates, y down).
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    /// A straight segment.
    Line {
        /// Start.
        from: [f64; 2],
        /// End.
        to: [f64; 2],
        /// Colour.
        color: Color,
        /// Width in pixels.
        width: f64,
        /// Dashed (6 on, 4 off).
        dashed: bool,
    },
    /// Connected segments.
    Polyline {
        /// Vertices.
        points: Vec<[f64; 2]>,
        /// Colour.
        color: Color,
        /// Width in pixels.
        width: f64,
    },
    /// A filled disc.
    Circle {
        /// Centre.
        center: [f64; 2],
        /// Radius in pixels.
        radius: f64,
        /// Fill colour.
        fill: Color,
    },
    /// A filled polygon (closed).
    Polygon {
        /// Vertices.
        points: Vec<[f64; 2]>,
        /// Fill colour.
        fill: Color,
    },
    /// An axis-aligned rectangle.
    Rect {
        /// Top-left corner.
        min: [f64; 2],
        /// Width and height.
        size: [f64; 2],
        /// Fill colour, if filled.
        fill: Option<Color>,
        /// Outline colour and width, if outlined.
        stroke: Option<(Color, f64)>,
    },
    /// Text (SVG text; in PNG DejaVu Sans).
    Text {
        /// Anchor point (baseline).
        at: [f64; 2],
        /// The text.
        text: String,
        /// Font size in pixels.
        size: f64,
        /// Alignment.
        anchor: Anchor,
        /// Rotated by −90° (reading upwards), for y-axis labels.
        vertical: bool,
        /// Colour.
        color: Color,
    },
}

impl Shape {
    /// The same shape moved by `d` pixels.
    pub fn translated(&self, d: [f64; 2]) -> Shape {
        let m = |p: [f64; 2]| [p[0] + d[0], p[1] + d[1]];
        let mut s = self.clone();
        match &mut s {
            Shape::Line { from, to, .. } => {
                *from = m(*from);
                *to = m(*to);
            }
            Shape::Polyline { points, .. } | Shape::Polygon { points, .. } => {
                points.iter_mut().for_each(|p| *p = m(*p))
            }
            Shape::Circle { center, .. } => *center = m(*center),
            Shape::Rect { min, .. } => *min = m(*min),
            Shape::Text { at, .. } => *at = m(*at),
        }
        s
    }
}

/// A picture: a size and shapes drawn in order on a white background.
#[derive(Clone, Debug, PartialEq)]
pub struct Canvas {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// The shapes, back to front.
    pub shapes: Vec<Shape>,
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

impl Canvas {
    /// An empty canvas.
    pub fn new(width: u32, height: u32) -> Self {
        Canvas {
            width,
            height,
            shapes: Vec::new(),
        }
    }

    /// Adds a shape.
    pub fn push(&mut self, s: Shape) {
        self.shapes.push(s);
    }

    /// Adds a solid line.
    pub fn line(&mut self, from: [f64; 2], to: [f64; 2], color: Color, width: f64) {
        self.push(Shape::Line {
            from,
            to,
            color,
            width,
            dashed: false,
        });
    }

    /// Adds text.
    pub fn text(&mut self, at: [f64; 2], text: impl Into<String>, size: f64, anchor: Anchor) {
        self.push(Shape::Text {
            at,
            text: text.into(),
            size,
            anchor,
            vertical: false,
            color: Color::BLACK,
        });
    }

    /// Several pictures as panels of one figure: row by row, `columns` per
    /// row, each in a cell as large as the largest panel, under an optional
    /// title.
    pub fn panels(panels: &[Canvas], columns: usize, title: Option<&str>) -> Canvas {
        let columns = columns.clamp(1, panels.len().max(1));
        let rows = panels.len().div_ceil(columns);
        let cw = panels.iter().map(|p| p.width).max().unwrap_or(0);
        let ch = panels.iter().map(|p| p.height).max().unwrap_or(0);
        let top = if title.is_some() { 36 } else { 0 };
        let mut c = Canvas::new(cw * columns as u32, top + ch * rows as u32);
        if let Some(t) = title {
            c.text([c.width as f64 / 2.0, 24.0], t, 18.0, Anchor::Middle);
        }
        for (k, p) in panels.iter().enumerate() {
            let d = [
                ((k % columns) as u32 * cw) as f64,
                (top + (k / columns) as u32 * ch) as f64,
            ];
            c.shapes.extend(p.shapes.iter().map(|s| s.translated(d)));
        }
        c
    }

    /// The picture as a standalone SVG document.
    pub fn to_svg(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(
            s,
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\" font-family=\"Helvetica, Arial, sans-serif\">",
            w = self.width,
            h = self.height
        );
        let _ = writeln!(s, "<rect width=\"100%\" height=\"100%\" fill=\"#ffffff\"/>");
        for sh in &self.shapes {
            match sh {
                Shape::Line {
                    from,
                    to,
                    color,
                    width,
                    dashed,
                } => {
                    let _ = writeln!(
                        s,
                        "<line x1=\"{:.2}\" y1=\"{:.2}\" x2=\"{:.2}\" y2=\"{:.2}\" stroke=\"{}\" stroke-width=\"{}\"{}/>",
                        from[0],
                        from[1],
                        to[0],
                        to[1],
                        color.hex(),
                        width,
                        if *dashed {
                            " stroke-dasharray=\"6,4\""
                        } else {
                            ""
                        }
                    );
                }
                Shape::Polyline {
                    points,
                    color,
                    width,
                } => {
                    let pts: Vec<String> = points
                        .iter()
                        .map(|p| format!("{:.2},{:.2}", p[0], p[1]))
                        .collect();
                    let _ = writeln!(
                        s,
                        "<polyline points=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"{}\"/>",
                        pts.join(" "),
                        color.hex(),
                        width
                    );
                }
                Shape::Circle {
                    center,
                    radius,
                    fill,
                } => {
                    let _ = writeln!(
                        s,
                        "<circle cx=\"{:.2}\" cy=\"{:.2}\" r=\"{}\" fill=\"{}\"/>",
                        center[0],
                        center[1],
                        radius,
                        fill.hex()
                    );
                }
                Shape::Polygon { points, fill } => {
                    let pts: Vec<String> = points
                        .iter()
                        .map(|p| format!("{:.2},{:.2}", p[0], p[1]))
                        .collect();
                    let _ = writeln!(
                        s,
                        "<polygon points=\"{}\" fill=\"{}\"/>",
                        pts.join(" "),
                        fill.hex()
                    );
                }
                Shape::Rect {
                    min,
                    size,
                    fill,
                    stroke,
                } => {
                    let f = fill.map_or("none".to_string(), |c| c.hex());
                    let st = stroke.map_or(String::new(), |(c, w)| {
                        format!(" stroke=\"{}\" stroke-width=\"{}\"", c.hex(), w)
                    });
                    let _ = writeln!(
                        s,
                        "<rect x=\"{:.2}\" y=\"{:.2}\" width=\"{:.2}\" height=\"{:.2}\" fill=\"{}\"{}/>",
                        min[0], min[1], size[0], size[1], f, st
                    );
                }
                Shape::Text {
                    at,
                    text,
                    size,
                    anchor,
                    vertical,
                    color,
                } => {
                    let a = match anchor {
                        Anchor::Start => "start",
                        Anchor::Middle => "middle",
                        Anchor::End => "end",
                    };
                    let rot = if *vertical {
                        format!(" transform=\"rotate(-90 {:.2} {:.2})\"", at[0], at[1])
                    } else {
                        String::new()
                    };
                    let _ = writeln!(
                        s,
                        "<text x=\"{:.2}\" y=\"{:.2}\" font-size=\"{}\" text-anchor=\"{}\" fill=\"{}\"{}>{}</text>",
                        at[0],
                        at[1],
                        size,
                        a,
                        color.hex(),
                        rot,
                        esc(text)
                    );
                }
            }
        }
        s.push_str("</svg>\n");
        s
    }

    /// The picture rasterised (plotters' bitmap backend, DejaVu Sans).
    pub fn to_png(&self) -> super::raster::RgbImage {
        super::raster::rasterise(self)
    }

    /// Writes the picture to `path`: SVG for `.svg`, PNG for `.png`.
    pub fn save(&self, path: &Path) -> Result<()> {
        let name = path.display().to_string();
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(|e| e.to_ascii_lowercase());
        match ext.as_deref() {
            Some("svg") => std::fs::write(path, self.to_svg()).map_err(|e| LabError::Io {
                path: name,
                source: e,
            }),
            Some("png") => {
                let bytes = self.to_png().encode_png().map_err(|e| LabError::Image {
                    path: name.clone(),
                    message: e.to_string(),
                })?;
                std::fs::write(path, bytes).map_err(|e| LabError::Io {
                    path: name,
                    source: e,
                })
            }
            _ => Err(LabError::InvalidArgument(format!(
                "{name}: plots are written as .svg or .png"
            ))),
        }
    }
}
