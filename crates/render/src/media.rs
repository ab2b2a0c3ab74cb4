//! Participating media: pbrt's `homogeneous` medium (`MakeNamedMedium`),
//! with Henyey–Greenstein scattering. Coefficients are per unit of world
//! distance, per RGB channel.
//!
//! | parameter | default | what |
//! |---|---|---|
//! | `sigma_a` | 1 1 1 | absorption coefficient |
//! | `sigma_s` | 1 1 1 | scattering coefficient |
//! | `scale` | 1 | factor on both |
//! | `g` | 0 | Henyey–Greenstein asymmetry |
//! | `Le` | 0 | emitted radiance (pbrt-v4) |
//! | `Lescale` | 1 | factor on `Le` |
//!
//! Other pbrt medium types (`uniformgrid`, `rgbgrid`, `cloud`, `nanovdb`)
//! are not supported: such a medium is vacuum, with a warning.

use nyquist_scene::Rgb;
use nyquist_scene::info::{ComponentInfo, FloatParam, RgbParam};
use nyquist_scene::scene_desc::MediumDesc;

use crate::error::{RenderError, warn_at};

/// A homogeneous medium.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HomogeneousMedium {
    /// Absorption coefficient σa.
    pub sigma_a: Rgb,
    /// Scattering coefficient σs.
    pub sigma_s: Rgb,
    /// Henyey–Greenstein asymmetry g.
    pub g: f32,
    /// Emitted radiance (per unit absorption: the source term is σa Le).
    pub le: Rgb,
}

impl HomogeneousMedium {
    /// σt = σa + σs.
    #[inline]
    pub fn sigma_t(&self) -> Rgb {
        self.sigma_a + self.sigma_s
    }

    /// Transmittance over a distance `d`: exp(−σt d) per channel.
    #[inline]
    pub fn tr(&self, d: f32) -> Rgb {
        self.sigma_t().map(|s| (-s * d).exp())
    }
}

const SIGMA_A: RgbParam =
    RgbParam::new("sigma_a", [1.0; 3], "absorption per unit distance").listed_as("rgb/spectrum");
const SIGMA_S: RgbParam =
    RgbParam::new("sigma_s", [1.0; 3], "scattering per unit distance").listed_as("rgb/spectrum");
const SCALE: FloatParam = FloatParam::new("scale", 1.0, "factor on sigma_a and sigma_s");
const G: FloatParam = FloatParam::new("g", 0.0, "Henyey-Greenstein asymmetry in (-1, 1)");
const LE: RgbParam =
    RgbParam::new("Le", [0.0; 3], "emitted radiance (pbrt-v4)").listed_as("rgb/spectrum");
const LESCALE: FloatParam = FloatParam::new("Lescale", 1.0, "factor on Le");

static MEDIUM_INFOS: &[ComponentInfo] = &[ComponentInfo {
    name: "homogeneous",
    doc: "MakeNamedMedium: constant absorption and scattering, Henyey-Greenstein phase function",
    params: &[
        SIGMA_A.decl(),
        SIGMA_S.decl(),
        SCALE.decl(),
        G.decl(),
        LE.decl(),
        LESCALE.decl(),
    ],
}];

/// The media nyquist knows, with their parameters.
pub fn medium_infos() -> &'static [ComponentInfo] {
    MEDIUM_INFOS
}

/// Creates a medium; `None` (vacuum, with a warning) for unsupported types.
pub fn create_medium(
    desc: &MediumDesc,
    warnings: &mut Vec<String>,
) -> Result<Option<HomogeneousMedium>, RenderError> {
    let p = &desc.desc.params;
    let loc = desc.desc.loc.clone().or_else(|| p.loc.clone());
    if desc.desc.kind != "homogeneous" {
        warnings.push(warn_at(
            &loc,
            format!(
                "medium \"{}\": type \"{}\" is not supported (only homogeneous): it is vacuum",
                desc.name, desc.desc.kind
            ),
        ));
        for n in p.unused() {
            p.mark_used(n);
        }
        return Ok(None);
    }
    if p.contains("preset") {
        return Err(p
            .error_at(
                "preset",
                "named scattering presets are not supported: give sigma_a and sigma_s",
            )
            .into());
    }
    let scale = SCALE.read(p)?;
    // Spectral coefficients as pbrt-v4 reads them (a constant stays constant).
    let sigma_a = p.rgb_reflectance(SIGMA_A.name, SIGMA_A.default_rgb())? * scale;
    let sigma_s = p.rgb_reflectance(SIGMA_S.name, SIGMA_S.default_rgb())? * scale;
    let g = G.read(p)?;
    let le = LE.read(p)? * LESCALE.read(p)?;
    for (n, v) in [("sigma_a", sigma_a), ("sigma_s", sigma_s)] {
        if !(v.is_finite() && v.r >= 0.0 && v.g >= 0.0 && v.b >= 0.0) {
            return Err(p
                .error_at(
                    n,
                    format!("\"{n}\" must be finite and non-negative, got {v:?}"),
                )
                .into());
        }
    }
    if !(g > -1.0 && g < 1.0) {
        return Err(p
            .error_at("g", format!("\"g\" must lie in (-1, 1), got {g}"))
            .into());
    }
    let known: Vec<&str> = medium_infos()[0].params.iter().map(|d| d.name).collect();
    p.check_all_used("MakeNamedMedium \"homogeneous\"", &known)?;
    Ok(Some(HomogeneousMedium {
        sigma_a,
        sigma_s,
        g,
        le,
    }))
}
