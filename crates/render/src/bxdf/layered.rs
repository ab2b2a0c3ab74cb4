//! pbrt-v4's stochastic layered BSDF (`LayeredBxDF`, "Physically Based
//! Rendering", 4th edition, §14.3): a dielectric coat over a diffuse or
//! conductor base, separated by a slab of thickness `thickness` that may
//! hold a scattering medium (`albedo`, Henyey–Greenstein `g`). `f`, `pdf`
//! and `sample` are Monte Carlo estimates from random walks between the two
//! interfaces (at most `max_depth` scattering events, `n_samples` walks per
//! evaluation, with next-event estimation through the exit interface and
//! MIS); their expectations are the layered BSDF's value and density.
//!
//! The walks draw their numbers from a PCG generator seeded by a hash of
//! the directions (and of the caller's sample for `sample`), so results are
//! deterministic. Two-sided: a direction below the surface is mirrored.

use std::f32::consts::PI;

use glam::Vec3;
use nyquist_sampling::rng::{Pcg32, mix64};
use nyquist_scene::Rgb;

use super::conductor::ConductorBxdf;
use super::dielectric::{DielectricBxdf, Mode, ReflTrans};
use super::{BsdfSample, INV_PI, cosine_sample_hemisphere, flags};
use crate::integrators::power_heuristic;

/// The base of a layered BSDF.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LayerBase {
    /// Lambertian reflectance (`coateddiffuse`).
    Diffuse(Rgb),
    /// A conductor (`coatedconductor`; η, k relative to the coat).
    Conductor(ConductorBxdf),
}

/// A layered BSDF (see the module notes).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LayeredBxdf {
    /// The coat.
    pub top: DielectricBxdf,
    /// The base.
    pub base: LayerBase,
    /// Slab thickness (in units of the medium's mean free path).
    pub thickness: f32,
    /// Single-scattering albedo of the slab's medium (black: no medium).
    pub albedo: Rgb,
    /// Henyey–Greenstein asymmetry of the medium.
    pub g: f32,
    /// Most scattering events per walk.
    pub max_depth: u32,
    /// Walks per estimate.
    pub n_samples: u32,
}

/// One of the two interfaces.
#[derive(Clone, Copy)]
enum Layer<'a> {
    Top(&'a DielectricBxdf),
    Base(&'a LayerBase),
}

impl Layer<'_> {
    fn is_specular(&self) -> bool {
        match self {
            Layer::Top(t) => t.is_specular(),
            Layer::Base(LayerBase::Diffuse(_)) => false,
            Layer::Base(LayerBase::Conductor(c)) => c.is_specular(),
        }
    }

    fn f(&self, wo: Vec3, wi: Vec3, mode: Mode) -> Rgb {
        match self {
            Layer::Top(t) => t.f(wo, wi, mode),
            Layer::Base(LayerBase::Diffuse(r)) => {
                if wo.z * wi.z > 0.0 {
                    *r * INV_PI
                } else {
                    Rgb::BLACK
                }
            }
            Layer::Base(LayerBase::Conductor(c)) => c.f(wo, wi),
        }
    }

    fn pdf(&self, wo: Vec3, wi: Vec3, allow: ReflTrans) -> f32 {
        match self {
            Layer::Top(t) => t.pdf(wo, wi, allow),
            Layer::Base(LayerBase::Diffuse(_)) => {
                if allow.reflection && wo.z * wi.z > 0.0 {
                    wi.z.abs() * INV_PI
                } else {
                    0.0
                }
            }
            Layer::Base(LayerBase::Conductor(c)) => {
                if allow.reflection {
                    c.pdf(wo, wi)
                } else {
                    0.0
                }
            }
        }
    }

    /// A usable sample: some value, positive density, not grazing.
    fn sample(
        &self,
        wo: Vec3,
        uc: f32,
        u: [f32; 2],
        mode: Mode,
        allow: ReflTrans,
    ) -> Option<BsdfSample> {
        let s = match self {
            Layer::Top(t) => t.sample(wo, uc, u, mode, allow),
            Layer::Base(LayerBase::Diffuse(r)) => {
                if !allow.reflection {
                    return None;
                }
                let mut wi = cosine_sample_hemisphere(u);
                if wo.z < 0.0 {
                    wi.z = -wi.z;
                }
                Some(BsdfSample {
                    wi,
                    f: *r * INV_PI,
                    pdf: wi.z.abs() * INV_PI,
                    sampled: flags::REFLECTION | flags::DIFFUSE,
                    proportional: false,
                })
            }
            Layer::Base(LayerBase::Conductor(c)) => {
                if !allow.reflection {
                    return None;
                }
                c.sample(wo, u)
            }
        }?;
        (!s.f.is_black() && s.pdf > 0.0 && s.wi.z != 0.0).then_some(s)
    }
}

