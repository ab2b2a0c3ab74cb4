//! Textures: float and spectrum (RGB) valued functions on surfaces.
//!
//! | name | what |
//! |---|---|
//! | `constant` | `value` |
//! | `checkerboard` | 2D (`dimension` 2, with a 2D mapping) or 3D (`dimension` 3, texture-space point) checks of `tex1`/`tex2`; `aamode` `none` or `closedform` (pbrt's box-filtered closed form over the pixel footprint from ray differentials) |
//! | `imagemap` | an EXR or PNG image; `filter` point, bilinear, trilinear (MIP map) or ewa (elliptically weighted average, `maxanisotropy`); `wrap` repeat/black/clamp, `scale`, `invert`, `gamma` (PNG: sRGB decoding by default) |
//! | `scale` | `tex1 * tex2` |
//! | `mix` | `(1 - amount) tex1 + amount tex2` |
//!
//! 2D textures share pbrt's mapping parameters: `mapping` (`uv`, `spherical`,
//! `cylindrical`, `planar`), `uscale`, `vscale`, `udelta`, `vdelta`, `v1`, `v2`.

mod checkerboard;
mod constant;
mod imagemap;
mod mapping;
pub mod mipmap;
mod mix;
mod scale;

pub use checkerboard::{AaMode, Checkerboard2D, Checkerboard3D};
pub use constant::ConstantTexture;
pub use imagemap::{ImageFilter, ImageTexture};
pub use mapping::{TextureMapping2D, TextureMapping3D};
pub use mipmap::{MipMap, WrapMode};
pub use mix::MixTexture;
pub use scale::ScaleTexture;

use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::Arc;

use nyquist_scene::Rgb;
use nyquist_scene::info::{ComponentInfo, ParamDoc};
use nyquist_scene::params::{ParamData, ParamSet};
use nyquist_scene::scene_desc::TextureDesc;

pub use crate::differentials::TextureEvalContext;
use crate::error::{RenderError, warn_at};

/// A value a texture can produce: `f32` or [`Rgb`].
pub trait TexValue: Copy + Send + Sync + std::fmt::Debug + 'static {
    /// `a * s`.
    fn scaled(self, s: f32) -> Self;
    /// `a + b`.
    fn plus(self, b: Self) -> Self;
    /// Component-wise product.
    fn times(self, b: Self) -> Self;
    /// From an image texel (RGB): the texel itself or its luminance.
    fn from_rgb(c: [f32; 3]) -> Self;
    /// The grey value `v`.
    fn splat(v: f32) -> Self;
}

impl TexValue for f32 {
    fn scaled(self, s: f32) -> Self {
        self * s
    }
    fn plus(self, b: Self) -> Self {
        self + b
    }
    fn times(self, b: Self) -> Self {
        self * b
    }
    fn from_rgb(c: [f32; 3]) -> Self {
        Rgb::new(c[0], c[1], c[2]).luminance()
    }
    fn splat(v: f32) -> Self {
        v
    }
}

impl TexValue for Rgb {
    fn scaled(self, s: f32) -> Self {
        self * s
    }
    fn plus(self, b: Self) -> Self {
        self + b
    }
    fn times(self, b: Self) -> Self {
        self * b
    }
    fn from_rgb(c: [f32; 3]) -> Self {
        Rgb::new(c[0], c[1], c[2])
    }
    fn splat(v: f32) -> Self {
        Rgb::splat(v)
    }
}

/// A texture of values `T`.
pub trait Texture<T>: Send + Sync + std::fmt::Debug {
    /// The value at a surface point.
    fn evaluate(&self, ctx: &TextureEvalContext) -> T;
    /// `Some(v)` if the texture is the constant `v` (lets materials skip work).
    fn constant_value(&self) -> Option<T> {
        None
    }
}

/// A float texture.
pub type FloatTexture = Arc<dyn Texture<f32>>;
/// An RGB texture.
pub type SpectrumTexture = Arc<dyn Texture<Rgb>>;

/// The textures declared so far, by name, and loaded images shared between them.
#[derive(Debug, Default)]
pub struct TextureTable {
    /// Float textures by name.
    pub floats: HashMap<String, FloatTexture>,
    /// Spectrum textures by name.
    pub spectra: HashMap<String, SpectrumTexture>,
    images: HashMap<(PathBuf, String), Arc<MipMap>>,
}

