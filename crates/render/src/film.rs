//! The film: pbrt's image film with filter-weighted splatting.
//!
//! A sample at continuous raster position `p` (pixel `(x, y)` covers
//! `[x, x+1) × [y, y+1)`, its centre is at `(x + ½, y + ½)`) adds
//! `w · L` and `w` to every pixel whose centre lies within the filter's
//! radius, with `w = filter(centre − p)`; a pixel's value is
//! `Σ w L / Σ w`. Rendering happens in tiles: each tile accumulates into its
//! own [`FilmTile`] (covering the pixels its samples can reach), and the
//! tiles are merged into the [`Film`] in a fixed order (tile index), so the
//! floating-point sums, and so the image, do not depend on the number of
//! threads.
//!
//! The crop window follows pbrt: the rendered pixels are
//! `ceil(xres · x0) .. ceil(xres · x1)` (at least one pixel), likewise in y.
//! Samples are taken over the crop's pixels grown by the filter radius
//! ([`Film::sample_bounds`]), so that the border pixels get their full
//! filter support, as in pbrt.

use nyquist_scene::Rgb;
use nyquist_scene::info::{BoolParam, ComponentInfo, FloatParam, IntParam, ParamDoc, StrParam};
use nyquist_scene::scene_desc::NamedDesc;

use crate::error::RenderError;
use crate::filter::Filter;
use crate::image_io::Image;

/// Limits checked before any image memory is allocated.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FilmLimits {
    /// Largest accepted resolution along either axis.
    pub max_axis: u32,
    /// Largest accepted pixel count (width × height of the full film).
    pub max_pixels: u64,
}

impl Default for FilmLimits {
    fn default() -> Self {
        FilmLimits {
            max_axis: 16384,
            max_pixels: 1 << 28,
        }
    }
}

/// An integer pixel rectangle `[x0, x1) × [y0, y1)`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PixelBounds {
    /// Lower corner (inclusive).
    pub min: [i32; 2],
    /// Upper corner (exclusive).
    pub max: [i32; 2],
}

impl PixelBounds {
    /// Width in pixels (0 if empty).
    pub fn width(&self) -> usize {
        (self.max[0] - self.min[0]).max(0) as usize
    }
    /// Height in pixels (0 if empty).
    pub fn height(&self) -> usize {
        (self.max[1] - self.min[1]).max(0) as usize
    }
    /// Number of pixels.
    pub fn area(&self) -> usize {
        self.width() * self.height()
    }
    /// The overlap of two rectangles (possibly empty).
    pub fn intersect(&self, o: &PixelBounds) -> PixelBounds {
        PixelBounds {
            min: [self.min[0].max(o.min[0]), self.min[1].max(o.min[1])],
            max: [self.max[0].min(o.max[0]), self.max[1].min(o.max[1])],
        }
    }
}

/// The `Film` directive's settings (pbrt's `image` film).
#[derive(Clone, Debug, PartialEq)]
pub struct FilmSettings {
    /// Full resolution (before the crop window).
    pub resolution: [u32; 2],
    /// Crop window `[x0, x1, y0, y1]` in NDC (0..1).
    pub crop_window: [f32; 4],
    /// Output file name as written in the scene (default `pbrt.exr`).
    pub filename: String,
    /// Factor applied to every pixel on output (pbrt-v3's `scale`).
    pub scale: f32,
    /// Samples whose luminance exceeds this are scaled down to it
    /// (pbrt-v3's `maxsampleluminance`; infinite by default).
    pub max_sample_luminance: f32,
    /// Samples whose largest component exceeds this are scaled down to it
    /// (pbrt-v4's `maxcomponentvalue`; infinite by default).
    pub max_component_value: f32,
    /// pbrt-v4's sensor: the imaging ratio ISO/100 (times the camera's
    /// exposure time, applied by the scene); 1 for other films.
    pub iso_ratio: f32,
    /// pbrt-v4's `whitebalance` temperature in kelvin (0: none): a von Kries
    /// adaptation (Bradford) from that white to D65, applied on output.
    pub white_balance: f32,
    /// True for pbrt-v4's `rgb` film (and `gbuffer`/`spectral`, read as `rgb`).
    pub pbrt_v4: bool,
}

