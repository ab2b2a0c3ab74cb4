//! pbrt-v4's `volpath`: path tracing through homogeneous participating
//! media (the default integrator of pbrt-v4 files).
//!
//! Without media in the scene it is exactly the `path` integrator. With
//! media, along each ray segment inside a medium a collision distance is
//! sampled from σt of one RGB channel chosen uniformly; the density used
//! is the average over the three channels (one-sample MIS over channels,
//! the RGB counterpart of pbrt-v4's spectral MIS), so chromatic media stay
//! unbiased. A collision scatters with weight σs·Tr/pdf (and adds σa·Le·Tr/pdf
//! for emissive media); next-event estimation from media and surfaces uses
//! shadow rays that cross medium boundaries (surfaces of material
//! `interface`/`none`) and multiply the transmittance of each segment;
//! light and phase-function/BSDF samples are combined with the power
//! heuristic. Surfaces that separate media (`MediumInterface`) switch the
//! ray's medium on crossing; others keep it.
//!
//! Sample dimensions at each vertex: in a medium, `get_1d` (distance),
//! then at a collision `get_1d`, `get_2d`, `get_2d` (light choice, light
//! sample, phase sample for MIS) and `get_2d` (the phase-function
//! direction); at surfaces as `path`.

use glam::Vec3;
use nyquist_sampling::Sampler;
use nyquist_scene::{Ray, RayDifferential, Rgb, SurfaceInteraction};

use super::{
    DirectMis, Integrator, MAX_PASS_THROUGH, PathIntegrator, RayCounts, Roulette, escaped,
    pass_through, power_heuristic,
};
use crate::bxdf::{Bsdf, flags, hg_p, sample_hg};
use crate::lights::{LightSampler, LightStrategyKind, Visibility};
use crate::scene::Scene;

/// Volumetric path tracing (pbrt-v4's default integrator).
#[derive(Debug)]
pub struct VolPathIntegrator {
    max_depth: u32,
    path: PathIntegrator,
}

impl VolPathIntegrator {
    /// With `maxdepth`.
    pub fn new(max_depth: u32) -> Self {
        VolPathIntegrator {
            max_depth,
            path: PathIntegrator::new(max_depth, 1.0),
        }
    }

    /// With the path tracer's pairing of light and BSDF samples and its
    /// roulette (for scenes without media, which the path tracer renders).
    pub fn with_path_rules(mut self, mis: DirectMis, roulette: Roulette) -> Self {
        self.path = self.path.with_mis(mis).with_roulette(roulette);
        self
    }

    /// With the light-selection strategy `strategy` (else the automatic one,
    /// as `path`).
    pub fn with_light_strategy(mut self, strategy: LightStrategyKind) -> Self {
        self.path = self.path.with_light_strategy(strategy);
        self
    }
}

/// What scatters at a path vertex.
#[derive(Clone, Copy)]
enum Scatter<'a> {
    Surface(&'a Bsdf),
    /// A medium's Henyey–Greenstein phase function.
    Phase(f32),
}

impl Scatter<'_> {
    /// f·|cos| (surfaces) or the phase function's value.
    fn f(&self, wo: Vec3, wi: Vec3) -> Rgb {
        match self {
            Scatter::Surface(b) => {
                let bf = flags::ALL & !flags::SPECULAR;
                b.f(wo, wi, bf) * wi.dot(b.shading_normal()).abs()
            }
            Scatter::Phase(g) => Rgb::splat(hg_p(wo, wi, *g)),
        }
    }

    fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        match self {
            Scatter::Surface(b) => b.pdf(wo, wi, flags::ALL & !flags::SPECULAR),
            Scatter::Phase(g) => hg_p(wo, wi, *g),
        }
    }

    /// A direction for MIS: (wi, f·|cos| / pdf, pdf for MIS), non-specular only.
    fn sample(&self, wo: Vec3, u: [f32; 2]) -> Option<(Vec3, Rgb, f32)> {
        match self {
            Scatter::Surface(b) => {
                let bf = flags::ALL & !flags::SPECULAR;
                let s = b.sample_f(wo, u, bf)?;
                if s.sampled & flags::SPECULAR != 0 || s.pdf == 0.0 {
                    return None;
                }
                let w = s.f * (s.wi.dot(b.shading_normal()).abs() / s.pdf);
                let p = if s.proportional {
                    b.pdf(wo, s.wi, bf)
                } else {
                    s.pdf
                };
                Some((s.wi, w, p))
            }
            Scatter::Phase(g) => {
                let (wi, p) = sample_hg(wo, *g, u);
                (p > 0.0).then_some((wi, Rgb::WHITE, p))
            }
        }
    }
}

