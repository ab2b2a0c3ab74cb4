//! The metal material.

use nyquist_scene::params::ParamSet;
use nyquist_scene::{Rgb, SurfaceInteraction};

use super::{Material, Roughness, frame};
use crate::bxdf::{Bsdf, Bxdf, Fresnel, TorranceSparrow};
use crate::error::RenderError;
use crate::textures::{SpectrumTexture, TextureEvalContext, TextureTable, spectrum_param};

/// RGB approximation of copper's complex index of refraction, pbrt-v3's
/// default metal (its sampled spectra reduced to sRGB primaries; these
/// commonly used values appear in pbrt-v3's scenes).
pub const COPPER_ETA: Rgb = Rgb::new(0.200_438, 0.924_033, 1.102_212);
/// See [`COPPER_ETA`].
pub const COPPER_K: Rgb = Rgb::new(3.912_949, 2.452_848, 2.142_188);

/// Torrance–Sparrow with the exact conductor Fresnel term.
#[derive(Debug)]
pub struct Metal {
    eta: SpectrumTexture,
    k: SpectrumTexture,
    rough: Roughness,
}

impl Metal {
    /// Reads `eta`, `k` (copper), `roughness` (0.01), `uroughness`, `vroughness`, `remaproughness`.
    pub fn new(p: &ParamSet, t: &TextureTable) -> Result<Self, RenderError> {
        Ok(Metal {
            eta: spectrum_param(p, "eta", COPPER_ETA, t)?,
            k: spectrum_param(p, "k", COPPER_K, t)?,
            rough: Roughness::read(p, 0.01, true, t)?,
        })
    }
}

impl Material for Metal {
    fn bsdf(&self, si: &SurfaceInteraction, ctx: &TextureEvalContext) -> Option<Bsdf> {
        let mut b = frame(si);
        b.add(Bxdf::TorranceSparrow(TorranceSparrow {
            r: Rgb::WHITE,
            distribution: self.rough.at(ctx),
            fresnel: Fresnel::Conductor {
                eta: self.eta.evaluate(ctx),
                k: self.k.evaluate(ctx),
            },
        }));
        Some(b)
    }
}
