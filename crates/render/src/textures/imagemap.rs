//! Image textures: an EXR or PNG image looked up with one of four filters
//! ([`ImageFilter`]): `point` (the nearest texel), `bilinear`, `trilinear`
//! (MIP-mapped) or `ewa` (pbrt-v1/v3's elliptically weighted average over
//! the MIP pyramid, anisotropic up to `maxanisotropy`); the pyramid and the
//! lookups are in [`super::mipmap`].
//!
//! The filter is `"string filter"` (pbrt-v4's spelling: `point`,
//! `bilinear`, `trilinear`, `ewa`) or else pbrt-v1/v3's `"bool trilinear"`
//! (true: trilinear, false: EWA); with neither the lookup is bilinear
//! (pbrt-v4's default). pbrt-v1, v2 and v3 filter with EWA by default: the
//! pbrt reader adds `"string filter" "ewa"` to their `imagemap` textures
//! that name no filter.
//!
//! Texture space has (0, 0) at the image's lower-left corner (the image is
//! flipped on load, as pbrt-v3 and v4 do) unless nyquist's `bool flipy` is
//! false: pbrt-v1 (and v2) put t = 0 at the image's *top* row, which the
//! pbrt-v1 reference of `spheres-over-plane` confirms (its line texture
//! only lines up with `flipy false`); the reader adds `"bool flipy" false`
//! for v1/v2 files. Bilinear lookups are over texel centres at
//! `(s·w − ½, t·h − ½)`. Trilinear lookups choose the level from the
//! footprint width `2 max(|∂s/∂x|, |∂s/∂y|, |∂t/∂x|, |∂t/∂y|)` (pbrt-v1's
//! and v4's width), blending the two nearest levels.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use nyquist_scene::SourceLoc;
use nyquist_scene::info::{BoolParam, Example, FloatParam, ParamDoc, StrParam};
use nyquist_scene::params::{ParamData, ParamSet};

use super::mapping::TextureMapping2D;
use super::mipmap::{MipMap, WrapMode};
use super::{TexValue, Texture, TextureEvalContext};
use crate::error::RenderError;
use crate::image_io::{read_image, srgb_to_linear};

/// How an image texture filters its lookups.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ImageFilter {
    /// The texel containing the point.
    Point,
    /// Bilinear interpolation of level 0.
    Bilinear,
    /// Trilinear MIP-mapping.
    Trilinear,
    /// EWA over the MIP pyramid, with the largest major/minor axis ratio.
    Ewa {
        /// pbrt's `maxanisotropy`.
        max_anisotropy: f32,
    },
}