/// A point from which rays leave (a surface hit, or a medium point with no
/// normal, so no offset).
fn medium_point(p: Vec3) -> SurfaceInteraction {
    SurfaceInteraction {
        p,
        n: Vec3::ZERO,
        ..Default::default()
    }
}

impl VolPathIntegrator {
    /// The transmittance along `ray` (up to `ray.t_max`) starting in
    /// `medium`, crossing interface surfaces; black if a scattering surface
    /// blocks it.
    fn transmittance(
        scene: &Scene,
        mut ray: Ray,
        mut medium: Option<u32>,
        counts: &mut RayCounts,
    ) -> Rgb {
        let mut tr = Rgb::WHITE;
        for _ in 0..=MAX_PASS_THROUGH {
            counts.shadow += 1;
            let hit = scene.intersect(&ray);
            let t_end = hit.as_ref().map_or(ray.t_max, |h| h.t);
            if let Some(m) = medium {
                let d = if t_end.is_finite() {
                    t_end * ray.d.length()
                } else {
                    f32::INFINITY
                };
                tr *= scene.media[m as usize].tr(d);
                if tr.is_black() {
                    return Rgb::BLACK;
                }
            }
            let Some(si) = hit else {
                return tr;
            };
            if !scene.is_pass_through(&si) {
                return Rgb::BLACK;
            }
            medium = scene.medium_after(&si, ray.d, medium);
            // Continue to the same end point.
            let end = ray.o + ray.d * ray.t_max;
            ray = if ray.t_max.is_finite() {
                si.spawn_ray_to(end)
            } else {
                si.spawn_ray(ray.d)
            };
        }
        Rgb::BLACK
    }

    /// Follows `ray` in `medium` through interface surfaces to the first
    /// scattering surface; the radiance it brings from light `light_index`
    /// (its emission or, escaping, its `le`) times the transmittance.
    fn trace_to_light(
        scene: &Scene,
        mut ray: Ray,
        mut medium: Option<u32>,
        light_index: usize,
        counts: &mut RayCounts,
    ) -> Rgb {
        let light = &scene.lights[light_index];
        let mut tr = Rgb::WHITE;
        for _ in 0..=MAX_PASS_THROUGH {
            counts.secondary += 1;
            let hit = scene.intersect(&ray);
            if let Some(m) = medium {
                let d = hit.as_ref().map_or(f32::INFINITY, |h| h.t * ray.d.length());
                tr *= scene.media[m as usize].tr(d);
                if tr.is_black() {
                    return Rgb::BLACK;
                }
            }
            match hit {
                None => return tr * light.le(ray.d.normalize()),
                Some(si) => {
                    if scene.area_light_index(&si) == Some(light_index) {
                        return tr * light.l_emit(si.n, -ray.d.normalize());
                    }
                    if !scene.is_pass_through(&si) {
                        return Rgb::BLACK;
                    }
                    medium = scene.medium_after(&si, ray.d, medium);
                    ray = si.spawn_ray(ray.d);
                }
            }
        }
        Rgb::BLACK
    }

