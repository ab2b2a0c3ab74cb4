//! Light sources, in pbrt's units: a point light's `I` is radiant
//! intensity (W/sr), a spot light's too (with its cone falloff); a distant
//! light's `L` is the radiance of its direction (it delivers irradiance
//! `L cos θ`), an area light's `L` is emitted radiance (on the side of the
//! shape's normal unless `twosided`), an infinite light's `L` (times its
//! map) is the radiance of each direction.
//!
//! | name | parameters |
//! |---|---|
//! | `point` | I, from, scale |
//! | `spot` | I, from, to, coneangle, conedelta, scale |
//! | `distant` | L, from, to, scale |
//! | `infinite` | L, mapname (lat-long image, importance sampled), nsamples, scale |
//! | `area` / `diffuse` (AreaLightSource) | L, nsamples, twosided, scale |
//!
//! A missing `mapname` file gives a warning and a constant `L` (the
//! pbrt-v3 Buddha scene ships without its environment map).

mod diffuse_area;
mod distant;
mod distribution;
mod infinite;
mod infinite_v4;
mod point;
pub mod selection;
mod spot;

pub use diffuse_area::DiffuseAreaLight;
pub use distant::DistantLight;
pub use distribution::{DiscreteDistribution, Distribution1D, Distribution2D};
pub use infinite::InfiniteLight;
pub use infinite_v4::{
    EqualAreaInfiniteLight, equal_area_sphere_to_square, equal_area_square_to_sphere,
};
pub use point::PointLight;
pub use selection::{LightSampler, LightStrategyKind, SPATIAL_MAX_LIGHTS};
pub use spot::SpotLight;

use std::sync::Arc;

use glam::Vec3;
use nyquist_scene::info::{
    BoolParam, ComponentInfo, FloatParam, IntParam, ParamDoc, PointParam, RgbParam, StrParam,
    unknown_component,
};
use nyquist_scene::params::ParamSet;
use nyquist_scene::scene_desc::{LightDesc, NamedDesc};
use nyquist_scene::{Rgb, Shape};

use crate::error::{RenderError, warn_at};

/// Where a shadow ray for a light sample must go.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Visibility {
    /// To a point (with its error bound and normal, zero for point lights).
    Point {
        /// The point.
        p: Vec3,
        /// Its floating-point error bound.
        p_error: Vec3,
        /// Its surface normal (zero if none).
        n: Vec3,
    },
    /// To infinity along `wi`.
    Infinite,
}

/// An incident-light sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LightSample {
    /// Direction towards the light (unit).
    pub wi: Vec3,
    /// Incident radiance along `-wi` (unoccluded).
    pub li: Rgb,
    /// Solid-angle density (1 for delta lights).
    pub pdf: f32,
    /// What the shadow ray must test.
    pub vis: Visibility,
}

/// A light source.
pub trait Light: Send + Sync + std::fmt::Debug {
    /// True for lights described by a delta distribution (point, spot, distant).
    fn is_delta(&self) -> bool;
    /// Samples the light should get per shading point (pbrt's `nsamples`).
    fn n_samples(&self) -> u32 {
        1
    }
    /// Samples incident light at `p` with `u`.
    fn sample_li(&self, p: Vec3, u: [f32; 2]) -> Option<LightSample>;
    /// Solid-angle density of [`Light::sample_li`] producing `wi` at `p`.
    fn pdf_li(&self, p: Vec3, wi: Vec3) -> f32;
    /// Radiance arriving along a ray that escapes the scene in direction `d`
    /// (non-zero for infinite lights only).
    fn le(&self, _d: Vec3) -> Rgb {
        Rgb::BLACK
    }
    /// True for lights at infinity that [`Light::le`] describes.
    fn is_infinite(&self) -> bool {
        false
    }
    /// Emitted radiance leaving a point with normal `n` in direction `w`
    /// (area lights only).
    fn l_emit(&self, _n: Vec3, _w: Vec3) -> Rgb {
        Rgb::BLACK
    }
    /// Total emitted power Φ (pbrt-v3's `Light::Power`); lights at infinity
    /// use the disc of the scene's bounding sphere, of radius `scene_radius`.
    fn power(&self, scene_radius: f32) -> Rgb;
    /// For a [`DiffuseAreaLight`] on a mesh triangle: the triangle, the
    /// emitted radiance and whether it emits on both sides.
    fn emitting_triangle(&self) -> Option<(&nyquist_scene::shapes::Triangle, Rgb, bool)> {
        None
    }
}

