//! Microfacet normal distributions: Trowbridge–Reitz (GGX), Beckmann and
//! pbrt-v1's Blinn.

use std::f32::consts::PI;

use glam::Vec3;

/// pbrt-v3's map from a user "roughness" in (0, 1] to the distribution's α
/// (a fit in ln roughness; used when `remaproughness` is true).
pub fn roughness_to_alpha(roughness: f32) -> f32 {
    let x = roughness.max(1e-3).ln();
    1.62142 + 0.819955 * x + 0.1734 * x * x + 0.0171201 * x * x * x + 0.000640711 * x * x * x * x
}

/// A distribution of microfacet normals around +z.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum MicrofacetDistribution {
    /// Trowbridge–Reitz / GGX with (αx, αy), Smith masking.
    TrowbridgeReitz {
        /// α along x.
        ax: f32,
        /// α along y.
        ay: f32,
    },
    /// Beckmann–Spizzichino with (αx, αy), Smith masking (rational fit).
    Beckmann {
        /// α along x.
        ax: f32,
        /// α along y.
        ay: f32,
    },
    /// Blinn's `(e + 2)/(2π) cos^e θh` with the Torrance–Sparrow V-cavity
    /// masking term: pbrt-v1's plastic (`exponent = 1 / roughness`).
    Blinn {
        /// The exponent e.
        exponent: f32,
    },
}

#[inline]
fn cos2_phi(w: Vec3) -> (f32, f32) {
    let s2 = (1.0 - w.z * w.z).max(0.0);
    if s2 <= 0.0 {
        return (1.0, 0.0);
    }
    let c = (w.x * w.x / s2).clamp(0.0, 1.0);
    (c, 1.0 - c)
}

impl MicrofacetDistribution {
    /// D(wh): density of normals per unit projected area.
    pub fn d(&self, wh: Vec3) -> f32 {
        let c2 = wh.z * wh.z;
        match *self {
            MicrofacetDistribution::TrowbridgeReitz { ax, ay } => {
                let tan2 = (1.0 - c2).max(0.0) / c2;
                if !tan2.is_finite() {
                    return 0.0;
                }
                let (cp, sp) = cos2_phi(wh);
                let e = (cp / (ax * ax) + sp / (ay * ay)) * tan2;
                1.0 / (PI * ax * ay * c2 * c2 * (1.0 + e) * (1.0 + e))
            }
            MicrofacetDistribution::Beckmann { ax, ay } => {
                let tan2 = (1.0 - c2).max(0.0) / c2;
                if !tan2.is_finite() {
                    return 0.0;
                }
                let (cp, sp) = cos2_phi(wh);
                (-tan2 * (cp / (ax * ax) + sp / (ay * ay))).exp() / (PI * ax * ay * c2 * c2)
            }
            MicrofacetDistribution::Blinn { exponent } => {
                (exponent + 2.0) / (2.0 * PI) * wh.z.abs().powf(exponent)
            }
        }
    }

    fn lambda(&self, w: Vec3) -> f32 {
        let c2 = w.z * w.z;
        let abs_tan = ((1.0 - c2).max(0.0) / c2).sqrt();
        if !abs_tan.is_finite() {
            return 0.0;
        }
        let alpha = |ax: f32, ay: f32| {
            let (cp, sp) = cos2_phi(w);
            (cp * ax * ax + sp * ay * ay).sqrt()
        };
        match *self {
            MicrofacetDistribution::TrowbridgeReitz { ax, ay } => {
                let a = alpha(ax, ay) * abs_tan;
                (-1.0 + (1.0 + a * a).sqrt()) / 2.0
            }
            MicrofacetDistribution::Beckmann { ax, ay } => {
                let a = 1.0 / (alpha(ax, ay) * abs_tan);
                if a >= 1.6 {
                    0.0
                } else {
                    (1.0 - 1.259 * a + 0.396 * a * a) / (3.535 * a + 2.181 * a * a)
                }
            }
            MicrofacetDistribution::Blinn { .. } => 0.0,
        }
    }

    /// Masking–shadowing G(wo, wi) (with the half vector for Blinn's V-cavity term).
    pub fn g(&self, wo: Vec3, wi: Vec3, wh: Vec3) -> f32 {
        match self {
            MicrofacetDistribution::Blinn { .. } => {
                let n_dot_h = wh.z.abs();
                let o_dot_h = wo.dot(wh).abs();
                if o_dot_h == 0.0 {
                    return 0.0;
                }
                (2.0 * n_dot_h * wo.z.abs() / o_dot_h)
                    .min(2.0 * n_dot_h * wi.z.abs() / o_dot_h)
                    .min(1.0)
            }
            _ => 1.0 / (1.0 + self.lambda(wo) + self.lambda(wi)),
        }
    }

    /// Samples a microfacet normal in wo's hemisphere with density `D(wh) |cos θh|`.
    pub fn sample_wh(&self, wo: Vec3, u: [f32; 2]) -> Vec3 {
        let (cos_t, phi) = match *self {
            MicrofacetDistribution::TrowbridgeReitz { ax, ay }
            | MicrofacetDistribution::Beckmann { ax, ay } => {
                let (phi, alpha2) = if ax == ay {
                    (2.0 * PI * u[1], ax * ax)
                } else {
                    let mut phi = (ay / ax * (2.0 * PI * u[1] + 0.5 * PI).tan()).atan();
                    if u[1] > 0.5 {
                        phi += PI;
                    }
                    let (s, c) = phi.sin_cos();
                    (phi, 1.0 / (c * c / (ax * ax) + s * s / (ay * ay)))
                };
                let u0 = u[0].min(1.0 - 1e-7);
                let tan2 = if matches!(self, MicrofacetDistribution::TrowbridgeReitz { .. }) {
                    alpha2 * u0 / (1.0 - u0)
                } else {
                    -alpha2 * (1.0 - u0).ln()
                };
                (1.0 / (1.0 + tan2).sqrt(), phi)
            }
            MicrofacetDistribution::Blinn { exponent } => {
                (u[0].powf(1.0 / (exponent + 1.0)), 2.0 * PI * u[1])
            }
        };
        let sin_t = (1.0 - cos_t * cos_t).max(0.0).sqrt();
        let wh = Vec3::new(sin_t * phi.cos(), sin_t * phi.sin(), cos_t);
        if wo.z * wh.z < 0.0 { -wh } else { wh }
    }

    /// Density of [`MicrofacetDistribution::sample_wh`].
    pub fn pdf_wh(&self, wh: Vec3) -> f32 {
        match *self {
            MicrofacetDistribution::Blinn { exponent } => {
                (exponent + 1.0) / (2.0 * PI) * wh.z.abs().powf(exponent)
            }
            _ => self.d(wh) * wh.z.abs(),
        }
    }
}