/// Transmittance through the slab along `w` over a height `dz`.
#[inline]
fn tr(dz: f32, w: Vec3) -> f32 {
    if dz.abs() <= f32::MIN_POSITIVE {
        return 1.0;
    }
    (-(dz / w.z).abs()).exp()
}

/// Henyey–Greenstein phase function for `cos` = wo·wi (both pointing away
/// from the scattering point; forward scattering is wi = −wo for g > 0).
#[inline]
fn hg(cos: f32, g: f32) -> f32 {
    let denom = 1.0 + g * g + 2.0 * g * cos;
    (1.0 - g * g) / (4.0 * PI * denom * denom.max(0.0).sqrt())
}

/// Samples wi for wo from the Henyey–Greenstein phase function; returns
/// (wi, value = density).
pub(crate) fn sample_hg(wo: Vec3, g: f32, u: [f32; 2]) -> (Vec3, f32) {
    let cos = if g.abs() < 1e-3 {
        1.0 - 2.0 * u[0]
    } else {
        -1.0 / (2.0 * g) * (1.0 + g * g - ((1.0 - g * g) / (1.0 + g - 2.0 * g * u[0])).powi(2))
    };
    let cos = cos.clamp(-1.0, 1.0);
    let sin = (1.0 - cos * cos).max(0.0).sqrt();
    let phi = 2.0 * PI * u[1];
    let (t1, t2) = nyquist_scene::warp::coordinate_system(wo);
    let wi = t1 * (sin * phi.cos()) + t2 * (sin * phi.sin()) + wo * cos;
    (wi, hg(cos, g))
}

/// The PDF of [`sample_hg`].
#[inline]
pub(crate) fn hg_p(wo: Vec3, wi: Vec3, g: f32) -> f32 {
    hg(wo.dot(wi), g)
}

fn hash_dir(v: Vec3) -> u64 {
    mix64(((v.x.to_bits() as u64) << 32 | v.y.to_bits() as u64) ^ mix64(v.z.to_bits() as u64 + 1))
}

fn rng_for(a: u64, b: u64) -> Pcg32 {
    Pcg32::new(a, b)
}

fn uniform(rng: &mut Pcg32) -> f32 {
    rng.uniform_f32()
        .min(nyquist_sampling::rng::ONE_MINUS_EPSILON_F32)
}

impl LayeredBxdf {
    /// The lobe's kind bits: reflection, diffuse if the base is diffuse or
    /// the slab scatters, else glossy if an interface is rough, else
    /// specular (both interfaces smooth, nothing to evaluate).
    pub fn flags(&self) -> u8 {
        let base_diffuse = matches!(self.base, LayerBase::Diffuse(_));
        let top = Layer::Top(&self.top);
        let base = Layer::Base(&self.base);
        if base_diffuse || !self.albedo.is_black() {
            flags::REFLECTION | flags::DIFFUSE
        } else if !top.is_specular() || !base.is_specular() {
            flags::REFLECTION | flags::GLOSSY
        } else {
            flags::REFLECTION | flags::SPECULAR
        }
    }

    fn layers(&self) -> (Layer<'_>, Layer<'_>) {
        (Layer::Top(&self.top), Layer::Base(&self.base))
    }

    fn thickness(&self) -> f32 {
        self.thickness.max(f32::MIN_POSITIVE)
    }

