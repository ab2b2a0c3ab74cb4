//! Textures: float and spectrum (RGB) valued functions on surfaces.
//!
//! | name | what |
//! |---|---|
//! | `constant` | `value` |
//! | `checkerboard` | 2D (`dimension` 2, with a 2D mapping) or 3D (`dimension` 3, texture-space point) checks of `tex1`/`tex2`; `aamode` `none` or `closedform` (pbrt's box-filtered closed form over the pixel footprint from ray differentials) |
//! | `imagemap` | an EXR or PNG image; `filter` point, bilinear, trilinear (MIP map) or ewa (elliptically weighted average, `maxanisotropy`); `wrap` repeat/black/clamp, `scale`, `invert`, `gamma` (PNG: sRGB decoding by default) |
//! | `scale` | `tex1 * tex2`, or pbrt-v4's `tex * scale` (a float texture) |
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
use nyquist_scene::info::{ComponentInfo, FloatParam, IntParam, ParamDoc, StrParam};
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

/// The 2D mapping parameters (read by [`TextureMapping2D::from_params`]).
pub(crate) mod mapping_params {
    use nyquist_scene::info::{FloatParam, PointParam, StrParam};

    pub const MAPPING: StrParam =
        StrParam::new("mapping", "uv", "uv, spherical, cylindrical or planar");
    pub const USCALE: FloatParam =
        FloatParam::new("uscale", 1.0, "uv mapping: s = uscale u + udelta");
    pub const VSCALE: FloatParam =
        FloatParam::new("vscale", 1.0, "uv mapping: t = vscale v + vdelta");
    pub const UDELTA: FloatParam =
        FloatParam::new("udelta", 0.0, "offset of s (uv and planar mappings)");
    pub const VDELTA: FloatParam =
        FloatParam::new("vdelta", 0.0, "offset of t (uv and planar mappings)");
    pub const V1: PointParam =
        PointParam::new("v1", [1.0, 0.0, 0.0], "planar mapping: s axis").listed_as("vector");
    pub const V2: PointParam =
        PointParam::new("v2", [0.0, 1.0, 0.0], "planar mapping: t axis").listed_as("vector");
}

use mapping_params::{MAPPING, UDELTA, USCALE, V1, V2, VDELTA, VSCALE};

const MAPPING_PARAMS: [ParamDoc; 7] = [
    MAPPING.decl(),
    USCALE.decl(),
    VSCALE.decl(),
    UDELTA.decl(),
    VDELTA.decl(),
    V1.decl(),
    V2.decl(),
];

/// A float/rgb texture parameter (its default is a float, grey for rgb).
const fn tex(name: &'static str, default: f32, doc: &'static str) -> FloatParam {
    FloatParam::new(name, default, doc).listed_as("float/rgb texture")
}

const VALUE: FloatParam = FloatParam::new("value", 1.0, "the value").listed_as("float/rgb");
const DIMENSION: IntParam = IntParam::new("dimension", 2, "2 or 3");
const CHECKER_TEX1: FloatParam = tex("tex1", 1.0, "even checks");
const CHECKER_TEX2: FloatParam = tex("tex2", 0.0, "odd checks");
const AAMODE: StrParam = StrParam::new("aamode", "closedform", "none or closedform (2D)");
const SCALE_TEX1: FloatParam = tex("tex1", 1.0, "first factor");
const SCALE_TEX2: FloatParam = tex("tex2", 1.0, "second factor");
/// pbrt-v4's form of `scale`: either of these given selects it (default 1 each).
const SCALE_TEX: FloatParam = tex("tex", 1.0, "pbrt-v4: the texture");
const SCALE_SCALE: FloatParam =
    FloatParam::new("scale", 1.0, "pbrt-v4: its scale").listed_as("float texture");
const SCALE_TEX_DOC: ParamDoc = ParamDoc::optional(
    "tex",
    "float/rgb texture",
    "pbrt-v4: the texture (1 when only scale is given); given, tex1/tex2 are not read",
);
const SCALE_SCALE_DOC: ParamDoc = ParamDoc::optional(
    "scale",
    "float texture",
    "pbrt-v4: its scale (1 when only tex is given)",
);
const MIX_TEX1: FloatParam = tex("tex1", 0.0, "at amount 0");
const MIX_TEX2: FloatParam = tex("tex2", 1.0, "at amount 1");
const AMOUNT: FloatParam =
    FloatParam::new("amount", 0.5, "blend factor").listed_as("float texture");

