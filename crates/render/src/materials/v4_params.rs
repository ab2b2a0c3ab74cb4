//! Parameters pbrt-v4's materials share: roughness (α = √roughness when
//! `remaproughness`), indices of refraction given as a float or a spectrum,
//! and conductor indices (η, k) given as spectra, RGB or a reflectance.

use nyquist_scene::Rgb;
use nyquist_scene::params::ParamSet;
use nyquist_scene::spectra::{self, Spectrum};

use crate::bxdf::{ConductorBxdf, TrowbridgeReitz, roughness_to_alpha_v4};
use crate::error::RenderError;
use crate::textures::{
    FloatTexture, SpectrumTexture, TextureEvalContext, TextureTable, float_param,
    reflectance_param, spectrum_param,
};

/// `[prefix]roughness` / `[prefix]uroughness` / `[prefix]vroughness` and
/// `remaproughness`.
#[derive(Debug, Clone)]
pub(crate) struct RoughnessV4 {
    u: FloatTexture,
    v: FloatTexture,
    remap: bool,
}

impl RoughnessV4 {
    /// Reads the roughness parameters with names prefixed by `prefix`
    /// (`""`, `"interface."`, `"conductor."`); default roughness 0.
    pub fn read(p: &ParamSet, prefix: &str, t: &TextureTable) -> Result<Self, RenderError> {
        let r = format!("{prefix}roughness");
        let (ur, vr) = (format!("{prefix}uroughness"), format!("{prefix}vroughness"));
        let base = float_param(p, &r, 0.0, t)?;
        let u = if p.contains(&ur) {
            float_param(p, &ur, 0.0, t)?
        } else {
            base.clone()
        };
        let v = if p.contains(&vr) {
            float_param(p, &vr, 0.0, t)?
        } else {
            base
        };
        Ok(RoughnessV4 {
            u,
            v,
            remap: p.bool("remaproughness", true)?,
        })
    }

    /// The distribution at a hit.
    pub fn at(&self, ctx: &TextureEvalContext) -> TrowbridgeReitz {
        let (mut u, mut v) = (self.u.evaluate(ctx), self.v.evaluate(ctx));
        if self.remap {
            u = roughness_to_alpha_v4(u);
            v = roughness_to_alpha_v4(v);
        }
        TrowbridgeReitz::new(u, v)
    }
}

/// An index of refraction given as `"float name"` or `"spectrum name"`
/// (a named spectrum such as `glass-BK7`, an SPD file, or pairs), as one
/// value: a spectrum is reduced by [`spectra::representative_eta`].
pub(crate) fn eta_param(p: &ParamSet, name: &str, default: f32) -> Result<f32, RenderError> {
    let eta = if p.is_spectrum(name) {
        spectra::representative_eta(&p.spectrum(name)?.expect("present"))
    } else {
        p.float(name, default)?
    };
    if !(eta.is_finite() && eta > 0.0) {
        return Err(p
            .error_at(
                name,
                format!("index of refraction \"{name}\" must be positive, got {eta}"),
            )
            .into());
    }
    Ok(eta)
}

/// A conductor's complex index, per channel, relative to the outside medium.
#[derive(Debug, Clone)]
pub(crate) enum ConductorIndex {
    /// Fitted from spectra (constant).
    Fitted { eta: Rgb, k: Rgb },
    /// RGB values or textures (divided by the outside index at each hit).
    Rgb {
        eta: SpectrumTexture,
        k: SpectrumTexture,
        outside: f32,
    },
    /// pbrt-v4's `reflectance`: η = 1, k = 2√r/√(1−r) (relative to the outside index).
    Reflectance { r: SpectrumTexture, outside: f32 },
}

impl ConductorIndex {
    /// Reads `[prefix]eta`, `[prefix]k` and `reflectance` (pbrt-v4's
    /// defaults: metal-Cu-eta / metal-Cu-k), relative to an outside medium of
    /// index `outside`. Spectra are fitted per channel
    /// ([`spectra::fit_conductor`]).
    pub fn read(
        p: &ParamSet,
        prefix: &str,
        outside: f32,
        t: &TextureTable,
    ) -> Result<Self, RenderError> {
        let (en, kn) = (format!("{prefix}eta"), format!("{prefix}k"));
        if p.contains("reflectance") {
            if p.contains(&en) || p.contains(&kn) {
                return Err(p
                    .error_at(
                        "reflectance",
                        format!(
                            "give either \"reflectance\" or \"{en}\"/\"{kn}\" for a conductor, \
                             not both"
                        ),
                    )
                    .into());
            }
            return Ok(ConductorIndex::Reflectance {
                r: reflectance_param(p, "reflectance", Rgb::splat(0.5), t)?,
                outside,
            });
        }
        let spectral = |n: &str, named: &str| -> Result<Option<Spectrum>, RenderError> {
            if p.is_spectrum(n) {
                return Ok(p.spectrum(n)?);
            }
            if !p.contains(n) {
                return Ok(spectra::named(named));
            }
            Ok(None)
        };
        let es = spectral(&en, "metal-Cu-eta")?;
        let ks = spectral(&kn, "metal-Cu-k")?;
        match (es, ks) {
            (Some(e), Some(k)) => {
                let (eta, k, _) = spectra::fit_conductor(&e, &k, outside);
                Ok(ConductorIndex::Fitted { eta, k })
            }
            (es, ks) => {
                // Mixed: a spectrum on one side, RGB on the other; the
                // spectrum is taken at the sRGB primaries' dominant wavelengths.
                let at = |s: &Spectrum| Rgb::new(s.eval(610.0), s.eval(550.0), s.eval(465.0));
                let eta = match es {
                    Some(s) => std::sync::Arc::new(crate::textures::ConstantTexture(at(&s)))
                        as SpectrumTexture,
                    None => spectrum_param(p, &en, Rgb::WHITE, t)?,
                };
                let k = match ks {
                    Some(s) => std::sync::Arc::new(crate::textures::ConstantTexture(at(&s)))
                        as SpectrumTexture,
                    None => spectrum_param(p, &kn, Rgb::BLACK, t)?,
                };
                Ok(ConductorIndex::Rgb { eta, k, outside })
            }
        }
    }

    /// The conductor lobe at a hit with distribution `d`.
    pub fn lobe(&self, d: TrowbridgeReitz, ctx: &TextureEvalContext) -> ConductorBxdf {
        let (eta, k) = match self {
            ConductorIndex::Fitted { eta, k } => (*eta, *k),
            ConductorIndex::Rgb { eta, k, outside } => {
                (eta.evaluate(ctx) / *outside, k.evaluate(ctx) / *outside)
            }
            ConductorIndex::Reflectance { r, outside } => {
                let r = r.evaluate(ctx).map(|c| c.clamp(0.0, 0.9999));
                let k = r.map(|c| 2.0 * c.sqrt() / (1.0 - c).sqrt());
                (Rgb::splat(1.0 / *outside), k / *outside)
            }
        };
        ConductorBxdf {
            distribution: d,
            eta,
            k,
        }
    }
}

impl super::Varies for RoughnessV4 {
    fn varies(&self) -> bool {
        super::any_varies(&[&self.u, &self.v])
    }
}

impl super::Varies for ConductorIndex {
    fn varies(&self) -> bool {
        match self {
            ConductorIndex::Fitted { .. } => false,
            ConductorIndex::Rgb { eta, k, .. } => super::any_varies(&[eta, k]),
            ConductorIndex::Reflectance { r, .. } => r.varies(),
        }
    }
}