const RESOLUTION: [IntParam; 2] = [
    IntParam::new("xresolution", 640, "width in pixels"),
    IntParam::new("yresolution", 480, "height in pixels"),
];
const V4_RESOLUTION: [IntParam; 2] = [
    IntParam::new("xresolution", 1280, "width in pixels (pbrt-v4 default)"),
    IntParam::new("yresolution", 720, "height in pixels (pbrt-v4 default)"),
];
const SENSOR: StrParam = StrParam::new(
    "sensor",
    "cie1931",
    "only cie1931 (others: warning, cie1931)",
);
const ISO: FloatParam = FloatParam::new("iso", 100.0, "imaging ratio = exposure time x iso / 100");
const WHITEBALANCE: FloatParam = FloatParam::new(
    "whitebalance",
    0.0,
    "kelvin; 0: no white balance (Bradford von Kries to D65 otherwise)",
);
const MAXCOMPONENTVALUE: FloatParam = FloatParam::new(
    "maxcomponentvalue",
    f32::INFINITY,
    "clamp each sample's largest component",
);
const SAVEFP16: BoolParam =
    BoolParam::new("savefp16", true, "accepted; EXR output is 32-bit float");
const CROPWINDOW: ParamDoc = ParamDoc::derived(
    "cropwindow",
    "float[4]",
    "0 1 0 1 (the whole film)",
    "x0 x1 y0 y1 in NDC",
);
const FILENAME: StrParam = StrParam::new("filename", "pbrt.exr", "output file");
const SCALE: FloatParam = FloatParam::new("scale", 1.0, "output scale (pbrt-v3)");
const MAXSAMPLELUMINANCE: FloatParam = FloatParam::new(
    "maxsampleluminance",
    f32::INFINITY,
    "clamp sample luminance (pbrt-v3)",
);
const DIAGONAL: FloatParam = FloatParam::new(
    "diagonal",
    35.0,
    "accepted, unused (pbrt-v3 realistic camera)",
);
const WRITEFREQUENCY: IntParam = IntParam::new("writefrequency", -1, "accepted, unused (pbrt-v1)");
const PREMULTIPLYALPHA: BoolParam =
    BoolParam::new("premultiplyalpha", true, "accepted, unused (pbrt-v1)");

impl Default for FilmSettings {
    /// The declared defaults.
    fn default() -> Self {
        FilmSettings {
            resolution: RESOLUTION.map(|p| p.default as u32),
            crop_window: [0.0, 1.0, 0.0, 1.0],
            filename: FILENAME.default.into(),
            scale: SCALE.default,
            max_sample_luminance: MAXSAMPLELUMINANCE.default,
            max_component_value: MAXCOMPONENTVALUE.default,
            iso_ratio: 1.0,
            white_balance: WHITEBALANCE.default,
            pbrt_v4: false,
        }
    }
}

static FILM_INFOS: &[ComponentInfo] = &[IMAGE_FILM, RGB_FILM];

const IMAGE_FILM: ComponentInfo = ComponentInfo {
    name: "image",
    doc: "float RGB film with filter-weighted splatting; output by extension: .exr (linear float) or .png (sRGB 8-bit)",
    params: &[
        RESOLUTION[0].decl(),
        RESOLUTION[1].decl(),
        CROPWINDOW,
        FILENAME.decl(),
        SCALE.decl(),
        MAXSAMPLELUMINANCE.decl(),
        DIAGONAL.decl(),
        WRITEFREQUENCY.decl(),
        PREMULTIPLYALPHA.decl(),
    ],
};

const RGB_FILM: ComponentInfo = ComponentInfo {
    name: "rgb",
    doc: "pbrt-v4's RGB film (also gbuffer, spectral: read as rgb with a warning): the image film's parameters (pbrt-v4's resolution) and these",
    params: &[
        V4_RESOLUTION[0].decl(),
        V4_RESOLUTION[1].decl(),
        CROPWINDOW,
        FILENAME.decl(),
        SCALE.decl(),
        MAXSAMPLELUMINANCE.decl(),
        DIAGONAL.decl(),
        WRITEFREQUENCY.decl(),
        PREMULTIPLYALPHA.decl(),
        SENSOR.decl(),
        ISO.decl(),
        WHITEBALANCE.decl(),
        MAXCOMPONENTVALUE.decl(),
        SAVEFP16.decl(),
    ],
};

/// The films nyquist knows, with their parameters.
pub fn film_infos() -> &'static [ComponentInfo] {
    FILM_INFOS
}