    /// Next-event estimation at `origin` (one light chosen by `lights`),
    /// multiple-importance sampled with the scattering function.
    #[allow(clippy::too_many_arguments)]
    fn direct(
        lights: &LightSampler,
        scene: &Scene,
        origin: &SurfaceInteraction,
        wo: Vec3,
        scatter: Scatter<'_>,
        medium: Option<u32>,
        sampler: &mut dyn Sampler,
        counts: &mut RayCounts,
    ) -> Rgb {
        if scene.lights.is_empty() {
            return Rgb::BLACK;
        }
        let u = sampler.get_1d();
        let ul = sampler.get_2d();
        let us = sampler.get_2d();
        let Some((li_index, inv_pmf)) = lights.sample(origin.p, u) else {
            return Rgb::BLACK;
        };
        let light = scene.lights[li_index].as_ref();
        let on_surface = matches!(scatter, Scatter::Surface(_));
        let medium_towards = |w: Vec3| {
            if on_surface {
                scene.medium_after(origin, w, medium)
            } else {
                medium
            }
        };
        let mut ld = Rgb::BLACK;
        if let Some(ls) = light.sample_li(origin.p, ul) {
            if ls.pdf > 0.0 && !ls.li.is_black() {
                let f = scatter.f(wo, ls.wi);
                if !f.is_black() {
                    let ray = match ls.vis {
                        Visibility::Point { p, p_error, n } => {
                            if n == Vec3::ZERO {
                                origin.spawn_ray_to(p)
                            } else {
                                origin.spawn_ray_to_surface(p, p_error, n)
                            }
                        }
                        Visibility::Infinite => origin.spawn_ray(ls.wi),
                    };
                    let tr = Self::transmittance(scene, ray, medium_towards(ls.wi), counts);
                    if !tr.is_black() {
                        let w = if light.is_delta() {
                            1.0
                        } else {
                            power_heuristic(1.0, ls.pdf, 1.0, scatter.pdf(wo, ls.wi))
                        };
                        ld += f * ls.li * tr * (w / ls.pdf);
                    }
                }
            }
        }
        if !light.is_delta() {
            if let Some((wi, weight, spdf)) = scatter.sample(wo, us) {
                let ray = origin.spawn_ray(wi);
                let lp = light.pdf_li(ray.o, wi);
                if lp > 0.0 && !weight.is_black() {
                    let li = Self::trace_to_light(scene, ray, medium_towards(wi), li_index, counts);
                    if !li.is_black() {
                        ld += weight * li * power_heuristic(1.0, spdf, 1.0, lp);
                    }
                }
            }
        }
        ld * inv_pmf
    }