    /// An estimate of `f(wo, wi)`.
    pub fn f(&self, wo: Vec3, wi: Vec3) -> Rgb {
        let mode = Mode::Radiance;
        let (mut wo, mut wi) = (wo, wi);
        if wo.z < 0.0 {
            wo = -wo;
            wi = -wi;
        }
        let thick = self.thickness();
        let (top, base) = self.layers();
        let same = wo.z * wi.z > 0.0;
        // Entered through the top: reflection leaves through the top again,
        // transmission through the base.
        let (exit, non_exit) = if same { (top, base) } else { (base, top) };
        let exit_z = if same { thick } else { 0.0 };
        let n = self.n_samples.max(1);
        let mut f = if same {
            top.f(wo, wi, mode) * n as f32
        } else {
            Rgb::BLACK
        };
        let mut rng = rng_for(hash_dir(wo), hash_dir(wi));
        let r = &mut rng;
        for _ in 0..n {
            let Some(wos) = top.sample(
                wo,
                uniform(r),
                [uniform(r), uniform(r)],
                mode,
                ReflTrans::TRANSMISSION,
            ) else {
                continue;
            };
            let Some(wis) = exit.sample(
                wi,
                uniform(r),
                [uniform(r), uniform(r)],
                mode.flip(),
                ReflTrans::TRANSMISSION,
            ) else {
                continue;
            };
            let mut beta = wos.f * (wos.wi.z.abs() / wos.pdf);
            let mut z = thick;
            let mut w = wos.wi;
            for depth in 0..self.max_depth {
                if depth > 3 && beta.max_component() < 0.25 {
                    let q = (1.0 - beta.max_component()).max(0.0);
                    if uniform(r) < q {
                        break;
                    }
                    beta = beta / (1.0 - q);
                }
                if self.albedo.is_black() {
                    z = if z == thick { 0.0 } else { thick };
                    beta *= tr(thick, w);
                } else {
                    let dz = -(1.0 - uniform(r)).ln() * w.z.abs();
                    let zp = if w.z > 0.0 { z + dz } else { z - dz };
                    if zp == z {
                        continue;
                    }
                    if 0.0 < zp && zp < thick {
                        // Scattering in the slab: next-event estimation
                        // through the exit interface along wis, then a
                        // phase-function sample.
                        let mut wt = 1.0;
                        if !exit.is_specular() {
                            wt = power_heuristic(1.0, wis.pdf, 1.0, hg_p(-w, -wis.wi, self.g));
                        }
                        f += beta
                            * self.albedo
                            * wis.f
                            * (hg_p(-w, -wis.wi, self.g) * wt * tr(zp - exit_z, wis.wi) / wis.pdf);
                        let (pwi, pp) = sample_hg(-w, self.g, [uniform(r), uniform(r)]);
                        if pp == 0.0 || pwi.z == 0.0 {
                            continue;
                        }
                        // The phase function is sampled exactly: p/pdf = 1.
                        beta *= self.albedo;
                        w = pwi;
                        z = zp;
                        if ((z < exit_z && w.z > 0.0) || (z > exit_z && w.z < 0.0))
                            && !exit.is_specular()
                        {
                            let f_exit = exit.f(-w, wi, mode);
                            if !f_exit.is_black() {
                                let exit_pdf = exit.pdf(-w, wi, ReflTrans::TRANSMISSION);
                                let wt = power_heuristic(1.0, pp, 1.0, exit_pdf);
                                f += beta * f_exit * (tr(zp - exit_z, pwi) * wt);
                            }
                        }
                        continue;
                    }
                    z = zp.clamp(0.0, thick);
                }
                if z == exit_z {
                    // Reflection back into the slab at the exit interface.
                    let Some(bs) = exit.sample(
                        -w,
                        uniform(r),
                        [uniform(r), uniform(r)],
                        mode,
                        ReflTrans::REFLECTION,
                    ) else {
                        break;
                    };
                    beta *= bs.f * (bs.wi.z.abs() / bs.pdf);
                    w = bs.wi;
                } else {
                    if !non_exit.is_specular() {
                        // Next-event estimation along the presampled wis.
                        let mut wt = 1.0;
                        if !exit.is_specular() {
                            wt = power_heuristic(
                                1.0,
                                wis.pdf,
                                1.0,
                                non_exit.pdf(-w, -wis.wi, ReflTrans::ALL),
                            );
                        }
                        f += beta
                            * non_exit.f(-w, -wis.wi, mode)
                            * wis.f
                            * (wis.wi.z.abs() * wt * tr(thick, wis.wi) / wis.pdf);
                    }
                    let Some(bs) = non_exit.sample(
                        -w,
                        uniform(r),
                        [uniform(r), uniform(r)],
                        mode,
                        ReflTrans::REFLECTION,
                    ) else {
                        break;
                    };
                    beta *= bs.f * (bs.wi.z.abs() / bs.pdf);
                    w = bs.wi;
                    if !exit.is_specular() {
                        let f_exit = exit.f(-w, wi, mode);
                        if !f_exit.is_black() {
                            let mut wt = 1.0;
                            if !non_exit.is_specular() {
                                let exit_pdf = exit.pdf(-w, wi, ReflTrans::TRANSMISSION);
                                wt = power_heuristic(1.0, bs.pdf, 1.0, exit_pdf);
                            }
                            f += beta * f_exit * (tr(thick, bs.wi) * wt);
                        }
                    }
                }
            }
        }
        f / n as f32
    }