static TEXTURE_INFOS: &[ComponentInfo] = &[
    ComponentInfo {
        name: "constant",
        doc: "a constant value",
        params: &[VALUE.decl()],
    },
    ComponentInfo {
        name: "checkerboard",
        doc: "checks of tex1 and tex2 (2D with a mapping, or 3D); aamode none or closedform",
        params: &[
            DIMENSION.decl(),
            CHECKER_TEX1.decl(),
            CHECKER_TEX2.decl(),
            AAMODE.decl(),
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
        doc: "an EXR or PNG image (relative to the scene file), bilinear or trilinear MIP-mapped, plus the 2D mapping parameters",
        params: imagemap::PARAMS,
    },
    ComponentInfo {
        name: "scale",
        doc: "tex1 * tex2 (pbrt-v1-v3), or tex * scale (pbrt-v4)",
        params: &[
            SCALE_TEX1.decl(),
            SCALE_TEX2.decl(),
            SCALE_TEX_DOC,
            SCALE_SCALE_DOC,
        ],
    },
    ComponentInfo {
        name: "mix",
        doc: "(1 - amount) tex1 + amount tex2",
        params: &[MIX_TEX1.decl(), MIX_TEX2.decl(), AMOUNT.decl()],
    },
];

/// The textures nyquist knows, with their parameters (mapping parameters
/// listed once under `checkerboard`).
pub fn texture_infos() -> &'static [ComponentInfo] {
    TEXTURE_INFOS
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

/// As [`spectrum_param`] for pbrt-v4's reflectance-like parameters: a
/// sampled spectrum is a reflectance seen under D65
/// ([`ParamSet::rgb_reflectance`]) rather than pbrt-v3's conversion.
pub fn reflectance_param(
    params: &ParamSet,
    name: &str,
    default: Rgb,
    table: &TextureTable,
) -> Result<SpectrumTexture, RenderError> {
    if params.is_spectrum(name) {
        return Ok(Arc::new(ConstantTexture(
            params.rgb_reflectance(name, default)?,
        )));
    }
    spectrum_param(params, name, default, table)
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

/// A float/rgb texture parameter, read through its declaration (its float
/// default is grey for an rgb texture).
fn tex_param<T: TexValue>(
    params: &ParamSet,
    decl: &FloatParam,
    table: &TextureTable,
) -> Result<Arc<dyn Texture<T>>, RenderError>
where
    TextureTable: Tables<T>,
{
    let (name, default) = (decl.name, T::splat(decl.default));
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
            "constant" => tex_param::<T>(p, &VALUE, self)?,
            // pbrt-v4: "tex" times the float texture "scale".
            "scale" if p.contains(SCALE_TEX.name) || p.contains(SCALE_SCALE.name) => {
                Arc::new(ScaleTexture {
                    tex1: tex_param::<T>(p, &SCALE_TEX, self)?,
                    tex2: Arc::new(scale::FloatAs {
                        tex: tex_param::<f32>(p, &SCALE_SCALE, self)?,
                        _t: std::marker::PhantomData,
                    }),
                })
            }
            "scale" => Arc::new(ScaleTexture {
                tex1: tex_param::<T>(p, &SCALE_TEX1, self)?,
                tex2: tex_param::<T>(p, &SCALE_TEX2, self)?,
            }),
            "mix" => Arc::new(MixTexture {
                tex1: tex_param::<T>(p, &MIX_TEX1, self)?,
                tex2: tex_param::<T>(p, &MIX_TEX2, self)?,
                amount: tex_param::<f32>(p, &AMOUNT, self)?,
            }),
            "checkerboard" => {
                let tex1 = tex_param::<T>(p, &CHECKER_TEX1, self)?;
                let tex2 = tex_param::<T>(p, &CHECKER_TEX2, self)?;
                let dim = DIMENSION.read(p)?;
                match dim {
                    2 => {
                        let aa = match AAMODE.read(p)?.as_str() {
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
                        p.mark_used(AAMODE.name);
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
                        "unknown texture \"{other}\"{} (\"{}\"): using the constant 1",
                        nyquist_scene::suggest::did_you_mean(
                            other,
                            texture_infos().iter().map(|i| i.name)
                        ),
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
