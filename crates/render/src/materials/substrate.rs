//! The substrate material.

use nyquist_scene::params::ParamSet;
use nyquist_scene::{Rgb, SurfaceInteraction};

use super::{Material, Roughness, frame};
use crate::bxdf::{Bsdf, Bxdf, FresnelBlend};
use crate::error::RenderError;
use crate::textures::{SpectrumTexture, TextureEvalContext, TextureTable, spectrum_param};

/// A diffuse substrate under a glossy coat (Ashikhmin–Shirley).
#[derive(Debug)]
pub struct Substrate {
    kd: SpectrumTexture,
    ks: SpectrumTexture,
    rough: Roughness,
}

impl Substrate {
    /// Reads `Kd` (0.5), `Ks` (0.5), `uroughness`/`vroughness` (0.1), `remaproughness`.
    pub fn new(p: &ParamSet, t: &TextureTable) -> Result<Self, RenderError> {
        let kd = spectrum_param(p, "Kd", Rgb::splat(0.5), t)?;
        let ks = spectrum_param(p, "Ks", Rgb::splat(0.5), t)?;
        // substrate has no plain "roughness"; read u/v with default 0.1.
        let rough = Roughness::read(p, 0.1, true, t)?;
        Ok(Substrate { kd, ks, rough })
    }
}

impl Material for Substrate {
    fn bsdf(&self, si: &SurfaceInteraction, ctx: &TextureEvalContext) -> Option<Bsdf> {
        let mut b = frame(si);
        let rd = self.kd.evaluate(ctx);
        let rs = self.ks.evaluate(ctx);
        if !rd.is_black() || !rs.is_black() {
            b.add(Bxdf::FresnelBlend(FresnelBlend {
                rd,
                rs,
                distribution: self.rough.at(ctx),
            }));
        }
        Some(b)
    }
}
