//! A conductor, smooth or rough (pbrt-v4's `ConductorBxDF`): the exact
//! conductor Fresnel term of the complex index η + ik, a mirror below
//! α = 10⁻³, else Trowbridge–Reitz microfacets sampled from the visible
//! normals.

use glam::Vec3;
use nyquist_scene::Rgb;

use super::trowbridge::TrowbridgeReitz;
use super::{BsdfSample, flags, fr_conductor};

/// pbrt-v4's conductor lobe (η and k relative to the outside medium).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ConductorBxdf {
    /// Microfacet normals.
    pub distribution: TrowbridgeReitz,
    /// Real part of the relative index, per channel.
    pub eta: Rgb,
    /// Imaginary part (absorption), per channel.
    pub k: Rgb,
}

impl ConductorBxdf {
    /// The lobe's kind bits.
    pub fn flags(&self) -> u8 {
        if self.distribution.effectively_smooth() {
            flags::REFLECTION | flags::SPECULAR
        } else {
            flags::REFLECTION | flags::GLOSSY
        }
    }

    /// True for the mirror.
    pub fn is_specular(&self) -> bool {
        self.distribution.effectively_smooth()
    }

    fn fresnel(&self, cos: f32) -> Rgb {
        fr_conductor(cos.abs(), 1.0, self.eta, self.k)
    }

    /// Samples wi for wo (reflection only).
    pub fn sample(&self, wo: Vec3, u: [f32; 2]) -> Option<BsdfSample> {
        if self.is_specular() {
            let wi = Vec3::new(-wo.x, -wo.y, wo.z);
            let c = wi.z.abs();
            if c == 0.0 {
                return None;
            }
            return Some(BsdfSample {
                wi,
                f: self.fresnel(c) / c,
                pdf: 1.0,
                sampled: flags::REFLECTION | flags::SPECULAR,
                proportional: false,
            });
        }
        if wo.z == 0.0 {
            return None;
        }
        let d = &self.distribution;
        // The distribution lives on +z; mirror it for wo below.
        let s = if wo.z < 0.0 { -1.0 } else { 1.0 };
        let wo_up = wo * s;
        let wm = d.sample_wm(wo_up, u);
        let wi_up = -wo_up + wm * (2.0 * wo_up.dot(wm));
        if wi_up.z <= 0.0 {
            return None;
        }
        let pdf = d.pdf(wo_up, wm) / (4.0 * wo_up.dot(wm).abs());
        let (co, ci) = (wo_up.z, wi_up.z);
        let f = self.fresnel(wo_up.dot(wm)) * (d.d(wm) * d.g(wo_up, wi_up) / (4.0 * ci * co));
        (pdf > 0.0).then(|| BsdfSample {
            wi: wi_up * s,
            f,
            pdf,
            sampled: flags::REFLECTION | flags::GLOSSY,
            proportional: false,
        })
    }

    /// `f(wo, wi)` (0 for the mirror and across the surface).
    pub fn f(&self, wo: Vec3, wi: Vec3) -> Rgb {
        if self.is_specular() || wo.z * wi.z <= 0.0 {
            return Rgb::BLACK;
        }
        let (co, ci) = (wo.z.abs(), wi.z.abs());
        let wm = wi + wo;
        if wm.length_squared() == 0.0 {
            return Rgb::BLACK;
        }
        let mut wm = wm.normalize();
        if wm.z < 0.0 {
            wm = -wm;
        }
        let d = &self.distribution;
        self.fresnel(wo.dot(wm)) * (d.d(wm) * d.g(wo, wi) / (4.0 * ci * co))
    }

    /// Density of [`ConductorBxdf::sample`].
    pub fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        if self.is_specular() || wo.z * wi.z <= 0.0 {
            return 0.0;
        }
        let wm = wo + wi;
        if wm.length_squared() == 0.0 {
            return 0.0;
        }
        let mut wm = wm.normalize();
        if wm.z < 0.0 {
            wm = -wm;
        }
        let s = if wo.z < 0.0 { -1.0 } else { 1.0 };
        self.distribution.pdf(wo * s, wm) / (4.0 * wo.dot(wm).abs())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nyquist_sampling::rng::Pcg32;

    #[test]
    fn rough_conductor_sampling_matches_f_and_pdf() {
        let b = ConductorBxdf {
            distribution: TrowbridgeReitz::new(0.2, 0.4),
            eta: Rgb::new(0.2, 0.9, 1.1),
            k: Rgb::new(3.9, 2.4, 2.1),
        };
        let mut rng = Pcg32::new(3, 9);
        for wo in [Vec3::new(0.3, 0.1, 0.9), Vec3::new(-0.7, 0.2, -0.3)] {
            let wo = wo.normalize();
            let mut white = 0.0f64;
            let n = 20000;
            for _ in 0..n {
                if let Some(s) = b.sample(wo, [rng.uniform_f32(), rng.uniform_f32()]) {
                    let f = b.f(wo, s.wi);
                    assert!((f.g - s.f.g).abs() <= 1e-3 * (1.0 + f.g));
                    assert!((b.pdf(wo, s.wi) - s.pdf).abs() <= 1e-3 * (1.0 + s.pdf));
                    white += (s.f.max_component() * s.wi.z.abs() / s.pdf) as f64;
                }
            }
            assert!(white / (n as f64) < 1.0, "{}", white / n as f64);
        }
    }
}
