//! pbrt-v4's `dielectric` and `thindielectric` materials.

use nyquist_scene::SurfaceInteraction;
use nyquist_scene::params::ParamSet;

use super::any_varies;
use super::v4_params::{RoughnessV4, eta_param};
use super::{Material, frame};
use crate::bxdf::{Bsdf, Bxdf, DielectricBxdf, ThinDielectricBxdf};
use crate::error::RenderError;
use crate::textures::{TextureEvalContext, TextureTable};

/// A smooth or rough dielectric interface of index `eta` (default 1.5).
#[derive(Debug)]
pub struct Dielectric {
    eta: f32,
    roughness: RoughnessV4,
}

impl Dielectric {
    /// Reads `eta` (float or spectrum), `roughness`/`uroughness`/`vroughness`
    /// (default 0: smooth) and `remaproughness`.
    pub fn new(p: &ParamSet, t: &TextureTable) -> Result<Self, RenderError> {
        Ok(Dielectric {
            eta: eta_param(p, "eta", 1.5)?,
            roughness: RoughnessV4::read(p, "", t)?,
        })
    }
}

impl Material for Dielectric {
    fn uses_differentials(&self) -> bool {
        any_varies(&[&self.roughness])
    }
    fn bsdf(&self, si: &SurfaceInteraction, ctx: &TextureEvalContext) -> Option<Bsdf> {
        let mut b = frame(si);
        b.add(Bxdf::Dielectric(DielectricBxdf::new(
            self.eta,
            self.roughness.at(ctx),
        )));
        Some(b)
    }
}

/// A thin slab of index `eta` (default 1.5): mirror reflection and
/// undeviated transmission.
#[derive(Debug)]
pub struct ThinDielectric {
    eta: f32,
}

impl ThinDielectric {
    /// Reads `eta`.
    pub fn new(p: &ParamSet) -> Result<Self, RenderError> {
        Ok(ThinDielectric {
            eta: eta_param(p, "eta", 1.5)?,
        })
    }
}

impl Material for ThinDielectric {
    fn uses_differentials(&self) -> bool {
        false
    }
    fn bsdf(&self, si: &SurfaceInteraction, _ctx: &TextureEvalContext) -> Option<Bsdf> {
        let mut b = frame(si);
        b.add(Bxdf::ThinDielectric(ThinDielectricBxdf { eta: self.eta }));
        Some(b)
    }
}