impl FilmSettings {
    /// Reads a `Film` directive (`image` film; pbrt-v3's `rgb` and v4's
    /// `rgb`/`gbuffer` are read the same way).
    pub fn from_desc(desc: &NamedDesc) -> Result<Self, RenderError> {
        let p = &desc.params;
        let loc = desc.loc.clone().or_else(|| p.loc.clone());
        if !matches!(
            desc.kind.as_str(),
            "image" | "rgb" | "gbuffer" | "spectral" | ""
        ) {
            return Err(RenderError::scene(
                loc,
                format!(
                    "unknown film \"{}\" (known: image, rgb; gbuffer and spectral are read as rgb)",
                    desc.kind
                ),
            ));
        }
        let pbrt_v4 = matches!(desc.kind.as_str(), "rgb" | "gbuffer" | "spectral");
        let mut s = FilmSettings {
            pbrt_v4,
            ..FilmSettings::default()
        };
        let resolution = if pbrt_v4 { &V4_RESOLUTION } else { &RESOLUTION };
        for (i, decl) in resolution.iter().enumerate() {
            let name = decl.name;
            let v = decl.read(p)?;
            if v <= 0 || v > u32::MAX as i64 {
                return Err(p
                    .error_at(
                        name,
                        format!("Film \"{name}\" must be a positive number of pixels, got {v}"),
                    )
                    .into());
            }
            s.resolution[i] = v as u32;
        }
        if let Some(c) = p.floats(CROPWINDOW.name)? {
            if c.len() != 4 {
                return Err(p
                    .error_at(
                        "cropwindow",
                        format!("\"cropwindow\" needs 4 values, got {}", c.len()),
                    )
                    .into());
            }
            let c = [c[0] as f32, c[1] as f32, c[2] as f32, c[3] as f32];
            s.crop_window =
                check_crop(c).map_err(|m| RenderError::from(p.error_at("cropwindow", m)))?;
        }
        s.filename = FILENAME.read(p)?;
        s.scale = SCALE.read(p)?;
        s.max_sample_luminance = MAXSAMPLELUMINANCE.read(p)?;
        // Accepted and ignored, whatever their type.
        for n in [DIAGONAL.name, WRITEFREQUENCY.name, PREMULTIPLYALPHA.name] {
            p.mark_used(n);
        }
        let info = if s.pbrt_v4 { &RGB_FILM } else { &IMAGE_FILM };
        if s.pbrt_v4 {
            let iso = ISO.read(p)?;
            if !(iso.is_finite() && iso > 0.0) {
                return Err(p
                    .error_at("iso", format!("Film \"iso\" must be positive, got {iso}"))
                    .into());
            }
            s.iso_ratio = iso / 100.0;
            s.white_balance = WHITEBALANCE.read(p)?;
            if s.white_balance != 0.0 && !(1000.0..=40000.0).contains(&s.white_balance) {
                return Err(p
                    .error_at(
                        "whitebalance",
                        format!(
                            "Film \"whitebalance\" must be 0 or a temperature in 1000..=40000 K, got {}",
                            s.white_balance
                        ),
                    )
                    .into());
            }
            s.max_component_value = MAXCOMPONENTVALUE.read(p)?;
            let _ = SAVEFP16.read(p)?;
            let _ = SENSOR.read(p)?;
        }
        let known = info.param_names();
        p.check_all_used(&format!("Film \"{}\"", desc.kind), &known)?;
        Ok(s)
    }
}

/// Checks a crop window: four finite values with `x0 < x1`, `y0 < y1`,
/// clamped into [0, 1] (as pbrt does).
pub fn check_crop(c: [f32; 4]) -> Result<[f32; 4], String> {
    if c.iter().any(|v| !v.is_finite()) {
        return Err(format!("crop window {c:?} has a non-finite value"));
    }
    let c = [
        c[0].min(c[1]).clamp(0.0, 1.0),
        c[0].max(c[1]).clamp(0.0, 1.0),
        c[2].min(c[3]).clamp(0.0, 1.0),
        c[2].max(c[3]).clamp(0.0, 1.0),
    ];
    if c[0] >= c[1] || c[2] >= c[3] {
        return Err(format!("crop window {c:?} is empty"));
    }
    Ok(c)
}

/// Which of the [`FilmLimits`] a resolution exceeds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FilmLimit {
    /// [`FilmLimits::max_axis`].
    MaxAxis,
    /// [`FilmLimits::max_pixels`].
    MaxPixels,
}

impl FilmLimit {
    /// The field that raises it, as a library user writes it.
    pub fn field(&self) -> &'static str {
        match self {
            FilmLimit::MaxAxis => "RenderOptions::limits.max_axis",
            FilmLimit::MaxPixels => "RenderOptions::limits.max_pixels",
        }
    }
}

/// A resolution [`check_resolution`] refuses: what is wrong and, for a
/// limit, which one (so that a front end can name its own way of raising it).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ResolutionError {
    /// What is wrong, without how to raise the limit.
    pub message: String,
    /// The limit exceeded (`None`: an empty resolution).
    pub limit: Option<FilmLimit>,
}

