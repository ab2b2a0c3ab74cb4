//! Materials: turn textures into a [`Bsdf`] at each hit.
//!
//! | name | lobes |
//! |---|---|
//! | `matte` | Lambert (`sigma` = 0) or Oren–Nayar |
//! | `plastic` | Lambert(Kd) + Torrance–Sparrow(Ks) with a dielectric Fresnel term |
//! | `mirror` | specular reflection (Kr) |
//! | `glass` | specular reflection (Kr) + transmission (Kt), Fresnel dielectric of `index`/`eta` |
//! | `metal` | Torrance–Sparrow with the conductor Fresnel term of (`eta`, `k`) |
//! | `substrate` | Ashikhmin–Shirley `FresnelBlend` (Kd, Ks) |
//! | `uber` | Lambert + glossy + specular reflection + transmission + opacity |
//! | `bluepaint`, `clay`, `felt`, `primer`, `skin`, `brushedmetal` | pbrt-v1's measured materials: Lafortune lobes with pbrt-v1's coefficients ([`measured`]) |
//! | `shinymetal` | pbrt-v1: Blinn glossy + mirror, approximate conductor Fresnel of `FresnelApproxEta(Ks)`, `(Kr)` |
//! | `translucent` | pbrt-v1: Lambert + Blinn glossy reflection and their mirror images into transmission |
//! | `none`, `interface` | no surface: rays pass through |
//!
//! Roughness follows pbrt-v3: with `remaproughness` true (the default) a
//! roughness is mapped to the microfacet α by [`roughness_to_alpha`], else
//! it *is* α. nyquist adds one parameter, `string distribution`:
//! `trowbridgereitz` (default, pbrt-v3), `beckmann`, or `blinn` (pbrt-v1's
//! plastic: Blinn's distribution with exponent 1/roughness, no remapping),
//! so that a pbrt-v1 reader can ask for pbrt-v1's highlights.
//!
//! An unknown material type becomes `matte` with its defaults and a
//! warning naming the directive's file:line. Every material takes a
//! `bumpmap` float texture ([`Bumped`]).

mod bump;
mod glass;
mod matte;
pub mod measured;
mod metal;
mod mirror;
mod plastic;
mod shinymetal;
mod substrate;
mod translucent;
mod uber;

pub use bump::{Bumped, bump_interaction};
pub use glass::Glass;
pub use matte::Matte;
pub use measured::Measured;
pub use metal::Metal;
pub use mirror::Mirror;
pub use plastic::Plastic;
pub use shinymetal::ShinyMetal;
pub use substrate::Substrate;
pub use translucent::Translucent;
pub use uber::Uber;

use std::sync::Arc;

use nyquist_scene::SurfaceInteraction;
use nyquist_scene::info::{ComponentInfo, ParamDoc};
use nyquist_scene::params::ParamSet;
use nyquist_scene::scene_desc::MaterialDesc;

use crate::bxdf::{Bsdf, MicrofacetDistribution, roughness_to_alpha};
use crate::error::{RenderError, warn_at};
use crate::textures::{FloatTexture, TextureEvalContext, TextureTable, float_param};

/// A surface's scattering, evaluated per hit.
pub trait Material: Send + Sync + std::fmt::Debug {
    /// The BSDF at a hit; `None` for an interface that scatters nothing
    /// (the ray continues in the same direction).
    fn bsdf(&self, si: &SurfaceInteraction, ctx: &TextureEvalContext) -> Option<Bsdf>;
}

/// A material with no surface (pbrt's `none`/`interface`).
#[derive(Debug)]
pub struct NoMaterial;

impl Material for NoMaterial {
    fn bsdf(&self, _si: &SurfaceInteraction, _ctx: &TextureEvalContext) -> Option<Bsdf> {
        None
    }
}

/// The empty BSDF frame at a hit.
pub(crate) fn frame(si: &SurfaceInteraction) -> Bsdf {
    Bsdf::new(si.n, si.shading_n, si.shading_dpdu)
}

