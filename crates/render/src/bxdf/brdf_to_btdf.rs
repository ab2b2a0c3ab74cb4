//! A reflection lobe turned into a transmission lobe by mirroring the
//! incident direction through the surface (pbrt-v1/v2's `BRDFToBTDF`,
//! used by their `translucent` material).

use glam::Vec3;
use nyquist_scene::Rgb;

use super::{BsdfSample, Lambertian, TorranceSparrow, flags};

/// `(x, y, z) → (x, y, −z)`: the direction mirrored into the other hemisphere.
#[inline]
pub fn other_hemisphere(w: Vec3) -> Vec3 {
    Vec3::new(w.x, w.y, -w.z)
}

/// The reflection lobes that can be turned into transmission.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ReflectionLobe {
    /// Lambertian reflection (diffuse transmission).
    Lambertian(Lambertian),
    /// Torrance–Sparrow reflection (glossy transmission).
    TorranceSparrow(TorranceSparrow),
}

/// `f(wo, wi) = f_brdf(wo, other_hemisphere(wi))`, sampled by sampling the
/// BRDF and mirroring; the density is the BRDF's at the mirrored direction
/// (pbrt-v1 evaluated it at `−wi` instead, which differs for glossy lobes
/// and would bias MIS; the mirrored direction is the consistent choice).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BrdfToBtdf {
    /// The reflection lobe.
    pub lobe: ReflectionLobe,
}

impl BrdfToBtdf {
    /// The lobe's kind bits: transmission, diffuse or glossy.
    pub fn flags(&self) -> u8 {
        match self.lobe {
            ReflectionLobe::Lambertian(_) => flags::TRANSMISSION | flags::DIFFUSE,
            ReflectionLobe::TorranceSparrow(_) => flags::TRANSMISSION | flags::GLOSSY,
        }
    }

    /// `f(wo, wi)` for wi on the other side.
    pub fn f(&self, wo: Vec3, wi: Vec3) -> Rgb {
        let wr = other_hemisphere(wi);
        match &self.lobe {
            ReflectionLobe::Lambertian(b) => {
                if wo.z * wr.z > 0.0 {
                    b.f(wo, wr)
                } else {
                    Rgb::BLACK
                }
            }
            ReflectionLobe::TorranceSparrow(b) => b.f(wo, wr),
        }
    }

    /// Samples the BRDF and mirrors the direction.
    pub fn sample_f(&self, wo: Vec3, u: [f32; 2]) -> Option<BsdfSample> {
        let s = match &self.lobe {
            ReflectionLobe::Lambertian(b) => {
                let mut wi = super::cosine_sample_hemisphere(u);
                if wo.z < 0.0 {
                    wi.z = -wi.z;
                }
                BsdfSample {
                    wi,
                    f: b.f(wo, wi),
                    pdf: wi.z.abs() * super::INV_PI,
                    sampled: 0,
                    proportional: false,
                }
            }
            ReflectionLobe::TorranceSparrow(b) => b.sample_f(wo, u)?,
        };
        (s.pdf > 0.0).then(|| BsdfSample {
            wi: other_hemisphere(s.wi),
            sampled: self.flags(),
            ..s
        })
    }

    /// Density of [`BrdfToBtdf::sample_f`].
    pub fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        let wr = other_hemisphere(wi);
        match &self.lobe {
            ReflectionLobe::Lambertian(_) => {
                if wo.z * wr.z > 0.0 {
                    wr.z.abs() * super::INV_PI
                } else {
                    0.0
                }
            }
            ReflectionLobe::TorranceSparrow(b) => b.pdf(wo, wr),
        }
    }
}
