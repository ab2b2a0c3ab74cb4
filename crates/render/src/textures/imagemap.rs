//! Image textures with bilinear and trilinear (MIP-map) lookups.
//!
//! Texture space has (0, 0) at the image's lower-left corner (the image is
//! flipped on load, as pbrt-v3 and v4 do) unless nyquist's `bool flipy` is
//! false: pbrt-v1 (and v2) put t = 0 at the image's *top* row, which the
//! pbrt-v1 reference of `spheres-over-plane` confirms (its line texture
//! only lines up with `flipy false`); a reader of v1/v2 files should add
//! `"bool flipy" false` to their `imagemap` textures. Lookups are bilinear over texel
//! centres at `(s·w − ½, t·h − ½)`. With `trilinear` (or pbrt-v4's
//! `filter "trilinear"`/`"ewa"`) a box-filtered image pyramid is built and
//! the level chosen from the footprint width `2 max(|∂s/∂x|, |∂s/∂y|,
//! |∂t/∂x|, |∂t/∂y|)`, blending the two nearest levels. pbrt's EWA
//! anisotropic filtering (`maxanisotropy`) is not implemented: such lookups
//! are trilinear, a documented simplification.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use nyquist_scene::SourceLoc;
use nyquist_scene::info::{BoolParam, Example, FloatParam, ParamDoc, StrParam};
use nyquist_scene::params::{ParamData, ParamSet};

use super::mapping::TextureMapping2D;
use super::{TexValue, Texture, TextureEvalContext};
use crate::error::RenderError;
use crate::image_io::{read_image, srgb_to_linear};

/// What a lookup outside [0, 1]² returns.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum WrapMode {
    /// Tile the image.
    Repeat,
    /// Black outside.
    Black,
    /// The nearest edge texel.
    Clamp,
}

/// An RGB image pyramid: level 0 is the image (bottom row first), each
/// further level halves the size (rounding down, at least 1) by 2×2 box
/// filtering.
#[derive(Debug)]
pub struct MipMap {
    levels: Vec<(usize, usize, Vec<[f32; 3]>)>,
}

impl MipMap {
    /// The pyramid of an image given bottom row first; with `pyramid`
    /// false only level 0 is kept.
    pub fn new(width: usize, height: usize, texels: Vec<[f32; 3]>, pyramid: bool) -> Self {
        let mut levels = vec![(width, height, texels)];
        if !pyramid {
            return MipMap { levels };
        }
        loop {
            let (w, h, prev) = levels.last().expect("non-empty");
            if *w == 1 && *h == 1 {
                break;
            }
            let (nw, nh) = ((*w / 2).max(1), (*h / 2).max(1));
            let mut next = vec![[0.0f32; 3]; nw * nh];
            for y in 0..nh {
                for x in 0..nw {
                    let mut acc = [0.0f32; 3];
                    for (dx, dy) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
                        let sx = (2 * x + dx).min(w - 1);
                        let sy = (2 * y + dy).min(h - 1);
                        let t = prev[sy * w + sx];
                        for c in 0..3 {
                            acc[c] += 0.25 * t[c];
                        }
                    }
                    next[y * nw + x] = acc;
                }
            }
            levels.push((nw, nh, next));
        }
        MipMap { levels }
    }

    /// Number of levels.
    pub fn levels(&self) -> usize {
        self.levels.len()
    }

    /// Size of level 0.
    pub fn size(&self) -> (usize, usize) {
        (self.levels[0].0, self.levels[0].1)
    }

    fn texel(&self, level: usize, x: i64, y: i64, wrap: WrapMode) -> [f32; 3] {
        let (w, h, data) = &self.levels[level];
        let (w, h) = (*w as i64, *h as i64);
        let (x, y) = match wrap {
            WrapMode::Repeat => (x.rem_euclid(w), y.rem_euclid(h)),
            WrapMode::Clamp => (x.clamp(0, w - 1), y.clamp(0, h - 1)),
            WrapMode::Black => {
                if x < 0 || y < 0 || x >= w || y >= h {
                    return [0.0; 3];
                }
                (x, y)
            }
        };
        data[(y * w + x) as usize]
    }

    /// Bilinear lookup at (s, t) in level `level`.
    pub fn bilinear(&self, level: usize, st: [f32; 2], wrap: WrapMode) -> [f32; 3] {
        let (w, h, _) = &self.levels[level];
        let x = st[0] * *w as f32 - 0.5;
        let y = st[1] * *h as f32 - 0.5;
        if !(x.is_finite() && y.is_finite()) {
            return [0.0; 3];
        }
        let (x0, y0) = (x.floor(), y.floor());
        let (dx, dy) = (x - x0, y - y0);
        let (ix, iy) = (x0 as i64, y0 as i64);
        let a = self.texel(level, ix, iy, wrap);
        let b = self.texel(level, ix + 1, iy, wrap);
        let c = self.texel(level, ix, iy + 1, wrap);
        let d = self.texel(level, ix + 1, iy + 1, wrap);
        let mut out = [0.0; 3];
        for k in 0..3 {
            out[k] = (1.0 - dx) * (1.0 - dy) * a[k]
                + dx * (1.0 - dy) * b[k]
                + (1.0 - dx) * dy * c[k]
                + dx * dy * d[k];
        }
        out
    }

    /// Trilinear lookup for a footprint of `width` in texture space.
    pub fn trilinear(&self, st: [f32; 2], width: f32, wrap: WrapMode) -> [f32; 3] {
        let n = self.levels.len();
        if n == 1 || width.is_nan() || width <= 0.0 {
            return self.bilinear(0, st, wrap);
        }
        // Level 0 has texels of size 1/max(w,h); level l of 2^l times that.
        let (w, h) = self.size();
        let level = (width * w.max(h) as f32).max(1e-8).log2();
        if level <= 0.0 {
            return self.bilinear(0, st, wrap);
        }
        if level >= (n - 1) as f32 {
            return self.bilinear(n - 1, st, wrap);
        }
        let l0 = level.floor() as usize;
        let d = level - l0 as f32;
        let a = self.bilinear(l0, st, wrap);
        let b = self.bilinear(l0 + 1, st, wrap);
        [
            (1.0 - d) * a[0] + d * b[0],
            (1.0 - d) * a[1] + d * b[1],
            (1.0 - d) * a[2] + d * b[2],
        ]
    }
}

