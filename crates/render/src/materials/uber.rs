//! The uber material.

use nyquist_scene::info::{FloatParam, RgbParam};
use nyquist_scene::params::ParamSet;
use nyquist_scene::{Rgb, SurfaceInteraction};

use super::any_varies;
use super::{Material, Roughness, frame, rgb_tex};
use crate::bxdf::{
    Bsdf, Bxdf, Fresnel, Lambertian, SpecularReflection, SpecularTransmission, TorranceSparrow,
};
use crate::error::RenderError;
use crate::textures::{SpectrumTexture, TextureEvalContext, TextureTable};

pub(super) const KD: RgbParam = RgbParam::new("Kd", [0.25; 3], "diffuse").listed_as("rgb texture");
pub(super) const KS: RgbParam = RgbParam::new("Ks", [0.25; 3], "glossy").listed_as("rgb texture");
pub(super) const KR: RgbParam =
    RgbParam::new("Kr", [0.0; 3], "specular reflection").listed_as("rgb texture");
pub(super) const KT: RgbParam =
    RgbParam::new("Kt", [0.0; 3], "specular transmission").listed_as("rgb texture");
pub(super) const OPACITY: RgbParam =
    RgbParam::new("opacity", [1.0; 3], "1 - pass-through transmission").listed_as("rgb texture");
pub(super) const ROUGHNESS: FloatParam = super::ROUGHNESS.with_doc("glossy roughness");

/// pbrt's catch-all: Lambert(Kd), glossy(Ks), specular reflection (Kr) and
/// specular transmission (Kt), all scaled by `opacity`, plus a pass-through
/// transmission of `1 − opacity`.
#[derive(Debug)]
pub struct Uber {
    kd: SpectrumTexture,
    ks: SpectrumTexture,
    kr: SpectrumTexture,
    kt: SpectrumTexture,
    opacity: SpectrumTexture,
    rough: Roughness,
    eta: f32,
}

impl Uber {
    /// Reads pbrt-v3's uber parameters with index `eta`.
    pub fn new(p: &ParamSet, t: &TextureTable, eta: f32) -> Result<Self, RenderError> {
        Ok(Uber {
            kd: rgb_tex(p, &KD, t)?,
            ks: rgb_tex(p, &KS, t)?,
            kr: rgb_tex(p, &KR, t)?,
            kt: rgb_tex(p, &KT, t)?,
            opacity: rgb_tex(p, &OPACITY, t)?,
            rough: Roughness::read(p, &ROUGHNESS, true, t)?,
            eta,
        })
    }
}

impl Material for Uber {
    fn uses_differentials(&self) -> bool {
        any_varies(&[
            &self.kd,
            &self.ks,
            &self.kr,
            &self.kt,
            &self.opacity,
            &self.rough,
        ])
    }
    fn bsdf(&self, si: &SurfaceInteraction, ctx: &TextureEvalContext) -> Option<Bsdf> {
        let mut b = frame(si);
        let op = self.opacity.evaluate(ctx);
        let pass = Rgb::WHITE - op;
        if !pass.is_black() {
            b.add(Bxdf::SpecularTransmission(SpecularTransmission {
                t: pass,
                eta_a: 1.0,
                eta_b: 1.0,
            }));
        }
        let kd = op * self.kd.evaluate(ctx);
        if !kd.is_black() {
            b.add(Bxdf::Lambertian(Lambertian { r: kd }));
        }
        let ks = op * self.ks.evaluate(ctx);
        if !ks.is_black() {
            b.add(Bxdf::TorranceSparrow(TorranceSparrow {
                r: ks,
                distribution: self.rough.at(ctx),
                fresnel: Fresnel::Dielectric {
                    eta_i: 1.0,
                    eta_t: self.eta,
                },
            }));
        }
        let kr = op * self.kr.evaluate(ctx);
        if !kr.is_black() {
            b.add(Bxdf::SpecularReflection(SpecularReflection {
                r: kr,
                fresnel: Fresnel::Dielectric {
                    eta_i: 1.0,
                    eta_t: self.eta,
                },
            }));
        }
        let kt = op * self.kt.evaluate(ctx);
        if !kt.is_black() {
            b.add(Bxdf::SpecularTransmission(SpecularTransmission {
                t: kt,
                eta_a: 1.0,
                eta_b: self.eta,
            }));
        }
        Some(b)
    }
}