const MAPPING_PARAMS: [ParamDoc; 7] = [
    ParamDoc {
        name: "mapping",
        ty: "string",
        default: "uv",
        doc: "uv, spherical, cylindrical or planar",
    },
    ParamDoc {
        name: "uscale",
        ty: "float",
        default: "1",
        doc: "uv mapping: s = uscale u + udelta",
    },
    ParamDoc {
        name: "vscale",
        ty: "float",
        default: "1",
        doc: "uv mapping: t = vscale v + vdelta",
    },
    ParamDoc {
        name: "udelta",
        ty: "float",
        default: "0",
        doc: "offset of s (uv and planar mappings)",
    },
    ParamDoc {
        name: "vdelta",
        ty: "float",
        default: "0",
        doc: "offset of t (uv and planar mappings)",
    },
    ParamDoc {
        name: "v1",
        ty: "vector",
        default: "1 0 0",
        doc: "planar mapping: s axis",
    },
    ParamDoc {
        name: "v2",
        ty: "vector",
        default: "0 1 0",
        doc: "planar mapping: t axis",
    },
];

/// The textures nyquist knows, with their parameters (mapping parameters
/// listed once under `checkerboard`).
pub fn texture_infos() -> &'static [ComponentInfo] {
    &[
        ComponentInfo {
            name: "constant",
            doc: "a constant value",
            params: &[ParamDoc {
                name: "value",
                ty: "float/rgb",
                default: "1",
                doc: "the value",
            }],
        },
        ComponentInfo {
            name: "checkerboard",
            doc: "checks of tex1 and tex2 (2D with a mapping, or 3D); aamode none or closedform",
            params: &[
                ParamDoc {
                    name: "dimension",
                    ty: "integer",
                    default: "2",
                    doc: "2 or 3",
                },
                ParamDoc {
                    name: "tex1",
                    ty: "float/rgb texture",
                    default: "1",
                    doc: "even checks",
                },
                ParamDoc {
                    name: "tex2",
                    ty: "float/rgb texture",
                    default: "0",
                    doc: "odd checks",
                },
                ParamDoc {
                    name: "aamode",
                    ty: "string",
                    default: "closedform",
                    doc: "none or closedform (2D)",
                },
                MAPPING_PARAMS[0],
                MAPPING_PARAMS[1],
                MAPPING_PARAMS[2],
                MAPPING_PARAMS[3],
                MAPPING_PARAMS[4],
                MAPPING_PARAMS[5],
                MAPPING_PARAMS[6],
            ],
        },
        ComponentInfo {
            name: "imagemap",
            doc: "an EXR or PNG image (relative to the scene file): point, bilinear, trilinear or EWA lookups, plus the 2D mapping parameters",
            params: &[
                ParamDoc {
                    name: "filename",
                    ty: "string",
                    default: "",
                    doc: "the image (required)",
                },
                ParamDoc {
                    name: "wrap",
                    ty: "string",
                    default: "repeat",
                    doc: "repeat, black or clamp",
                },
                ParamDoc {
                    name: "scale",
                    ty: "float",
                    default: "1",
                    doc: "factor on the texel values",
                },
                ParamDoc {
                    name: "invert",
                    ty: "bool",
                    default: "false",
                    doc: "1 - value (after scale)",
                },
                ParamDoc {
                    name: "gamma",
                    ty: "bool/float",
                    default: "true for PNG",
                    doc: "bool: decode sRGB; float (pbrt-v1): value^gamma",
                },
                ParamDoc {
                    name: "encoding",
                    ty: "string",
                    default: "sRGB for PNG",
                    doc: "pbrt-v4: sRGB, linear or \"gamma g\"",
                },
                ParamDoc {
                    name: "filter",
                    ty: "string",
                    default: "bilinear",
                    doc: "point, bilinear, trilinear or ewa (the pbrt reader gives pbrt-v1/v2/v3 files ewa, their default)",
                },
                ParamDoc {
                    name: "trilinear",
                    ty: "bool",
                    default: "none",
                    doc: "pbrt-v1/v3 (without filter): true trilinear, false EWA",
                },
                ParamDoc {
                    name: "maxanisotropy",
                    ty: "float",
                    default: "8",
                    doc: "EWA: largest ratio of the footprint's major to minor axis",
                },
            ],
        },
        ComponentInfo {
            name: "scale",
            doc: "tex1 * tex2",
            params: &[
                ParamDoc {
                    name: "tex1",
                    ty: "float/rgb texture",
                    default: "1",
                    doc: "first factor",
                },
                ParamDoc {
                    name: "tex2",
                    ty: "float/rgb texture",
                    default: "1",
                    doc: "second factor",
                },
            ],
        },
        ComponentInfo {
            name: "mix",
            doc: "(1 - amount) tex1 + amount tex2",
            params: &[
                ParamDoc {
                    name: "tex1",
                    ty: "float/rgb texture",
                    default: "0",
                    doc: "at amount 0",
                },
                ParamDoc {
                    name: "tex2",
                    ty: "float/rgb texture",
                    default: "1",
                    doc: "at amount 1",
                },
                ParamDoc {
                    name: "amount",
                    ty: "float texture",
                    default: "0.5",
                    doc: "blend factor",
                },
            ],
        },
    ]
}

