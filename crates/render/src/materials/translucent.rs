//! pbrt-v1's `translucent`.

use nyquist_scene::params::ParamSet;
use nyquist_scene::{Rgb, SurfaceInteraction};

use super::shinymetal::clamp_positive;
use nyquist_scene::info::{FloatParam, RgbParam};

use super::any_varies;
use super::{Material, float_tex, frame, rgb_tex};
use crate::bxdf::{
    BrdfToBtdf, Bsdf, Bxdf, Fresnel, Lambertian, MicrofacetDistribution, ReflectionLobe,
    TorranceSparrow,
};
use crate::error::RenderError;
use crate::textures::{FloatTexture, SpectrumTexture, TextureEvalContext, TextureTable};

pub(super) const KD: RgbParam = RgbParam::new("Kd", [1.0; 3], "diffuse").listed_as("rgb texture");
pub(super) const KS: RgbParam = RgbParam::new("Ks", [1.0; 3], "glossy").listed_as("rgb texture");
pub(super) const REFLECT: RgbParam =
    RgbParam::new("reflect", [0.5; 3], "fraction reflected").listed_as("rgb texture");
pub(super) const TRANSMIT: RgbParam =
    RgbParam::new("transmit", [0.5; 3], "fraction transmitted").listed_as("rgb texture");
pub(super) const ROUGHNESS: FloatParam = super::shinymetal::ROUGHNESS;

/// pbrt-v1's (and v2's) `translucent`: Lambert(`reflect`·Kd) and its
/// mirror image into transmission (`transmit`·Kd), a Blinn glossy lobe
/// (`reflect`·Ks, exponent 1/roughness, dielectric Fresnel (1.5, 1) as
/// pbrt-v1's plastic) and its mirror image (`transmit`·Ks). Transmission is
/// the reflection lobe with the incident direction mirrored through the
/// surface (pbrt-v1's `BRDFToBTDF`), not refraction.
#[derive(Debug)]
pub struct Translucent {
    kd: SpectrumTexture,
    ks: SpectrumTexture,
    reflect: SpectrumTexture,
    transmit: SpectrumTexture,
    roughness: FloatTexture,
}

impl Translucent {
    /// Reads `Kd` (1), `Ks` (1), `reflect` (0.5), `transmit` (0.5) and
    /// `roughness` (0.1), pbrt-v1's defaults.
    pub fn new(p: &ParamSet, t: &TextureTable) -> Result<Self, RenderError> {
        Ok(Translucent {
            kd: rgb_tex(p, &KD, t)?,
            ks: rgb_tex(p, &KS, t)?,
            reflect: rgb_tex(p, &REFLECT, t)?,
            transmit: rgb_tex(p, &TRANSMIT, t)?,
            roughness: float_tex(p, &ROUGHNESS, t)?,
        })
    }
}

impl Material for Translucent {
    fn uses_differentials(&self) -> bool {
        any_varies(&[
            &self.kd,
            &self.ks,
            &self.reflect,
            &self.transmit,
            &self.roughness,
        ])
    }
    fn bsdf(&self, si: &SurfaceInteraction, ctx: &TextureEvalContext) -> Option<Bsdf> {
        let mut b = frame(si);
        let r = clamp_positive(self.reflect.evaluate(ctx));
        let t = clamp_positive(self.transmit.evaluate(ctx));
        if r.is_black() && t.is_black() {
            return Some(b);
        }
        let kd = clamp_positive(self.kd.evaluate(ctx));
        if !kd.is_black() {
            if !r.is_black() {
                b.add(Bxdf::Lambertian(Lambertian { r: r * kd }));
            }
            if !t.is_black() {
                b.add(Bxdf::BrdfToBtdf(BrdfToBtdf {
                    lobe: ReflectionLobe::Lambertian(Lambertian { r: t * kd }),
                }));
            }
        }
        let ks = clamp_positive(self.ks.evaluate(ctx));
        if !ks.is_black() {
            let glossy = |scale: Rgb| TorranceSparrow {
                r: scale * ks,
                distribution: MicrofacetDistribution::Blinn {
                    exponent: 1.0 / self.roughness.evaluate(ctx).max(1e-4),
                },
                fresnel: Fresnel::Dielectric {
                    eta_i: 1.5,
                    eta_t: 1.0,
                },
            };
            if !r.is_black() {
                b.add(Bxdf::TorranceSparrow(glossy(r)));
            }
            if !t.is_black() {
                b.add(Bxdf::BrdfToBtdf(BrdfToBtdf {
                    lobe: ReflectionLobe::TorranceSparrow(glossy(t)),
                }));
            }
        }
        Some(b)
    }
}