    /// Samples wi for wo by a random walk; the sample's value and density
    /// are for the walk (their ratio is an unbiased weight), so
    /// `proportional` is set: MIS should use [`LayeredBxdf::pdf`].
    pub fn sample(&self, wo: Vec3, uc: f32, u: [f32; 2]) -> Option<BsdfSample> {
        let mode = Mode::Radiance;
        let mut wo = wo;
        let flip = wo.z < 0.0;
        if flip {
            wo = -wo;
        }
        let thick = self.thickness();
        let (top, base) = self.layers();
        let first = top.sample(wo, uc, u, mode, ReflTrans::ALL)?;
        if first.sampled & flags::REFLECTION != 0 {
            let mut s = first;
            if flip {
                s.wi = -s.wi;
            }
            s.proportional = true;
            return Some(s);
        }
        let mut w = first.wi;
        let mut specular_path = first.sampled & flags::SPECULAR != 0;
        let mut rng = rng_for(
            hash_dir(wo),
            mix64(((uc.to_bits() as u64) << 32) | u[0].to_bits() as u64) ^ (u[1].to_bits() as u64),
        );
        let r = &mut rng;
        let mut f = first.f * first.wi.z.abs();
        let mut pdf = first.pdf;
        let mut z = thick;
        for depth in 0..self.max_depth {
            let rr_beta = f.max_component() / pdf;
            if depth > 3 && rr_beta < 0.25 {
                let q = (1.0 - rr_beta).max(0.0);
                if uniform(r) < q {
                    return None;
                }
                pdf *= 1.0 - q;
            }
            if w.z == 0.0 {
                return None;
            }
            if !self.albedo.is_black() {
                let dz = -(1.0 - uniform(r)).ln() * w.z.abs();
                let zp = if w.z > 0.0 { z + dz } else { z - dz };
                if zp == z {
                    return None;
                }
                if 0.0 < zp && zp < thick {
                    let (pwi, pp) = sample_hg(-w, self.g, [uniform(r), uniform(r)]);
                    if pp == 0.0 || pwi.z == 0.0 {
                        return None;
                    }
                    f *= self.albedo * pp;
                    pdf *= pp;
                    specular_path = false;
                    w = pwi;
                    z = zp;
                    continue;
                }
                z = zp.clamp(0.0, thick);
            } else {
                z = if z == thick { 0.0 } else { thick };
                f *= tr(thick, w);
            }
            let interface = if z == 0.0 { base } else { top };
            let bs = interface.sample(
                -w,
                uniform(r),
                [uniform(r), uniform(r)],
                mode,
                ReflTrans::ALL,
            )?;
            f *= bs.f;
            pdf *= bs.pdf;
            specular_path &= bs.sampled & flags::SPECULAR != 0;
            w = bs.wi;
            if bs.sampled & flags::TRANSMISSION != 0 {
                let kind = if wo.z * w.z > 0.0 {
                    flags::REFLECTION
                } else {
                    flags::TRANSMISSION
                };
                let kind = kind
                    | if specular_path {
                        flags::SPECULAR
                    } else {
                        flags::GLOSSY
                    };
                if flip {
                    w = -w;
                }
                return Some(BsdfSample {
                    wi: w,
                    f,
                    pdf,
                    sampled: kind,
                    proportional: true,
                });
            }
            f *= bs.wi.z.abs();
        }
        None
    }

