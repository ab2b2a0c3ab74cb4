//! The path tracer: pbrt-v3's `path`, and pbrt-v4's way of sharing direct
//! light between light and BSDF samples (`"string mis" "pbrt-v4"`).

use glam::Vec3;
use nyquist_sampling::Sampler;
use nyquist_scene::{Ray, RayDifferential, Rgb, SurfaceInteraction};

use super::{
    Integrator, RayCounts, escaped, pass_through, power_heuristic, sample_one_light, unoccluded,
};
use crate::bxdf::{Bsdf, BsdfSample, flags};
use crate::lights::{LightSampler, LightStrategyKind};
use crate::scene::Scene;

/// How a path vertex's light sample and BSDF sampling share the direct
/// light (`"string mis"`; both weigh by the power heuristic).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DirectMis {
    /// pbrt-v3's `EstimateDirect`: each light sample has a BSDF sample of
    /// its own, and a ray is traced for it when it points at the light; the
    /// path continues with a third sample.
    PbrtV3,
    /// pbrt-v4's and Mitsuba 3's: the path's continuation ray is the BSDF
    /// sample, and emission it finds is weighted against the density with
    /// which the previous vertex's light sample could have found it.
    PbrtV4,
}

impl DirectMis {
    /// From its parameter value (`pbrt-v3`/`v3`, `pbrt-v4`/`v4`).
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "pbrt-v3" | "v3" => Some(DirectMis::PbrtV3),
            "pbrt-v4" | "v4" => Some(DirectMis::PbrtV4),
            _ => None,
        }
    }
}

/// When a path may end early (`"string roulette"`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Roulette {
    /// pbrt-v3's: after 3 bounces, when the throughput's largest component
    /// `m` is below the threshold, end with probability `max(0.05, 1 − m)`.
    PbrtV3 {
        /// `rrthreshold`.
        threshold: f32,
    },
    /// pbrt-v4's: after 1 bounce, when `m` (of the throughput times the
    /// squared relative index of refraction of the transmissions so far) is
    /// below 1, end with probability `1 − m`.
    PbrtV4,
}

/// What a path vertex samples for its BSDF-side MIS under [`DirectMis::PbrtV4`]:
/// the density of the continuation direction and where it left from.
#[derive(Clone, Copy)]
pub(super) struct PrevVertex {
    /// The vertex (for the light selection's probability).
    pub(super) p: Vec3,
    /// The continuation ray's (offset) origin (for the light's density).
    pub(super) o: Vec3,
    /// The BSDF's density of the continuation direction.
    pub(super) pdf: f32,
}

/// A [`DirectMis::PbrtV4`] path between two vertices: what
/// [`PathIntegrator::vertex_v4`] reads and updates.
#[derive(Clone, Copy)]
pub(super) struct PathV4 {
    /// Radiance gathered so far.
    pub(super) l: Rgb,
    /// Throughput.
    pub(super) beta: Rgb,
    /// The squared relative indices of refraction crossed (for the roulette).
    pub(super) eta_scale: f32,
    /// The ray to the next vertex.
    pub(super) ray: Ray,
    /// The vertex the ray left (`None` at the camera and after specular bounces).
    pub(super) prev: Option<PrevVertex>,
    /// Scattering bounces so far.
    pub(super) bounces: u32,
    /// Surfaces without a BSDF passed through so far.
    pub(super) passes: u32,
}

impl PathV4 {
    /// A path starting with the camera ray `ray`.
    pub(super) fn new(ray: Ray) -> Self {
        PathV4 {
            l: Rgb::BLACK,
            beta: Rgb::WHITE,
            eta_scale: 1.0,
            ray,
            prev: None,
            bounces: 0,
            passes: 0,
        }
    }
}

/// The emission `le` of light `i`, found along direction `d` from the
/// vertex `prev` (none: the camera or a specular bounce), weighted by the
/// power heuristic against `prev`'s light sample finding it.
#[inline(always)]
pub(super) fn weighted_emission(
    le: Rgb,
    i: usize,
    d: Vec3,
    prev: &Option<PrevVertex>,
    scene: &Scene,
    lights: &LightSampler,
) -> Rgb {
    match prev {
        None => le,
        Some(v) => {
            let p_l = lights.pmf(v.p, i) * scene.lights[i].pdf_li(v.o, d);
            le * power_heuristic(1.0, v.pdf, 1.0, p_l)
        }
    }
}

/// Adds to `l` the infinite lights' emission along `d` (a ray that left
/// `prev` and escaped), each weighted by [`weighted_emission`] and times
/// the throughput `beta`, light by light.
#[inline(always)]
pub(super) fn add_escaped_v4(
    l: &mut Rgb,
    beta: Rgb,
    d: Vec3,
    prev: &Option<PrevVertex>,
    scene: &Scene,
    lights: &LightSampler,
) {
    for &i in &scene.infinite_lights {
        let le = scene.lights[i].le(d);
        if !le.is_black() {
            *l += beta * weighted_emission(le, i, d, prev, scene, lights);
        }
    }
}