/// An image texture.
#[derive(Debug)]
pub struct ImageTexture<T> {
    /// (s, t) mapping.
    pub mapping: TextureMapping2D,
    /// The texels (already scaled, gamma-decoded and inverted).
    pub mipmap: Arc<MipMap>,
    /// Wrap mode.
    pub wrap: WrapMode,
    /// Trilinear (MIP-mapped) instead of bilinear lookups.
    pub trilinear: bool,
    _t: std::marker::PhantomData<fn() -> T>,
}

impl<T: TexValue> Texture<T> for ImageTexture<T> {
    fn evaluate(&self, ctx: &TextureEvalContext) -> T {
        let c = self.mapping.map(ctx);
        let rgb = if self.trilinear {
            let width = 2.0
                * c.dstdx[0]
                    .abs()
                    .max(c.dstdx[1].abs())
                    .max(c.dstdy[0].abs())
                    .max(c.dstdy[1].abs());
            self.mipmap.trilinear(c.st, width, self.wrap)
        } else {
            self.mipmap.bilinear(0, c.st, self.wrap)
        };
        T::from_rgb(rgb)
    }
}

/// How stored values become linear ones.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Encoding {
    Linear,
    Srgb,
    Gamma(f32),
}

fn encoding_key(e: Encoding) -> String {
    match e {
        Encoding::Linear => "linear".into(),
        Encoding::Srgb => "srgb".into(),
        Encoding::Gamma(g) => format!("gamma {g}"),
    }
}

fn is_png(path: &Path) -> bool {
    path.extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("png"))
}

const FILENAME: ParamDoc = ParamDoc::required(
    "filename",
    "string",
    Example::File("docs/checkerboard-jittered-1spp.png"),
    "the image",
);
const WRAP: StrParam = StrParam::new("wrap", "repeat", "repeat, black or clamp");
const SCALE: FloatParam = FloatParam::new("scale", 1.0, "factor on the texel values");
const FLIPY: BoolParam = BoolParam::new(
    "flipy",
    true,
    "nyquist: flip the image on load (pbrt-v3/v4); false for pbrt-v1/v2 files",
);
const INVERT: BoolParam = BoolParam::new("invert", false, "1 - value (after scale)");
const GAMMA: ParamDoc = ParamDoc::derived(
    "gamma",
    "bool/float",
    "true for PNG",
    "bool: decode sRGB; float (pbrt-v1): value^gamma",
);
const ENCODING: ParamDoc = ParamDoc::derived(
    "encoding",
    "string",
    "sRGB for PNG",
    "pbrt-v4: sRGB, linear or \"gamma g\"",
);
const TRILINEAR: BoolParam = BoolParam::new(
    "trilinear",
    false,
    "MIP-mapped trilinear lookups (else bilinear)",
);
const MAXANISOTROPY: FloatParam = FloatParam::new(
    "maxanisotropy",
    8.0,
    "accepted; EWA is not implemented (trilinear is used)",
);
const FILTER: StrParam = StrParam::new(
    "filter",
    "bilinear",
    "pbrt-v4: point, bilinear, trilinear or ewa (ewa is treated as trilinear)",
);

