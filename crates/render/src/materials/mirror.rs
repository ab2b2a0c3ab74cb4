//! The mirror material.

use nyquist_scene::SurfaceInteraction;
use nyquist_scene::info::RgbParam;
use nyquist_scene::params::ParamSet;

use super::any_varies;
use super::{Material, frame, rgb_tex};
use crate::bxdf::{Bsdf, Bxdf, Fresnel, SpecularReflection};
use crate::error::RenderError;
use crate::textures::{SpectrumTexture, TextureEvalContext, TextureTable};

pub(super) const KR: RgbParam =
    RgbParam::new("Kr", [0.9; 3], "reflectance").listed_as("rgb texture");

/// A perfect mirror of reflectance Kr (no Fresnel falloff).
#[derive(Debug)]
pub struct Mirror {
    kr: SpectrumTexture,
}

impl Mirror {
    /// Reads `Kr` (0.9).
    pub fn new(p: &ParamSet, t: &TextureTable) -> Result<Self, RenderError> {
        Ok(Mirror {
            kr: rgb_tex(p, &KR, t)?,
        })
    }
}

impl Material for Mirror {
    fn uses_differentials(&self) -> bool {
        any_varies(&[&self.kr])
    }
    fn bsdf(&self, si: &SurfaceInteraction, ctx: &TextureEvalContext) -> Option<Bsdf> {
        let mut b = frame(si);
        let r = self.kr.evaluate(ctx);
        if !r.is_black() {
            b.add(Bxdf::SpecularReflection(SpecularReflection {
                r,
                fresnel: Fresnel::NoOp,
            }));
        }
        Some(b)
    }
}