/// Unidirectional path tracing: at each vertex, next-event estimation of
/// one light (MIS with the BSDF) chosen by the light strategy
/// (`lightsamplestrategy`, [`crate::lights::selection`]; unless told
/// otherwise [`LightStrategyKind::automatic`]: pbrt-v3's `spatial` for a
/// scene of at most [`crate::lights::SPATIAL_MAX_LIGHTS`] lights, `power` above), then a BSDF-sampled
/// continuation; emission is added only where next-event estimation could
/// not have found it (the camera vertex and after specular bounces).
/// Russian roulette after 3 bounces: continue with probability
/// `max(0.05, max component of the throughput)` when that is below
/// `rrthreshold`.
#[derive(Debug)]
pub struct PathIntegrator {
    pub(super) max_depth: u32,
    pub(super) mis: DirectMis,
    roulette: Roulette,
    /// The requested strategy; `None`: [`LightStrategyKind::automatic`].
    strategy: Option<LightStrategyKind>,
    /// Built in `preprocess` for the scene.
    pub(super) lights: Option<LightSampler>,
}

impl PathIntegrator {
    /// `maxdepth` and `rrthreshold`, with the automatic light selection.
    /// pbrt-v3's path tracer: [`DirectMis::PbrtV3`] and [`Roulette::PbrtV3`].
    pub fn new(max_depth: u32, rr_threshold: f32) -> Self {
        PathIntegrator {
            max_depth,
            mis: DirectMis::PbrtV3,
            roulette: Roulette::PbrtV3 {
                threshold: rr_threshold,
            },
            strategy: None,
            lights: None,
        }
    }

    /// With the pairing of light and BSDF samples `mis`.
    pub fn with_mis(mut self, mis: DirectMis) -> Self {
        self.mis = mis;
        self
    }

    /// With the Russian roulette rule `roulette`.
    pub fn with_roulette(mut self, roulette: Roulette) -> Self {
        self.roulette = roulette;
        self
    }

    /// The light sampler built by `preprocess`.
    pub(crate) fn light_sampler(&self) -> Option<&LightSampler> {
        self.lights.as_ref()
    }

    /// With the light-selection strategy `strategy`.
    pub fn with_light_strategy(mut self, strategy: LightStrategyKind) -> Self {
        self.strategy = Some(strategy);
        self
    }
}

impl Integrator for PathIntegrator {
    fn name(&self) -> &'static str {
        "path"
    }
    fn preprocess(&mut self, scene: &Scene, _sampler: &mut dyn Sampler) {
        self.lights = Some(LightSampler::new(
            self.strategy
                .unwrap_or_else(|| LightStrategyKind::automatic(scene.lights.len())),
            &scene.lights,
            scene.bounds(),
        ));
    }

    fn li(
        &self,
        ray: &Ray,
        rd: Option<&RayDifferential>,
        scene: &Scene,
        sampler: &mut dyn Sampler,
        counts: &mut RayCounts,
    ) -> Rgb {
        let uniform;
        let lights = match &self.lights {
            Some(l) => l,
            None => {
                uniform = LightSampler::uniform(scene.lights.len());
                &uniform
            }
        };
        match self.mis {
            DirectMis::PbrtV3 => self.li_pbrt_v3(ray, rd, scene, lights, sampler, counts),
            DirectMis::PbrtV4 => self.li_pbrt_v4(ray, rd, scene, lights, sampler, counts),
        }
    }
    fn as_path(&self) -> Option<&PathIntegrator> {
        Some(self)
    }
}