/// Which microfacet distribution a glossy lobe uses, and how roughness maps to it.
#[derive(Debug, Clone)]
pub(crate) struct Roughness {
    pub u: FloatTexture,
    pub v: FloatTexture,
    pub remap: bool,
    pub kind: DistKind,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum DistKind {
    TrowbridgeReitz,
    Beckmann,
    Blinn,
}

impl Roughness {
    /// Reads `roughness` (or `uroughness`/`vroughness` where `anisotropic`),
    /// `remaproughness` and nyquist's `distribution`.
    pub fn read(
        p: &ParamSet,
        default: f32,
        anisotropic: bool,
        textures: &TextureTable,
    ) -> Result<Self, RenderError> {
        let r = float_param(p, "roughness", default, textures)?;
        let (u, v) = if anisotropic {
            let u = if p.contains("uroughness") {
                float_param(p, "uroughness", default, textures)?
            } else {
                r.clone()
            };
            let v = if p.contains("vroughness") {
                float_param(p, "vroughness", default, textures)?
            } else {
                r.clone()
            };
            (u, v)
        } else {
            (r.clone(), r)
        };
        let kind = match p.string("distribution", "trowbridgereitz")?.as_str() {
            "trowbridgereitz" | "ggx" => DistKind::TrowbridgeReitz,
            "beckmann" => DistKind::Beckmann,
            "blinn" => DistKind::Blinn,
            other => {
                return Err(p
                    .error_at(
                        "distribution",
                        format!(
                            "unknown distribution \"{other}\" (trowbridgereitz, beckmann, blinn)"
                        ),
                    )
                    .into());
            }
        };
        Ok(Roughness {
            u,
            v,
            remap: p.bool("remaproughness", true)?,
            kind,
        })
    }

