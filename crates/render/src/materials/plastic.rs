//! The plastic material.

use nyquist_scene::SurfaceInteraction;
use nyquist_scene::info::{FloatParam, RgbParam};
use nyquist_scene::params::ParamSet;

use super::any_varies;
use super::{Material, Roughness, frame, rgb_tex};
use crate::bxdf::{Bsdf, Bxdf, Fresnel, Lambertian, TorranceSparrow};
use crate::error::RenderError;
use crate::textures::{SpectrumTexture, TextureEvalContext, TextureTable};

pub(super) const KD: RgbParam =
    RgbParam::new("Kd", [0.25; 3], "diffuse reflectance").listed_as("rgb texture");
pub(super) const KS: RgbParam =
    RgbParam::new("Ks", [0.25; 3], "glossy reflectance").listed_as("rgb texture");
pub(super) const ROUGHNESS: FloatParam = super::ROUGHNESS;

/// Lambert(Kd) + Torrance–Sparrow(Ks). The Fresnel term is pbrt's
/// `FresnelDielectric(1.5, 1)` (pbrt-v1 and v3 both pass the indices in
/// that order, which makes the coat reflect fully beyond ~42°; kept for
/// fidelity to their images).
#[derive(Debug)]
pub struct Plastic {
    kd: SpectrumTexture,
    ks: SpectrumTexture,
    rough: Roughness,
}

impl Plastic {
    /// Reads `Kd` (0.25), `Ks` (0.25), `roughness` (0.1), `remaproughness`, `distribution`.
    pub fn new(p: &ParamSet, t: &TextureTable) -> Result<Self, RenderError> {
        Ok(Plastic {
            kd: rgb_tex(p, &KD, t)?,
            ks: rgb_tex(p, &KS, t)?,
            rough: Roughness::read(p, &ROUGHNESS, false, t)?,
        })
    }
}

impl Material for Plastic {
    fn uses_differentials(&self) -> bool {
        any_varies(&[&self.kd, &self.ks, &self.rough])
    }
    fn bsdf(&self, si: &SurfaceInteraction, ctx: &TextureEvalContext) -> Option<Bsdf> {
        let mut b = frame(si);
        let kd = self.kd.evaluate(ctx);
        if !kd.is_black() {
            b.add(Bxdf::Lambertian(Lambertian { r: kd }));
        }
        let ks = self.ks.evaluate(ctx);
        if !ks.is_black() {
            b.add(Bxdf::TorranceSparrow(TorranceSparrow {
                r: ks,
                distribution: self.rough.at(ctx),
                fresnel: Fresnel::Dielectric {
                    eta_i: 1.5,
                    eta_t: 1.0,
                },
            }));
        }
        Some(b)
    }
}