/// The `imagemap` texture's own parameters (the 2D mapping's come on top).
pub(super) static PARAMS: &[ParamDoc] = &[
    FILENAME,
    WRAP.decl(),
    SCALE.decl(),
    FLIPY.decl(),
    INVERT.decl(),
    GAMMA,
    ENCODING,
    TRILINEAR.decl(),
    MAXANISOTROPY.decl(),
    FILTER.decl(),
];

pub(super) fn create<T: TexValue>(
    p: &ParamSet,
    mapping: TextureMapping2D,
    cache: &mut HashMap<(PathBuf, String), Arc<MipMap>>,
    warnings: &mut Vec<String>,
    loc: &Option<SourceLoc>,
) -> Result<ImageTexture<T>, RenderError> {
    let path = p.filename(FILENAME.name)?.ok_or_else(|| {
        RenderError::from(p.error_at(FILENAME.name, "imagemap needs a \"string filename\""))
    })?;
    let wrap = match WRAP.read(p)?.as_str() {
        "repeat" => WrapMode::Repeat,
        "black" => WrapMode::Black,
        "clamp" => WrapMode::Clamp,
        other => {
            return Err(p
                .error_at(
                    "wrap",
                    format!("unknown wrap mode \"{other}\" (repeat, black, clamp)"),
                )
                .into());
        }
    };
    let scale = SCALE.read(p)?;
    let flip = FLIPY.read(p)?;
    let invert = INVERT.read(p)?;
    let mut trilinear = TRILINEAR.read(p)?;
    let _ = MAXANISOTROPY.read(p)?;
    match FILTER.read(p)?.as_str() {
        "point" | "bilinear" => {}
        "trilinear" => trilinear = true,
        "ewa" | "EWA" => trilinear = true,
        other => {
            return Err(p
                .error_at("filter", format!("unknown image filter \"{other}\""))
                .into());
        }
    }
    // pbrt-v3: bool gamma (default true for PNG/TGA); pbrt-v1: float gamma;
    // pbrt-v4: string encoding.
    let mut encoding = if is_png(&path) {
        Encoding::Srgb
    } else {
        Encoding::Linear
    };
    if let Some(g) = p
        .iter()
        .find(|q| q.name == GAMMA.name)
        .map(|q| q.data.clone())
    {
        encoding = match g {
            ParamData::Bool(_) => {
                if p.bool(GAMMA.name, false)? {
                    Encoding::Srgb
                } else {
                    Encoding::Linear
                }
            }
            ParamData::Float(_) => {
                let g = p.float(GAMMA.name, 1.0)?;
                if g == 1.0 {
                    Encoding::Linear
                } else {
                    Encoding::Gamma(g)
                }
            }
            _ => {
                return Err(p
                    .error_at("gamma", "\"gamma\" must be a bool or a float")
                    .into());
            }
        };
    }
    if p.contains(ENCODING.name) {
        let e = p.string(ENCODING.name, "")?;
        encoding = match e.as_str() {
            "sRGB" | "srgb" => Encoding::Srgb,
            "linear" => Encoding::Linear,
            s if s.starts_with("gamma ") => match s[6..].trim().parse::<f32>() {
                Ok(g) => Encoding::Gamma(g),
                Err(_) => {
                    return Err(p
                        .error_at("encoding", format!("bad encoding \"{s}\""))
                        .into());
                }
            },
            s => {
                return Err(p
                    .error_at("encoding", format!("unknown encoding \"{s}\""))
                    .into());
            }
        };
    }
    let key = (
        path.clone(),
        format!("{} {scale} {invert} {trilinear}", encoding_key(encoding)),
    );
    let mipmap = if let Some(m) = cache.get(&key) {
        m.clone()
    } else {
        let img = read_image(&path).map_err(|e| match loc {
            Some(l) => RenderError::scene(Some(l.clone()), format!("imagemap: {e}")),
            None => e,
        })?;
        let (w, h) = (img.width, img.height);
        let mut texels = Vec::with_capacity(w * h);
        // Texture row 0 is the image's bottom row (flipy, pbrt-v3) or top row (pbrt-v1/v2).
        for i in 0..h {
            let y = if flip { h - 1 - i } else { i };
            for x in 0..w {
                let px = img.get(x, y);
                let mut t = [0.0f32; 3];
                for c in 0..3 {
                    let v = match encoding {
                        Encoding::Linear => px[c],
                        Encoding::Srgb => srgb_to_linear(px[c]),
                        Encoding::Gamma(g) => px[c].max(0.0).powf(g),
                    };
                    let v = v * scale;
                    t[c] = if invert { (1.0 - v).max(0.0) } else { v };
                }
                texels.push(t);
            }
        }
        let m = Arc::new(MipMap::new(w, h, texels, trilinear));
        cache.insert(key, m.clone());
        m
    };
    let _ = warnings;
    Ok(ImageTexture {
        mapping,
        mipmap,
        wrap,
        trilinear,
        _t: std::marker::PhantomData,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn two_by_two() -> MipMap {
        // bottom row: 0, 1 ; top row: 2, 3 (single channel replicated)
        let t = vec![[0.0; 3], [1.0; 3], [2.0; 3], [3.0; 3]];
        MipMap::new(2, 2, t, true)
    }

    #[test]
    fn bilinear_hits_texel_centres_and_interpolates() {
        let m = two_by_two();
        assert_eq!(m.bilinear(0, [0.25, 0.25], WrapMode::Clamp)[0], 0.0);
        assert_eq!(m.bilinear(0, [0.75, 0.25], WrapMode::Clamp)[0], 1.0);
        assert_eq!(m.bilinear(0, [0.25, 0.75], WrapMode::Clamp)[0], 2.0);
        assert_eq!(m.bilinear(0, [0.5, 0.5], WrapMode::Clamp)[0], 1.5);
        // Repeat wraps: s = 1.25 is s = 0.25.
        assert_eq!(m.bilinear(0, [1.25, 0.25], WrapMode::Repeat)[0], 0.0);
        // Black outside; half-way into the border at the edge.
        assert_eq!(m.bilinear(0, [-0.5, 0.25], WrapMode::Black)[0], 0.0);
        assert_eq!(m.bilinear(0, [0.0, 0.25], WrapMode::Black)[0], 0.0);
        assert_eq!(m.bilinear(0, [1.0, 0.25], WrapMode::Black)[0], 0.5);
        assert_eq!(m.bilinear(0, [1.0, 0.25], WrapMode::Clamp)[0], 1.0);
    }

    #[test]
    fn pyramid_levels_average() {
        let m = two_by_two();
        assert_eq!(m.levels(), 2);
        assert_eq!(m.bilinear(1, [0.3, 0.9], WrapMode::Repeat)[0], 1.5);
        // A footprint of the whole texture selects the top level.
        assert_eq!(m.trilinear([0.25, 0.25], 1.0, WrapMode::Repeat)[0], 1.5);
        // A tiny one, level 0.
        assert_eq!(m.trilinear([0.25, 0.25], 1e-4, WrapMode::Repeat)[0], 0.0);
    }

    #[test]
    fn loads_the_shared_lines_texture_exr_and_png() {
        let shared = std::env::var("NYQUIST_SHARED").unwrap_or_else(|_| {
            concat!(env!("CARGO_MANIFEST_DIR"), "/../../../shared").to_string()
        });
        let exr = Path::new(&shared).join("scenes/spheres/pbrt-v1/textures/lines.exr");
        let png = Path::new(&shared).join("scenes/spheres/pbrt-v3/textures/lines.png");
        for f in [&exr, &png] {
            assert!(
                f.exists(),
                "{} is missing: put the shared folder beside the clone or set NYQUIST_SHARED",
                f.display()
            );
        }
        let a = read_image(&exr).unwrap();
        let b = read_image(&png).unwrap();
        assert!(a.width > 0 && b.width > 0);
        // Both are mostly white with dark lines: the mean is between 0 and 1.
        let m = a.block_mean(0, 0, a.width, a.height);
        assert!(m[0] > 0.05 && m[0] < 1.0, "{m:?}");
    }
}
