//! The glass material.

use nyquist_scene::SurfaceInteraction;
use nyquist_scene::info::{BoolParam, FloatParam, RgbParam};
use nyquist_scene::params::ParamSet;

use super::any_varies;
use super::{Material, frame, rgb_tex};
use crate::bxdf::{
    Bsdf, Bxdf, DielectricBxdf, Fresnel, SpecularReflection, SpecularTransmission, TrowbridgeReitz,
    roughness_to_alpha,
};
use crate::error::RenderError;
use crate::textures::{SpectrumTexture, TextureEvalContext, TextureTable};

pub(super) const KR: RgbParam =
    RgbParam::new("Kr", [1.0; 3], "reflection scale").listed_as("rgb texture");
pub(super) const KT: RgbParam =
    RgbParam::new("Kt", [1.0; 3], "transmission scale").listed_as("rgb texture");
pub(super) const INDEX: FloatParam =
    FloatParam::new("index", 1.5, "index of refraction (pbrt-v1/v3)");
pub(super) const ETA: FloatParam =
    FloatParam::new("eta", 1.5, "index of refraction (pbrt-v3/v4 name)");
pub(super) const UROUGHNESS: FloatParam = FloatParam::new(
    "uroughness",
    0.0,
    "microfacet roughness along u (0 with vroughness 0: smooth glass); rough: Walter et al. 2007",
);
pub(super) const VROUGHNESS: FloatParam = UROUGHNESS.with_name("vroughness").with_doc("along v");
pub(super) const REMAPROUGHNESS: BoolParam = super::REMAP;

/// pbrt-v3's `glass`: a dielectric of index `eta` (outside: 1). Smooth
/// (both roughnesses 0): specular reflection (Kr) and refraction (Kt)
/// weighted by the Fresnel term. Rough: Trowbridge–Reitz microfacet
/// reflection and transmission (Walter et al. 2007, the lobe of pbrt-v4's
/// `dielectric`) scaled by Kr and Kt, with α from pbrt-v3's roughness
/// mapping when `remaproughness` is true.
#[derive(Debug)]
pub struct Glass {
    kr: SpectrumTexture,
    kt: SpectrumTexture,
    eta: f32,
    /// The microfacet distribution when a roughness is non-zero.
    pub rough: Option<TrowbridgeReitz>,
}

impl Glass {
    /// Reads `Kr` (1), `Kt` (1), `uroughness`/`vroughness` (0) and
    /// `remaproughness` (true), with index `eta`.
    pub fn new(p: &ParamSet, t: &TextureTable, eta: f32) -> Result<Self, RenderError> {
        let ur = UROUGHNESS.read(p)?;
        let vr = VROUGHNESS.read(p)?;
        let remap = REMAPROUGHNESS.read(p)?;
        for (d, r) in [(&UROUGHNESS, ur), (&VROUGHNESS, vr)] {
            if !(r.is_finite() && r >= 0.0) {
                return Err(p
                    .error_at(
                        d.name,
                        format!(
                            "glass: \"{}\" must be a non-negative number, got {r}",
                            d.name
                        ),
                    )
                    .into());
            }
        }
        let alpha = |r: f32| if remap { roughness_to_alpha(r) } else { r };
        Ok(Glass {
            kr: rgb_tex(p, &KR, t)?,
            kt: rgb_tex(p, &KT, t)?,
            eta,
            rough: (ur != 0.0 || vr != 0.0).then(|| TrowbridgeReitz {
                ax: alpha(ur),
                ay: alpha(vr),
            }),
        })
    }
}

impl Material for Glass {
    fn uses_differentials(&self) -> bool {
        any_varies(&[&self.kr, &self.kt])
    }
    fn bsdf(&self, si: &SurfaceInteraction, ctx: &TextureEvalContext) -> Option<Bsdf> {
        let mut b = frame(si);
        let r = self.kr.evaluate(ctx);
        let t = self.kt.evaluate(ctx);
        if let Some(distribution) = self.rough {
            if !(r.is_black() && t.is_black()) {
                b.add(Bxdf::Dielectric(DielectricBxdf {
                    eta: self.eta,
                    distribution,
                    kr: r,
                    kt: t,
                }));
            }
            return Some(b);
        }
        if !r.is_black() {
            b.add(Bxdf::SpecularReflection(SpecularReflection {
                r,
                fresnel: Fresnel::Dielectric {
                    eta_i: 1.0,
                    eta_t: self.eta,
                },
            }));
        }
        if !t.is_black() {
            b.add(Bxdf::SpecularTransmission(SpecularTransmission {
                t,
                eta_a: 1.0,
                eta_b: self.eta,
            }));
        }
        Some(b)
    }
}
