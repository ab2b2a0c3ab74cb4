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
mod point;
mod spot;

pub use diffuse_area::DiffuseAreaLight;
pub use distant::DistantLight;
pub use distribution::{Distribution1D, Distribution2D};
pub use infinite::InfiniteLight;
pub use point::PointLight;
pub use spot::SpotLight;

use std::sync::Arc;

use glam::Vec3;
use nyquist_scene::info::{ComponentInfo, ParamDoc, unknown_component};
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
}

const SCALE: ParamDoc = ParamDoc {
    name: "scale",
    ty: "rgb",
    default: "1",
    doc: "factor on the emission (pbrt-v3)",
};
const NSAMPLES: ParamDoc = ParamDoc {
    name: "nsamples",
    ty: "integer",
    default: "1",
    doc: "shadow samples per shading point (also `samples`)",
};

/// The lights nyquist knows, with their parameters.
pub fn light_infos() -> &'static [ComponentInfo] {
    &[
        ComponentInfo {
            name: "point",
            doc: "isotropic point light of intensity I",
            params: &[
                ParamDoc {
                    name: "I",
                    ty: "rgb",
                    default: "1",
                    doc: "radiant intensity",
                },
                ParamDoc {
                    name: "from",
                    ty: "point",
                    default: "0 0 0",
                    doc: "position",
                },
                SCALE,
            ],
        },
        ComponentInfo {
            name: "spot",
            doc: "point light restricted to a cone, smooth (delta^4) falloff",
            params: &[
                ParamDoc {
                    name: "I",
                    ty: "rgb",
                    default: "1",
                    doc: "radiant intensity on the axis",
                },
                ParamDoc {
                    name: "from",
                    ty: "point",
                    default: "0 0 0",
                    doc: "position",
                },
                ParamDoc {
                    name: "to",
                    ty: "point",
                    default: "0 0 1",
                    doc: "point on the axis",
                },
                ParamDoc {
                    name: "coneangle",
                    ty: "float",
                    default: "30",
                    doc: "half-angle of the cone, degrees",
                },
                ParamDoc {
                    name: "conedelta",
                    ty: "float",
                    default: "5",
                    doc: "width of the falloff, degrees",
                },
                SCALE,
            ],
        },
        ComponentInfo {
            name: "distant",
            doc: "directional light arriving from `from - to`",
            params: &[
                ParamDoc {
                    name: "L",
                    ty: "rgb",
                    default: "1",
                    doc: "radiance",
                },
                ParamDoc {
                    name: "from",
                    ty: "point",
                    default: "0 0 0",
                    doc: "",
                },
                ParamDoc {
                    name: "to",
                    ty: "point",
                    default: "0 0 1",
                    doc: "",
                },
                SCALE,
            ],
        },
        ComponentInfo {
            name: "infinite",
            doc: "environment light: constant L, or L times a lat-long map (importance sampled)",
            params: &[
                ParamDoc {
                    name: "L",
                    ty: "rgb",
                    default: "1",
                    doc: "radiance",
                },
                ParamDoc {
                    name: "mapname",
                    ty: "string",
                    default: "none",
                    doc: "EXR/PNG lat-long map; missing file: warning, constant L",
                },
                NSAMPLES,
                SCALE,
            ],
        },
        ComponentInfo {
            name: "area",
            doc: "AreaLightSource: diffuse emitter on each shape (one light per mesh triangle)",
            params: &[
                ParamDoc {
                    name: "L",
                    ty: "rgb",
                    default: "1",
                    doc: "emitted radiance",
                },
                NSAMPLES,
                ParamDoc {
                    name: "twosided",
                    ty: "bool",
                    default: "false",
                    doc: "emit on both sides",
                },
                SCALE,
            ],
        },
    ]
}

fn known(kind: &str) -> Vec<&'static str> {
    let mut v: Vec<&str> = light_infos()
        .iter()
        .find(|i| i.name == kind)
        .map(|i| i.params.iter().map(|d| d.name).collect())
        .unwrap_or_default();
    v.push("samples");
    v
}

fn scale(p: &ParamSet) -> Result<Rgb, RenderError> {
    Ok(p.rgb("scale", Rgb::WHITE)?)
}

fn nsamples(p: &ParamSet) -> Result<u32, RenderError> {
    let n = if p.contains("samples") {
        p.int("samples", 1)?
    } else {
        p.int("nsamples", 1)?
    };
    p.mark_used("nsamples");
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
            let i = p.rgb("I", Rgb::WHITE)? * scale(p)?;
            Arc::new(PointLight {
                p: t.point(p.vec3("from", Vec3::ZERO)?),
                i,
            })
        }
        "spot" => {
            let i = p.rgb("I", Rgb::WHITE)? * scale(p)?;
            let from = p.vec3("from", Vec3::ZERO)?;
            let to = p.vec3("to", Vec3::Z)?;
            let cone = p.float("coneangle", 30.0)?;
            let delta = p.float("conedelta", 5.0)?;
            let dir = t.vector(to - from).try_normalize().ok_or_else(|| {
                RenderError::from(p.error_at("to", "spot light: \"from\" and \"to\" coincide"))
            })?;
            Arc::new(SpotLight::new(t.point(from), dir, i, cone, delta))
        }
        "distant" => {
            let l = p.rgb("L", Rgb::WHITE)? * scale(p)?;
            let from = p.vec3("from", Vec3::ZERO)?;
            let to = p.vec3("to", Vec3::Z)?;
            let w = t.vector(from - to).try_normalize().ok_or_else(|| {
                RenderError::from(p.error_at("to", "distant light: \"from\" and \"to\" coincide"))
            })?;
            Arc::new(DistantLight { w, l })
        }
        "infinite" | "exinfinite" => {
            let l = p.rgb("L", Rgb::WHITE)? * scale(p)?;
            let n = nsamples(p)?;
            let map = match p.filename("mapname")? {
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
        let s = AreaLightSettings {
            l: p.rgb("L", Rgb::WHITE)? * scale(p)?,
            n_samples: nsamples(p)?,
            two_sided: p.bool("twosided", false)?,
        };
        p.check_all_used(
            &format!("AreaLightSource \"{}\"", desc.kind),
            &known("area"),
        )?;
        Ok(s)
    }

    /// The light of one shape part.
    pub fn light(&self, shape: Arc<dyn Shape>) -> DiffuseAreaLight {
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
