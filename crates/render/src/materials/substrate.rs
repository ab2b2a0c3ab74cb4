//! The substrate material.

use nyquist_scene::SurfaceInteraction;
use nyquist_scene::info::{FloatParam, RgbParam};
use nyquist_scene::params::ParamSet;

use super::any_varies;
use super::{Material, Roughness, frame, rgb_tex};
use crate::bxdf::{Bsdf, Bxdf, FresnelBlend};
use crate::error::RenderError;
use crate::textures::{SpectrumTexture, TextureEvalContext, TextureTable};

pub(super) const KD: RgbParam =
    RgbParam::new("Kd", [0.5; 3], "diffuse reflectance").listed_as("rgb texture");
pub(super) const KS: RgbParam =
    RgbParam::new("Ks", [0.5; 3], "coat reflectance at normal incidence").listed_as("rgb texture");
/// pbrt's substrate has only `uroughness`/`vroughness`; nyquist also
/// takes `roughness` for both (their default).
pub(super) const ROUGHNESS: FloatParam =
    super::ROUGHNESS.with_doc("roughness along u and v unless given separately (nyquist)");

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
        let kd = rgb_tex(p, &KD, t)?;
        let ks = rgb_tex(p, &KS, t)?;
        let rough = Roughness::read(p, &ROUGHNESS, true, t)?;
        Ok(Substrate { kd, ks, rough })
    }
}

impl Material for Substrate {
    fn uses_differentials(&self) -> bool {
        any_varies(&[&self.kd, &self.ks, &self.rough])
    }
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
