//! Oren–Nayar rough diffuse reflection.

use glam::Vec3;
use nyquist_scene::Rgb;

use super::INV_PI;

/// The qualitative Oren–Nayar model ("Generalization of Lambert's
/// reflectance model", SIGGRAPH 1994) with facet slope deviation σ.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OrenNayar {
    /// Reflectance.
    pub r: Rgb,
    a: f32,
    b: f32,
}

impl OrenNayar {
    /// Reflectance `r` and σ in degrees.
    pub fn new(r: Rgb, sigma_degrees: f32) -> Self {
        let s = sigma_degrees.to_radians();
        let s2 = s * s;
        OrenNayar {
            r,
            a: 1.0 - s2 / (2.0 * (s2 + 0.33)),
            b: 0.45 * s2 / (s2 + 0.09),
        }
    }

    /// `f(wo, wi)`.
    pub fn f(&self, wo: Vec3, wi: Vec3) -> Rgb {
        let sin_i = (1.0 - wi.z * wi.z).max(0.0).sqrt();
        let sin_o = (1.0 - wo.z * wo.z).max(0.0).sqrt();
        let mut max_cos = 0.0;
        if sin_i > 1e-4 && sin_o > 1e-4 {
            let (ci, si) = (wi.x / sin_i, wi.y / sin_i);
            let (co, so) = (wo.x / sin_o, wo.y / sin_o);
            max_cos = (ci * co + si * so).max(0.0);
        }
        let (sin_alpha, tan_beta) = if wi.z.abs() > wo.z.abs() {
            (sin_o, sin_i / wi.z.abs())
        } else {
            (sin_i, sin_o / wo.z.abs())
        };
        self.r * (INV_PI * (self.a + self.b * max_cos * sin_alpha * tan_beta))
    }
}