const SCALE: RgbParam = RgbParam::new("scale", [1.0; 3], "factor on the emission (pbrt-v3)");
const NSAMPLES: IntParam = IntParam::new(
    "nsamples",
    1,
    "shadow samples per shading point (also `samples`)",
);
/// pbrt-v1/v2's name of `nsamples`.
const SAMPLES: &str = "samples";
const I: RgbParam = RgbParam::new("I", [1.0; 3], "radiant intensity");
const FROM: PointParam = PointParam::new("from", [0.0; 3], "position");
const TO: PointParam = PointParam::new("to", [0.0, 0.0, 1.0], "point on the axis");
const CONEANGLE: FloatParam = FloatParam::new("coneangle", 30.0, "half-angle of the cone, degrees");
const CONEDELTA: FloatParam = FloatParam::new("conedelta", 5.0, "width of the falloff, degrees");
const L: RgbParam = RgbParam::new("L", [1.0; 3], "radiance");
const MAPNAME: ParamDoc = ParamDoc::optional(
    "mapname",
    "string",
    "EXR/PNG lat-long map; missing file: warning, constant L",
);
const POWER: ParamDoc = ParamDoc::optional(
    "power",
    "float",
    "pbrt-v4: scale the light to emit this power",
);
const FALLOFF: StrParam = StrParam::new(
    "falloff",
    "delta4",
    "nyquist: delta4 (pbrt-v3) or smoothstep (pbrt-v4; the reader sets it for pbrt-v4 files)",
);
const ILLUMINANCE: ParamDoc = ParamDoc::optional(
    "illuminance",
    "float",
    "pbrt-v4: scale L to this irradiance at normal incidence",
);
const INFINITE_ILLUMINANCE: ParamDoc =
    ParamDoc::optional("illuminance", "float", "pbrt-v4: accepted, no effect");
const INFINITE_FILENAME: ParamDoc = ParamDoc::optional(
    "filename",
    "string",
    "pbrt-v4: square equal-area octahedral EXR/PNG map (importance sampled)",
);
const PORTAL: ParamDoc = ParamDoc::optional(
    "portal",
    "point3[4]",
    "pbrt-v4: accepted, ignored (warning)",
);
const AREA_FILENAME: ParamDoc = ParamDoc::optional(
    "filename",
    "string",
    "pbrt-v4 image emission: emitted uniformly with the image's mean colour (warning)",
);
const TWOSIDED: BoolParam = BoolParam::new("twosided", false, "emit on both sides");

static LIGHT_INFOS: &[ComponentInfo] = &[
    ComponentInfo {
        name: "point",
        doc: "isotropic point light of intensity I",
        params: &[I.decl(), FROM.decl(), SCALE.decl(), POWER],
    },
    ComponentInfo {
        name: "spot",
        doc: "point light restricted to a cone, smooth (delta^4) falloff",
        params: &[
            I.with_doc("radiant intensity on the axis").decl(),
            FROM.decl(),
            TO.decl(),
            CONEANGLE.decl(),
            CONEDELTA.decl(),
            FALLOFF.decl(),
            SCALE.decl(),
            POWER,
        ],
    },
    ComponentInfo {
        name: "distant",
        doc: "directional light arriving from `from - to`",
        params: &[
            L.decl(),
            FROM.with_doc("").decl(),
            TO.with_doc("").decl(),
            ILLUMINANCE,
            SCALE.decl(),
        ],
    },
    ComponentInfo {
        name: "infinite",
        doc: "environment light: constant L, or L times a lat-long map (importance sampled)",
        params: &[
            L.decl(),
            MAPNAME,
            INFINITE_FILENAME,
            PORTAL,
            INFINITE_ILLUMINANCE,
            NSAMPLES.decl(),
            SCALE.decl(),
        ],
    },
    ComponentInfo {
        name: "area",
        doc: "AreaLightSource: diffuse emitter on each shape (one light per mesh triangle)",
        params: &[
            L.with_doc("emitted radiance").decl(),
            NSAMPLES.decl(),
            TWOSIDED.decl(),
            AREA_FILENAME,
            SCALE.decl(),
            POWER,
        ],
    },
];

/// The lights nyquist knows, with their parameters.
pub fn light_infos() -> &'static [ComponentInfo] {
    LIGHT_INFOS
}

fn known(kind: &str) -> Vec<&'static str> {
    let mut v: Vec<&str> = light_infos()
        .iter()
        .find(|i| i.name == kind)
        .map(|i| i.params.iter().map(|d| d.name).collect())
        .unwrap_or_default();
    v.push(SAMPLES);
    v
}