impl std::fmt::Display for ResolutionError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.limit {
            Some(l) => write!(f, "{} (raise {})", self.message, l.field()),
            None => f.write_str(&self.message),
        }
    }
}

/// Checks a resolution against the limits; the error says which limit.
pub fn check_resolution(res: [u32; 2], limits: &FilmLimits) -> Result<(), ResolutionError> {
    let err = |message: String, limit| Err(ResolutionError { message, limit });
    if res[0] == 0 || res[1] == 0 {
        return err(
            format!("film resolution {}x{} is empty", res[0], res[1]),
            None,
        );
    }
    if res[0] > limits.max_axis || res[1] > limits.max_axis {
        return err(
            format!(
                "film resolution {}x{} exceeds the limit of {} pixels per axis",
                res[0], res[1], limits.max_axis
            ),
            Some(FilmLimit::MaxAxis),
        );
    }
    let n = res[0] as u64 * res[1] as u64;
    if n > limits.max_pixels {
        return err(
            format!(
                "film resolution {}x{} = {n} pixels exceeds the limit of {} pixels",
                res[0], res[1], limits.max_pixels
            ),
            Some(FilmLimit::MaxPixels),
        );
    }
    Ok(())
}

/// Accumulated sums of one pixel: Σ w·L (rgb) and Σ w.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FilmPixel {
    /// Σ w · L.
    pub sum: [f32; 3],
    /// Σ w.
    pub weight: f32,
}

impl FilmPixel {
    /// Adds a sample of radiance `l` with filter weight `w`.
    #[inline]
    fn add(&mut self, w: f32, l: Rgb) {
        self.sum[0] += w * l.r;
        self.sum[1] += w * l.g;
        self.sum[2] += w * l.b;
        self.weight += w;
    }
}

/// The whole film: the crop window's pixels.
#[derive(Debug)]
pub struct Film<'f> {
    /// Full resolution.
    pub resolution: [u32; 2],
    /// The pixels being rendered (the crop window).
    pub pixel_bounds: PixelBounds,
    filter: &'f dyn Filter,
    pixels: Vec<FilmPixel>,
}

impl<'f> Film<'f> {
    /// A black film; checks the resolution against `limits` first.
    pub fn new(
        resolution: [u32; 2],
        crop_window: [f32; 4],
        filter: &'f dyn Filter,
        limits: &FilmLimits,
    ) -> Result<Self, String> {
        check_resolution(resolution, limits).map_err(|e| e.to_string())?;
        let crop = check_crop(crop_window)?;
        // In f32, as pbrt computes it (200 * 0.23f rounds to 46 exactly).
        let (rx, ry) = (resolution[0] as f32, resolution[1] as f32);
        let x0 = (rx * crop[0]).ceil() as i32;
        let x1 = ((rx * crop[1]).ceil() as i32).max(x0 + 1);
        let y0 = (ry * crop[2]).ceil() as i32;
        let y1 = ((ry * crop[3]).ceil() as i32).max(y0 + 1);
        let pixel_bounds = PixelBounds {
            min: [x0, y0],
            max: [
                x1.min(resolution[0] as i32).max(x0 + 1),
                y1.min(resolution[1] as i32).max(y0 + 1),
            ],
        };
        Ok(Film {
            resolution,
            pixel_bounds,
            filter,
            pixels: vec![FilmPixel::default(); pixel_bounds.area()],
        })
    }

