//! A dielectric interface, smooth or rough, as one lobe that reflects and
//! transmits (pbrt-v4's `DielectricBxDF`): the smooth case chooses between
//! the mirror and the refracted direction by the Fresnel reflectance; the
//! rough case is Walter et al.'s microfacet model (EGSR 2007, "Microfacet
//! Models for Refraction through Rough Surfaces") with the generalised half
//! vector and Trowbridge–Reitz normals sampled from the visible ones.
//!
//! The `+z` side is outside; `eta` is inside over outside. Radiance is
//! carried (transmitted radiance is divided by η'², the relative index
//! along the path), except when a caller asks for [`Mode::Importance`]
//! (the layered BSDF's paths from the light side).

use glam::Vec3;
use nyquist_scene::Rgb;

use super::trowbridge::TrowbridgeReitz;
use super::{BsdfSample, flags, fr_dielectric};

/// What a path carries (pbrt's `TransportMode`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    /// Radiance, from the camera.
    Radiance,
    /// Importance, from a light.
    Importance,
}

impl Mode {
    /// The other mode.
    pub fn flip(self) -> Mode {
        match self {
            Mode::Radiance => Mode::Importance,
            Mode::Importance => Mode::Radiance,
        }
    }
}

/// Which kinds of scattering a sample may choose (pbrt's `BxDFReflTransFlags`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ReflTrans {
    /// Reflection allowed.
    pub reflection: bool,
    /// Transmission allowed.
    pub transmission: bool,
}

impl ReflTrans {
    /// Both.
    pub const ALL: ReflTrans = ReflTrans {
        reflection: true,
        transmission: true,
    };
    /// Reflection only.
    pub const REFLECTION: ReflTrans = ReflTrans {
        reflection: true,
        transmission: false,
    };
    /// Transmission only.
    pub const TRANSMISSION: ReflTrans = ReflTrans {
        reflection: false,
        transmission: true,
    };
}

/// Refraction of `wi` through the interface of normal `n` and relative
/// index `eta` (inside over outside, `n` on the outside): the refracted
/// direction and the relative index η' along it, or `None` on total
/// internal reflection.
pub fn refract_v4(wi: Vec3, mut n: Vec3, mut eta: f32) -> Option<(Vec3, f32)> {
    let mut cos_i = n.dot(wi);
    if cos_i < 0.0 {
        eta = 1.0 / eta;
        cos_i = -cos_i;
        n = -n;
    }
    let sin2_i = (1.0 - cos_i * cos_i).max(0.0);
    let sin2_t = sin2_i / (eta * eta);
    if sin2_t >= 1.0 {
        return None;
    }
    let cos_t = (1.0 - sin2_t).max(0.0).sqrt();
    Some((-wi / eta + n * (cos_i / eta - cos_t), eta))
}

/// Fresnel reflectance for incident cosine `cos_i` against `+z`, relative
/// index `eta` (negative cosines arrive from inside).
#[inline]
pub fn fr_eta(cos_i: f32, eta: f32) -> f32 {
    fr_dielectric(cos_i, 1.0, eta)
}

#[inline]
fn face_forward(v: Vec3, n: Vec3) -> Vec3 {
    if v.dot(n) < 0.0 { -v } else { v }
}

/// pbrt-v4's dielectric lobe; `kr`/`kt` scale reflection and transmission
/// (1 for pbrt-v4; pbrt-v3's `glass` has `Kr`/`Kt`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DielectricBxdf {
    /// Relative index of refraction (inside / outside).
    pub eta: f32,
    /// Microfacet normals (smooth below α = 10⁻³).
    pub distribution: TrowbridgeReitz,
    /// Reflection scale.
    pub kr: Rgb,
    /// Transmission scale.
    pub kt: Rgb,
}

impl DielectricBxdf {
    /// An untinted interface.
    pub fn new(eta: f32, distribution: TrowbridgeReitz) -> Self {
        DielectricBxdf {
            eta,
            distribution,
            kr: Rgb::WHITE,
            kt: Rgb::WHITE,
        }
    }