/// `scale`: an RGB factor (pbrt-v3) or a float (pbrt-v4).
fn scale(p: &ParamSet) -> Result<Rgb, RenderError> {
    // pbrt-v4 gives a float scale.
    if let Some(q) = p.iter().find(|q| q.name == SCALE.name)
        && let nyquist_scene::params::ParamData::Float(_) = q.data
    {
        return Ok(Rgb::splat(p.float(SCALE.name, 1.0)?));
    }
    Ok(SCALE.read(p)?)
}

/// pbrt-v4's `power` (W, photometric: the luminance-1 spectrum's units) of
/// a light: the factor that makes its emitted power `power` given the
/// power `k_e` it emits at scale 1, or 1 if `power` is absent.
fn power_factor(p: &ParamSet, colour: Rgb, k_e: f32) -> Result<f32, RenderError> {
    let phi = p.float(POWER.name, -1.0)?;
    if phi <= 0.0 {
        return Ok(1.0);
    }
    let k = k_e * colour.luminance();
    if !(k > 0.0 && k.is_finite()) {
        return Err(p
            .error_at(
                "power",
                "\"power\" cannot be met: the light emits nothing at scale 1",
            )
            .into());
    }
    Ok(phi / k)
}

fn nsamples(p: &ParamSet) -> Result<u32, RenderError> {
    let n = if p.contains(SAMPLES) {
        p.int(SAMPLES, NSAMPLES.default)?
    } else {
        NSAMPLES.read(p)?
    };
    p.mark_used(NSAMPLES.name);
    if !(1..=65536).contains(&n) {
        return Err(p
            .error_at(
                "nsamples",
                format!("light \"nsamples\" must be in 1..=65536, got {n}"),
            )
            .into());
    }
    Ok(n as u32)
}

/// Creates a `LightSource`.
pub fn create_light(
    desc: &LightDesc,
    warnings: &mut Vec<String>,
) -> Result<Arc<dyn Light>, RenderError> {
    let p = &desc.desc.params;
    let t = &desc.light_to_world;
    let kind = desc.desc.kind.as_str();
    let loc = desc.desc.loc.clone().or_else(|| p.loc.clone());
    let light: Arc<dyn Light> = match kind {
        "point" => {
            let i = I.read(p)?;
            let i = i * scale(p)? * power_factor(p, i, 4.0 * std::f32::consts::PI)?;
            Arc::new(PointLight {
                p: t.point(FROM.read(p)?),
                i,
            })
        }
        "spot" => {
            let i = I.read(p)?;
            let from = FROM.read(p)?;
            let to = TO.read(p)?;
            let cone = CONEANGLE.read(p)?;
            let delta = CONEDELTA.read(p)?;
            let smooth = match FALLOFF.read(p)?.as_str() {
                "delta4" => false,
                "smoothstep" => true,
                other => {
                    return Err(p
                        .error_at(
                            "falloff",
                            format!("unknown spot falloff \"{other}\" (delta4 or smoothstep)"),
                        )
                        .into());
                }
            };
            // pbrt-v4: power = I 2π (1 − ½(cos_start + cos_end)).
            let (c0, c1) = ((cone - delta).to_radians().cos(), cone.to_radians().cos());
            let k_e = 2.0 * std::f32::consts::PI * (1.0 - 0.5 * (c0 + c1));
            let i = i * scale(p)? * power_factor(p, i, k_e)?;
            let dir = t.vector(to - from).try_normalize().ok_or_else(|| {
                RenderError::from(p.error_at("to", "spot light: \"from\" and \"to\" coincide"))
            })?;
            let mut s = SpotLight::new(t.point(from), dir, i, cone, delta);
            s.smoothstep = smooth;
            Arc::new(s)
        }
        "distant" => {
            let l = L.read(p)?;
            // pbrt-v4's "illuminance": the irradiance at normal incidence.
            let e = p.float(ILLUMINANCE.name, -1.0)?;
            let l = if e > 0.0 && l.luminance() > 0.0 {
                l * (e / l.luminance())
            } else {
                l
            };
            let l = l * scale(p)?;
            let from = FROM.read(p)?;
            let to = TO.read(p)?;
            let w = t.vector(from - to).try_normalize().ok_or_else(|| {
                RenderError::from(p.error_at("to", "distant light: \"from\" and \"to\" coincide"))
            })?;
            Arc::new(DistantLight { w, l })
        }
        "infinite" if p.contains("filename") => {
            // pbrt-v4: a square equal-area octahedral map.
            if p.contains("L") {
                return Err(p
                    .error_at(
                        "L",
                        "infinite light: give either \"L\" or \"filename\", not both",
                    )
                    .into());
            }
            let n = nsamples(p)?;
            let s = scale(p)?;
            if p.contains("portal") {
                p.mark_used("portal");
                warnings.push(warn_at(
                    &loc,
                    "infinite light: \"portal\" is not supported and is ignored",
                ));
            }
            let _ = p.float("illuminance", -1.0)?;
            let path = p.filename("filename")?.expect("present");
            let img = crate::image_io::read_image(&path)
                .map_err(|e| RenderError::scene(loc.clone(), format!("infinite light: {e}")))?;
            if img.width != img.height {
                return Err(p
                    .error_at(
                        "filename",
                        format!(
                            "infinite light: {} is {}x{}; pbrt-v4's equal-area maps are square",
                            path.display(),
                            img.width,
                            img.height
                        ),
                    )
                    .into());
            }
            Arc::new(EqualAreaInfiniteLight::new(*t, s, &img, n))
        }
        "infinite" | "exinfinite" => {
            let l = L.read(p)? * scale(p)?;
            let n = nsamples(p)?;
            let map = match p.filename(MAPNAME.name)? {
                None => None,
                Some(path) if !path.exists() => {
                    warnings.push(warn_at(
                        &loc,
                        format!(
                            "infinite light: environment map {} not found; using constant L",
                            path.display()
                        ),
                    ));
                    None
                }
                Some(path) => Some(crate::image_io::read_image(&path).map_err(|e| {
                    RenderError::scene(loc.clone(), format!("infinite light: {e}"))
                })?),
            };
            Arc::new(InfiniteLight::new(*t, l, map.as_ref(), n))
        }
        other => {
            return Err(RenderError::scene(
                loc,
                unknown_component("light", other, light_infos()),
            ));
        }
    };
    p.check_all_used(&format!("LightSource \"{kind}\""), &known(kind))?;
    Ok(light)
}

