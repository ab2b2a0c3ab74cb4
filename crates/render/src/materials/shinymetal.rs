//! pbrt-v1's `shinymetal`.

use nyquist_scene::params::ParamSet;
use nyquist_scene::{Rgb, SurfaceInteraction};

use nyquist_scene::info::{FloatParam, RgbParam};

use super::any_varies;
use super::{Material, float_tex, frame, rgb_tex};
use crate::bxdf::{
    Bsdf, Bxdf, Fresnel, MicrofacetDistribution, SpecularReflection, TorranceSparrow, approx_eta,
};
use crate::error::RenderError;
use crate::textures::{FloatTexture, SpectrumTexture, TextureEvalContext, TextureTable};

pub(super) const KS: RgbParam = RgbParam::new(
    "Ks",
    [1.0; 3],
    "normal-incidence reflectance of the glossy lobe",
)
.listed_as("rgb texture");
pub(super) const KR: RgbParam =
    RgbParam::new("Kr", [1.0; 3], "normal-incidence reflectance of the mirror")
        .listed_as("rgb texture");
pub(super) const ROUGHNESS: FloatParam =
    FloatParam::new("roughness", 0.1, "Blinn exponent 1/roughness").listed_as("float texture");

/// pbrt-v1's (and v2's) `shinymetal`: a Blinn microfacet lobe and a perfect
/// mirror, each with pbrt-v1's approximate conductor Fresnel term of
/// `k = 0` and the index whose normal reflectance is `Ks` (glossy) or `Kr`
/// (mirror): `FresnelApproxEta`. The lobes themselves are unscaled.
#[derive(Debug)]
pub struct ShinyMetal {
    ks: SpectrumTexture,
    kr: SpectrumTexture,
    roughness: FloatTexture,
}

impl ShinyMetal {
    /// Reads `Ks` (1), `Kr` (1) and `roughness` (0.1; the Blinn exponent is
    /// 1/roughness).
    pub fn new(p: &ParamSet, t: &TextureTable) -> Result<Self, RenderError> {
        Ok(ShinyMetal {
            ks: rgb_tex(p, &KS, t)?,
            kr: rgb_tex(p, &KR, t)?,
            roughness: float_tex(p, &ROUGHNESS, t)?,
        })
    }
}

/// pbrt-v1's `Spectrum::Clamp()`: negative values to 0.
pub(crate) fn clamp_positive(c: Rgb) -> Rgb {
    c.map(|v| v.max(0.0))
}

impl Material for ShinyMetal {
    fn uses_differentials(&self) -> bool {
        any_varies(&[&self.ks, &self.kr, &self.roughness])
    }
    fn bsdf(&self, si: &SurfaceInteraction, ctx: &TextureEvalContext) -> Option<Bsdf> {
        let mut b = frame(si);
        let spec = clamp_positive(self.ks.evaluate(ctx));
        let r = clamp_positive(self.kr.evaluate(ctx));
        let rough = self.roughness.evaluate(ctx);
        b.add(Bxdf::TorranceSparrow(TorranceSparrow {
            r: Rgb::WHITE,
            distribution: MicrofacetDistribution::Blinn {
                exponent: 1.0 / rough.max(1e-4),
            },
            fresnel: Fresnel::ConductorApprox {
                eta: approx_eta(spec),
                k: Rgb::BLACK,
            },
        }));
        b.add(Bxdf::SpecularReflection(SpecularReflection {
            r: Rgb::WHITE,
            fresnel: Fresnel::ConductorApprox {
                eta: approx_eta(r),
                k: Rgb::BLACK,
            },
        }));
        Some(b)
    }
}
