//! The glass material.

use nyquist_scene::params::ParamSet;
use nyquist_scene::{Rgb, SurfaceInteraction};

use super::{Material, frame};
use crate::bxdf::{Bsdf, Bxdf, Fresnel, SpecularReflection, SpecularTransmission};
use crate::error::RenderError;
use crate::textures::{SpectrumTexture, TextureEvalContext, TextureTable, spectrum_param};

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
        let ur = p.float("uroughness", 0.0)?;
        let vr = p.float("vroughness", 0.0)?;
        let _ = p.bool("remaproughness", true)?;
        Ok(Glass {
            kr: spectrum_param(p, "Kr", Rgb::WHITE, t)?,
            kt: spectrum_param(p, "Kt", Rgb::WHITE, t)?,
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
