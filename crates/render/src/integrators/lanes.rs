//! The lane path tracer: [`PathIntegrator`]'s [`DirectMis::PbrtV4`] paths
//! of several camera samples of one pixel traced in lockstep "lanes".
//!
//! Each lane has its own sampler (a clone of the tile's, started on the
//! same pixel and on its own sample index), so each lane draws the same
//! values in the same order as the scalar path tracer ([`PathIntegrator`]'s
//! `li_pbrt_v4`) does for that sample, and the radiance of each lane is
//! bit-identical to the scalar result. Used by the render loop only for the
//! scenes [`PathIntegrator::lanes_qualify`] accepts.

use nyquist_sampling::Sampler;
use nyquist_scene::{Ray, Rgb, SurfaceInteraction};

use super::path::{
    DirectMis, PathIntegrator, PrevVertex, continuation, light_sample_v4, transmission_eta_scale,
};
use super::{RayCounts, pass_through, power_heuristic};
use crate::bxdf::{Bsdf, flags};
use crate::lights::LightSampler;
use crate::scene::Scene;

/// Paths traced in lockstep by [`PathIntegrator::li_lanes`].
pub const LANES: usize = 4;

impl PathIntegrator {
    /// True if the lane path tracer handles `scene` with this integrator:
    /// [`DirectMis::PbrtV4`], no participating media, no infinite lights,
    /// every light a diffuse area light, every material a constant
    /// Lambertian ([`crate::materials::Material::constant_lambertian`]) and
    /// no texture differentials.
    pub fn lanes_qualify(&self, scene: &Scene) -> bool {
        self.mis == DirectMis::PbrtV4
            && !scene.has_media()
            && scene.infinite_lights.is_empty()
            && scene.lights.iter().all(|l| l.is_diffuse_area())
            && scene
                .materials()
                .iter()
                .all(|m| m.constant_lambertian().is_some())
            && !scene.uses_differentials()
    }

    /// The radiance along each lane's camera ray (`None`: an inactive lane,
    /// black), each lane drawing from its own sampler: for each lane the
    /// same value as `li` with that lane's ray and sampler.
    pub fn li_lanes(
        &self,
        rays: &[Option<Ray>; LANES],
        scene: &Scene,
        samplers: &mut [Box<dyn Sampler>; LANES],
        counts: &mut RayCounts,
    ) -> [Rgb; LANES] {
        let uniform;
        let lights = match &self.lights {
            Some(l) => l,
            None => {
                uniform = LightSampler::uniform(scene.lights.len());
                &uniform
            }
        };
        let mut l = [Rgb::BLACK; LANES];
        let mut beta = [Rgb::WHITE; LANES];
        let mut eta_scale = [1.0f32; LANES];
        let mut active = rays.map(|r| r.is_some());
        let mut ray = rays.map(|r| r.unwrap_or(Ray::new(glam::Vec3::ZERO, glam::Vec3::Z)));
        let mut prev: [Option<PrevVertex>; LANES] = [None; LANES];
        let mut bounces = [0u32; LANES];
        let mut passes = [0u32; LANES];
        let mut hits: [Option<SurfaceInteraction>; LANES] = [None; LANES];
        let mut bsdfs: [Option<Bsdf>; LANES] = [None; LANES];
        // The emission `le` of light `i` found along the ray, MIS-weighted.
        let weighted = |le: Rgb, i: usize, d: glam::Vec3, prev: &Option<PrevVertex>| -> Rgb {
            match prev {
                None => le,
                Some(v) => {
                    let p_l = lights.pmf(v.p, i) * scene.lights[i].pdf_li(v.o, d);
                    le * power_heuristic(1.0, v.pdf, 1.0, p_l)
                }
            }
        };
        while active.iter().any(|&a| a) {
            // Nearest hits.
            for k in 0..LANES {
                if active[k] {
                    hits[k] = scene.intersect(&ray[k]);
                }
            }
            // Emission found, the depth limit, the BSDFs. `shade[k]`: the
            // lane scatters at this hit (false after a pass-through).
            let mut shade = [false; LANES];
            for k in 0..LANES {
                if !active[k] {
                    continue;
                }
                let Some(si) = &hits[k] else {
                    for &i in &scene.infinite_lights {
                        let le = scene.lights[i].le(ray[k].d);
                        if !le.is_black() {
                            l[k] += beta[k] * weighted(le, i, ray[k].d, &prev[k]);
                        }
                    }
                    active[k] = false;
                    continue;
                };
                if let Some(i) = scene.area_light_index(si) {
                    let le = scene.lights[i].l_emit(si.n, si.wo);
                    if !le.is_black() {
                        l[k] += beta[k] * weighted(le, i, ray[k].d, &prev[k]);
                    }
                }
                if bounces[k] >= self.max_depth && !scene.is_pass_through(si) {
                    active[k] = false;
                    continue;
                }
                bsdfs[k] = scene.bsdf(si, None);
                if bsdfs[k].is_none() {
                    if !pass_through(si, &mut ray[k], &mut passes[k], counts) {
                        active[k] = false;
                    }
                    continue;
                }
                shade[k] = true;
            }
            // Next-event estimation.
            for k in 0..LANES {
                if !shade[k] {
                    continue;
                }
                let (Some(si), Some(bsdf)) = (&hits[k], &bsdfs[k]) else {
                    continue;
                };
                if bsdf.num_components(flags::ALL & !flags::SPECULAR) > 0 {
                    l[k] += beta[k]
                        * light_sample_v4(
                            si,
                            bsdf,
                            si.wo,
                            scene,
                            lights,
                            samplers[k].as_mut(),
                            counts,
                        );
                }
            }
            // Continuation, throughput, roulette.
            for k in 0..LANES {
                if !shade[k] {
                    continue;
                }
                let (Some(si), Some(bsdf)) = (&hits[k], &bsdfs[k]) else {
                    continue;
                };
                let wo = si.wo;
                let sample = continuation(bsdf, wo, samplers[k].as_mut(), true);
                let Some(bs) = &sample else {
                    active[k] = false;
                    continue;
                };
                let ns = bsdf.shading_normal();
                beta[k] *= bs.f * (bs.wi.dot(ns).abs() / bs.pdf);
                eta_scale[k] *= transmission_eta_scale(bsdf, bs, wo);
                ray[k] = si.spawn_ray(bs.wi);
                prev[k] = (bs.sampled & flags::SPECULAR == 0).then(|| PrevVertex {
                    p: si.p,
                    o: ray[k].o,
                    pdf: if bs.proportional {
                        bsdf.pdf(wo, bs.wi, flags::ALL)
                    } else {
                        bs.pdf
                    },
                });
                counts.secondary += 1;
                bounces[k] += 1;
                match self.survive_roulette(beta[k], eta_scale[k], bounces[k], samplers[k].as_mut())
                {
                    Some(b) => beta[k] = b,
                    None => {
                        active[k] = false;
                        continue;
                    }
                }
                if beta[k].is_black() {
                    active[k] = false;
                }
            }
        }
        l
    }
}