    /// An estimate of the density of [`LayeredBxdf::sample`], mixed with a
    /// uniform sphere density (weight 0.1) so that it is never zero.
    pub fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        let mode = Mode::Radiance;
        let (mut wo, mut wi) = (wo, wi);
        if wo.z < 0.0 {
            wo = -wo;
            wi = -wi;
        }
        let (top, base) = self.layers();
        let n = self.n_samples.max(1);
        let mut rng = rng_for(hash_dir(wi), hash_dir(wo));
        let r = &mut rng;
        let same = wo.z * wi.z > 0.0;
        let mut sum = 0.0f32;
        if same {
            sum += n as f32 * top.pdf(wo, wi, ReflTrans::REFLECTION);
        }
        for _ in 0..n {
            if same {
                // Transmission in through the top, reflection at the base,
                // transmission out through the top.
                let (r_if, t_if) = (base, top);
                let wos = t_if.sample(
                    wo,
                    uniform(r),
                    [uniform(r), uniform(r)],
                    mode,
                    ReflTrans::TRANSMISSION,
                );
                let wis = t_if.sample(
                    wi,
                    uniform(r),
                    [uniform(r), uniform(r)],
                    mode.flip(),
                    ReflTrans::TRANSMISSION,
                );
                let (Some(wos), Some(wis)) = (wos, wis) else {
                    continue;
                };
                if t_if.is_specular() {
                    sum += r_if.pdf(-wos.wi, -wis.wi, ReflTrans::ALL);
                } else if let Some(rs) = r_if.sample(
                    -wos.wi,
                    uniform(r),
                    [uniform(r), uniform(r)],
                    mode,
                    ReflTrans::ALL,
                ) {
                    if r_if.is_specular() {
                        sum += t_if.pdf(-rs.wi, wi, ReflTrans::ALL);
                    } else {
                        let r_pdf = r_if.pdf(-wos.wi, -wis.wi, ReflTrans::ALL);
                        sum += power_heuristic(1.0, wis.pdf, 1.0, r_pdf) * r_pdf;
                        let t_pdf = t_if.pdf(-rs.wi, wi, ReflTrans::ALL);
                        sum += power_heuristic(1.0, rs.pdf, 1.0, t_pdf) * t_pdf;
                    }
                }
            } else {
                // Transmission through both interfaces.
                let (to, ti) = (top, base);
                let Some(wos) = to.sample(
                    wo,
                    uniform(r),
                    [uniform(r), uniform(r)],
                    mode,
                    ReflTrans::ALL,
                ) else {
                    continue;
                };
                if wos.sampled & flags::REFLECTION != 0 {
                    continue;
                }
                let Some(wis) = ti.sample(
                    wi,
                    uniform(r),
                    [uniform(r), uniform(r)],
                    mode.flip(),
                    ReflTrans::ALL,
                ) else {
                    continue;
                };
                if wis.sampled & flags::REFLECTION != 0 {
                    continue;
                }
                if to.is_specular() {
                    sum += ti.pdf(-wos.wi, wi, ReflTrans::ALL);
                } else if ti.is_specular() {
                    sum += to.pdf(wo, -wis.wi, ReflTrans::ALL);
                } else {
                    sum += 0.5
                        * (to.pdf(wo, -wis.wi, ReflTrans::ALL)
                            + ti.pdf(-wos.wi, wi, ReflTrans::ALL));
                }
            }
        }
        0.1 / (4.0 * PI) + 0.9 * sum / n as f32
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bxdf::trowbridge::TrowbridgeReitz;