/// Reads a float parameter that may be a texture: a texture reference is
/// looked up in `table`, a value becomes a constant texture.
pub fn float_param(
    params: &ParamSet,
    name: &str,
    default: f32,
    table: &TextureTable,
) -> Result<FloatTexture, RenderError> {
    if let Some(t) = params.texture_name(name) {
        return table.floats.get(&t).cloned().ok_or_else(|| {
            params
                .error_at(
                    name,
                    format!("unknown float texture \"{t}\" for parameter \"{name}\""),
                )
                .into()
        });
    }
    Ok(Arc::new(ConstantTexture(params.float(name, default)?)))
}

/// Reads an RGB parameter that may be a texture (a single float is taken as grey).
pub fn spectrum_param(
    params: &ParamSet,
    name: &str,
    default: Rgb,
    table: &TextureTable,
) -> Result<SpectrumTexture, RenderError> {
    if let Some(t) = params.texture_name(name) {
        return table.spectra.get(&t).cloned().ok_or_else(|| {
            params
                .error_at(
                    name,
                    format!("unknown spectrum texture \"{t}\" for parameter \"{name}\""),
                )
                .into()
        });
    }
    if let Some(p) = params.iter().find(|p| p.name == name) {
        if let ParamData::Float(v) = &p.data {
            if v.len() == 1 {
                params.mark_used(name);
                return Ok(Arc::new(ConstantTexture(Rgb::splat(v[0] as f32))));
            }
        }
    }
    Ok(Arc::new(ConstantTexture(params.rgb(name, default)?)))
}

/// Reads a float parameter that may be a texture but must be constant here
/// (e.g. `roughness` of a material used in pbrt-v1 style as a value).
pub fn float_value(params: &ParamSet, name: &str, default: f32) -> Result<f32, RenderError> {
    Ok(params.float(name, default)?)
}

/// Where a 2D texture's parameter table ends: the known names for
/// [`ParamSet::check_all_used`].
fn known_names(kind: &str) -> Vec<&'static str> {
    texture_infos()
        .iter()
        .find(|i| i.name == kind)
        .map(|i| {
            let mut v: Vec<&str> = i.params.iter().map(|p| p.name).collect();
            if kind == "imagemap" {
                v.extend(MAPPING_PARAMS.iter().map(|p| p.name));
            }
            v
        })
        .unwrap_or_default()
}

trait Tables<T: TexValue> {
    fn get(&self, name: &str) -> Option<Arc<dyn Texture<T>>>;
    fn value(params: &ParamSet, name: &str, default: T) -> Result<T, RenderError>;
    const KIND: &'static str;
}

impl Tables<f32> for TextureTable {
    fn get(&self, name: &str) -> Option<Arc<dyn Texture<f32>>> {
        self.floats.get(name).cloned()
    }
    fn value(params: &ParamSet, name: &str, default: f32) -> Result<f32, RenderError> {
        Ok(params.float(name, default)?)
    }
    const KIND: &'static str = "float";
}

impl Tables<Rgb> for TextureTable {
    fn get(&self, name: &str) -> Option<Arc<dyn Texture<Rgb>>> {
        self.spectra.get(name).cloned()
    }
    fn value(params: &ParamSet, name: &str, default: Rgb) -> Result<Rgb, RenderError> {
        if let Some(p) = params.iter().find(|p| p.name == name) {
            if let ParamData::Float(v) = &p.data {
                if v.len() == 1 {
                    params.mark_used(name);
                    return Ok(Rgb::splat(v[0] as f32));
                }
            }
        }
        Ok(params.rgb(name, default)?)
    }
    const KIND: &'static str = "spectrum";
}