    /// The lobe's kind bits.
    pub fn flags(&self) -> u8 {
        let rt = if self.eta == 1.0 {
            flags::TRANSMISSION
        } else {
            flags::REFLECTION | flags::TRANSMISSION
        };
        rt | if self.distribution.effectively_smooth() {
            flags::SPECULAR
        } else {
            flags::GLOSSY
        }
    }

    /// True if the interface is a perfect specular one.
    pub fn is_specular(&self) -> bool {
        self.eta == 1.0 || self.distribution.effectively_smooth()
    }

    /// Samples wi for wo with `uc` (reflection or transmission) and `u`
    /// (the microfacet normal), restricted to `allow`.
    pub fn sample(
        &self,
        wo: Vec3,
        uc: f32,
        u: [f32; 2],
        mode: Mode,
        allow: ReflTrans,
    ) -> Option<BsdfSample> {
        if self.is_specular() {
            let r = fr_eta(wo.z, self.eta);
            let t = 1.0 - r;
            let pr = if allow.reflection { r } else { 0.0 };
            let pt = if allow.transmission { t } else { 0.0 };
            if pr == 0.0 && pt == 0.0 {
                return None;
            }
            if uc < pr / (pr + pt) {
                let wi = Vec3::new(-wo.x, -wo.y, wo.z);
                let c = wi.z.abs();
                return Some(BsdfSample {
                    wi,
                    f: self.kr * (r / c),
                    pdf: pr / (pr + pt),
                    sampled: flags::REFLECTION | flags::SPECULAR,
                    proportional: false,
                });
            }
            let (wi, etap) = refract_v4(wo, Vec3::Z, self.eta)?;
            let c = wi.z.abs();
            if c == 0.0 {
                return None;
            }
            let mut ft = t / c;
            if mode == Mode::Radiance {
                ft /= etap * etap;
            }
            return Some(BsdfSample {
                wi,
                f: self.kt * ft,
                pdf: pt / (pr + pt),
                sampled: flags::TRANSMISSION | flags::SPECULAR,
                proportional: false,
            });
        }
        if wo.z == 0.0 {
            return None;
        }
        let d = &self.distribution;
        let wm = d.sample_wm(wo, u);
        let r = fr_eta(wo.dot(wm), self.eta);
        let t = 1.0 - r;
        let pr = if allow.reflection { r } else { 0.0 };
        let pt = if allow.transmission { t } else { 0.0 };
        if pr == 0.0 && pt == 0.0 {
            return None;
        }
        if uc < pr / (pr + pt) {
            let wi = -wo + wm * (2.0 * wo.dot(wm));
            if wo.z * wi.z <= 0.0 {
                return None;
            }
            let pdf = d.pdf(wo, wm) / (4.0 * wo.dot(wm).abs()) * pr / (pr + pt);
            let f = d.d(wm) * d.g(wo, wi) * r / (4.0 * wi.z * wo.z).abs();
            (pdf > 0.0 && f.is_finite()).then(|| BsdfSample {
                wi,
                f: self.kr * f,
                pdf,
                sampled: flags::REFLECTION | flags::GLOSSY,
                proportional: false,
            })
        } else {
            let (wi, etap) = refract_v4(wo, wm, self.eta)?;
            if wo.z * wi.z >= 0.0 || wi.z == 0.0 {
                return None;
            }
            let denom = (wi.dot(wm) + wo.dot(wm) / etap).powi(2);
            let dwm_dwi = wi.dot(wm).abs() / denom;
            let pdf = d.pdf(wo, wm) * dwm_dwi * pt / (pr + pt);
            let mut ft =
                t * d.d(wm) * d.g(wo, wi) * (wi.dot(wm) * wo.dot(wm) / (wi.z * wo.z * denom)).abs();
            if mode == Mode::Radiance {
                ft /= etap * etap;
            }
            (pdf > 0.0 && ft.is_finite()).then(|| BsdfSample {
                wi,
                f: self.kt * ft,
                pdf,
                sampled: flags::TRANSMISSION | flags::GLOSSY,
                proportional: false,
            })
        }
    }

