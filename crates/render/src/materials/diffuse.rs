//! pbrt-v4's `diffuse` material.

use nyquist_scene::params::ParamSet;
use nyquist_scene::{Rgb, SurfaceInteraction};

use super::any_varies;
use super::{Material, frame};
use crate::bxdf::{Bsdf, Bxdf, Lambertian};
use crate::error::RenderError;
use crate::textures::{SpectrumTexture, TextureEvalContext, TextureTable, reflectance_param};

/// Lambertian reflection of `reflectance` (default 0.5, clamped to [0, 1]).
#[derive(Debug)]
pub struct Diffuse {
    reflectance: SpectrumTexture,
}

impl Diffuse {
    /// Reads `reflectance`.
    pub fn new(p: &ParamSet, t: &TextureTable) -> Result<Self, RenderError> {
        Ok(Diffuse {
            reflectance: reflectance_param(p, "reflectance", Rgb::splat(0.5), t)?,
        })
    }
}

impl Material for Diffuse {
    fn bsdf(&self, si: &SurfaceInteraction, ctx: &TextureEvalContext) -> Option<Bsdf> {
        let mut b = frame(si);
        let r = self.reflectance.evaluate(ctx).map(|c| c.clamp(0.0, 1.0));
        if !r.is_black() {
            b.add(Bxdf::Lambertian(Lambertian { r }));
        }
        Some(b)
    }
    fn uses_differentials(&self) -> bool {
        any_varies(&[&self.reflectance])
    }
    fn constant_lambertian(&self) -> Option<Rgb> {
        Some(
            self.reflectance
                .constant_value()?
                .map(|c| c.clamp(0.0, 1.0)),
        )
    }
}
