//! Diffuse reflection and transmission (pbrt-v4's `DiffuseTransmissionBxDF`).

use glam::Vec3;
use nyquist_scene::Rgb;

use super::{BsdfSample, flags};

/// R/π on wo's side, T/π on the other, sampled
/// in proportion to max(R) and max(T).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DiffuseTransmissionBxdf {
    /// Reflectance.
    pub r: Rgb,
    /// Transmittance.
    pub t: Rgb,
}

impl DiffuseTransmissionBxdf {
    /// The lobe's kind bits.
    pub fn flags(&self) -> u8 {
        let mut f = flags::DIFFUSE;
        if !self.r.is_black() {
            f |= flags::REFLECTION;
        }
        if !self.t.is_black() {
            f |= flags::TRANSMISSION;
        }
        f
    }

    /// `f(wo, wi)`.
    pub fn f(&self, wo: Vec3, wi: Vec3) -> Rgb {
        if wo.z * wi.z > 0.0 {
            self.r * super::INV_PI
        } else {
            self.t * super::INV_PI
        }
    }

    fn split(&self) -> (f32, f32) {
        (self.r.max_component(), self.t.max_component())
    }

    /// Samples reflection or transmission with `uc`, a cosine-weighted direction with `u`.
    pub fn sample(&self, wo: Vec3, uc: f32, u: [f32; 2]) -> Option<BsdfSample> {
        let (pr, pt) = self.split();
        if pr + pt <= 0.0 {
            return None;
        }
        let mut wi = super::cosine_sample_hemisphere(u);
        let reflect = uc < pr / (pr + pt);
        let same_side = if reflect { wo.z >= 0.0 } else { wo.z < 0.0 };
        if !same_side {
            wi.z = -wi.z;
        }
        let pdf = self.pdf(wo, wi);
        (pdf > 0.0).then(|| BsdfSample {
            wi,
            f: self.f(wo, wi),
            pdf,
            sampled: flags::DIFFUSE
                | if reflect {
                    flags::REFLECTION
                } else {
                    flags::TRANSMISSION
                },
            proportional: false,
        })
    }

    /// Density of [`DiffuseTransmissionBxdf::sample`].
    pub fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        let (pr, pt) = self.split();
        if pr + pt <= 0.0 {
            return 0.0;
        }
        let c = wi.z.abs() * super::INV_PI;
        if wo.z * wi.z > 0.0 {
            pr / (pr + pt) * c
        } else {
            pt / (pr + pt) * c
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sampling_matches_pdf_and_sides() {
        let d = DiffuseTransmissionBxdf {
            r: Rgb::splat(0.25),
            t: Rgb::splat(0.5),
        };
        let s = d.sample(Vec3::Z, 0.9, [0.3, 0.3]).unwrap();
        assert!(s.wi.z < 0.0 && (s.pdf - d.pdf(Vec3::Z, s.wi)).abs() < 1e-6);
        assert_eq!(s.sampled, flags::DIFFUSE | flags::TRANSMISSION);
        let s = d.sample(-Vec3::Z, 0.1, [0.3, 0.3]).unwrap();
        assert!(s.wi.z < 0.0 && (s.f.r - 0.25 / std::f32::consts::PI).abs() < 1e-6);
        // Probabilities 1/3 and 2/3 of cosine densities: the pdf integrates to 1.
        assert!((d.pdf(Vec3::Z, Vec3::Z) - 1.0 / 3.0 / std::f32::consts::PI).abs() < 1e-6);
    }
}