impl PathIntegrator {
    /// [`DirectMis::PbrtV3`]: emission only at the camera vertex and after
    /// specular bounces, since every other vertex's light sample and its own
    /// BSDF sample account for it.
    fn li_pbrt_v3(
        &self,
        ray: &Ray,
        rd: Option<&RayDifferential>,
        scene: &Scene,
        lights: &LightSampler,
        sampler: &mut dyn Sampler,
        counts: &mut RayCounts,
    ) -> Rgb {
        let mut l = Rgb::BLACK;
        let mut beta = Rgb::WHITE;
        let mut ray = *ray;
        let mut specular = false;
        let mut bounces = 0u32;
        let mut passes = 0u32;
        loop {
            let hit = scene.intersect(&ray);
            if bounces == 0 || specular {
                match &hit {
                    Some(si) => l += beta * scene.emitted(si, si.wo),
                    None => l += beta * escaped(scene, ray.d),
                }
            }
            // Bound by reference: the hit and the BSDF stay where they were
            // written (no copy of the 336-byte interaction or the 680-byte BSDF).
            let Some(si) = &hit else { break };
            if bounces >= self.max_depth {
                break;
            }
            let bsdf = scene.bsdf(si, if bounces == 0 { rd } else { None });
            let Some(bsdf) = &bsdf else {
                if pass_through(si, &mut ray, &mut passes, counts) {
                    continue;
                }
                break;
            };
            let wo = si.wo;
            if bsdf.num_components(flags::ALL & !flags::SPECULAR) > 0 {
                l += beta * sample_one_light(si, bsdf, wo, scene, lights, sampler, counts);
            }
            // pbrt-v4's lobes take a 1D sample first (as pbrt-v4 does).
            // By reference, as the hit and the BSDF: the sample stays where
            // the BSDF wrote it.
            let sample = continuation(bsdf, wo, sampler, false);
            let Some(bs) = &sample else {
                break;
            };
            beta *= bs.f * (bs.wi.dot(bsdf.shading_normal()).abs() / bs.pdf);
            specular = bs.sampled & flags::SPECULAR != 0;
            ray = si.spawn_ray(bs.wi);
            counts.secondary += 1;
            bounces += 1;
            match self.survive_roulette(beta, 1.0, bounces, sampler) {
                Some(b) => beta = b,
                None => break,
            }
            if beta.is_black() {
                break;
            }
        }
        l
    }

    /// [`DirectMis::PbrtV4`]: emission found by the continuation ray is
    /// weighted by the power heuristic against the light sample of the
    /// vertex it left (the camera vertex and specular bounces: weight 1).
    /// Sample use per vertex: `get_1d` (light choice) and `get_2d` (light
    /// position) when the BSDF has a non-specular lobe, then `get_1d` and
    /// `get_2d` (the BSDF sample), then `get_1d` for the roulette, as pbrt-v4.
    fn li_pbrt_v4(
        &self,
        ray: &Ray,
        rd: Option<&RayDifferential>,
        scene: &Scene,
        lights: &LightSampler,
        sampler: &mut dyn Sampler,
        counts: &mut RayCounts,
    ) -> Rgb {
        let mut path = PathV4::new(*ray);
        loop {
            let hit = scene.intersect(&path.ray);
            if !self.vertex_v4(&mut path, hit.as_ref(), rd, scene, lights, sampler, counts) {
                break;
            }
        }
        path.l
    }

    /// One vertex of a [`DirectMis::PbrtV4`] path: the emission `path.ray`
    /// found at `hit` (or, escaped, the infinite lights'), then the light
    /// sample and the continuation from `hit`, which become `path`'s next
    /// ray. False when the path ends here. `rd`: the camera ray's
    /// differentials, used at the first vertex.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    pub(super) fn vertex_v4(
        &self,
        path: &mut PathV4,
        hit: Option<&SurfaceInteraction>,
        rd: Option<&RayDifferential>,
        scene: &Scene,
        lights: &LightSampler,
        sampler: &mut dyn Sampler,
        counts: &mut RayCounts,
    ) -> bool {
        let Some(si) = hit else {
            add_escaped_v4(
                &mut path.l,
                path.beta,
                path.ray.d,
                &path.prev,
                scene,
                lights,
            );
            return false;
        };
        if let Some(i) = scene.area_light_index(si) {
            let le = scene.lights[i].l_emit(si.n, si.wo);
            if !le.is_black() {
                path.l +=
                    path.beta * weighted_emission(le, i, path.ray.d, &path.prev, scene, lights);
            }
        }
        // pbrt-v4 passes through surfaces without a BSDF even at the
        // last depth.
        if path.bounces >= self.max_depth && !scene.is_pass_through(si) {
            return false;
        }
        let bsdf = scene.bsdf(si, if path.bounces == 0 { rd } else { None });
        let Some(bsdf) = &bsdf else {
            return pass_through(si, &mut path.ray, &mut path.passes, counts);
        };
        let wo = si.wo;
        if bsdf.num_components(flags::ALL & !flags::SPECULAR) > 0 {
            path.l += path.beta * light_sample_v4(si, bsdf, wo, scene, lights, sampler, counts);
        }
        // By reference, as the hit and the BSDF: the sample is read where
        // the BSDF wrote it, not copied out of that slot first.
        let sample = continuation(bsdf, wo, sampler, true);
        let Some(bs) = &sample else {
            return false;
        };
        let ns = bsdf.shading_normal();
        path.beta *= bs.f * (bs.wi.dot(ns).abs() / bs.pdf);
        path.eta_scale *= transmission_eta_scale(bsdf, bs, wo);
        path.ray = si.spawn_ray(bs.wi);
        path.prev = (bs.sampled & flags::SPECULAR == 0).then(|| PrevVertex {
            p: si.p,
            o: path.ray.o,
            // A layered sample's density is only proportional: MIS uses the BSDF's.
            pdf: if bs.proportional {
                bsdf.pdf(wo, bs.wi, flags::ALL)
            } else {
                bs.pdf
            },
        });
        counts.secondary += 1;
        path.bounces += 1;
        match self.survive_roulette(path.beta, path.eta_scale, path.bounces, sampler) {
            Some(b) => path.beta = b,
            None => return false,
        }
        !path.beta.is_black()
    }

    /// Russian roulette after `bounces` bounces with throughput `beta` (and
    /// `eta_scale`, the squared relative indices of refraction crossed): the
    /// throughput to go on with, or `None` if the path ends here.
    #[inline]
    pub(super) fn survive_roulette(
        &self,
        beta: Rgb,
        eta_scale: f32,
        bounces: u32,
        sampler: &mut dyn Sampler,
    ) -> Option<Rgb> {
        let q = match self.roulette {
            Roulette::PbrtV3 { threshold } => {
                if bounces <= 3 {
                    return Some(beta);
                }
                let m = beta.max_component();
                if m >= threshold {
                    return Some(beta);
                }
                (1.0 - m).max(0.05)
            }
            Roulette::PbrtV4 => {
                if bounces <= 1 {
                    return Some(beta);
                }
                let m = beta.max_component() * eta_scale;
                if m >= 1.0 {
                    return Some(beta);
                }
                (1.0 - m).max(0.0)
            }
        };
        if sampler.get_1d() < q {
            None
        } else {
            Some(beta / (1.0 - q))
        }
    }
}

