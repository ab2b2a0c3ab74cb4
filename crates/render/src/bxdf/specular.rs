//! Perfect specular reflection and transmission.

use glam::Vec3;
use nyquist_scene::Rgb;

use super::{BsdfSample, Fresnel, flags, fr_dielectric};

/// Mirror direction of `wo` about the normal `n`: `-wo + 2 (wo·n) n`.
#[inline]
pub fn reflect(wo: Vec3, n: Vec3) -> Vec3 {
    -wo + n * (2.0 * wo.dot(n))
}

/// Refraction of `wi` through a surface with normal `n` (on wi's side) and
/// relative index `eta = eta_i / eta_t` (Snell's law); `None` on total
/// internal reflection.
#[inline]
pub fn refract(wi: Vec3, n: Vec3, eta: f32) -> Option<Vec3> {
    let cos_i = n.dot(wi);
    let sin2_i = (1.0 - cos_i * cos_i).max(0.0);
    let sin2_t = eta * eta * sin2_i;
    if sin2_t >= 1.0 {
        return None;
    }
    let cos_t = (1.0 - sin2_t).sqrt();
    Some(-wi * eta + n * (eta * cos_i - cos_t))
}

/// A perfect mirror: `f = F(cos θi) R / |cos θi|` for the mirror direction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpecularReflection {
    /// Scale (mirror's Kr).
    pub r: Rgb,
    /// Fresnel term.
    pub fresnel: Fresnel,
}

impl SpecularReflection {
    /// The mirror direction (density 1 by convention).
    pub fn sample_f(&self, wo: Vec3) -> Option<BsdfSample> {
        let wi = Vec3::new(-wo.x, -wo.y, wo.z);
        let c = wi.z.abs();
        if c == 0.0 {
            return None;
        }
        let f = self.fresnel.evaluate(wi.z) * self.r / c;
        Some(BsdfSample {
            wi,
            f,
            pdf: 1.0,
            sampled: flags::REFLECTION | flags::SPECULAR,
            proportional: false,
        })
    }
}

/// Perfect refraction between `eta_a` (outside, +z side) and `eta_b`
/// (inside): `f = (1 − F) T (ηi/ηt)² / |cos θi|` (radiance is compressed
/// into the smaller solid angle, as pbrt does in radiance mode).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpecularTransmission {
    /// Scale (glass's Kt).
    pub t: Rgb,
    /// Index outside.
    pub eta_a: f32,
    /// Index inside.
    pub eta_b: f32,
}

impl SpecularTransmission {
    /// The refracted direction (density 1), or `None` on total internal reflection.
    pub fn sample_f(&self, wo: Vec3) -> Option<BsdfSample> {
        let entering = wo.z > 0.0;
        let (eta_i, eta_t) = if entering {
            (self.eta_a, self.eta_b)
        } else {
            (self.eta_b, self.eta_a)
        };
        let n = if entering { Vec3::Z } else { -Vec3::Z };
        let wi = refract(wo, n, eta_i / eta_t)?;
        let c = wi.z.abs();
        if c == 0.0 {
            return None;
        }
        let fr = fr_dielectric(wi.z, self.eta_a, self.eta_b);
        let f = self.t * ((1.0 - fr) * (eta_i * eta_i) / (eta_t * eta_t) / c);
        Some(BsdfSample {
            wi,
            f,
            pdf: 1.0,
            sampled: flags::TRANSMISSION | flags::SPECULAR,
            proportional: false,
        })
    }
}