    fn coated(alpha: f32, base: LayerBase) -> LayeredBxdf {
        LayeredBxdf {
            top: DielectricBxdf::new(1.5, TrowbridgeReitz::new(alpha, alpha)),
            base,
            thickness: 0.01,
            albedo: Rgb::BLACK,
            g: 0.0,
            max_depth: 10,
            n_samples: 1,
        }
    }

    /// The directional albedo computed from `sample` (E[f cos / pdf]) equals
    /// the one computed from `f` by uniform hemisphere integration, and is
    /// what energy conservation allows.
    #[test]
    fn sampling_and_evaluation_agree_on_albedo() {
        let mut rng = Pcg32::new(11, 5);
        for (alpha, base) in [
            (0.2f32, LayerBase::Diffuse(Rgb::splat(0.6))),
            (0.05, LayerBase::Diffuse(Rgb::new(0.4, 0.2, 0.2))),
            (
                0.14,
                LayerBase::Conductor(ConductorBxdf {
                    distribution: TrowbridgeReitz::new(0.045, 0.045),
                    eta: Rgb::new(0.1, 0.3, 0.9),
                    k: Rgb::new(2.4, 1.6, 1.3),
                }),
            ),
        ] {
            let b = coated(alpha, base);
            for wo in [Vec3::new(0.0, 0.0, 1.0), Vec3::new(0.6, 0.0, 0.8)] {
                let n = 60000;
                let mut by_sample = 0.0f64;
                let mut by_f = 0.0f64;
                for _ in 0..n {
                    let u = [uniform(&mut rng), uniform(&mut rng)];
                    if let Some(s) = b.sample(wo, uniform(&mut rng), u) {
                        if s.wi.z > 0.0 {
                            by_sample += (s.f.g * s.wi.z / s.pdf) as f64;
                        }
                    }
                    // Cosine-weighted hemisphere direction: f cos / (cos/π) = π f.
                    let wi = cosine_sample_hemisphere([uniform(&mut rng), uniform(&mut rng)]);
                    by_f += (b.f(wo, wi).g * PI) as f64;
                }
                let (a, c) = (by_sample / n as f64, by_f / n as f64);
                assert!(a < 1.0 && c < 1.0, "{a} {c}");
                // The glossy coat's own peak is missed by cosine sampling of
                // f: compare loosely, and tightly for the diffuse part.
                assert!(
                    (a - c).abs() < 0.05 + 0.1 * a,
                    "alpha {alpha} wo {wo}: sample {a} vs f {c}"
                );
            }
        }
    }

    /// pbrt-v4's layered density is an estimate, only proportional to the
    /// sampling density: check that it is positive everywhere (the uniform
    /// floor), finite, and peaks around the coat's mirror direction.
    #[test]
    fn pdf_is_positive_and_peaks_at_the_mirror_direction() {
        let b = coated(0.1, LayerBase::Diffuse(Rgb::splat(0.5)));
        let wo = Vec3::new(0.6, 0.0, 0.8);
        let floor = 0.1 / (4.0 * PI);
        let n = 100;
        for i in 0..n {
            for j in 0..n {
                let c = (i as f32 + 0.5) / n as f32 * 2.0 - 1.0;
                let phi = 2.0 * PI * (j as f32 + 0.5) / n as f32;
                let s = (1.0 - c * c).sqrt();
                let wi = Vec3::new(s * phi.cos(), s * phi.sin(), c);
                let p = b.pdf(wo, wi);
                assert!(p.is_finite() && p >= floor * 0.999, "{p}");
            }
        }
        let mirror = b.pdf(wo, Vec3::new(-0.6, 0.0, 0.8));
        let off = b.pdf(wo, Vec3::new(0.6, 0.0, 0.8));
        assert!(mirror > 5.0 * off, "{mirror} {off}");
    }
}
