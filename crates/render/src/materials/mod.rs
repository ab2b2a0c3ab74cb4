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
//! | `none`, `interface` | no surface: rays pass through |
//!
//! pbrt-v4's materials (their own modules; roughness maps to α = √roughness
//! when `remaproughness` is true, as in pbrt-v4):
//!
//! | name | lobe |
//! |---|---|
//! | `diffuse` | Lambert(reflectance) |
//! | `dielectric` | smooth or rough (Walter et al. 2007) dielectric, one lobe for reflection and transmission |
//! | `thindielectric` | thin slab: mirror + straight-through transmission |
//! | `conductor` | smooth or rough conductor, η/k from spectra (fitted per channel), RGB, or `reflectance` |
//! | `coateddiffuse`, `coatedconductor` | pbrt-v4's stochastic layered BSDF |
//! | `diffusetransmission` | Lambertian reflection and transmission |
//! | `mix` | one of two named materials chosen per hit, the second with probability `amount` |
//!
//! Roughness follows pbrt-v3: with `remaproughness` true (the default) a
//! roughness is mapped to the microfacet α by [`roughness_to_alpha`], else
//! it *is* α. nyquist adds one parameter, `string distribution`:
//! `trowbridgereitz` (default, pbrt-v3), `beckmann`, or `blinn` (pbrt-v1's
//! plastic: Blinn's distribution with exponent 1/roughness, no remapping),
//! so that a pbrt-v1 reader can ask for pbrt-v1's highlights.
//!
//! An unknown material type (pbrt-v1's `bluepaint` in the Buddha scene, or
//! any other) becomes `matte` with its defaults and a warning naming the
//! directive's file:line. Every material takes a `bumpmap` float texture
//! ([`Bumped`]).

mod bump;
mod coated;
mod conductor;
mod dielectric;
mod diffuse;
mod diffuse_transmission;
mod glass;
mod matte;
mod metal;
mod mirror;
mod mix;
mod plastic;
mod substrate;
mod uber;
mod v4_params;

pub use bump::{Bumped, bump_interaction};
pub use coated::{CoatedConductor, CoatedDiffuse};
pub use conductor::Conductor;
pub use dielectric::{Dielectric, ThinDielectric};
pub use diffuse::Diffuse;
pub use diffuse_transmission::DiffuseTransmission;
pub use mix::MixMaterial;
pub use glass::Glass;
pub use matte::Matte;
pub use metal::Metal;
pub use mirror::Mirror;
pub use plastic::Plastic;
pub use substrate::Substrate;
pub use uber::Uber;

use std::collections::HashMap;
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
    /// True for a surface that never scatters (`none`/`interface`): rays,
    /// shadow rays included, pass through it.
    fn is_interface(&self) -> bool {
        false
    }
}

/// A material with no surface (pbrt's `none`/`interface`).
#[derive(Debug)]
pub struct NoMaterial;