    /// The distribution at a hit.
    pub fn at(&self, ctx: &TextureEvalContext) -> MicrofacetDistribution {
        let ru = self.u.evaluate(ctx);
        let rv = self.v.evaluate(ctx);
        match self.kind {
            DistKind::Blinn => MicrofacetDistribution::Blinn {
                exponent: 1.0 / ru.max(1e-4),
            },
            k => {
                let (ax, ay) = if self.remap {
                    (roughness_to_alpha(ru), roughness_to_alpha(rv))
                } else {
                    (ru.max(1e-4), rv.max(1e-4))
                };
                if k == DistKind::Beckmann {
                    MicrofacetDistribution::Beckmann { ax, ay }
                } else {
                    MicrofacetDistribution::TrowbridgeReitz { ax, ay }
                }
            }
        }
    }
}

const ROUGH: ParamDoc = ParamDoc {
    name: "roughness",
    ty: "float texture",
    default: "0.1",
    doc: "microfacet roughness",
};
const REMAP: ParamDoc = ParamDoc {
    name: "remaproughness",
    ty: "bool",
    default: "true",
    doc: "map roughness to alpha (pbrt-v3); false: roughness is alpha",
};
const DIST: ParamDoc = ParamDoc {
    name: "distribution",
    ty: "string",
    default: "trowbridgereitz",
    doc: "nyquist: trowbridgereitz, beckmann, or blinn (pbrt-v1 plastic, exponent 1/roughness)",
};
const BUMP: ParamDoc = ParamDoc {
    name: "bumpmap",
    ty: "float texture",
    default: "none",
    doc: "displacement for bump mapping",
};

/// The materials nyquist knows, with their parameters.
pub fn material_infos() -> &'static [ComponentInfo] {
    &[
        ComponentInfo {
            name: "matte",
            doc: "diffuse: Lambert, or Oren-Nayar for sigma > 0",
            params: &[
                ParamDoc {
                    name: "Kd",
                    ty: "rgb texture",
                    default: "0.5",
                    doc: "reflectance",
                },
                ParamDoc {
                    name: "sigma",
                    ty: "float texture",
                    default: "0",
                    doc: "Oren-Nayar slope deviation, degrees",
                },
                BUMP,
            ],
        },
        ComponentInfo {
            name: "plastic",
            doc: "Lambert(Kd) + Torrance-Sparrow(Ks) with pbrt's dielectric Fresnel (1.5, 1)",
            params: &[
                ParamDoc {
                    name: "Kd",
                    ty: "rgb texture",
                    default: "0.25",
                    doc: "diffuse reflectance",
                },
                ParamDoc {
                    name: "Ks",
                    ty: "rgb texture",
                    default: "0.25",
                    doc: "glossy reflectance",
                },
                ROUGH,
                REMAP,
                DIST,
                BUMP,
            ],
        },
        ComponentInfo {
            name: "mirror",
            doc: "perfect specular reflection",
            params: &[
                ParamDoc {
                    name: "Kr",
                    ty: "rgb texture",
                    default: "0.9",
                    doc: "reflectance",
                },
                BUMP,
            ],
        },
        ComponentInfo {
            name: "glass",
            doc: "specular reflection and refraction with the dielectric Fresnel term",
            params: &[
                ParamDoc {
                    name: "Kr",
                    ty: "rgb texture",
                    default: "1",
                    doc: "reflection scale",
                },
                ParamDoc {
                    name: "Kt",
                    ty: "rgb texture",
                    default: "1",
                    doc: "transmission scale",
                },
                ParamDoc {
                    name: "index",
                    ty: "float",
                    default: "1.5",
                    doc: "index of refraction (pbrt-v1/v3)",
                },
                ParamDoc {
                    name: "eta",
                    ty: "float",
                    default: "1.5",
                    doc: "index of refraction (pbrt-v3/v4 name)",
                },
                ParamDoc {
                    name: "uroughness",
                    ty: "float",
                    default: "0",
                    doc: "rough glass is not implemented (warning)",
                },
                ParamDoc {
                    name: "vroughness",
                    ty: "float",
                    default: "0",
                    doc: "rough glass is not implemented (warning)",
                },
                ParamDoc {
                    name: "remaproughness",
                    ty: "bool",
                    default: "true",
                    doc: "accepted",
                },
                BUMP,
            ],
        },
        ComponentInfo {
            name: "metal",
            doc: "Torrance-Sparrow with the conductor Fresnel term (default copper)",
            params: &[
                ParamDoc {
                    name: "eta",
                    ty: "rgb texture",
                    default: "0.2004 0.9240 1.1022",
                    doc: "real index (copper)",
                },
                ParamDoc {
                    name: "k",
                    ty: "rgb texture",
                    default: "3.9129 2.4528 2.1422",
                    doc: "absorption (copper)",
                },
                ParamDoc {
                    name: "roughness",
                    ty: "float texture",
                    default: "0.01",
                    doc: "isotropic roughness",
                },
                ParamDoc {
                    name: "uroughness",
                    ty: "float texture",
                    default: "roughness",
                    doc: "roughness along u",
                },
                ParamDoc {
                    name: "vroughness",
                    ty: "float texture",
                    default: "roughness",
                    doc: "roughness along v",
                },
                REMAP,
                DIST,
                BUMP,
            ],
        },
        ComponentInfo {
            name: "substrate",
            doc: "Ashikhmin-Shirley diffuse substrate under a glossy coat",
            params: &[
                ParamDoc {
                    name: "Kd",
                    ty: "rgb texture",
                    default: "0.5",
                    doc: "diffuse reflectance",
                },
                ParamDoc {
                    name: "Ks",
                    ty: "rgb texture",
                    default: "0.5",
                    doc: "coat reflectance at normal incidence",
                },
                ParamDoc {
                    name: "uroughness",
                    ty: "float texture",
                    default: "0.1",
                    doc: "roughness along u",
                },
                ParamDoc {
                    name: "vroughness",
                    ty: "float texture",
                    default: "0.1",
                    doc: "roughness along v",
                },
                REMAP,
                DIST,
                BUMP,
            ],
        },
        ComponentInfo {
            name: "uber",
            doc: "Lambert + glossy + specular reflection + specular transmission, with opacity",
            params: &[
                ParamDoc {
                    name: "Kd",
                    ty: "rgb texture",
                    default: "0.25",
                    doc: "diffuse",
                },
                ParamDoc {
                    name: "Ks",
                    ty: "rgb texture",
                    default: "0.25",
                    doc: "glossy",
                },
                ParamDoc {
                    name: "Kr",
                    ty: "rgb texture",
                    default: "0",
                    doc: "specular reflection",
                },
                ParamDoc {
                    name: "Kt",
                    ty: "rgb texture",
                    default: "0",
                    doc: "specular transmission",
                },
                ParamDoc {
                    name: "roughness",
                    ty: "float texture",
                    default: "0.1",
                    doc: "glossy roughness",
                },
                ParamDoc {
                    name: "uroughness",
                    ty: "float texture",
                    default: "roughness",
                    doc: "along u",
                },
                ParamDoc {
                    name: "vroughness",
                    ty: "float texture",
                    default: "roughness",
                    doc: "along v",
                },
                ParamDoc {
                    name: "eta",
                    ty: "float",
                    default: "1.5",
                    doc: "index of refraction (also `index`)",
                },
                ParamDoc {
                    name: "index",
                    ty: "float",
                    default: "1.5",
                    doc: "index of refraction",
                },
                ParamDoc {
                    name: "opacity",
                    ty: "rgb texture",
                    default: "1",
                    doc: "1 - pass-through transmission",
                },
                REMAP,
                DIST,
                BUMP,
            ],
        },
        ComponentInfo {
            name: "bluepaint",
            doc: "pbrt-v1 measured blue paint: Lafortune fit (diffuse + 3 lobes), pbrt-v1's coefficients",
            params: &[BUMP],
        },
        ComponentInfo {
            name: "clay",
            doc: "pbrt-v1 measured clay: Lafortune fit",
            params: &[BUMP],
        },
        ComponentInfo {
            name: "felt",
            doc: "pbrt-v1 measured felt: Lafortune fit",
            params: &[BUMP],
        },
        ComponentInfo {
            name: "primer",
            doc: "pbrt-v1 measured primer: Lafortune fit",
            params: &[BUMP],
        },
        ComponentInfo {
            name: "skin",
            doc: "pbrt-v1 measured skin: Lafortune fit",
            params: &[BUMP],
        },
        ComponentInfo {
            name: "brushedmetal",
            doc: "pbrt-v1 measured brushed metal: Lafortune fit (3 lobes, glossy)",
            params: &[BUMP],
        },
        ComponentInfo {
            name: "shinymetal",
            doc: "pbrt-v1: Blinn glossy + mirror with approximate conductor Fresnel (k = 0, eta from Ks / Kr)",
            params: &[
                ParamDoc {
                    name: "Ks",
                    ty: "rgb texture",
                    default: "1",
                    doc: "normal-incidence reflectance of the glossy lobe",
                },
                ParamDoc {
                    name: "Kr",
                    ty: "rgb texture",
                    default: "1",
                    doc: "normal-incidence reflectance of the mirror",
                },
                ParamDoc {
                    name: "roughness",
                    ty: "float texture",
                    default: "0.1",
                    doc: "Blinn exponent 1/roughness",
                },
                BUMP,
            ],
        },
        ComponentInfo {
            name: "translucent",
            doc: "pbrt-v1: Lambert + Blinn glossy, reflected (reflect) and mirrored into transmission (transmit)",
            params: &[
                ParamDoc {
                    name: "Kd",
                    ty: "rgb texture",
                    default: "1",
                    doc: "diffuse",
                },
                ParamDoc {
                    name: "Ks",
                    ty: "rgb texture",
                    default: "1",
                    doc: "glossy",
                },
                ParamDoc {
                    name: "reflect",
                    ty: "rgb texture",
                    default: "0.5",
                    doc: "fraction reflected",
                },
                ParamDoc {
                    name: "transmit",
                    ty: "rgb texture",
                    default: "0.5",
                    doc: "fraction transmitted",
                },
                ParamDoc {
                    name: "roughness",
                    ty: "float texture",
                    default: "0.1",
                    doc: "Blinn exponent 1/roughness",
                },
                BUMP,
            ],
        },
        ComponentInfo {
            name: "none",
            doc: "no surface (rays pass through); also `interface`",
            params: &[],
        },
    ]
}