    /// The filter.
    pub fn filter(&self) -> &'f dyn Filter {
        self.filter
    }

    /// The pixels whose samples can reach the crop window: the crop grown by
    /// the filter radius (pbrt's `GetSampleBounds`).
    pub fn sample_bounds(&self) -> PixelBounds {
        let r = self.filter.radius();
        let b = &self.pixel_bounds;
        PixelBounds {
            min: [
                (b.min[0] as f32 + 0.5 - r[0]).floor() as i32,
                (b.min[1] as f32 + 0.5 - r[1]).floor() as i32,
            ],
            max: [
                (b.max[0] as f32 - 0.5 + r[0]).ceil() as i32,
                (b.max[1] as f32 - 0.5 + r[1]).ceil() as i32,
            ],
        }
    }

    /// A tile for samples taken in the pixels `sample_pixels`: it covers
    /// every film pixel those samples can reach.
    pub fn tile(&self, sample_pixels: PixelBounds) -> FilmTile<'f> {
        let r = self.filter.radius();
        let reach = PixelBounds {
            min: [
                (sample_pixels.min[0] as f32 - 0.5 - r[0]).ceil() as i32,
                (sample_pixels.min[1] as f32 - 0.5 - r[1]).ceil() as i32,
            ],
            max: [
                (sample_pixels.max[0] as f32 - 0.5 + r[0]).floor() as i32 + 1,
                (sample_pixels.max[1] as f32 - 0.5 + r[1]).floor() as i32 + 1,
            ],
        };
        FilmTile::new(reach.intersect(&self.pixel_bounds), self.filter)
    }

    /// Adds a tile's sums (call in a fixed tile order for reproducible images).
    pub fn merge_tile(&mut self, tile: &FilmTile<'_>) {
        let b = tile.bounds;
        let w = self.pixel_bounds.width();
        for y in b.min[1]..b.max[1] {
            for x in b.min[0]..b.max[0] {
                let src =
                    tile.pixels[(y - b.min[1]) as usize * b.width() + (x - b.min[0]) as usize];
                let dst = &mut self.pixels[(y - self.pixel_bounds.min[1]) as usize * w
                    + (x - self.pixel_bounds.min[0]) as usize];
                for c in 0..3 {
                    dst.sum[c] += src.sum[c];
                }
                dst.weight += src.weight;
            }
        }
    }

    /// The accumulated sums of pixel `(x, y)` (absolute raster coordinates).
    pub fn pixel(&self, x: i32, y: i32) -> FilmPixel {
        let b = &self.pixel_bounds;
        self.pixels[(y - b.min[1]) as usize * b.width() + (x - b.min[0]) as usize]
    }

    /// The image of the crop window: `Σ wL / Σ w` per pixel (black where no
    /// sample reached), times `scale`, negative values clamped to 0.
    pub fn image(&self, scale: f32) -> Image {
        let mut img = Image::new(self.pixel_bounds.width(), self.pixel_bounds.height(), false);
        for (dst, src) in img.pixels.iter_mut().zip(&self.pixels) {
            if src.weight != 0.0 {
                let inv = scale / src.weight;
                // Filters with negative lobes (Mitchell, sinc) can make a
                // pixel negative; like pbrt's film, output clamps it to 0.
                *dst = [
                    (src.sum[0] * inv).max(0.0),
                    (src.sum[1] * inv).max(0.0),
                    (src.sum[2] * inv).max(0.0),
                    1.0,
                ];
            } else {
                *dst = [0.0, 0.0, 0.0, 1.0];
            }
        }
        img
    }
}

/// One tile's share of the film.
#[derive(Debug)]
pub struct FilmTile<'f> {
    /// The film pixels this tile covers.
    pub bounds: PixelBounds,
    filter: &'f dyn Filter,
    /// The filter's radius, read once.
    radius: [f32; 2],
    /// [`Filter::is_pixel_box`], read once.
    pixel_box: bool,
    pixels: Vec<FilmPixel>,
    wx: Vec<f32>,
    wy: Vec<f32>,
}

impl<'f> FilmTile<'f> {
    fn new(bounds: PixelBounds, filter: &'f dyn Filter) -> Self {
        let r = filter.radius();
        FilmTile {
            bounds,
            filter,
            radius: r,
            pixel_box: filter.is_pixel_box(),
            pixels: vec![FilmPixel::default(); bounds.area()],
            wx: Vec::with_capacity(2 * r[0].ceil() as usize + 2),
            wy: Vec::with_capacity(2 * r[1].ceil() as usize + 2),
        }
    }

    /// Splats radiance `l` taken at continuous raster position `p`.
    #[inline]
    pub fn add_sample(&mut self, p: [f32; 2], l: Rgb) {
        if self.pixel_box && self.add_inside_pixel(p, l) {
            return;
        }
        self.add_sample_spread(p, l);
    }

