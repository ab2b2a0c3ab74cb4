//! Materials: turn textures into a [`Bsdf`] at each hit.
//!
//! | name | lobes |
//! |---|---|
//! | `matte` | Lambert (`sigma` = 0) or Oren–Nayar |
//! | `plastic` | Lambert(Kd) + Torrance–Sparrow(Ks) with a dielectric Fresnel term |
//! | `mirror` | specular reflection (Kr) |
//! | `glass` | specular reflection (Kr) + transmission (Kt), Fresnel dielectric of `index`/`eta`; with `uroughness`/`vroughness` > 0 microfacet reflection and transmission (Walter et al. 2007), pbrt-v3's roughness mapping |
//! | `metal` | Torrance–Sparrow with the conductor Fresnel term of (`eta`, `k`) |
//! | `substrate` | Ashikhmin–Shirley `FresnelBlend` (Kd, Ks) |
//! | `uber` | Lambert + glossy + specular reflection + transmission + opacity |
//! | `bluepaint`, `clay`, `felt`, `primer`, `skin`, `brushedmetal` | pbrt-v1's measured materials: Lafortune lobes with pbrt-v1's coefficients ([`measured`]) |
//! | `shinymetal` | pbrt-v1: Blinn glossy + mirror, approximate conductor Fresnel of `FresnelApproxEta(Ks)`, `(Kr)` |
//! | `translucent` | pbrt-v1: Lambert + Blinn glossy reflection and their mirror images into transmission |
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
//! An unknown material type becomes `matte` with its defaults and a
//! warning naming the directive's file:line. Every material takes a
//! `bumpmap` float texture ([`Bumped`]).

mod bump;
mod coated;
mod conductor;
mod dielectric;
mod diffuse;
mod diffuse_transmission;
mod glass;
mod matte;
pub mod measured;
mod metal;
mod mirror;
mod mix;
mod plastic;
mod shinymetal;
mod substrate;
mod translucent;
mod uber;
mod v4_params;

pub use bump::{Bumped, bump_interaction};
pub use coated::{CoatedConductor, CoatedDiffuse};
pub use conductor::Conductor;
pub use dielectric::{Dielectric, ThinDielectric};
pub use diffuse::Diffuse;
pub use diffuse_transmission::DiffuseTransmission;
pub use glass::Glass;
pub use matte::Matte;
pub use measured::Measured;
pub use metal::Metal;
pub use mirror::Mirror;
pub use mix::MixMaterial;
pub use plastic::Plastic;
pub use shinymetal::ShinyMetal;
pub use substrate::Substrate;
pub use translucent::Translucent;
pub use uber::Uber;

use std::collections::HashMap;
use std::sync::Arc;

use nyquist_scene::info::{
    BoolParam, ComponentInfo, FloatParam, IntParam, ParamDoc, RgbParam, StrParam,
};
use nyquist_scene::params::ParamSet;
use nyquist_scene::scene_desc::MaterialDesc;
use nyquist_scene::suggest::did_you_mean;
use nyquist_scene::{Rgb, SurfaceInteraction};

use crate::bxdf::{Bsdf, MicrofacetDistribution, roughness_to_alpha};
use crate::error::{RenderError, warn_at};
use crate::textures::{
    FloatTexture, SpectrumTexture, TextureEvalContext, TextureTable, float_param, spectrum_param,
};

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
    /// False if the BSDF never depends on texture differentials (every
    /// texture constant): the hit's differentials are then not computed.
    fn uses_differentials(&self) -> bool {
        true
    }
    /// `Some(R)` if the BSDF is one Lambertian lobe of the constant
    /// reflectance `R` at every hit, or no lobe when `R` is black (`matte`
    /// with a constant `Kd` and `sigma` 0, pbrt-v4's `diffuse` with a
    /// constant `reflectance`; no bump map): the materials the lane path
    /// tracer handles.
    fn constant_lambertian(&self) -> Option<Rgb> {
        None
    }
    /// True if the BSDF reads the shading normal's derivatives (`dndu`,
    /// `dndv`: bump mapping); otherwise hits leave them zero.
    fn uses_normal_derivatives(&self) -> bool {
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
    fn uses_differentials(&self) -> bool {
        false
    }
}

/// The empty BSDF frame at a hit.
#[inline]
pub(crate) fn frame(si: &SurfaceInteraction) -> Bsdf {
    Bsdf::new(si.n, si.shading_n, si.shading_dpdu)
}