impl ImageFilter {
    /// True if the filter needs the MIP pyramid.
    pub fn needs_pyramid(self) -> bool {
        matches!(self, ImageFilter::Trilinear | ImageFilter::Ewa { .. })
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
    /// The lookup filter.
    pub filter: ImageFilter,
    _t: std::marker::PhantomData<fn() -> T>,
}

impl<T: TexValue> Texture<T> for ImageTexture<T> {
    fn evaluate(&self, ctx: &TextureEvalContext) -> T {
        let c = self.mapping.map(ctx);
        let rgb = match self.filter {
            ImageFilter::Point => self.mipmap.nearest(c.st, self.wrap),
            ImageFilter::Bilinear => self.mipmap.bilinear(0, c.st, self.wrap),
            ImageFilter::Trilinear => {
                let width = 2.0
                    * c.dstdx[0]
                        .abs()
                        .max(c.dstdx[1].abs())
                        .max(c.dstdy[0].abs())
                        .max(c.dstdy[1].abs());
                self.mipmap.trilinear(c.st, width, self.wrap)
            }
            ImageFilter::Ewa { max_anisotropy } => {
                self.mipmap
                    .ewa(c.st, c.dstdx, c.dstdy, max_anisotropy, self.wrap)
            }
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
const TRILINEAR: ParamDoc = ParamDoc::optional(
    "trilinear",
    "bool",
    "pbrt-v1/v3 (without filter): true trilinear, false EWA",
);
const MAXANISOTROPY: FloatParam = FloatParam::new(
    "maxanisotropy",
    8.0,
    "EWA: largest ratio of the footprint's major to minor axis",
);
const FILTER: StrParam = StrParam::new(
    "filter",
    "bilinear",
    "point, bilinear, trilinear or ewa (the pbrt reader gives pbrt-v1/v2/v3 files ewa, their default)",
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
    TRILINEAR,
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
    let max_anisotropy = MAXANISOTROPY.read(p)?;
    if !(max_anisotropy.is_finite() && max_anisotropy >= 1.0) {
        return Err(p
            .error_at(
                "maxanisotropy",
                format!("\"maxanisotropy\" must be at least 1, got {max_anisotropy}"),
            )
            .into());
    }
    let filter = if p.contains(FILTER.name) {
        p.mark_used(TRILINEAR.name);
        match FILTER.read(p)?.as_str() {
            "point" => ImageFilter::Point,
            "bilinear" => ImageFilter::Bilinear,
            "trilinear" => ImageFilter::Trilinear,
            "ewa" | "EWA" => ImageFilter::Ewa { max_anisotropy },
            other => {
                return Err(p
                    .error_at(
                        "filter",
                        format!(
                            "unknown image filter \"{other}\" (point, bilinear, trilinear, ewa)"
                        ),
                    )
                    .into());
            }
        }
    } else if p.contains(TRILINEAR.name) {
        if p.bool(TRILINEAR.name, false)? {
            ImageFilter::Trilinear
        } else {
            ImageFilter::Ewa { max_anisotropy }
        }
    } else {
        ImageFilter::Bilinear
    };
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
    // The pyramid depends on the wrap mode (it decides the texels beyond
    // the edges when resampling to powers of two).
    let levels = if filter.needs_pyramid() {
        format!("pyramid {wrap:?}")
    } else {
        "single".to_string()
    };
    let key = (
        path.clone(),
        format!(
            "{} {scale} {invert} {flip} {levels}",
            encoding_key(encoding)
        ),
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
        let m = Arc::new(if filter.needs_pyramid() {
            MipMap::pyramid(w, h, texels, wrap)
        } else {
            MipMap::single(w, h, texels)
        });
        cache.insert(key, m.clone());
        m
    };
    let _ = warnings;
    Ok(ImageTexture {
        mapping,
        mipmap,
        wrap,
        filter,
        _t: std::marker::PhantomData,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn two_by_two() -> MipMap {
        // bottom row: 0, 1 ; top row: 2, 3 (single channel replicated)
        let t = vec![[0.0; 3], [1.0; 3], [2.0; 3], [3.0; 3]];
        MipMap::pyramid(2, 2, t, WrapMode::Clamp)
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
        let shared = nyquist_scene::shared_folder();
        let exr = shared.join("scenes/spheres/pbrt-v1/textures/lines.exr");
        let png = shared.join("scenes/spheres/pbrt-v3/textures/lines.png");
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

    #[test]
    fn the_filter_comes_from_filter_then_trilinear_then_bilinear() {
        use crate::image_io::write_image;
        use nyquist_scene::Transform;
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("t.exr");
        write_image(&crate::image_io::Image::new(3, 5, false), &path).unwrap();
        let file = ParamData::Str(vec![path.to_string_lossy().into_owned()]);
        let make = |extra: &[(&str, ParamData)]| {
            let mut p = ParamSet::new().with("filename", file.clone());
            for (n, d) in extra {
                p = p.with(n, d.clone());
            }
            let mapping = TextureMapping2D::from_params(&p, &Transform::IDENTITY).unwrap();
            let r = create::<f32>(&p, mapping, &mut HashMap::new(), &mut Vec::new(), &None);
            r.map(|t| (t.filter, t.mipmap.levels(), t.mipmap.size()))
        };
        let s = |v: &str| ParamData::Str(vec![v.into()]);
        let b = |v: bool| ParamData::Bool(vec![v]);
        assert_eq!(make(&[]).unwrap(), (ImageFilter::Bilinear, 1, (3, 5)));
        assert_eq!(
            make(&[("filter", s("point"))]).unwrap().0,
            ImageFilter::Point
        );
        assert_eq!(
            make(&[
                ("filter", s("ewa")),
                ("maxanisotropy", ParamData::Float(vec![4.0]))
            ])
            .unwrap(),
            (
                ImageFilter::Ewa {
                    max_anisotropy: 4.0
                },
                4,
                (4, 8)
            )
        );
        assert_eq!(
            make(&[("trilinear", b(true))]).unwrap().0,
            ImageFilter::Trilinear
        );
        // pbrt-v1/v3: trilinear false means EWA (their default).
        assert_eq!(
            make(&[("trilinear", b(false))]).unwrap().0,
            ImageFilter::Ewa {
                max_anisotropy: 8.0
            }
        );
        // filter wins over trilinear.
        assert_eq!(
            make(&[("filter", s("bilinear")), ("trilinear", b(true))])
                .unwrap()
                .0,
            ImageFilter::Bilinear
        );
        let e = make(&[("filter", s("gaussian"))]).unwrap_err().to_string();
        assert!(e.contains("unknown image filter \"gaussian\""), "{e}");
        let e = make(&[
            ("filter", s("ewa")),
            ("maxanisotropy", ParamData::Float(vec![0.5])),
        ])
        .unwrap_err()
        .to_string();
        assert!(e.contains("maxanisotropy"), "{e}");
    }
}