    /// The generalised half vector of (wo, wi), facing +z, and η' (1 for
    /// reflection); `None` for degenerate or back-facing configurations.
    fn half_vector(&self, wo: Vec3, wi: Vec3) -> Option<(Vec3, f32, bool)> {
        let (co, ci) = (wo.z, wi.z);
        let reflect = co * ci > 0.0;
        let etap = if reflect {
            1.0
        } else if co > 0.0 {
            self.eta
        } else {
            1.0 / self.eta
        };
        let wm = wi * etap + wo;
        if ci == 0.0 || co == 0.0 || wm.length_squared() == 0.0 {
            return None;
        }
        let wm = face_forward(wm.normalize(), Vec3::Z);
        if wm.dot(wi) * ci < 0.0 || wm.dot(wo) * co < 0.0 {
            return None;
        }
        Some((wm, etap, reflect))
    }

    /// `f(wo, wi)` (0 for the smooth interface).
    pub fn f(&self, wo: Vec3, wi: Vec3, mode: Mode) -> Rgb {
        if self.is_specular() {
            return Rgb::BLACK;
        }
        let Some((wm, etap, reflect)) = self.half_vector(wo, wi) else {
            return Rgb::BLACK;
        };
        let d = &self.distribution;
        let fr = fr_eta(wo.dot(wm), self.eta);
        if reflect {
            return self.kr * (d.d(wm) * d.g(wo, wi) * fr / (4.0 * wi.z * wo.z).abs());
        }
        let denom = (wi.dot(wm) + wo.dot(wm) / etap).powi(2) * wi.z * wo.z;
        let mut ft = d.d(wm) * (1.0 - fr) * d.g(wo, wi) * (wi.dot(wm) * wo.dot(wm) / denom).abs();
        if mode == Mode::Radiance {
            ft /= etap * etap;
        }
        self.kt * ft
    }

    /// Density of [`DielectricBxdf::sample`] (0 for the smooth interface).
    pub fn pdf(&self, wo: Vec3, wi: Vec3, allow: ReflTrans) -> f32 {
        if self.is_specular() {
            return 0.0;
        }
        let Some((wm, etap, reflect)) = self.half_vector(wo, wi) else {
            return 0.0;
        };
        let r = fr_eta(wo.dot(wm), self.eta);
        let t = 1.0 - r;
        let pr = if allow.reflection { r } else { 0.0 };
        let pt = if allow.transmission { t } else { 0.0 };
        if pr == 0.0 && pt == 0.0 {
            return 0.0;
        }
        let d = &self.distribution;
        if reflect {
            d.pdf(wo, wm) / (4.0 * wo.dot(wm).abs()) * pr / (pr + pt)
        } else {
            let denom = (wi.dot(wm) + wo.dot(wm) / etap).powi(2);
            let dwm_dwi = wi.dot(wm).abs() / denom;
            d.pdf(wo, wm) * dwm_dwi * pt / (pr + pt)
        }
    }
}

/// A thin dielectric slab (pbrt-v4's `ThinDielectricBxDF`): mirror
/// reflection and straight-through transmission, with the internal
/// reflections summed in closed form (R' = R + T²R/(1 − R²)).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ThinDielectricBxdf {
    /// Index of refraction of the slab.
    pub eta: f32,
}