fn tex_param<T: TexValue>(
    params: &ParamSet,
    name: &str,
    default: T,
    table: &TextureTable,
) -> Result<Arc<dyn Texture<T>>, RenderError>
where
    TextureTable: Tables<T>,
{
    if let Some(t) = params.texture_name(name) {
        return <TextureTable as Tables<T>>::get(table, &t).ok_or_else(|| {
            params
                .error_at(
                    name,
                    format!(
                        "unknown {} texture \"{t}\" for parameter \"{name}\"",
                        <TextureTable as Tables<T>>::KIND
                    ),
                )
                .into()
        });
    }
    Ok(Arc::new(ConstantTexture(
        <TextureTable as Tables<T>>::value(params, name, default)?,
    )))
}

impl TextureTable {
    /// An empty table.
    pub fn new() -> Self {
        Self::default()
    }

    /// Creates the texture `desc` and adds it under its name (a later
    /// texture of the same name and type replaces the earlier one).
    pub fn add(
        &mut self,
        desc: &TextureDesc,
        warnings: &mut Vec<String>,
    ) -> Result<(), RenderError> {
        match desc.value_type.as_str() {
            "float" => {
                let t = self.create::<f32>(desc, warnings)?;
                self.floats.insert(desc.name.clone(), t);
            }
            "spectrum" | "color" | "rgb" => {
                let t = self.create::<Rgb>(desc, warnings)?;
                self.spectra.insert(desc.name.clone(), t);
            }
            other => {
                return Err(RenderError::scene(
                    desc.desc.loc.clone(),
                    format!(
                        "texture \"{}\": unknown value type \"{other}\" (float or spectrum)",
                        desc.name
                    ),
                ));
            }
        }
        Ok(())
    }

