//! BxDFs and the BSDF that combines them at a surface point.
//!
//! Directions are in the local shading frame (`z` = shading normal) inside
//! BxDFs, in world space at the [`Bsdf`] interface. A [`Bsdf`] holds up to
//! [`MAX_BXDFS`] lobes by value (no allocation per hit); dispatch is a
//! `match` over the closed set [`Bxdf`].
//!
//! pbrt-v4's lobes ([`DielectricBxdf`], [`ThinDielectricBxdf`],
//! [`ConductorBxdf`], [`DiffuseTransmissionBxdf`], [`LayeredBxdf`]) are one
//! lobe per BSDF, as in pbrt-v4: they take a separate 1D sample to choose
//! between reflection and transmission ([`Bsdf::sample`]), and their
//! samples carry their own value and density, which the BSDF returns
//! unchanged (the layered lobe's are stochastic estimates).

mod brdf_to_btdf;
mod conductor;
mod dielectric;
mod diffuse_transmission;
mod fresnel;
mod fresnel_blend;
mod lafortune;
mod lambertian;
mod layered;
mod microfacet;
mod oren_nayar;
mod specular;
mod torrance_sparrow;
mod trowbridge;

pub use brdf_to_btdf::{BrdfToBtdf, ReflectionLobe, other_hemisphere};
pub use conductor::ConductorBxdf;
pub use dielectric::{DielectricBxdf, Mode, ReflTrans, ThinDielectricBxdf, refract_v4};
pub use diffuse_transmission::DiffuseTransmissionBxdf;
pub use fresnel::{Fresnel, approx_eta, fr_conductor, fr_conductor_approx, fr_dielectric};
pub use fresnel_blend::FresnelBlend;
pub use lafortune::{Lafortune, LafortuneFit, LafortuneLobe};
pub use lambertian::Lambertian;
pub use layered::{LayerBase, LayeredBxdf};
pub(crate) use layered::{hg_p, sample_hg};
pub use microfacet::{MicrofacetDistribution, roughness_to_alpha};
pub use oren_nayar::OrenNayar;
pub use specular::{SpecularReflection, SpecularTransmission, reflect, refract};
pub use torrance_sparrow::TorranceSparrow;
pub use trowbridge::{TrowbridgeReitz, roughness_to_alpha_v4};

use std::f32::consts::{FRAC_1_PI, PI};

use glam::{Vec3, Vec3A};
use nyquist_scene::Rgb;
use nyquist_scene::warp::{concentric_sample_disk, coordinate_system};

/// Lobe kinds (pbrt's `BxDFType`), combined as bits.
pub mod flags {
    /// Reflects (wi on wo's side).
    pub const REFLECTION: u8 = 1;
    /// Transmits (wi on the other side).
    pub const TRANSMISSION: u8 = 2;
    /// Diffuse.
    pub const DIFFUSE: u8 = 4;
    /// Glossy.
    pub const GLOSSY: u8 = 8;
    /// Perfectly specular (a delta distribution).
    pub const SPECULAR: u8 = 16;
    /// Every lobe.
    pub const ALL: u8 = 31;
}

/// `cos θ` of a local direction.
#[inline]
pub fn cos_theta(w: Vec3) -> f32 {
    w.z
}

/// True if both local directions are on the same side of the surface.
#[inline]
pub fn same_hemisphere(a: Vec3, b: Vec3) -> bool {
    a.z * b.z > 0.0
}

/// Cosine-weighted direction on the +z hemisphere (Malley's method).
#[inline]
pub fn cosine_sample_hemisphere(u: [f32; 2]) -> Vec3 {
    let d = concentric_sample_disk(u);
    let z = (1.0 - d[0] * d[0] - d[1] * d[1]).max(0.0).sqrt();
    Vec3::new(d[0], d[1], z)
}

/// A cosine-distributed direction on `wo`'s side of the shading plane and
/// its density (0 if it lies in the plane): the sampling of the diffuse
/// lobes (Lambertian, Oren–Nayar, Lafortune), whose density is this too.
#[inline]
fn cosine_lobe_sample(wo: Vec3, u: [f32; 2]) -> (Vec3, f32) {
    let mut wi = cosine_sample_hemisphere(u);
    if wo.z < 0.0 {
        wi.z = -wi.z;
    }
    (wi, cosine_lobe_pdf(wo, wi))
}

