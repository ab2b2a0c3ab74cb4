//! Torrance–Sparrow microfacet reflection.

use glam::Vec3;
use nyquist_scene::Rgb;

use super::{BsdfSample, Fresnel, MicrofacetDistribution, flags, same_hemisphere};
use crate::bxdf::specular::reflect;

/// `f = R D(wh) G(wo, wi) F(wi·wh) / (4 cos θo cos θi)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TorranceSparrow {
    /// Scale (pbrt's R, e.g. plastic's Ks).
    pub r: Rgb,
    /// Normal distribution.
    pub distribution: MicrofacetDistribution,
    /// Fresnel term.
    pub fresnel: Fresnel,
}

impl TorranceSparrow {
    /// `f(wo, wi)`.
    pub fn f(&self, wo: Vec3, wi: Vec3) -> Rgb {
        let (co, ci) = (wo.z.abs(), wi.z.abs());
        if co == 0.0 || ci == 0.0 || !same_hemisphere(wo, wi) {
            return Rgb::BLACK;
        }
        let wh = wi + wo;
        if wh == Vec3::ZERO {
            return Rgb::BLACK;
        }
        let wh = wh.normalize();
        let wh_f = if wh.z < 0.0 { -wh } else { wh };
        let f = self.fresnel.evaluate(wi.dot(wh_f));
        self.r * f * (self.distribution.d(wh) * self.distribution.g(wo, wi, wh) / (4.0 * ci * co))
    }

    /// Samples wi by sampling a microfacet normal and reflecting wo.
    pub fn sample_f(&self, wo: Vec3, u: [f32; 2]) -> Option<BsdfSample> {
        if wo.z == 0.0 {
            return None;
        }
        let wh = self.distribution.sample_wh(wo, u);
        if wo.dot(wh) < 0.0 {
            return None;
        }
        let wi = reflect(wo, wh);
        if !same_hemisphere(wo, wi) {
            return None;
        }
        let pdf = self.pdf(wo, wi);
        (pdf > 0.0).then(|| BsdfSample {
            wi,
            f: self.f(wo, wi),
            pdf,
            sampled: flags::REFLECTION | flags::GLOSSY,
            proportional: false,
        })
    }

    /// Density of [`TorranceSparrow::sample_f`].
    pub fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        if !same_hemisphere(wo, wi) {
            return 0.0;
        }
        let wh = (wo + wi).normalize_or_zero();
        let d = wo.dot(wh);
        if d <= 0.0 {
            return 0.0;
        }
        self.distribution.pdf_wh(wh) / (4.0 * d)
    }
}