    fn create<T: TexValue>(
        &mut self,
        desc: &TextureDesc,
        warnings: &mut Vec<String>,
    ) -> Result<Arc<dyn Texture<T>>, RenderError>
    where
        TextureTable: Tables<T>,
    {
        let p = &desc.desc.params;
        let loc = desc.desc.loc.clone().or_else(|| p.loc.clone());
        let kind = desc.desc.kind.as_str();
        let tex: Arc<dyn Texture<T>> = match kind {
            "constant" => tex_param::<T>(p, "value", T::splat(1.0), self)?,
            "scale" => Arc::new(ScaleTexture {
                tex1: tex_param::<T>(p, "tex1", T::splat(1.0), self)?,
                tex2: tex_param::<T>(p, "tex2", T::splat(1.0), self)?,
            }),
            "mix" => Arc::new(MixTexture {
                tex1: tex_param::<T>(p, "tex1", T::splat(0.0), self)?,
                tex2: tex_param::<T>(p, "tex2", T::splat(1.0), self)?,
                amount: tex_param::<f32>(p, "amount", 0.5, self)?,
            }),
            "checkerboard" => {
                let tex1 = tex_param::<T>(p, "tex1", T::splat(1.0), self)?;
                let tex2 = tex_param::<T>(p, "tex2", T::splat(0.0), self)?;
                let dim = p.int("dimension", 2)?;
                match dim {
                    2 => {
                        let aa = match p.string("aamode", "closedform")?.as_str() {
                            "none" => AaMode::None,
                            "closedform" => AaMode::ClosedForm,
                            "supersample" => {
                                warnings.push(warn_at(
                                    &loc,
                                    "checkerboard aamode \"supersample\" is not implemented; using \"closedform\"",
                                ));
                                AaMode::ClosedForm
                            }
                            other => {
                                return Err(p
                                    .error_at(
                                        "aamode",
                                        format!("unknown aamode \"{other}\" (none or closedform)"),
                                    )
                                    .into());
                            }
                        };
                        let mapping = TextureMapping2D::from_params(p, &desc.texture_to_world)?;
                        Arc::new(Checkerboard2D {
                            mapping,
                            tex1,
                            tex2,
                            aa,
                        })
                    }
                    3 => {
                        p.mark_used("aamode");
                        Arc::new(Checkerboard3D {
                            mapping: TextureMapping3D::new(&desc.texture_to_world),
                            tex1,
                            tex2,
                        })
                    }
                    _ => {
                        return Err(p
                            .error_at(
                                "dimension",
                                format!("checkerboard \"dimension\" must be 2 or 3, got {dim}"),
                            )
                            .into());
                    }
                }
            }
            "imagemap" => {
                let mapping = TextureMapping2D::from_params(p, &desc.texture_to_world)?;
                let tex = imagemap::create::<T>(p, mapping, &mut self.images, warnings, &loc)?;
                Arc::new(tex)
            }
            other => {
                // pbrt has more (fbm, wrinkled, marble, dots, ...): not here.
                warnings.push(warn_at(
                    &loc,
                    format!(
                        "unknown texture \"{other}\" (\"{}\"): using the constant 1",
                        desc.name
                    ),
                ));
                for n in p.unused() {
                    p.mark_used(n);
                }
                Arc::new(ConstantTexture(T::splat(1.0)))
            }
        };
        let known = known_names(kind);
        let mut known = known;
        if kind == "checkerboard" {
            known.extend(MAPPING_PARAMS.iter().map(|q| q.name));
        }
        p.check_all_used(&format!("Texture \"{kind}\""), &known)?;
        Ok(tex)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;
    use nyquist_scene::Transform;
    use nyquist_scene::scene_desc::NamedDesc;

    pub(crate) fn ctx_uv(u: f32, v: f32) -> TextureEvalContext {
        TextureEvalContext {
            uv: [u, v],
            p: Vec3::new(u, v, 0.0),
            n: Vec3::Z,
            dpdu: Vec3::X,
            dpdv: Vec3::Y,
            ..Default::default()
        }
    }

    fn desc(name: &str, ty: &str, kind: &str, params: ParamSet) -> TextureDesc {
        TextureDesc {
            name: name.into(),
            value_type: ty.into(),
            desc: NamedDesc::new(kind).with_params(params),
            texture_to_world: Transform::IDENTITY,
        }
    }

    #[test]
    fn scale_and_mix_compose_named_textures() {
        let mut t = TextureTable::new();
        let mut w = Vec::new();
        t.add(
            &desc(
                "a",
                "spectrum",
                "constant",
                ParamSet::new().with("value", ParamData::Rgb(vec![[0.5, 1.0, 2.0]])),
            ),
            &mut w,
        )
        .unwrap();
        t.add(
            &desc(
                "s",
                "spectrum",
                "scale",
                ParamSet::new()
                    .with("tex1", ParamData::Texture("a".into()))
                    .with("tex2", ParamData::Rgb(vec![[0.5, 0.5, 0.5]])),
            ),
            &mut w,
        )
        .unwrap();
        let v = t.spectra["s"].evaluate(&ctx_uv(0.0, 0.0));
        assert_eq!(v, Rgb::new(0.25, 0.5, 1.0));
        t.add(
            &desc(
                "m",
                "spectrum",
                "mix",
                ParamSet::new()
                    .with("tex1", ParamData::Texture("a".into()))
                    .with("tex2", ParamData::Rgb(vec![[1.0, 1.0, 1.0]]))
                    .with("amount", ParamData::Float(vec![0.25])),
            ),
            &mut w,
        )
        .unwrap();
        let v = t.spectra["m"].evaluate(&ctx_uv(0.0, 0.0));
        assert!(
            (v.r - 0.625).abs() < 1e-6 && (v.g - 1.0).abs() < 1e-6 && (v.b - 1.75).abs() < 1e-6
        );
        let e = t
            .add(
                &desc(
                    "x",
                    "spectrum",
                    "scale",
                    ParamSet::new().with("tex1", ParamData::Texture("nope".into())),
                ),
                &mut w,
            )
            .unwrap_err();
        assert!(
            e.to_string().contains("unknown spectrum texture \"nope\""),
            "{e}"
        );
        let e = t
            .add(
                &desc(
                    "x",
                    "float",
                    "constant",
                    ParamSet::new().with("valu", ParamData::Float(vec![1.0])),
                ),
                &mut w,
            )
            .unwrap_err();
        assert!(
            e.to_string().contains("unknown parameter \"float valu\""),
            "{e}"
        );
    }
}
