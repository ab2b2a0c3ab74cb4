//! Whitted-style ray tracing (pbrt's `whitted`).

use nyquist_sampling::Sampler;
use nyquist_scene::{Ray, RayDifferential, Rgb};

use super::{Integrator, RayCounts, first_scattering_hit, specular_recursion, unoccluded};
use crate::bxdf::flags;
use crate::scene::Scene;

/// Emission + one unweighted light sample per light at each hit, perfect
/// specular reflection and refraction to `maxdepth`.
#[derive(Debug)]
pub struct Whitted {
    max_depth: u32,
}

impl Whitted {
    /// With `maxdepth`.
    pub fn new(max_depth: u32) -> Self {
        Whitted { max_depth }
    }

    fn li_depth(
        &self,
        ray: &Ray,
        rd: Option<&RayDifferential>,
        depth: u32,
        scene: &Scene,
        sampler: &mut dyn Sampler,
        counts: &mut RayCounts,
    ) -> Rgb {
        let (si, bsdf) = match first_scattering_hit(scene, ray, rd, counts) {
            Ok(hit) => hit,
            Err(l) => return l,
        };
        let wo = si.wo;
        let ns = bsdf.shading_normal();
        let mut l = scene.emitted(&si, wo);
        for light in &scene.lights {
            let u = sampler.get_2d();
            let Some(ls) = light.sample_li(si.p, u) else {
                continue;
            };
            if ls.pdf == 0.0 || ls.li.is_black() {
                continue;
            }
            let f = bsdf.f(wo, ls.wi, flags::ALL);
            if !f.is_black() && unoccluded(&si, ls.wi, &ls.vis, scene, counts) {
                l += f * ls.li * (ls.wi.dot(ns).abs() / ls.pdf);
            }
        }
        if depth + 1 < self.max_depth {
            l += specular_recursion(
                &si,
                &bsdf,
                wo,
                rd,
                scene,
                sampler,
                counts,
                |r, rd2, sampler, counts| self.li_depth(r, rd2, depth + 1, scene, sampler, counts),
            );
        }
        l
    }
}

impl Integrator for Whitted {
    fn name(&self) -> &'static str {
        "whitted"
    }
    fn preprocess(&mut self, _scene: &Scene, _sampler: &mut dyn Sampler) {}
    fn li(
        &self,
        ray: &Ray,
        rd: Option<&RayDifferential>,
        scene: &Scene,
        sampler: &mut dyn Sampler,
        counts: &mut RayCounts,
    ) -> Rgb {
        self.li_depth(ray, rd, 0, scene, sampler, counts)
    }
}