    fn li_media(
        &self,
        camera_ray: &Ray,
        rd: Option<&RayDifferential>,
        scene: &Scene,
        sampler: &mut dyn Sampler,
        counts: &mut RayCounts,
    ) -> Rgb {
        let uniform;
        let lights = match self.path.light_sampler() {
            Some(l) => l,
            None => {
                uniform = LightSampler::uniform(scene.lights.len());
                &uniform
            }
        };
        let mut l = Rgb::BLACK;
        let mut beta = Rgb::WHITE;
        let mut ray = *camera_ray;
        let mut medium = scene.camera_medium;
        // Emission is counted where next-event estimation could not have
        // found it: at the camera vertex and after specular bounces.
        let mut count_emission = true;
        let mut depth = 0u32;
        let mut passes = 0u32;
        loop {
            let hit = scene.intersect(&ray);
            if let Some(m) = medium {
                let med = scene.media[m as usize];
                let sigma_t = med.sigma_t();
                let len = ray.d.length();
                let t_surface = hit.as_ref().map_or(f32::INFINITY, |h| h.t * len);
                let u = sampler.get_1d();
                let c = ((u * 3.0) as usize).min(2);
                let uc = (u * 3.0 - c as f32).min(nyquist_sampling::rng::ONE_MINUS_EPSILON_F32);
                let sc = sigma_t.component(c);
                let dist = if sc > 0.0 {
                    -(1.0 - uc).ln() / sc
                } else {
                    f32::INFINITY
                };
                if dist < t_surface {
                    let tr = med.tr(dist);
                    let pdf = (sigma_t * tr).average();
                    if pdf.is_nan() || pdf <= 0.0 {
                        break;
                    }
                    if !med.le.is_black() {
                        l += beta * tr * med.sigma_a * med.le / pdf;
                    }
                    beta *= tr * med.sigma_s / pdf;
                    if beta.is_black() || depth >= self.max_depth {
                        break;
                    }
                    depth += 1;
                    let p = ray.o + ray.d * (dist / len);
                    let wo = -ray.d / len;
                    let origin = medium_point(p);
                    l += beta
                        * Self::direct(
                            lights,
                            scene,
                            &origin,
                            wo,
                            Scatter::Phase(med.g),
                            medium,
                            sampler,
                            counts,
                        );
                    // The phase function is sampled exactly: weight 1.
                    let (wi, _) = sample_hg(wo, med.g, sampler.get_2d());
                    ray = Ray::new(p, wi);
                    counts.secondary += 1;
                    count_emission = false;
                    if !self.roulette(&mut beta, depth, sampler) {
                        break;
                    }
                    continue;
                }
                let tr = med.tr(t_surface);
                let p_pass = tr.average();
                if p_pass.is_nan() || p_pass <= 0.0 {
                    break;
                }
                beta *= tr / p_pass;
            }
            let Some(si) = hit else {
                if count_emission {
                    l += beta * escaped(scene, ray.d);
                }
                break;
            };
            if count_emission {
                l += beta * scene.emitted(&si, si.wo);
            }
            let Some(bsdf) = scene.bsdf(&si, if depth == 0 { rd } else { None }) else {
                if !pass_through(&si, &mut ray, &mut passes, counts) {
                    break;
                }
                // (The ray keeps its direction.)
                medium = scene.medium_after(&si, ray.d, medium);
                continue;
            };
            if depth >= self.max_depth {
                break;
            }
            let wo = si.wo;
            if bsdf.num_components(flags::ALL & !flags::SPECULAR) > 0 {
                l += beta
                    * Self::direct(
                        lights,
                        scene,
                        &si,
                        wo,
                        Scatter::Surface(&bsdf),
                        medium,
                        sampler,
                        counts,
                    );
            }
            let bs = if bsdf.wants_uc() {
                let uc = sampler.get_1d();
                bsdf.sample(wo, uc, sampler.get_2d(), flags::ALL)
            } else {
                bsdf.sample_f(wo, sampler.get_2d(), flags::ALL)
            };
            let Some(bs) = bs else {
                break;
            };
            if bs.f.is_black() || bs.pdf == 0.0 {
                break;
            }
            beta *= bs.f * (bs.wi.dot(bsdf.shading_normal()).abs() / bs.pdf);
            count_emission = bs.sampled & flags::SPECULAR != 0;
            medium = scene.medium_after(&si, bs.wi, medium);
            ray = si.spawn_ray(bs.wi);
            counts.secondary += 1;
            depth += 1;
            if !self.roulette(&mut beta, depth, sampler) {
                break;
            }
        }
        l
    }

    /// Russian roulette after 3 bounces, as `path`; false to stop.
    fn roulette(&self, beta: &mut Rgb, depth: u32, sampler: &mut dyn Sampler) -> bool {
        if depth > 3 {
            let m = beta.max_component();
            if m < 1.0 {
                let q = (1.0 - m).max(0.05);
                if sampler.get_1d() < q {
                    return false;
                }
                *beta = *beta / (1.0 - q);
            }
        }
        !beta.is_black()
    }
}

impl Integrator for VolPathIntegrator {
    fn name(&self) -> &'static str {
        "volpath"
    }
    fn preprocess(&mut self, scene: &Scene, sampler: &mut dyn Sampler) {
        self.path.preprocess(scene, sampler)
    }
    fn as_path(&self) -> Option<&PathIntegrator> {
        // What renders scenes without media (the lanes take no media).
        Some(&self.path)
    }
    fn li(
        &self,
        ray: &Ray,
        rd: Option<&RayDifferential>,
        scene: &Scene,
        sampler: &mut dyn Sampler,
        counts: &mut RayCounts,
    ) -> Rgb {
        if !scene.has_media() {
            return self.path.li(ray, rd, scene, sampler, counts);
        }
        self.li_media(ray, rd, scene, sampler, counts)
    }
}
