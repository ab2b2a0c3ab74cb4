//! Ashikhmin–Shirley's diffuse substrate under a glossy coat.

use glam::Vec3;
use nyquist_scene::Rgb;

use super::specular::reflect;
use super::{
    BsdfSample, INV_PI, MicrofacetDistribution, PI_F, cosine_sample_hemisphere, flags,
    same_hemisphere,
};

/// pbrt's `FresnelBlend` ("An Anisotropic Phong BRDF Model", Ashikhmin and
/// Shirley 2000): a diffuse term that loses what the coat reflects, plus a
/// microfacet coat with Schlick's Fresnel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FresnelBlend {
    /// Diffuse reflectance.
    pub rd: Rgb,
    /// Specular reflectance at normal incidence.
    pub rs: Rgb,
    /// Coat normal distribution.
    pub distribution: MicrofacetDistribution,
}

fn pow5(x: f32) -> f32 {
    let x2 = x * x;
    x2 * x2 * x
}

impl FresnelBlend {
    fn schlick(&self, c: f32) -> Rgb {
        self.rs + (Rgb::WHITE - self.rs) * pow5(1.0 - c)
    }

    /// `f(wo, wi)`.
    pub fn f(&self, wo: Vec3, wi: Vec3) -> Rgb {
        if !same_hemisphere(wo, wi) {
            return Rgb::BLACK;
        }
        let (ci, co) = (wi.z.abs(), wo.z.abs());
        let diffuse = self.rd
            * (Rgb::WHITE - self.rs)
            * ((28.0 / (23.0 * PI_F))
                * (1.0 - pow5(1.0 - 0.5 * ci))
                * (1.0 - pow5(1.0 - 0.5 * co)));
        let wh = wi + wo;
        if wh == Vec3::ZERO {
            return Rgb::BLACK;
        }
        let wh = wh.normalize();
        let d = wi.dot(wh).abs();
        let spec = self.schlick(d) * (self.distribution.d(wh) / (4.0 * d * ci.max(co)));
        diffuse + spec
    }

    /// Half the time cosine-weighted, half the time by microfacet normal.
    pub fn sample_f(&self, wo: Vec3, u: [f32; 2]) -> Option<BsdfSample> {
        let wi = if u[0] < 0.5 {
            let mut wi =
                cosine_sample_hemisphere([(2.0 * u[0]).min(1.0 - f32::EPSILON / 2.0), u[1]]);
            if wo.z < 0.0 {
                wi.z = -wi.z;
            }
            wi
        } else {
            let wh = self.distribution.sample_wh(
                wo,
                [(2.0 * (u[0] - 0.5)).min(1.0 - f32::EPSILON / 2.0), u[1]],
            );
            let wi = reflect(wo, wh);
            if !same_hemisphere(wo, wi) {
                return None;
            }
            wi
        };
        let pdf = self.pdf(wo, wi);
        (pdf > 0.0).then(|| BsdfSample {
            wi,
            f: self.f(wo, wi),
            pdf,
            sampled: flags::REFLECTION | flags::GLOSSY,
            proportional: false,
        })
    }

    /// Density of [`FresnelBlend::sample_f`].
    pub fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        if !same_hemisphere(wo, wi) {
            return 0.0;
        }
        let wh = (wo + wi).normalize_or_zero();
        let d = wo.dot(wh);
        let spec = if d > 0.0 {
            self.distribution.pdf_wh(wh) / (4.0 * d)
        } else {
            0.0
        };
        0.5 * (wi.z.abs() * INV_PI + spec)
    }
}
