//! The metal material.

use nyquist_scene::info::{FloatParam, RgbParam};
use nyquist_scene::params::ParamSet;
use nyquist_scene::{Rgb, SurfaceInteraction};

use super::any_varies;
use super::{Material, Roughness, frame, rgb_tex};
use crate::bxdf::{Bsdf, Bxdf, Fresnel, TorranceSparrow};
use crate::error::RenderError;
use crate::textures::{SpectrumTexture, TextureEvalContext, TextureTable};

/// Copper's complex index of refraction as RGB, pbrt-v3's default metal
/// (its sampled spectra reduced to sRGB primaries; these commonly used values
/// appear in pbrt-v3's scenes): real part `eta`, absorption `k`.
pub(super) const ETA: RgbParam = RgbParam::new(
    "eta",
    [0.200_438, 0.924_033, 1.102_212],
    "real index (copper)",
)
.listed_as("rgb texture");
/// See [`ETA`].
pub(super) const K: RgbParam = RgbParam::new(
    "k",
    [3.912_949, 2.452_848, 2.142_188],
    "absorption (copper)",
)
.listed_as("rgb texture");
pub(super) const ROUGHNESS: FloatParam = super::ROUGHNESS
    .with_default(0.01)
    .with_doc("isotropic roughness");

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
            eta: rgb_tex(p, &ETA, t)?,
            k: rgb_tex(p, &K, t)?,
            rough: Roughness::read(p, &ROUGHNESS, true, t)?,
        })
    }
}

impl Material for Metal {
    fn uses_differentials(&self) -> bool {
        any_varies(&[&self.eta, &self.k, &self.rough])
    }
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
