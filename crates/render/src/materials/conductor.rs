//! pbrt-v4's `conductor` material.

use nyquist_scene::SurfaceInteraction;
use nyquist_scene::params::ParamSet;

use super::any_varies;
use super::v4_params::{ConductorIndex, RoughnessV4};
use super::{Material, frame};
use crate::bxdf::{Bsdf, Bxdf};
use crate::error::RenderError;
use crate::textures::{TextureEvalContext, TextureTable};

/// A smooth or rough conductor of index η + ik (default copper).
#[derive(Debug)]
pub struct Conductor {
    index: ConductorIndex,
    roughness: RoughnessV4,
}

impl Conductor {
    /// Reads `eta`, `k` (spectra, RGB, or by default metal-Cu-eta/k) or
    /// `reflectance`, and the roughness parameters (default 0).
    pub fn new(p: &ParamSet, t: &TextureTable) -> Result<Self, RenderError> {
        Ok(Conductor {
            index: ConductorIndex::read(p, "", 1.0, t)?,
            roughness: RoughnessV4::read(p, "", t)?,
        })
    }
}

impl Material for Conductor {
    fn uses_differentials(&self) -> bool {
        any_varies(&[&self.index, &self.roughness])
    }
    fn bsdf(&self, si: &SurfaceInteraction, ctx: &TextureEvalContext) -> Option<Bsdf> {
        let mut b = frame(si);
        b.add(Bxdf::Conductor(
            self.index.lobe(self.roughness.at(ctx), ctx),
        ));
        Some(b)
    }
}