impl Material for NoMaterial {
    fn bsdf(&self, _si: &SurfaceInteraction, _ctx: &TextureEvalContext) -> Option<Bsdf> {
        None
    }
    fn is_interface(&self) -> bool {
        true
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
    default: "",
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
            name: "diffuse",
            doc: "pbrt-v4: Lambertian reflection",
            params: &[
                ParamDoc {
                    name: "reflectance",
                    ty: "spectrum texture",
                    default: "0.5",
                    doc: "albedo (rgb, spectrum or texture)",
                },
                DISPLACEMENT,
            ],
        },
        ComponentInfo {
            name: "dielectric",
            doc: "pbrt-v4: smooth or rough (Walter et al. 2007) dielectric",
            params: &[
                V4_ETA,
                V4_ROUGH,
                V4_UROUGH,
                V4_VROUGH,
                V4_REMAP,
                DISPLACEMENT,
            ],
        },
        ComponentInfo {
            name: "thindielectric",
            doc: "pbrt-v4: thin slab, mirror reflection and undeviated transmission",
            params: &[V4_ETA, DISPLACEMENT],
        },
        ComponentInfo {
            name: "conductor",
            doc: "pbrt-v4: smooth or rough conductor; spectral eta/k fitted per channel",
            params: &[
                ParamDoc {
                    name: "eta",
                    ty: "spectrum texture",
                    default: "metal-Cu-eta",
                    doc: "real index (named spectrum, SPD file, pairs or rgb)",
                },
                ParamDoc {
                    name: "k",
                    ty: "spectrum texture",
                    default: "metal-Cu-k",
                    doc: "absorption",
                },
                ParamDoc {
                    name: "reflectance",
                    ty: "spectrum texture",
                    default: "",
                    doc: "instead of eta/k: eta 1, k = 2 sqrt(r)/sqrt(1-r)",
                },
                V4_ROUGH,
                V4_UROUGH,
                V4_VROUGH,
                V4_REMAP,
                DISPLACEMENT,
            ],
        },
        ComponentInfo {
            name: "coateddiffuse",
            doc: "pbrt-v4: dielectric coat over a diffuse base (stochastic layered BSDF)",
            params: &[
                ParamDoc {
                    name: "reflectance",
                    ty: "spectrum texture",
                    default: "0.5",
                    doc: "base albedo",
                },
                V4_ROUGH,
                V4_UROUGH,
                V4_VROUGH,
                V4_ETA,
                THICKNESS,
                ALBEDO,
                G,
                MAXDEPTH,
                NSAMPLES,
                V4_REMAP,
                DISPLACEMENT,
            ],
        },
        ComponentInfo {
            name: "coatedconductor",
            doc: "pbrt-v4: dielectric coat over a conductor (stochastic layered BSDF)",
            params: &[
                ParamDoc {
                    name: "interface.roughness",
                    ty: "float texture",
                    default: "0",
                    doc: "coat roughness (also interface.uroughness/.vroughness)",
                },
                ParamDoc {
                    name: "interface.uroughness",
                    ty: "float texture",
                    default: "interface.roughness",
                    doc: "",
                },
                ParamDoc {
                    name: "interface.vroughness",
                    ty: "float texture",
                    default: "interface.roughness",
                    doc: "",
                },
                ParamDoc {
                    name: "interface.eta",
                    ty: "float or spectrum",
                    default: "1.5",
                    doc: "coat index",
                },
                ParamDoc {
                    name: "conductor.roughness",
                    ty: "float texture",
                    default: "0",
                    doc: "base roughness (also conductor.uroughness/.vroughness)",
                },
                ParamDoc {
                    name: "conductor.uroughness",
                    ty: "float texture",
                    default: "conductor.roughness",
                    doc: "",
                },
                ParamDoc {
                    name: "conductor.vroughness",
                    ty: "float texture",
                    default: "conductor.roughness",
                    doc: "",
                },
                ParamDoc {
                    name: "conductor.eta",
                    ty: "spectrum texture",
                    default: "metal-Cu-eta",
                    doc: "base real index (relative to the coat)",
                },
                ParamDoc {
                    name: "conductor.k",
                    ty: "spectrum texture",
                    default: "metal-Cu-k",
                    doc: "base absorption",
                },
                ParamDoc {
                    name: "reflectance",
                    ty: "spectrum texture",
                    default: "",
                    doc: "instead of conductor.eta/k",
                },
                THICKNESS,
                ALBEDO,
                G,
                MAXDEPTH,
                NSAMPLES,
                V4_REMAP,
                DISPLACEMENT,
            ],
        },
        ComponentInfo {
            name: "diffusetransmission",
            doc: "pbrt-v4: Lambertian reflection and transmission",
            params: &[
                ParamDoc {
                    name: "reflectance",
                    ty: "spectrum texture",
                    default: "0.25",
                    doc: "",
                },
                ParamDoc {
                    name: "transmittance",
                    ty: "spectrum texture",
                    default: "0.25",
                    doc: "",
                },
                ParamDoc {
                    name: "scale",
                    ty: "float",
                    default: "1",
                    doc: "factor on both",
                },
                DISPLACEMENT,
            ],
        },
        ComponentInfo {
            name: "mix",
            doc: "one of two named materials per hit (pbrt-v4: the second with probability amount)",
            params: &[
                ParamDoc {
                    name: "materials",
                    ty: "string[2]",
                    default: "",
                    doc: "pbrt-v4: the two named materials",
                },
                ParamDoc {
                    name: "namedmaterial1",
                    ty: "string",
                    default: "",
                    doc: "pbrt-v3: weighted by amount",
                },
                ParamDoc {
                    name: "namedmaterial2",
                    ty: "string",
                    default: "",
                    doc: "pbrt-v3: weighted by 1 - amount",
                },
                ParamDoc {
                    name: "amount",
                    ty: "float texture",
                    default: "0.5",
                    doc: "mixing weight",
                },
            ],
        },
        ComponentInfo {
            name: "none",
            doc: "no surface (rays pass through); also `interface`",
            params: &[],
        },
    ]
}