/// The density of [`cosine_lobe_sample`]: |cos θᵢ|/π on `wo`'s side, else 0.
#[inline]
fn cosine_lobe_pdf(wo: Vec3, wi: Vec3) -> f32 {
    if same_hemisphere(wo, wi) {
        wi.z.abs() * FRAC_1_PI
    } else {
        0.0
    }
}

/// A sampled direction with its BSDF value and density.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BsdfSample {
    /// The incident direction (world space from [`Bsdf`], local from a BxDF).
    pub wi: Vec3,
    /// The BSDF value for (wo, wi).
    pub f: Rgb,
    /// Solid-angle density (1 for specular lobes, by convention).
    pub pdf: f32,
    /// The kind of lobe that was sampled.
    pub sampled: u8,
    /// True if `pdf` is only proportional to the density (the layered
    /// lobe's walk density): `f / pdf` is the sample's weight, and MIS must
    /// use [`Bsdf::pdf`] instead (pbrt-v4's `pdfIsProportional`).
    pub proportional: bool,
}

/// One lobe.
#[derive(Clone, Copy, Debug)]
pub enum Bxdf {
    /// Lambertian reflection.
    Lambertian(Lambertian),
    /// Oren–Nayar rough diffuse reflection.
    OrenNayar(OrenNayar),
    /// Torrance–Sparrow microfacet reflection.
    TorranceSparrow(TorranceSparrow),
    /// Perfect specular reflection.
    SpecularReflection(SpecularReflection),
    /// Perfect specular transmission.
    SpecularTransmission(SpecularTransmission),
    /// Ashikhmin–Shirley diffuse + glossy coat (pbrt's `FresnelBlend`).
    FresnelBlend(FresnelBlend),
    /// Lafortune's cosine lobes (pbrt-v1's measured materials).
    Lafortune(Lafortune),
    /// A reflection lobe mirrored into transmission (pbrt-v1's `BRDFToBTDF`).
    BrdfToBtdf(BrdfToBtdf),
    /// pbrt-v4's dielectric (smooth or rough), reflection and transmission.
    Dielectric(DielectricBxdf),
    /// pbrt-v4's thin dielectric slab.
    ThinDielectric(ThinDielectricBxdf),
    /// pbrt-v4's conductor (smooth or rough).
    Conductor(ConductorBxdf),
    /// pbrt-v4's diffuse reflection and transmission.
    DiffuseTransmission(DiffuseTransmissionBxdf),
    /// pbrt-v4's stochastic layered BSDF (coated diffuse / conductor).
    Layered(LayeredBxdf),
}

/// A 1D value from a 2D sample, for pbrt-v4 lobes sampled through the
/// two-value interface ([`Bxdf::sample_f`]): a hash of both values.
fn uc_from(u: [f32; 2]) -> f32 {
    let h = nyquist_sampling::rng::mix64(((u[0].to_bits() as u64) << 32) | u[1].to_bits() as u64);
    ((h >> 40) as f32 / (1u64 << 24) as f32).min(nyquist_sampling::rng::ONE_MINUS_EPSILON_F32)
}

impl Bxdf {
    /// The lobe's kind bits.
    #[inline]
    pub fn flags(&self) -> u8 {
        use flags::*;
        match self {
            Bxdf::Lambertian(_) | Bxdf::OrenNayar(_) => REFLECTION | DIFFUSE,
            Bxdf::TorranceSparrow(_) => REFLECTION | GLOSSY,
            Bxdf::SpecularReflection(_) => REFLECTION | SPECULAR,
            Bxdf::SpecularTransmission(_) => TRANSMISSION | SPECULAR,
            Bxdf::FresnelBlend(_) => REFLECTION | GLOSSY,
            Bxdf::Lafortune(b) => REFLECTION | if b.glossy { GLOSSY } else { DIFFUSE },
            Bxdf::BrdfToBtdf(b) => b.flags(),
            Bxdf::Dielectric(b) => b.flags(),
            Bxdf::ThinDielectric(_) => REFLECTION | TRANSMISSION | SPECULAR,
            Bxdf::Conductor(b) => b.flags(),
            Bxdf::DiffuseTransmission(b) => b.flags(),
            Bxdf::Layered(b) => b.flags(),
        }
    }

    /// True for pbrt-v4's lobes (see the module notes).
    pub fn is_v4(&self) -> bool {
        matches!(
            self,
            Bxdf::Dielectric(_)
                | Bxdf::ThinDielectric(_)
                | Bxdf::Conductor(_)
                | Bxdf::DiffuseTransmission(_)
                | Bxdf::Layered(_)
        )
    }

