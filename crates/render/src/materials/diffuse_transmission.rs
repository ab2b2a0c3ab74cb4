//! pbrt-v4's `diffusetransmission` material.

use nyquist_scene::params::ParamSet;
use nyquist_scene::{Rgb, SurfaceInteraction};

use super::any_varies;
use super::{Material, frame};
use crate::bxdf::{Bsdf, Bxdf, DiffuseTransmissionBxdf};
use crate::error::RenderError;
use crate::textures::{SpectrumTexture, TextureEvalContext, TextureTable, reflectance_param};

/// Lambertian reflection and transmission, both scaled by `scale`.
#[derive(Debug)]
pub struct DiffuseTransmission {
    reflectance: SpectrumTexture,
    transmittance: SpectrumTexture,
    scale: f32,
}

impl DiffuseTransmission {
    /// Reads `reflectance` (0.25), `transmittance` (0.25) and `scale` (1).
    pub fn new(p: &ParamSet, t: &TextureTable) -> Result<Self, RenderError> {
        Ok(DiffuseTransmission {
            reflectance: reflectance_param(p, "reflectance", Rgb::splat(0.25), t)?,
            transmittance: reflectance_param(p, "transmittance", Rgb::splat(0.25), t)?,
            scale: p.float("scale", 1.0)?,
        })
    }
}

impl Material for DiffuseTransmission {
    fn uses_differentials(&self) -> bool {
        any_varies(&[&self.reflectance, &self.transmittance])
    }
    fn bsdf(&self, si: &SurfaceInteraction, ctx: &TextureEvalContext) -> Option<Bsdf> {
        let mut b = frame(si);
        let c = |v: Rgb| (v * self.scale).map(|x| x.clamp(0.0, 1.0));
        b.add(Bxdf::DiffuseTransmission(DiffuseTransmissionBxdf {
            r: c(self.reflectance.evaluate(ctx)),
            t: c(self.transmittance.evaluate(ctx)),
        }));
        Some(b)
    }
}