/// The BSDF sample that continues a path from a vertex, `None` if the path
/// ends there (no sample, a black value or a zero density). Its 1D value
/// (`get_1d`, then `get_2d`) is drawn if the BSDF holds a pbrt-v4 lobe, or
/// always when `always_uc` (pbrt-v4's sample layout).
fn continuation(
    bsdf: &Bsdf,
    wo: Vec3,
    sampler: &mut dyn Sampler,
    always_uc: bool,
) -> Option<BsdfSample> {
    let uc = (always_uc || bsdf.wants_uc()).then(|| sampler.get_1d());
    let u = sampler.get_2d();
    let bs = match uc {
        Some(uc) if bsdf.wants_uc() => bsdf.sample(wo, uc, u, flags::ALL),
        _ => bsdf.sample_f(wo, u, flags::ALL),
    }?;
    (!bs.f.is_black() && bs.pdf != 0.0).then_some(bs)
}

/// pbrt-v4's factor of a transmission to the roulette's scale: the squared
/// relative index of refraction (η² entering, 1/η² leaving); 1 otherwise.
fn transmission_eta_scale(bsdf: &Bsdf, bs: &BsdfSample, wo: Vec3) -> f32 {
    if bs.sampled & flags::TRANSMISSION == 0 {
        return 1.0;
    }
    match bsdf.eta() {
        Some(eta) if eta > 0.0 => {
            if wo.dot(bsdf.shading_normal()) > 0.0 {
                eta * eta
            } else {
                1.0 / (eta * eta)
            }
        }
        _ => 1.0,
    }
}

/// [`DirectMis::PbrtV4`]'s light sample at `si`: a light chosen by `lights`
/// (`get_1d`), a point on it (`get_2d`), weighted by the power heuristic
/// against the BSDF's density of sampling the same direction.
fn light_sample_v4(
    si: &SurfaceInteraction,
    bsdf: &Bsdf,
    wo: Vec3,
    scene: &Scene,
    lights: &LightSampler,
    sampler: &mut dyn Sampler,
    counts: &mut RayCounts,
) -> Rgb {
    let u = sampler.get_1d();
    let ul = sampler.get_2d();
    let Some((i, inv_pmf)) = lights.sample(si.p, u) else {
        return Rgb::BLACK;
    };
    let light = scene.lights[i].as_ref();
    // By reference: read where the light wrote it (perf showed the copy out
    // of that slot waiting on the light's field-by-field stores).
    let sample = light.sample_li(si.p, ul);
    let Some(ls) = &sample else {
        return Rgb::BLACK;
    };
    if ls.pdf == 0.0 || ls.li.is_black() {
        return Rgb::BLACK;
    }
    let pair = bsdf.pair(wo, ls.wi);
    let f = bsdf.f_of(&pair, flags::ALL) * ls.wi.dot(bsdf.shading_normal()).abs();
    if f.is_black() || !unoccluded(si, ls.wi, &ls.vis, scene, counts) {
        return Rgb::BLACK;
    }
    if light.is_delta() {
        return f * ls.li * (inv_pmf / ls.pdf);
    }
    let p_l = ls.pdf / inv_pmf;
    let w = power_heuristic(1.0, p_l, 1.0, bsdf.pdf_of(&pair, flags::ALL));
    f * ls.li * (w / p_l)
}