    /// Samples wi for wo with a 1D value `uc` (reflection or transmission,
    /// for pbrt-v4's lobes) and a 2D value `u` (the direction); lobes of
    /// pbrt-v1–v3 ignore `uc`.
    pub fn sample(&self, wo: Vec3, uc: f32, u: [f32; 2]) -> Option<BsdfSample> {
        match self {
            Bxdf::Dielectric(b) => b.sample(wo, uc, u, Mode::Radiance, ReflTrans::ALL),
            Bxdf::ThinDielectric(b) => b.sample(wo, uc),
            Bxdf::Conductor(b) => b.sample(wo, u),
            Bxdf::DiffuseTransmission(b) => b.sample(wo, uc, u),
            Bxdf::Layered(b) => b.sample(wo, uc, u),
            _ => self.sample_f(wo, u),
        }
    }

    /// `f(wo, wi)` (0 for specular lobes).
    #[inline]
    pub fn f(&self, wo: Vec3, wi: Vec3) -> Rgb {
        // The commonest lobe where its caller is; the others out of line.
        match self {
            Bxdf::Lambertian(b) => b.f(wo, wi),
            _ => self.f_other(wo, wi),
        }
    }

    #[inline(never)]
    fn f_other(&self, wo: Vec3, wi: Vec3) -> Rgb {
        match self {
            Bxdf::Lambertian(b) => b.f(wo, wi),
            Bxdf::OrenNayar(b) => b.f(wo, wi),
            Bxdf::TorranceSparrow(b) => b.f(wo, wi),
            Bxdf::FresnelBlend(b) => b.f(wo, wi),
            Bxdf::Lafortune(b) => b.f(wo, wi),
            Bxdf::BrdfToBtdf(b) => b.f(wo, wi),
            Bxdf::SpecularReflection(_) | Bxdf::SpecularTransmission(_) => Rgb::BLACK,
            Bxdf::Dielectric(b) => b.f(wo, wi, Mode::Radiance),
            Bxdf::ThinDielectric(_) => Rgb::BLACK,
            Bxdf::Conductor(b) => b.f(wo, wi),
            Bxdf::DiffuseTransmission(b) => b.f(wo, wi),
            Bxdf::Layered(b) => b.f(wo, wi),
        }
    }

    /// Samples wi for wo.
    pub fn sample_f(&self, wo: Vec3, u: [f32; 2]) -> Option<BsdfSample> {
        match self {
            Bxdf::Lambertian(_) | Bxdf::OrenNayar(_) | Bxdf::Lafortune(_) => {
                let (wi, pdf) = cosine_lobe_sample(wo, u);
                (pdf > 0.0).then(|| BsdfSample {
                    wi,
                    f: self.f(wo, wi),
                    pdf,
                    sampled: self.flags(),
                    proportional: false,
                })
            }
            Bxdf::TorranceSparrow(b) => b.sample_f(wo, u),
            Bxdf::FresnelBlend(b) => b.sample_f(wo, u),
            Bxdf::BrdfToBtdf(b) => b.sample_f(wo, u),
            Bxdf::SpecularReflection(b) => b.sample_f(wo),
            Bxdf::SpecularTransmission(b) => b.sample_f(wo),
            _ => self.sample(wo, uc_from(u), u),
        }
    }

    /// Density of [`Bxdf::sample_f`] (0 for specular lobes).
    #[inline]
    pub fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        // The cosine lobes where their caller is; the others out of line.
        match self {
            Bxdf::Lambertian(_) | Bxdf::OrenNayar(_) | Bxdf::Lafortune(_) => {
                cosine_lobe_pdf(wo, wi)
            }
            _ => self.pdf_other(wo, wi),
        }
    }

    #[inline(never)]
    fn pdf_other(&self, wo: Vec3, wi: Vec3) -> f32 {
        match self {
            Bxdf::Lambertian(_) | Bxdf::OrenNayar(_) | Bxdf::Lafortune(_) => {
                cosine_lobe_pdf(wo, wi)
            }
            Bxdf::TorranceSparrow(b) => b.pdf(wo, wi),
            Bxdf::FresnelBlend(b) => b.pdf(wo, wi),
            Bxdf::BrdfToBtdf(b) => b.pdf(wo, wi),
            Bxdf::SpecularReflection(_) | Bxdf::SpecularTransmission(_) => 0.0,
            Bxdf::Dielectric(b) => b.pdf(wo, wi, ReflTrans::ALL),
            Bxdf::ThinDielectric(_) => 0.0,
            Bxdf::Conductor(b) => b.pdf(wo, wi),
            Bxdf::DiffuseTransmission(b) => b.pdf(wo, wi),
            Bxdf::Layered(b) => b.pdf(wo, wi),
        }
    }
}