fn index_param(p: &ParamSet) -> Result<f32, RenderError> {
    let eta = if p.contains("eta") {
        p.float("eta", 1.5)?
    } else {
        p.float("index", 1.5)?
    };
    p.mark_used("index");
    if !(eta.is_finite() && eta > 0.0) {
        return Err(p
            .error_at(
                "eta",
                format!("index of refraction must be positive, got {eta}"),
            )
            .into());
    }
    Ok(eta)
}

/// Creates a material from its description. Unknown types become matte
/// with a warning; unknown parameters of known types are errors.
pub fn create_material(
    desc: &MaterialDesc,
    textures: &TextureTable,
    warnings: &mut Vec<String>,
) -> Result<Arc<dyn Material>, RenderError> {
    let p = &desc.desc.params;
    let loc = desc.desc.loc.clone().or_else(|| p.loc.clone());
    let kind = desc.desc.kind.as_str();
    let bump = if p.contains("bumpmap") {
        Some(float_param(p, "bumpmap", 0.0, textures)?)
    } else {
        None
    };
    let m: Arc<dyn Material> = match kind {
        "matte" => Arc::new(Matte::new(p, textures)?),
        "plastic" => Arc::new(Plastic::new(p, textures)?),
        "mirror" => Arc::new(Mirror::new(p, textures)?),
        "glass" => {
            let g = Glass::new(p, textures, index_param(p)?)?;
            if g.rough {
                warnings.push(warn_at(
                    &loc,
                    "glass: rough glass is not implemented; rendering it as smooth glass",
                ));
            }
            Arc::new(g)
        }
        "metal" => Arc::new(Metal::new(p, textures)?),
        "substrate" => Arc::new(Substrate::new(p, textures)?),
        "uber" => Arc::new(Uber::new(p, textures, index_param(p)?)?),
        "shinymetal" => Arc::new(ShinyMetal::new(p, textures)?),
        "translucent" => Arc::new(Translucent::new(p, textures)?),
        "none" | "interface" | "" => Arc::new(NoMaterial),
        measured if Measured::new(measured).is_some() => {
            Arc::new(Measured::new(measured).expect("checked"))
        }
        other => {
            warnings.push(warn_at(
                &loc,
                format!("unknown material \"{other}\": using matte (Kd 0.5) instead"),
            ));
            for n in p.unused() {
                p.mark_used(n);
            }
            return Ok(Arc::new(Matte::new(&ParamSet::new(), textures)?));
        }
    };
    let known: Vec<&str> = material_infos()
        .iter()
        .find(|i| i.name == kind)
        .map(|i| i.params.iter().map(|d| d.name).collect())
        .unwrap_or_default();
    // `type` is how named materials carry their kind.
    p.mark_used("type");
    p.check_all_used(&format!("Material \"{kind}\""), &known)?;
    Ok(match bump {
        Some(bump) => Arc::new(Bumped { inner: m, bump }),
        None => m,
    })
}

#[cfg(test)]
mod tests;
