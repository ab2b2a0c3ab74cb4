//! pbrt-v4's `coateddiffuse` and `coatedconductor` materials: a dielectric
//! coat over a diffuse or conductor base, rendered with the stochastic
//! layered BSDF ([`crate::bxdf::LayeredBxdf`]).

use nyquist_scene::params::ParamSet;
use nyquist_scene::{Rgb, SurfaceInteraction};

use super::any_varies;
use super::v4_params::{ConductorIndex, RoughnessV4, eta_param};
use super::{Material, frame};
use crate::bxdf::{Bsdf, Bxdf, DielectricBxdf, LayerBase, LayeredBxdf};
use crate::error::RenderError;
use crate::textures::{
    FloatTexture, SpectrumTexture, TextureEvalContext, TextureTable, float_param, reflectance_param,
};

/// The slab between coat and base: thickness, medium, walk limits.
#[derive(Debug)]
struct Slab {
    thickness: FloatTexture,
    albedo: SpectrumTexture,
    g: FloatTexture,
    max_depth: u32,
    n_samples: u32,
}

impl super::Varies for Slab {
    fn varies(&self) -> bool {
        super::any_varies(&[&self.thickness, &self.albedo, &self.g])
    }
}

impl Slab {
    fn read(p: &ParamSet, t: &TextureTable) -> Result<Self, RenderError> {
        let count = |name: &str, default: i64| -> Result<u32, RenderError> {
            let v = p.int(name, default)?;
            if !(1..=1000).contains(&v) {
                return Err(p
                    .error_at(name, format!("\"{name}\" must be in 1..=1000, got {v}"))
                    .into());
            }
            Ok(v as u32)
        };
        Ok(Slab {
            thickness: float_param(p, "thickness", 0.01, t)?,
            albedo: reflectance_param(p, "albedo", Rgb::BLACK, t)?,
            g: float_param(p, "g", 0.0, t)?,
            max_depth: count("maxdepth", 10)?,
            n_samples: count("nsamples", 1)?,
        })
    }

    fn lobe(&self, top: DielectricBxdf, base: LayerBase, ctx: &TextureEvalContext) -> LayeredBxdf {
        LayeredBxdf {
            top,
            base,
            thickness: self.thickness.evaluate(ctx),
            albedo: self.albedo.evaluate(ctx).map(|c| c.clamp(0.0, 1.0)),
            g: self.g.evaluate(ctx).clamp(-0.99, 0.99),
            max_depth: self.max_depth,
            n_samples: self.n_samples,
        }
    }
}

/// A diffuse base under a dielectric coat.
#[derive(Debug)]
pub struct CoatedDiffuse {
    reflectance: SpectrumTexture,
    roughness: RoughnessV4,
    eta: f32,
    slab: Slab,
}

impl CoatedDiffuse {
    /// Reads `reflectance` (0.5), the coat's `roughness`/`uroughness`/
    /// `vroughness` (0) and `eta` (1.5), `thickness` (0.01), `albedo` (0),
    /// `g` (0), `maxdepth` (10), `nsamples` (1), `remaproughness`.
    pub fn new(p: &ParamSet, t: &TextureTable) -> Result<Self, RenderError> {
        Ok(CoatedDiffuse {
            reflectance: reflectance_param(p, "reflectance", Rgb::splat(0.5), t)?,
            roughness: RoughnessV4::read(p, "", t)?,
            eta: eta_param(p, "eta", 1.5)?,
            slab: Slab::read(p, t)?,
        })
    }
}

impl Material for CoatedDiffuse {
    fn uses_differentials(&self) -> bool {
        any_varies(&[&self.reflectance, &self.roughness, &self.slab])
    }
    fn bsdf(&self, si: &SurfaceInteraction, ctx: &TextureEvalContext) -> Option<Bsdf> {
        let mut b = frame(si);
        let r = self.reflectance.evaluate(ctx).map(|c| c.clamp(0.0, 1.0));
        let top = DielectricBxdf::new(self.eta, self.roughness.at(ctx));
        b.add(Bxdf::Layered(self.slab.lobe(
            top,
            LayerBase::Diffuse(r),
            ctx,
        )));
        Some(b)
    }
}

/// A conductor base under a dielectric coat.
#[derive(Debug)]
pub struct CoatedConductor {
    interface: RoughnessV4,
    interface_eta: f32,
    conductor: RoughnessV4,
    index: ConductorIndex,
    slab: Slab,
}

impl CoatedConductor {
    /// Reads `interface.roughness`/`.uroughness`/`.vroughness` (0),
    /// `interface.eta` (1.5), `conductor.roughness`/… (0), `conductor.eta`
    /// and `conductor.k` (metal-Cu) or `reflectance`, and the slab
    /// parameters as [`CoatedDiffuse`]. The conductor's index is taken
    /// relative to the coat's.
    pub fn new(p: &ParamSet, t: &TextureTable) -> Result<Self, RenderError> {
        let interface_eta = eta_param(p, "interface.eta", 1.5)?;
        Ok(CoatedConductor {
            interface: RoughnessV4::read(p, "interface.", t)?,
            interface_eta,
            conductor: RoughnessV4::read(p, "conductor.", t)?,
            index: ConductorIndex::read(p, "conductor.", interface_eta, t)?,
            slab: Slab::read(p, t)?,
        })
    }
}

impl Material for CoatedConductor {
    fn uses_differentials(&self) -> bool {
        any_varies(&[&self.interface, &self.conductor, &self.index, &self.slab])
    }
    fn bsdf(&self, si: &SurfaceInteraction, ctx: &TextureEvalContext) -> Option<Bsdf> {
        let mut b = frame(si);
        let top = DielectricBxdf::new(self.interface_eta, self.interface.at(ctx));
        let base = LayerBase::Conductor(self.index.lobe(self.conductor.at(ctx), ctx));
        b.add(Bxdf::Layered(self.slab.lobe(top, base, ctx)));
        Some(b)
    }
}