/// Two directions at a BSDF in its local frame, with the world ones they
/// came from ([`Bsdf::pair`]).
#[derive(Clone, Copy, Debug)]
pub struct LocalPair {
    wo: Vec3,
    wi: Vec3,
    wo_w: Vec3,
    wi_w: Vec3,
}

/// Most lobes a [`Bsdf`] holds (uber has five).
pub const MAX_BXDFS: usize = 6;

/// The BSDF at a surface point: a shading frame and its lobes.
#[derive(Clone, Copy, Debug)]
pub struct Bsdf {
    // The frame in SIMD lanes (`Vec3A`): the same operations per component
    // as `Vec3`'s, so the same bits.
    ng: Vec3A,
    ns: Vec3A,
    ss: Vec3A,
    ts: Vec3A,
    bxdfs: [Option<Bxdf>; MAX_BXDFS],
    /// Per lobe: its [`Bxdf::flags`], read once when it is added.
    lobe_flags: [u8; MAX_BXDFS],
    /// True if some lobe is a pbrt-v4 lobe ([`Bxdf::is_v4`]).
    any_v4: bool,
    n: usize,
}

impl Bsdf {
    /// An empty BSDF with the frame of shading normal `ns` (tangent from
    /// `dpdu`, Gram–Schmidt) and geometric normal `ng`.
    #[inline]
    pub fn new(ng: Vec3, ns: Vec3, dpdu: Vec3) -> Self {
        let (ns_v, ns, dpdu) = (ns, Vec3A::from(ns), Vec3A::from(dpdu));
        let t = dpdu - ns * ns.dot(dpdu);
        let ss = t
            .try_normalize()
            .unwrap_or_else(|| coordinate_system(ns_v).0.into());
        let ts = ns.cross(ss);
        Bsdf {
            ng: ng.into(),
            ns,
            ss,
            ts,
            bxdfs: [None; MAX_BXDFS],
            lobe_flags: [0; MAX_BXDFS],
            any_v4: false,
            n: 0,
        }
    }

    /// Adds a lobe (ignored beyond [`MAX_BXDFS`]).
    pub fn add(&mut self, b: Bxdf) {
        if self.n < MAX_BXDFS {
            self.bxdfs[self.n] = Some(b);
            self.lobe_flags[self.n] = b.flags();
            self.any_v4 |= b.is_v4();
            self.n += 1;
        }
    }

    /// Number of lobes.
    pub fn len(&self) -> usize {
        self.n
    }

    /// True if there is no lobe.
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    /// Number of lobes matching `flags`.
    pub fn num_components(&self, f: u8) -> usize {
        self.lobe_flags[..self.n]
            .iter()
            .filter(|&&bf| bf & f == bf)
            .count()
    }

    /// The lobes with their flags.
    #[inline]
    fn lobes(&self) -> impl Iterator<Item = (u8, &Bxdf)> {
        self.lobe_flags[..self.n]
            .iter()
            .copied()
            .zip(self.bxdfs[..self.n].iter().flatten())
    }

    /// World to local.
    #[inline]
    pub fn to_local(&self, v: Vec3) -> Vec3 {
        let v = Vec3A::from(v);
        Vec3::new(v.dot(self.ss), v.dot(self.ts), v.dot(self.ns))
    }

    /// Local to world.
    #[inline]
    pub fn to_world(&self, v: Vec3) -> Vec3 {
        (self.ss * v.x + self.ts * v.y + self.ns * v.z).into()
    }

    /// The shading normal.
    pub fn shading_normal(&self) -> Vec3 {
        self.ns.into()
    }

    /// Relative index of refraction (inside / outside) of the first
    /// specular transmission lobe, if any.
    pub fn eta(&self) -> Option<f32> {
        self.lobes().find_map(|(_, b)| match b {
            Bxdf::SpecularTransmission(t) => Some(t.eta_b / t.eta_a),
            Bxdf::Dielectric(d) => Some(d.eta),
            _ => None,
        })
    }