const DISPLACEMENT: ParamDoc = ParamDoc {
    name: "displacement",
    ty: "float texture",
    default: "",
    doc: "pbrt-v4 bump map (as bumpmap)",
};
const V4_ETA: ParamDoc = ParamDoc {
    name: "eta",
    ty: "float or spectrum",
    default: "1.5",
    doc: "index of refraction; a spectrum is averaged with weight y*D65",
};
const V4_ROUGH: ParamDoc = ParamDoc {
    name: "roughness",
    ty: "float texture",
    default: "0",
    doc: "microfacet roughness (0: smooth)",
};
const V4_UROUGH: ParamDoc = ParamDoc {
    name: "uroughness",
    ty: "float texture",
    default: "roughness",
    doc: "along u",
};
const V4_VROUGH: ParamDoc = ParamDoc {
    name: "vroughness",
    ty: "float texture",
    default: "roughness",
    doc: "along v",
};
const V4_REMAP: ParamDoc = ParamDoc {
    name: "remaproughness",
    ty: "bool",
    default: "true",
    doc: "alpha = sqrt(roughness) (pbrt-v4); false: roughness is alpha",
};
const THICKNESS: ParamDoc = ParamDoc {
    name: "thickness",
    ty: "float texture",
    default: "0.01",
    doc: "layer thickness",
};
const ALBEDO: ParamDoc = ParamDoc {
    name: "albedo",
    ty: "spectrum texture",
    default: "0",
    doc: "scattering albedo of the layer's medium",
};
const G: ParamDoc = ParamDoc {
    name: "g",
    ty: "float texture",
    default: "0",
    doc: "Henyey-Greenstein asymmetry of the layer's medium",
};
const MAXDEPTH: ParamDoc = ParamDoc {
    name: "maxdepth",
    ty: "integer",
    default: "10",
    doc: "most scattering events per random walk",
};
const NSAMPLES: ParamDoc = ParamDoc {
    name: "nsamples",
    ty: "integer",
    default: "1",
    doc: "random walks per evaluation",
};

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
/// with a warning; unknown parameters of known types are errors. A `mix`
/// here has no named materials to refer to: see [`create_material_with`].
pub fn create_material(
    desc: &MaterialDesc,
    textures: &TextureTable,
    warnings: &mut Vec<String>,
) -> Result<Arc<dyn Material>, RenderError> {
    create_material_with(desc, textures, &HashMap::new(), warnings)
}

/// The materials named so far (`MakeNamedMaterial`), for `mix`.
pub type NamedMaterials = HashMap<String, Arc<dyn Material>>;

/// Two materials (of a `mix`).
type MaterialPair = (Arc<dyn Material>, Arc<dyn Material>);

/// The two materials of a `mix`: pbrt-v4's `"string materials" [a b]`
/// (b chosen with probability `amount`) or pbrt-v3's `namedmaterial1`/
/// `namedmaterial2` (1 weighted by `amount`), as (first, second).
fn mix_materials(
    p: &ParamSet,
    named: &NamedMaterials,
) -> Result<MaterialPair, RenderError> {
    let (names, param): (Vec<String>, &str) = if p.contains("materials") {
        let v = match p.find("materials").map(|q| q.data.clone()) {
            Some(nyquist_scene::params::ParamData::Str(v)) => v,
            _ => {
                return Err(p
                    .error_at("materials", "\"materials\" must be two strings")
                    .into());
            }
        };
        if v.len() != 2 {
            return Err(p
                .error_at(
                    "materials",
                    format!("mix needs exactly 2 material names, got {}", v.len()),
                )
                .into());
        }
        (v, "materials")
    } else {
        // pbrt-v3 weights namedmaterial1 by amount: it is the "second".
        let a = p.string("namedmaterial2", "")?;
        let b = p.string("namedmaterial1", "")?;
        (vec![a, b], "namedmaterial1")
    };
    let get = |n: &str| -> Result<Arc<dyn Material>, RenderError> {
        named.get(n).cloned().ok_or_else(|| {
            let mut known: Vec<&str> = named.keys().map(|s| s.as_str()).collect();
            known.sort_unstable();
            p.error_at(
                param,
                format!(
                    "mix: unknown named material \"{n}\" (defined before it: {})",
                    if known.is_empty() {
                        "none".to_string()
                    } else {
                        known.join(", ")
                    }
                ),
            )
            .into()
        })
    };
    Ok((get(&names[0])?, get(&names[1])?))
}

/// [`create_material`] with the named materials defined before this one
/// (which pbrt's `mix` refers to).
pub fn create_material_with(
    desc: &MaterialDesc,
    textures: &TextureTable,
    named: &NamedMaterials,
    warnings: &mut Vec<String>,
) -> Result<Arc<dyn Material>, RenderError> {
    let p = &desc.desc.params;
    let loc = desc.desc.loc.clone().or_else(|| p.loc.clone());
    let kind = desc.desc.kind.as_str();
    let bump = if p.contains("bumpmap") {
        Some(float_param(p, "bumpmap", 0.0, textures)?)
    } else if p.contains("displacement") {
        Some(float_param(p, "displacement", 0.0, textures)?)
    } else {
        None
    };
    if p.contains("normalmap") {
        p.mark_used("normalmap");
        warnings.push(warn_at(
            &loc,
            "normal maps (\"normalmap\") are not supported: the geometric shading normal is used",
        ));
    }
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
        "none" | "interface" | "" => Arc::new(NoMaterial),
        "diffuse" => Arc::new(Diffuse::new(p, textures)?),
        "dielectric" => Arc::new(Dielectric::new(p, textures)?),
        "thindielectric" => Arc::new(ThinDielectric::new(p)?),
        "conductor" => Arc::new(Conductor::new(p, textures)?),
        "coateddiffuse" => Arc::new(CoatedDiffuse::new(p, textures)?),
        "coatedconductor" => Arc::new(CoatedConductor::new(p, textures)?),
        "diffusetransmission" => Arc::new(DiffuseTransmission::new(p, textures)?),
        "mix" => {
            let (first, second) = mix_materials(p, named)?;
            Arc::new(MixMaterial {
                first,
                second,
                amount: float_param(p, "amount", 0.5, textures)?,
            })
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