impl ThinDielectricBxdf {
    /// Samples the mirror or the pass-through direction with `uc`.
    pub fn sample(&self, wo: Vec3, uc: f32) -> Option<BsdfSample> {
        let mut r = fr_eta(wo.z.abs(), self.eta);
        let mut t = 1.0 - r;
        if r < 1.0 {
            r += t * t * r / (1.0 - r * r);
            t = 1.0 - r;
        }
        let c = wo.z.abs();
        if c == 0.0 {
            return None;
        }
        if uc < r / (r + t) {
            Some(BsdfSample {
                wi: Vec3::new(-wo.x, -wo.y, wo.z),
                f: Rgb::splat(r / c),
                pdf: r / (r + t),
                sampled: flags::REFLECTION | flags::SPECULAR,
                proportional: false,
            })
        } else {
            Some(BsdfSample {
                wi: -wo,
                f: Rgb::splat(t / c),
                pdf: t / (r + t),
                sampled: flags::TRANSMISSION | flags::SPECULAR,
                proportional: false,
            })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nyquist_sampling::rng::Pcg32;

    fn dir(rng: &mut Pcg32) -> Vec3 {
        loop {
            let v = Vec3::new(
                rng.uniform_f32() * 2.0 - 1.0,
                rng.uniform_f32() * 2.0 - 1.0,
                rng.uniform_f32() * 2.0 - 1.0,
            );
            if v.length_squared() <= 1.0 && v.length_squared() > 1e-4 {
                return v.normalize();
            }
        }
    }

    /// The sampled value and density agree with `f` and `pdf`, and the
    /// density integrates to at most 1 (energy below 1 too).
    #[test]
    fn rough_dielectric_sample_f_pdf_agree() {
        let mut rng = Pcg32::new(7, 1);
        for &(eta, alpha) in &[(1.5f32, 0.3f32), (1.33, 0.05), (1.0 / 1.5, 0.5)] {
            let b = DielectricBxdf::new(eta, TrowbridgeReitz::new(alpha, alpha));
            for _ in 0..20 {
                let wo = dir(&mut rng);
                let mut total = 0.0f64;
                let n = 20000;
                for _ in 0..n {
                    let u = [rng.uniform_f32(), rng.uniform_f32()];
                    if let Some(s) =
                        b.sample(wo, rng.uniform_f32(), u, Mode::Importance, ReflTrans::ALL)
                    {
                        let f = b.f(wo, s.wi, Mode::Importance);
                        let p = b.pdf(wo, s.wi, ReflTrans::ALL);
                        assert!(
                            (f.r - s.f.r).abs() <= 1e-3 * (1.0 + f.r),
                            "f {f:?} vs {:?}",
                            s.f
                        );
                        assert!(
                            (p - s.pdf).abs() <= 1e-3 * (1.0 + p),
                            "pdf {p} vs {}",
                            s.pdf
                        );
                        total += (s.f.r * s.wi.z.abs() / s.pdf) as f64;
                    }
                }
                let albedo = total / n as f64;
                // Importance mode conserves energy: the albedo is at most 1.
                assert!(albedo < 1.02, "eta {eta} alpha {alpha} albedo {albedo}");
            }
        }
    }

    #[test]
    fn smooth_dielectric_splits_by_fresnel() {
        let b = DielectricBxdf::new(1.5, TrowbridgeReitz::new(0.0, 0.0));
        let wo = Vec3::new(0.0, 0.0, 1.0);
        let r = b
            .sample(wo, 0.01, [0.5, 0.5], Mode::Radiance, ReflTrans::ALL)
            .unwrap();
        assert_eq!(r.wi, Vec3::new(0.0, 0.0, 1.0));
        assert!((r.pdf - 0.04).abs() < 1e-6);
        let t = b
            .sample(wo, 0.5, [0.5, 0.5], Mode::Radiance, ReflTrans::ALL)
            .unwrap();
        assert!((t.wi.z + 1.0).abs() < 1e-6);
        // Radiance is divided by η² on the way in: f cos / pdf = 1/2.25.
        assert!((t.f.r * t.wi.z.abs() / t.pdf - 1.0 / 2.25).abs() < 1e-5);
        // Total internal reflection from inside at grazing angles.
        let wo_in = Vec3::new(0.8, 0.0, -0.6);
        let s = b
            .sample(wo_in, 0.99, [0.5, 0.5], Mode::Radiance, ReflTrans::ALL)
            .unwrap();
        assert!(s.wi.z < 0.0 && s.sampled & flags::REFLECTION != 0);
    }
}