    /// `f(wo, wi)` summed over the lobes matching `f` whose kind
    /// (reflection or transmission, by the geometric normal) fits.
    pub fn f(&self, wo_w: Vec3, wi_w: Vec3, f: u8) -> Rgb {
        self.f_of(&self.pair(wo_w, wi_w), f)
    }

    /// `wo` and `wi` in the local frame, for [`Bsdf::f_of`] and
    /// [`Bsdf::pdf_of`] of the same pair (a light sample's value and its MIS
    /// density transform them once).
    #[inline]
    pub fn pair(&self, wo_w: Vec3, wi_w: Vec3) -> LocalPair {
        LocalPair {
            wo: self.to_local(wo_w),
            wi: self.to_local(wi_w),
            wo_w,
            wi_w,
        }
    }

    /// [`Bsdf::f`] of a [`Bsdf::pair`].
    #[inline]
    pub fn f_of(&self, pair: &LocalPair, f: u8) -> Rgb {
        let LocalPair { wo, wi, wo_w, wi_w } = *pair;
        if wo.z == 0.0 {
            return Rgb::BLACK;
        }
        let reflect = Vec3A::from(wi_w).dot(self.ng) * Vec3A::from(wo_w).dot(self.ng) > 0.0;
        let mut sum = Rgb::BLACK;
        for (bf, b) in self.lobes() {
            if bf & f == bf && kind_fits(bf, reflect) {
                sum += b.f(wo, wi);
            }
        }
        sum
    }

    /// Density of [`Bsdf::sample_f`] with the same `f`.
    pub fn pdf(&self, wo_w: Vec3, wi_w: Vec3, f: u8) -> f32 {
        self.pdf_of(&self.pair(wo_w, wi_w), f)
    }

    /// [`Bsdf::pdf`] of a [`Bsdf::pair`].
    pub fn pdf_of(&self, pair: &LocalPair, f: u8) -> f32 {
        let (wo, wi) = (pair.wo, pair.wi);
        if wo.z == 0.0 {
            return 0.0;
        }
        let mut pdf = 0.0;
        let mut n = 0;
        for (bf, b) in self.lobes() {
            if bf & f == bf {
                n += 1;
                pdf += b.pdf(wo, wi);
            }
        }
        if n > 0 { pdf / n as f32 } else { 0.0 }
    }

    /// Samples a lobe matching `f` with `u[0]` (re-scaled for reuse), then a
    /// direction from it; for non-specular lobes the value and density
    /// include every matching lobe (pbrt's `BSDF::Sample_f`).
    pub fn sample_f(&self, wo_w: Vec3, u: [f32; 2], f: u8) -> Option<BsdfSample> {
        if self.n == 1 {
            if let Some(Bxdf::Lambertian(l)) = &self.bxdfs[0] {
                let bf = self.lobe_flags[0];
                if bf & f == bf {
                    return self.sample_lone_lambertian(l, bf, wo_w, u);
                }
            }
        }
        let n = self.num_components(f);
        if n == 0 {
            return None;
        }
        let comp = ((u[0] * n as f32).floor() as usize).min(n - 1);
        let u_remapped = [
            (u[0] * n as f32 - comp as f32).min(1.0 - f32::EPSILON / 2.0),
            u[1],
        ];
        self.sample_lobe(wo_w, comp, u_remapped, f)
    }

    /// True if the BSDF holds a pbrt-v4 lobe, which wants a separate 1D
    /// sample ([`Bsdf::sample`]).
    pub fn wants_uc(&self) -> bool {
        self.any_v4
    }

    /// Samples a direction with a separate 1D value `uc` (pbrt-v4's
    /// interface): a single pbrt-v4 lobe gets `uc` and `u` and its sample is
    /// returned as it is; otherwise this is [`Bsdf::sample_f`] with `u`.
    pub fn sample(&self, wo_w: Vec3, uc: f32, u: [f32; 2], f: u8) -> Option<BsdfSample> {
        if self.n == 1 {
            let bf = self.lobe_flags[0];
            if let Some(b) = self.bxdfs[0].filter(|b| b.is_v4() && bf & f == bf) {
                let wo = self.to_local(wo_w);
                if wo.z == 0.0 {
                    return None;
                }
                let s = b.sample(wo, uc, u)?;
                if s.pdf == 0.0 || s.f.is_black() {
                    return None;
                }
                return Some(BsdfSample {
                    wi: self.to_world(s.wi),
                    ..s
                });
            }
        }
        self.sample_f(wo_w, u, f)
    }