/// The settings of an `AreaLightSource`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AreaLightSettings {
    /// Emitted radiance (times `scale`).
    pub l: Rgb,
    /// Samples per shading point.
    pub n_samples: u32,
    /// Emits on both sides.
    pub two_sided: bool,
    /// pbrt-v4's `power`: if positive, the emitted power of the whole shape
    /// (applied by [`AreaLightSettings::scaled_for_area`]).
    pub power: f32,
}

impl AreaLightSettings {
    /// Reads an `AreaLightSource "area"` (or `"diffuse"`) directive.
    pub fn from_desc(desc: &NamedDesc) -> Result<Self, RenderError> {
        let p = &desc.params;
        if !matches!(desc.kind.as_str(), "area" | "diffuse") {
            return Err(RenderError::scene(
                desc.loc.clone().or_else(|| p.loc.clone()),
                format!(
                    "unknown area light \"{}\" (known: area, diffuse)",
                    desc.kind
                ),
            ));
        }
        let l = match p.filename("filename")? {
            // pbrt-v4's image-textured emitter: emitted uniformly with the
            // image's mean colour (Scene::build warns).
            Some(path) => {
                if p.contains("L") {
                    return Err(p
                        .error_at(
                            "L",
                            "AreaLightSource: give either \"L\" or \"filename\", not both",
                        )
                        .into());
                }
                let img = crate::image_io::read_image(&path).map_err(|e| {
                    RenderError::scene(desc.loc.clone().or_else(|| p.loc.clone()), e.to_string())
                })?;
                let m = img.block_mean(0, 0, img.width, img.height);
                Rgb::new(m[0] as f32, m[1] as f32, m[2] as f32)
            }
            None => L.read(p)?,
        } * scale(p)?;
        let s = AreaLightSettings {
            l,
            n_samples: nsamples(p)?,
            two_sided: TWOSIDED.read(p)?,
            power: p.float(POWER.name, -1.0)?,
        };
        p.check_all_used(
            &format!("AreaLightSource \"{}\"", desc.kind),
            &known("area"),
        )?;
        Ok(s)
    }

    /// The settings with `L` scaled so that a shape of total area `area`
    /// emits `power` (pbrt-v4: Φ = π A L, twice for two-sided lights).
    pub fn scaled_for_area(&self, area: f32) -> AreaLightSettings {
        let mut s = *self;
        if self.power > 0.0 {
            let k = std::f32::consts::PI * area * if self.two_sided { 2.0 } else { 1.0 };
            let y = self.l.luminance();
            if k > 0.0 && y > 0.0 {
                s.l = self.l * (self.power / (k * y));
            }
        }
        s
    }

    /// The light of one shape part.
    pub fn light<S: Shape + ?Sized>(&self, shape: Arc<S>) -> DiffuseAreaLight<S> {
        DiffuseAreaLight {
            shape,
            l: self.l,
            two_sided: self.two_sided,
            n_samples: self.n_samples,
        }
    }
}

#[cfg(test)]
mod tests;