    /// [`FilmTile::add_sample`] for any filter: the pixels within its
    /// radius, each with its weight. Out of line, so that the one-pixel
    /// box filter's path inlines into the render loop alone.
    #[inline(never)]
    fn add_sample_spread(&mut self, p: [f32; 2], l: Rgb) {
        let r = self.radius;
        let pd = [p[0] - 0.5, p[1] - 0.5];
        let x0 = ceil_i32(pd[0] - r[0]).max(self.bounds.min[0]);
        let x1 = floor_i32(pd[0] + r[0])
            .saturating_add(1)
            .min(self.bounds.max[0]);
        let y0 = ceil_i32(pd[1] - r[1]).max(self.bounds.min[1]);
        let y1 = floor_i32(pd[1] + r[1])
            .saturating_add(1)
            .min(self.bounds.max[1]);
        if x0 >= x1 || y0 >= y1 {
            return;
        }
        if x1 - x0 == 1 && y1 - y0 == 1 {
            // One pixel (a box filter of radius 1/2): the same sums as below.
            let wgt = self.filter.eval_x(x0 as f32 - pd[0]) * self.filter.eval_y(y0 as f32 - pd[1]);
            if wgt != 0.0 {
                let w = self.bounds.width();
                let i = (y0 - self.bounds.min[1]) as usize * w + (x0 - self.bounds.min[0]) as usize;
                self.pixels[i].add(wgt, l);
            }
            return;
        }
        // The offsets, then their weights in one call per axis.
        self.wx.clear();
        self.wx.extend((x0..x1).map(|x| x as f32 - pd[0]));
        self.filter.eval_x_in_place(&mut self.wx);
        self.wy.clear();
        self.wy.extend((y0..y1).map(|y| y as f32 - pd[1]));
        self.filter.eval_y_in_place(&mut self.wy);
        let w = self.bounds.width();
        let first = (x0 - self.bounds.min[0]) as usize;
        let rows = self.pixels[(y0 - self.bounds.min[1]) as usize * w..]
            .chunks_mut(w)
            .zip(&self.wy);
        for (row, &fy) in rows {
            if fy == 0.0 {
                continue;
            }
            for (pixel, &fx) in row[first..first + self.wx.len()].iter_mut().zip(&self.wx) {
                let wgt = fx * fy;
                if wgt == 0.0 {
                    continue;
                }
                pixel.add(wgt, l);
            }
        }
    }
}

impl FilmTile<'_> {
    /// [`FilmTile::add_sample`] for a box filter of radius ½ and a sample
    /// with 1 ≤ x, y < 2²² not on a pixel edge (else false, and nothing
    /// done): then `x - ½` is exact, so the general splat's range is
    /// `⌈x - 1⌉ = ⌊x⌋` to `⌊x⌋ + 1` (the same for y), one pixel, of weight
    /// 1 (its centre is less than ½ away); it is added if the tile holds it.
    #[inline]
    fn add_inside_pixel(&mut self, p: [f32; 2], l: Rgb) -> bool {
        const LIMIT: f32 = (1 << 22) as f32;
        let [x, y] = p;
        if !((1.0..LIMIT).contains(&x) && (1.0..LIMIT).contains(&y)) {
            return false;
        }
        // Truncation is the floor for positive values.
        let (px, py) = (x as i32, y as i32);
        if px as f32 == x || py as f32 == y {
            return false;
        }
        let b = &self.bounds;
        if (b.min[0]..b.max[0]).contains(&px) && (b.min[1]..b.max[1]).contains(&py) {
            let i = (py - b.min[1]) as usize * b.width() + (px - b.min[0]) as usize;
            self.pixels[i].add(1.0, l);
        }
        true
    }
}

/// `x.ceil() as i32` (saturating; NaN gives 0) without a call to libm's `ceilf`.
#[inline]
fn ceil_i32(x: f32) -> i32 {
    let t = x as i32;
    if (t as f32) < x {
        t.saturating_add(1)
    } else {
        t
    }
}