    /// As [`Bsdf::sample_f`], with the lobe chosen by its own value
    /// `u_component` (pbrt-v1's separate BSDF-component sample) and `u`
    /// used whole for the direction.
    pub fn sample_f_component(
        &self,
        wo_w: Vec3,
        u: [f32; 2],
        u_component: f32,
        f: u8,
    ) -> Option<BsdfSample> {
        let n = self.num_components(f);
        if n == 0 {
            return None;
        }
        let comp = ((u_component * n as f32).floor() as usize).min(n - 1);
        self.sample_lobe(wo_w, comp, u, f)
    }

    /// [`Bsdf::sample_f`] of a BSDF whose one lobe is Lambertian: the same
    /// arithmetic as the general path (component choice, remapped sample,
    /// the lobe's own sample, value summed over the lobes of the sample's
    /// kind), without its bookkeeping over lobes.
    #[inline]
    fn sample_lone_lambertian(
        &self,
        l: &Lambertian,
        bf: u8,
        wo_w: Vec3,
        u: [f32; 2],
    ) -> Option<BsdfSample> {
        let u = [u[0].min(1.0 - f32::EPSILON / 2.0), u[1]];
        let wo = self.to_local(wo_w);
        if wo.z == 0.0 {
            return None;
        }
        let (wi, pdf) = cosine_lobe_sample(wo, u);
        if pdf.is_nan() || pdf <= 0.0 {
            return None;
        }
        let wi_w = self.to_world(wi);
        let reflect = Vec3A::from(wi_w).dot(self.ng) * Vec3A::from(wo_w).dot(self.ng) > 0.0;
        let mut sum = Rgb::BLACK;
        if kind_fits(bf, reflect) {
            sum += l.f(wo, wi);
        }
        Some(BsdfSample {
            wi: wi_w,
            f: sum,
            pdf,
            sampled: bf,
            proportional: false,
        })
    }

    fn sample_lobe(
        &self,
        wo_w: Vec3,
        comp: usize,
        u_remapped: [f32; 2],
        f: u8,
    ) -> Option<BsdfSample> {
        let n = self.num_components(f);
        let (chosen_idx, (cf, chosen)) = self
            .lobes()
            .enumerate()
            .filter(|(_, (bf, _))| bf & f == *bf)
            .nth(comp)?;
        let wo = self.to_local(wo_w);
        if wo.z == 0.0 {
            return None;
        }
        let s = chosen.sample_f(wo, u_remapped)?;
        if s.pdf == 0.0 {
            return None;
        }
        let wi_w = self.to_world(s.wi);
        let mut out = BsdfSample { wi: wi_w, ..s };
        if chosen.is_v4() && n == 1 {
            // pbrt-v4's lobes return their own value and density.
            return Some(out);
        }
        if cf & flags::SPECULAR == 0 && n > 1 {
            let mut pdf = s.pdf;
            for (i, (bf, b)) in self.lobes().enumerate() {
                if i != chosen_idx && bf & f == bf {
                    pdf += b.pdf(wo, s.wi);
                }
            }
            out.pdf = pdf / n as f32;
        } else if n > 1 {
            out.pdf = s.pdf / n as f32;
        }
        if cf & flags::SPECULAR == 0 {
            let reflect = Vec3A::from(wi_w).dot(self.ng) * Vec3A::from(wo_w).dot(self.ng) > 0.0;
            let mut sum = Rgb::BLACK;
            for (bf, b) in self.lobes() {
                if bf & f == bf && kind_fits(bf, reflect) {
                    sum += b.f(wo, s.wi);
                }
            }
            out.f = sum;
        }
        Some(out)
    }
}

/// True if a lobe of flags `bf` contributes to a pair of directions on the
/// same side of the geometric surface (`reflect`) or on opposite sides: pbrt's
/// test against light leaking through shading normals.
#[inline]
fn kind_fits(bf: u8, reflect: bool) -> bool {
    (reflect && bf & flags::REFLECTION != 0) || (!reflect && bf & flags::TRANSMISSION != 0)
}

/// `1/π`, for lobes.
pub(crate) const INV_PI: f32 = FRAC_1_PI;
/// `π`.
pub(crate) const PI_F: f32 = PI;

#[cfg(test)]
mod tests;
