//! The matte material.

use nyquist_scene::params::ParamSet;
use nyquist_scene::{Rgb, SurfaceInteraction};

use nyquist_scene::info::{FloatParam, RgbParam};

use super::any_varies;
use super::{Material, float_tex, frame, rgb_tex};
use crate::bxdf::{Bsdf, Bxdf, Lambertian, OrenNayar};
use crate::error::RenderError;
use crate::textures::{FloatTexture, SpectrumTexture, TextureEvalContext, TextureTable};

pub(super) const KD: RgbParam =
    RgbParam::new("Kd", [0.5; 3], "reflectance").listed_as("rgb texture");
pub(super) const SIGMA: FloatParam =
    FloatParam::new("sigma", 0.0, "Oren-Nayar slope deviation, degrees").listed_as("float texture");

/// Diffuse reflection: Lambert, or Oren–Nayar where `sigma` > 0.
#[derive(Debug)]
pub struct Matte {
    kd: SpectrumTexture,
    sigma: FloatTexture,
}

impl Matte {
    /// Reads `Kd` (0.5) and `sigma` (0).
    pub fn new(p: &ParamSet, t: &TextureTable) -> Result<Self, RenderError> {
        Ok(Matte {
            kd: rgb_tex(p, &KD, t)?,
            sigma: float_tex(p, &SIGMA, t)?,
        })
    }

    /// A Lambertian matte of constant reflectance (for tests and examples).
    pub fn constant(kd: Rgb) -> Self {
        use std::sync::Arc;
        Matte {
            kd: Arc::new(crate::textures::ConstantTexture(kd)),
            sigma: Arc::new(crate::textures::ConstantTexture(0.0)),
        }
    }
}

impl Material for Matte {
    fn bsdf(&self, si: &SurfaceInteraction, ctx: &TextureEvalContext) -> Option<Bsdf> {
        let mut b = frame(si);
        let r = self.kd.evaluate(ctx).map(|c| c.clamp(0.0, f32::INFINITY));
        if !r.is_black() {
            let sigma = self.sigma.evaluate(ctx).clamp(0.0, 90.0);
            b.add(if sigma == 0.0 {
                Bxdf::Lambertian(Lambertian { r })
            } else {
                Bxdf::OrenNayar(OrenNayar::new(r, sigma))
            });
        }
        Some(b)
    }
    fn uses_differentials(&self) -> bool {
        any_varies(&[&self.kd, &self.sigma])
    }
    fn constant_lambertian(&self) -> Option<Rgb> {
        let sigma = self.sigma.constant_value()?.clamp(0.0, 90.0);
        let r = self
            .kd
            .constant_value()?
            .map(|c| c.clamp(0.0, f32::INFINITY));
        (sigma == 0.0).then_some(r)
    }
}