/// `x.floor() as i32` (saturating; NaN gives 0) without a call to libm's `floorf`.
#[inline]
fn floor_i32(x: f32) -> i32 {
    let t = x as i32;
    if (t as f32) > x {
        t.saturating_sub(1)
    } else {
        t
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inline_floor_and_ceil_match_libm() {
        let mut xs = vec![
            0.0,
            -0.0,
            0.5,
            -0.5,
            1.0,
            -1.0,
            2.5e9,
            -2.5e9,
            f32::MAX,
            f32::MIN,
            f32::INFINITY,
            f32::NEG_INFINITY,
            f32::NAN,
            f32::MIN_POSITIVE,
            8_388_607.5,
            -8_388_607.5,
            16_777_217.0,
        ];
        let mut u = 0x1234_5678u32;
        for _ in 0..10_000 {
            u = u.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
            xs.push((u as i32) as f32 / 65_536.0);
            xs.push(f32::from_bits(u));
        }
        for x in xs {
            assert_eq!(floor_i32(x), x.floor() as i32, "floor {x}");
            assert_eq!(ceil_i32(x), x.ceil() as i32, "ceil {x}");
        }
    }
    use crate::filter::{BoxFilter, MitchellFilter};

    #[test]
    fn crop_window_rounds_as_pbrt() {
        let f = BoxFilter::new([0.5, 0.5]);
        let film = Film::new(
            [200, 200],
            [0.25, 0.75, 0.23, 0.58],
            &f,
            &FilmLimits::default(),
        )
        .unwrap();
        // ceil(50)=50, ceil(150)=150, ceil(46)=46, ceil(116)=116
        assert_eq!(
            film.pixel_bounds,
            PixelBounds {
                min: [50, 46],
                max: [150, 116]
            }
        );
        let film = Film::new([10, 10], [0.21, 0.22, 0.0, 1.0], &f, &FilmLimits::default()).unwrap();
        // ceil(2.1)=3, ceil(2.2)=3 -> at least one pixel.
        assert_eq!(film.pixel_bounds.min[0], 3);
        assert_eq!(film.pixel_bounds.width(), 1);
    }

    #[test]
    fn sample_bounds_grow_by_the_radius() {
        let f = MitchellFilter::new([2.0, 2.0], 1.0 / 3.0, 1.0 / 3.0);
        let film = Film::new([8, 4], [0.0, 1.0, 0.0, 1.0], &f, &FilmLimits::default()).unwrap();
        assert_eq!(
            film.sample_bounds(),
            PixelBounds {
                min: [-2, -2],
                max: [10, 6]
            }
        );
        let b = BoxFilter::new([0.5, 0.5]);
        let film = Film::new([8, 4], [0.0, 1.0, 0.0, 1.0], &b, &FilmLimits::default()).unwrap();
        assert_eq!(film.sample_bounds(), film.pixel_bounds);
    }

    #[test]
    fn absurd_resolutions_are_refused_naming_the_limit() {
        let f = BoxFilter::new([0.5, 0.5]);
        let e = Film::new(
            [100000, 100000],
            [0.0, 1.0, 0.0, 1.0],
            &f,
            &FilmLimits::default(),
        )
        .unwrap_err();
        assert!(e.contains("16384 pixels per axis"), "{e}");
        let small = FilmLimits {
            max_axis: 16384,
            max_pixels: 1 << 20,
        };
        let e = Film::new([2048, 1024], [0.0, 1.0, 0.0, 1.0], &f, &small).unwrap_err();
        assert!(
            e.contains("2097152 pixels exceeds the limit of 1048576 pixels"),
            "{e}"
        );
        assert_eq!(
            check_resolution([16384, 16384], &FilmLimits::default()),
            Ok(())
        );
        let e = check_resolution([16384, 16385], &FilmLimits::default()).unwrap_err();
        assert_eq!(e.limit, Some(FilmLimit::MaxAxis));
        assert_eq!(
            e.to_string(),
            "film resolution 16384x16385 exceeds the limit of 16384 pixels per axis (raise RenderOptions::limits.max_axis)"
        );
        assert_eq!(
            Film::new([0, 10], [0.0, 1.0, 0.0, 1.0], &f, &FilmLimits::default())
                .unwrap_err()
                .to_string(),
            "film resolution 0x10 is empty"
        );
    }

    #[test]
    fn one_sample_per_pixel_through_the_box_filter_reproduces_the_sample() {
        let f = BoxFilter::new([0.5, 0.5]);
        let mut film = Film::new([5, 3], [0.0, 1.0, 0.0, 1.0], &f, &FilmLimits::default()).unwrap();
        let mut tile = film.tile(film.sample_bounds());
        for y in 0..3 {
            for x in 0..5 {
                let v = Rgb::new(x as f32, y as f32, (x * y) as f32 + 0.25);
                // anywhere inside the pixel
                tile.add_sample([x as f32 + 0.3, y as f32 + 0.9], v);
            }
        }
        film.merge_tile(&tile);
        let img = film.image(1.0);
        for y in 0..3 {
            for x in 0..5 {
                let p = img.pixels[y * 5 + x];
                assert_eq!(p[..3], [x as f32, y as f32, (x * y) as f32 + 0.25]);
            }
        }
    }

    #[test]
    fn splat_weights_are_filter_values_and_tiles_merge_to_the_whole() {
        let f = MitchellFilter::new([2.0, 2.0], 1.0 / 3.0, 1.0 / 3.0);
        let mut film = Film::new([6, 6], [0.0, 1.0, 0.0, 1.0], &f, &FilmLimits::default()).unwrap();
        // A sample exactly at the centre of pixel (2, 3).
        let sb = film.sample_bounds();
        let mut t = film.tile(sb);
        t.add_sample([2.5, 3.5], Rgb::splat(2.0));
        film.merge_tile(&t);
        let c = film.pixel(2, 3);
        assert!((c.weight - 64.0 / 81.0).abs() < 1e-6);
        assert!((c.sum[0] - 2.0 * 64.0 / 81.0).abs() < 1e-6);
        // One pixel over: k(0) k(1) with k(1) = 1/18 at radius 2 (offset 1 -> t = 1).
        let n = film.pixel(3, 3);
        assert!((n.weight - (8.0 / 9.0) * (1.0 / 18.0)).abs() < 1e-6);
        // Two pixels over: zero weight.
        assert_eq!(film.pixel(4, 3).weight, 0.0);
        // A tile of sample pixels near the corner covers the reach of its samples.
        let t = film.tile(PixelBounds {
            min: [0, 0],
            max: [2, 2],
        });
        assert_eq!(
            t.bounds,
            PixelBounds {
                min: [0, 0],
                max: [4, 4]
            }
        );
    }

    /// The splat written out pixel by pixel, one filter call per factor:
    /// the definition [`FilmTile::add_sample`] must match to the bit.
    fn splat_by_definition(tile: &mut FilmTile, p: [f32; 2], l: Rgb) {
        let r = tile.filter.radius();
        let pd = [p[0] - 0.5, p[1] - 0.5];
        let b = tile.bounds;
        let x0 = ceil_i32(pd[0] - r[0]).max(b.min[0]);
        let x1 = (floor_i32(pd[0] + r[0]) + 1).min(b.max[0]);
        let y0 = ceil_i32(pd[1] - r[1]).max(b.min[1]);
        let y1 = (floor_i32(pd[1] + r[1]) + 1).min(b.max[1]);
        for y in y0..y1 {
            let fy = tile.filter.eval_y(y as f32 - pd[1]);
            if fy == 0.0 {
                continue;
            }
            for x in x0..x1 {
                let wgt = tile.filter.eval_x(x as f32 - pd[0]) * fy;
                if wgt != 0.0 {
                    let i = (y - b.min[1]) as usize * b.width() + (x - b.min[0]) as usize;
                    tile.pixels[i].add(wgt, l);
                }
            }
        }
    }

    #[test]
    fn splats_match_their_definition_to_the_bit() {
        use crate::filter::{GaussianFilter, LanczosSincFilter, TriangleFilter};
        let filters: Vec<Box<dyn Filter>> = vec![
            Box::new(BoxFilter::new([0.5, 0.5])),
            Box::new(BoxFilter::new([1.0, 0.75])),
            Box::new(MitchellFilter::new([2.0, 2.0], 1.0 / 3.0, 1.0 / 3.0)),
            Box::new(MitchellFilter::new([1.5, 2.5], 0.2, 0.4)),
            Box::new(GaussianFilter::new([1.5, 1.5], 2.0)),
            Box::new(TriangleFilter::new([2.0, 1.0])),
            Box::new(LanczosSincFilter::new([4.0, 4.0], 3.0)),
        ];
        let mut u = 0x9e37_79b9u32;
        let mut next = || {
            u = u.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
            (u >> 8) as f32 / (1u32 << 24) as f32
        };
        for f in &filters {
            let film = Film::new(
                [40, 30],
                [0.0, 1.0, 0.0, 1.0],
                f.as_ref(),
                &FilmLimits::default(),
            )
            .unwrap();
            let bounds = PixelBounds {
                min: [8, 4],
                max: [24, 20],
            };
            let (mut fast, mut slow) = (film.tile(bounds), film.tile(bounds));
            for k in 0..20_000 {
                // Sample positions inside the tile's pixels, every fourth on
                // a pixel corner (as a sampler's first sample often is), some
                // on a horizontal edge only.
                let mut p = [8.0 + 16.0 * next(), 4.0 + 16.0 * next()];
                if k % 4 == 0 {
                    p = [p[0].floor(), p[1].floor()];
                } else if k % 4 == 1 {
                    p[0] = p[0].floor() + 0.5;
                } else if k % 8 == 2 {
                    p[1] = p[1].floor();
                }
                let l = Rgb::new(next(), 2.0 * next() - 0.5, 10.0 * next());
                fast.add_sample(p, l);
                splat_by_definition(&mut slow, p, l);
            }
            // Beside and far from the tile, near zero and at the limits of
            // the pixel-box shortcut (`FilmTile::add_inside_pixel`).
            for k in 0..4_000 {
                let mut p = [-2.0 + 36.0 * next(), -2.0 + 26.0 * next()];
                if k % 3 == 0 {
                    p[k % 2] = [
                        0.0, 1e-30, 0.3, 0.75, 1.0, 1.5, 4194303.5, 4194304.0, 5e6, -0.5,
                    ][k / 3 % 10];
                }
                let l = Rgb::new(next(), next(), next());
                fast.add_sample(p, l);
                splat_by_definition(&mut slow, p, l);
            }
            for (a, b) in fast.pixels.iter().zip(&slow.pixels) {
                assert_eq!(a.weight.to_bits(), b.weight.to_bits(), "{}", f.name());
                for c in 0..3 {
                    assert_eq!(a.sum[c].to_bits(), b.sum[c].to_bits(), "{}", f.name());
                }
            }
        }
    }
}
