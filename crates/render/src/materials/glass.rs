//! The glass material.

use nyquist_scene::SurfaceInteraction;
use nyquist_scene::info::{BoolParam, FloatParam, RgbParam};
use nyquist_scene::params::ParamSet;

use super::{Material, frame, rgb_tex};
use crate::bxdf::{Bsdf, Bxdf, Fresnel, SpecularReflection, SpecularTransmission};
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
    "rough glass is not implemented (warning)",
);
pub(super) const VROUGHNESS: FloatParam = UROUGHNESS.with_name("vroughness");
pub(super) const REMAPROUGHNESS: BoolParam = super::REMAP.with_doc("accepted");

/// Smooth dielectric: specular reflection (Kr) and refraction (Kt) weighted
/// by the Fresnel term of index `eta` (outside: 1).
#[derive(Debug)]
pub struct Glass {
    kr: SpectrumTexture,
    kt: SpectrumTexture,
    eta: f32,
    /// True if a non-zero roughness was given (rendered smooth).
    pub rough: bool,
}

impl Glass {
    /// Reads `Kr` (1), `Kt` (1), roughness parameters (accepted), with index `eta`.
    pub fn new(p: &ParamSet, t: &TextureTable, eta: f32) -> Result<Self, RenderError> {
        let ur = UROUGHNESS.read(p)?;
        let vr = VROUGHNESS.read(p)?;
        let _ = REMAPROUGHNESS.read(p)?;
        Ok(Glass {
            kr: rgb_tex(p, &KR, t)?,
            kt: rgb_tex(p, &KT, t)?,
            eta,
            rough: ur != 0.0 || vr != 0.0,
        })
    }
}

impl Material for Glass {
    fn bsdf(&self, si: &SurfaceInteraction, ctx: &TextureEvalContext) -> Option<Bsdf> {
        let mut b = frame(si);
        let r = self.kr.evaluate(ctx);
        let t = self.kt.evaluate(ctx);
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