/// A material parameter that may vary over the surface: one that a texture
/// lookup, and so the texture differentials, can change.
pub(crate) trait Varies {
    /// False if the parameter is the same at every hit.
    fn varies(&self) -> bool;
}

impl<T: 'static> Varies for Arc<dyn crate::textures::Texture<T>> {
    fn varies(&self) -> bool {
        self.constant_value().is_none()
    }
}

impl Varies for Roughness {
    fn varies(&self) -> bool {
        self.u.varies() || self.v.varies()
    }
}

/// True if some parameter varies: [`Material::uses_differentials`] of a
/// material with these parameters and no other use of differentials.
pub(crate) fn any_varies(params: &[&dyn Varies]) -> bool {
    params.iter().any(|p| p.varies())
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
    /// Reads `roughness` (declared by `rough`, or `uroughness`/`vroughness`
    /// where `anisotropic`, defaulting to it), `remaproughness` and nyquist's
    /// `distribution`.
    pub fn read(
        p: &ParamSet,
        rough: &FloatParam,
        anisotropic: bool,
        textures: &TextureTable,
    ) -> Result<Self, RenderError> {
        let r = float_tex(p, rough, textures)?;
        let (u, v) = if anisotropic {
            let along = |d: &ParamDoc| -> Result<FloatTexture, RenderError> {
                if p.contains(d.name) {
                    float_param(p, d.name, rough.default, textures)
                } else {
                    Ok(r.clone())
                }
            };
            (along(&UROUGHNESS)?, along(&VROUGHNESS)?)
        } else {
            (r.clone(), r)
        };
        let kind = match DIST.read(p)?.as_str() {
            "trowbridgereitz" | "ggx" => DistKind::TrowbridgeReitz,
            "beckmann" => DistKind::Beckmann,
            "blinn" => DistKind::Blinn,
            other => {
                return Err(p
                    .error_at(
                        DIST.name,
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
            remap: REMAP.read(p)?,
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

/// A float parameter that may be a texture, read through its declaration.
pub(crate) fn float_tex(
    p: &ParamSet,
    d: &FloatParam,
    t: &TextureTable,
) -> Result<FloatTexture, RenderError> {
    float_param(p, d.name, d.default, t)
}

/// An RGB parameter that may be a texture, read through its declaration.
pub(crate) fn rgb_tex(
    p: &ParamSet,
    d: &RgbParam,
    t: &TextureTable,
) -> Result<SpectrumTexture, RenderError> {
    spectrum_param(p, d.name, d.default_rgb(), t)
}

/// The glossy materials' roughness (each material sets its default and doc).
const ROUGHNESS: FloatParam =
    FloatParam::new("roughness", 0.1, "microfacet roughness").listed_as("float texture");
const UROUGHNESS: ParamDoc = ParamDoc::derived(
    "uroughness",
    "float texture",
    "roughness",
    "roughness along u",
);
const VROUGHNESS: ParamDoc = ParamDoc::derived(
    "vroughness",
    "float texture",
    "roughness",
    "roughness along v",
);
const REMAP: BoolParam = BoolParam::new(
    "remaproughness",
    true,
    "map roughness to alpha (pbrt-v3); false: roughness is alpha",
);
const DIST: StrParam = StrParam::new(
    "distribution",
    "trowbridgereitz",
    "nyquist: trowbridgereitz, beckmann, or blinn (pbrt-v1 plastic, exponent 1/roughness)",
);
const BUMP: ParamDoc =
    ParamDoc::optional("bumpmap", "float texture", "displacement for bump mapping");

/// The parameters of a material with two colours and an anisotropic glossy lobe.
const fn anisotropic(colours: [ParamDoc; 2], rough: FloatParam) -> [ParamDoc; 8] {
    [
        colours[0],
        colours[1],
        rough.decl(),
        UROUGHNESS,
        VROUGHNESS,
        REMAP.decl(),
        DIST.decl(),
        BUMP,
    ]
}

/// pbrt-v4's bump map (read as `bumpmap`).
const DISPLACEMENT: ParamDoc = ParamDoc::optional(
    "displacement",
    "float texture",
    "pbrt-v4 bump map (as bumpmap)",
);
const V4_ETA: FloatParam = FloatParam::new(
    "eta",
    1.5,
    "index of refraction; a spectrum is averaged with weight y*D65",
)
.listed_as("float or spectrum");
const V4_ROUGH: FloatParam = FloatParam::new("roughness", 0.0, "microfacet roughness (0: smooth)")
    .listed_as("float texture");
const V4_UROUGH: ParamDoc =
    ParamDoc::derived("uroughness", "float texture", "roughness", "along u");
const V4_VROUGH: ParamDoc =
    ParamDoc::derived("vroughness", "float texture", "roughness", "along v");
const V4_REMAP: BoolParam = BoolParam::new(
    "remaproughness",
    true,
    "alpha = sqrt(roughness) (pbrt-v4); false: roughness is alpha",
);
const THICKNESS: FloatParam =
    FloatParam::new("thickness", 0.01, "layer thickness").listed_as("float texture");
const ALBEDO: RgbParam = RgbParam::new(
    "albedo",
    [0.0; 3],
    "scattering albedo of the layer's medium",
)
.listed_as("spectrum texture");
const G: FloatParam = FloatParam::new(
    "g",
    0.0,
    "Henyey-Greenstein asymmetry of the layer's medium",
)
.listed_as("float texture");
const LAYER_MAXDEPTH: IntParam =
    IntParam::new("maxdepth", 10, "most scattering events per random walk");
const LAYER_NSAMPLES: IntParam = IntParam::new("nsamples", 1, "random walks per evaluation");
const V4_REFLECTANCE: RgbParam =
    RgbParam::new("reflectance", [0.5; 3], "albedo (rgb, spectrum or texture)")
        .listed_as("spectrum texture");
const CONDUCTOR_ETA: ParamDoc = ParamDoc::derived(
    "eta",
    "spectrum texture",
    "metal-Cu-eta",
    "real index (named spectrum, SPD file, pairs or rgb)",
);
const CONDUCTOR_K: ParamDoc =
    ParamDoc::derived("k", "spectrum texture", "metal-Cu-k", "absorption");
const CONDUCTOR_REFLECTANCE: ParamDoc = ParamDoc::optional(
    "reflectance",
    "spectrum texture",
    "instead of eta/k: eta 1, k = 2 sqrt(r)/sqrt(1-r)",
);
const INTERFACE_ROUGHNESS: FloatParam = FloatParam::new(
    "interface.roughness",
    0.0,
    "coat roughness (also interface.uroughness/.vroughness)",
)
.listed_as("float texture");
const INTERFACE_UROUGHNESS: ParamDoc = ParamDoc::derived(
    "interface.uroughness",
    "float texture",
    "interface.roughness",
    "coat roughness along u",
);
const INTERFACE_VROUGHNESS: ParamDoc = ParamDoc::derived(
    "interface.vroughness",
    "float texture",
    "interface.roughness",
    "coat roughness along v",
);
const INTERFACE_ETA: FloatParam =
    FloatParam::new("interface.eta", 1.5, "coat index").listed_as("float or spectrum");
const CONDUCTOR_ROUGHNESS: FloatParam = FloatParam::new(
    "conductor.roughness",
    0.0,
    "base roughness (also conductor.uroughness/.vroughness)",
)
.listed_as("float texture");
const CONDUCTOR_UROUGHNESS: ParamDoc = ParamDoc::derived(
    "conductor.uroughness",
    "float texture",
    "conductor.roughness",
    "base roughness along u",
);
const CONDUCTOR_VROUGHNESS: ParamDoc = ParamDoc::derived(
    "conductor.vroughness",
    "float texture",
    "conductor.roughness",
    "base roughness along v",
);
const CONDUCTOR_DOT_ETA: ParamDoc = ParamDoc::derived(
    "conductor.eta",
    "spectrum texture",
    "metal-Cu-eta",
    "base real index (relative to the coat)",
);
const CONDUCTOR_DOT_K: ParamDoc = ParamDoc::derived(
    "conductor.k",
    "spectrum texture",
    "metal-Cu-k",
    "base absorption",
);
const COATED_CONDUCTOR_REFLECTANCE: ParamDoc = ParamDoc::optional(
    "reflectance",
    "spectrum texture",
    "instead of conductor.eta/k",
);
const DT_REFLECTANCE: RgbParam =
    RgbParam::new("reflectance", [0.25; 3], "diffuse reflectance").listed_as("spectrum texture");
const DT_TRANSMITTANCE: RgbParam =
    RgbParam::new("transmittance", [0.25; 3], "diffuse transmittance")
        .listed_as("spectrum texture");
const DT_SCALE: FloatParam = FloatParam::new("scale", 1.0, "factor on both");
const MIX_MATERIALS: ParamDoc =
    ParamDoc::optional("materials", "string[2]", "pbrt-v4: the two named materials");
const MIX_NAMED1: ParamDoc =
    ParamDoc::optional("namedmaterial1", "string", "pbrt-v3: weighted by amount");
const MIX_NAMED2: ParamDoc = ParamDoc::optional(
    "namedmaterial2",
    "string",
    "pbrt-v3: weighted by 1 - amount",
);
const MIX_AMOUNT: FloatParam =
    FloatParam::new("amount", 0.5, "mixing weight").listed_as("float texture");

static MATERIAL_INFOS: &[ComponentInfo] = &[
    ComponentInfo {
        name: "matte",
        doc: "diffuse: Lambert, or Oren-Nayar for sigma > 0",
        params: &[matte::KD.decl(), matte::SIGMA.decl(), BUMP],
    },
    ComponentInfo {
        name: "plastic",
        doc: "Lambert(Kd) + Torrance-Sparrow(Ks) with pbrt's dielectric Fresnel (1.5, 1)",
        params: &[
            plastic::KD.decl(),
            plastic::KS.decl(),
            plastic::ROUGHNESS.decl(),
            REMAP.decl(),
            DIST.decl(),
            BUMP,
        ],
    },
    ComponentInfo {
        name: "mirror",
        doc: "perfect specular reflection",
        params: &[mirror::KR.decl(), BUMP],
    },
    ComponentInfo {
        name: "glass",
        doc: "dielectric: specular reflection and refraction with the Fresnel term, or rough (microfacet, Walter et al. 2007) when a roughness is non-zero",
        params: &[
            glass::KR.decl(),
            glass::KT.decl(),
            glass::INDEX.decl(),
            glass::ETA.decl(),
            glass::UROUGHNESS.decl(),
            glass::VROUGHNESS.decl(),
            glass::REMAPROUGHNESS.decl(),
            BUMP,
        ],
    },
    ComponentInfo {
        name: "metal",
        doc: "Torrance-Sparrow with the conductor Fresnel term (default copper)",
        params: &anisotropic([metal::ETA.decl(), metal::K.decl()], metal::ROUGHNESS),
    },
    ComponentInfo {
        name: "substrate",
        doc: "Ashikhmin-Shirley diffuse substrate under a glossy coat",
        params: &anisotropic(
            [substrate::KD.decl(), substrate::KS.decl()],
            substrate::ROUGHNESS,
        ),
    },
    ComponentInfo {
        name: "uber",
        doc: "Lambert + glossy + specular reflection + specular transmission, with opacity",
        params: &[
            uber::KD.decl(),
            uber::KS.decl(),
            uber::KR.decl(),
            uber::KT.decl(),
            uber::ROUGHNESS.decl(),
            ParamDoc {
                doc: "along u",
                ..UROUGHNESS
            },
            ParamDoc {
                doc: "along v",
                ..VROUGHNESS
            },
            glass::ETA
                .with_doc("index of refraction (also `index`)")
                .decl(),
            glass::INDEX.with_doc("index of refraction").decl(),
            uber::OPACITY.decl(),
            REMAP.decl(),
            DIST.decl(),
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
            shinymetal::KS.decl(),
            shinymetal::KR.decl(),
            shinymetal::ROUGHNESS.decl(),
            BUMP,
        ],
    },
    ComponentInfo {
        name: "translucent",
        doc: "pbrt-v1: Lambert + Blinn glossy, reflected (reflect) and mirrored into transmission (transmit)",
        params: &[
            translucent::KD.decl(),
            translucent::KS.decl(),
            translucent::REFLECT.decl(),
            translucent::TRANSMIT.decl(),
            translucent::ROUGHNESS.decl(),
            BUMP,
        ],
    },
    ComponentInfo {
        name: "diffuse",
        doc: "pbrt-v4: Lambertian reflection",
        params: &[V4_REFLECTANCE.decl(), DISPLACEMENT],
    },
    ComponentInfo {
        name: "dielectric",
        doc: "pbrt-v4: smooth or rough (Walter et al. 2007) dielectric",
        params: &[
            V4_ETA.decl(),
            V4_ROUGH.decl(),
            V4_UROUGH,
            V4_VROUGH,
            V4_REMAP.decl(),
            DISPLACEMENT,
        ],
    },
    ComponentInfo {
        name: "thindielectric",
        doc: "pbrt-v4: thin slab, mirror reflection and undeviated transmission",
        params: &[V4_ETA.decl(), DISPLACEMENT],
    },
    ComponentInfo {
        name: "conductor",
        doc: "pbrt-v4: smooth or rough conductor; spectral eta/k fitted per channel",
        params: &[
            CONDUCTOR_ETA,
            CONDUCTOR_K,
            CONDUCTOR_REFLECTANCE,
            V4_ROUGH.decl(),
            V4_UROUGH,
            V4_VROUGH,
            V4_REMAP.decl(),
            DISPLACEMENT,
        ],
    },
    ComponentInfo {
        name: "coateddiffuse",
        doc: "pbrt-v4: dielectric coat over a diffuse base (stochastic layered BSDF)",
        params: &[
            V4_REFLECTANCE.with_doc("base albedo").decl(),
            V4_ROUGH.decl(),
            V4_UROUGH,
            V4_VROUGH,
            V4_ETA.decl(),
            THICKNESS.decl(),
            ALBEDO.decl(),
            G.decl(),
            LAYER_MAXDEPTH.decl(),
            LAYER_NSAMPLES.decl(),
            V4_REMAP.decl(),
            DISPLACEMENT,
        ],
    },
    ComponentInfo {
        name: "coatedconductor",
        doc: "pbrt-v4: dielectric coat over a conductor (stochastic layered BSDF)",
        params: &[
            INTERFACE_ROUGHNESS.decl(),
            INTERFACE_UROUGHNESS,
            INTERFACE_VROUGHNESS,
            INTERFACE_ETA.decl(),
            CONDUCTOR_ROUGHNESS.decl(),
            CONDUCTOR_UROUGHNESS,
            CONDUCTOR_VROUGHNESS,
            CONDUCTOR_DOT_ETA,
            CONDUCTOR_DOT_K,
            COATED_CONDUCTOR_REFLECTANCE,
            THICKNESS.decl(),
            ALBEDO.decl(),
            G.decl(),
            LAYER_MAXDEPTH.decl(),
            LAYER_NSAMPLES.decl(),
            V4_REMAP.decl(),
            DISPLACEMENT,
        ],
    },
    ComponentInfo {
        name: "diffusetransmission",
        doc: "pbrt-v4: Lambertian reflection and transmission",
        params: &[
            DT_REFLECTANCE.decl(),
            DT_TRANSMITTANCE.decl(),
            DT_SCALE.decl(),
            DISPLACEMENT,
        ],
    },
    ComponentInfo {
        name: "mix",
        doc: "one of two named materials per hit (pbrt-v4: the second with probability amount)",
        params: &[MIX_MATERIALS, MIX_NAMED1, MIX_NAMED2, MIX_AMOUNT.decl()],
    },
    ComponentInfo {
        name: "none",
        doc: "no surface (rays pass through); also `interface`",
        params: &[],
    },
];

/// The materials nyquist knows, with their parameters.
pub fn material_infos() -> &'static [ComponentInfo] {
    MATERIAL_INFOS
}

fn index_param(p: &ParamSet) -> Result<f32, RenderError> {
    let eta = if p.contains(glass::ETA.name) {
        glass::ETA.read(p)?
    } else {
        glass::INDEX.read(p)?
    };
    p.mark_used(glass::INDEX.name);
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
fn mix_materials(p: &ParamSet, named: &NamedMaterials) -> Result<MaterialPair, RenderError> {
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
    let bump = if p.contains(BUMP.name) {
        Some(float_param(p, BUMP.name, 0.0, textures)?)
    } else if p.contains(DISPLACEMENT.name) {
        Some(float_param(p, DISPLACEMENT.name, 0.0, textures)?)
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
        "glass" => Arc::new(Glass::new(p, textures, index_param(p)?)?),
        "metal" => Arc::new(Metal::new(p, textures)?),
        "substrate" => Arc::new(Substrate::new(p, textures)?),
        "uber" => Arc::new(Uber::new(p, textures, index_param(p)?)?),
        "shinymetal" => Arc::new(ShinyMetal::new(p, textures)?),
        "translucent" => Arc::new(Translucent::new(p, textures)?),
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
                amount: float_tex(p, &MIX_AMOUNT, textures)?,
            })
        }
        measured if Measured::new(measured).is_some() => {
            Arc::new(Measured::new(measured).expect("checked"))
        }
        other => {
            warnings.push(warn_at(
                &loc,
                format!(
                    "unknown material \"{other}\"{}: using matte (Kd 0.5) instead",
                    did_you_mean(other, material_infos().iter().map(|i| i.name))
                ),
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
