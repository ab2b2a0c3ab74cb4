//! The path tracer (pbrt-v3's `path`).

use nyquist_sampling::Sampler;
use nyquist_scene::{Ray, RayDifferential, Rgb};

use super::{Integrator, MAX_PASS_THROUGH, RayCounts, escaped, sample_one_light};
use crate::bxdf::flags;
use crate::lights::{LightSampler, LightStrategyKind};
use crate::scene::Scene;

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
    max_depth: u32,
    rr_threshold: f32,
    /// The requested strategy; `None`: [`LightStrategyKind::automatic`].
    strategy: Option<LightStrategyKind>,
    /// Built in `preprocess` for the scene.
    lights: Option<LightSampler>,
}

impl PathIntegrator {
    /// `maxdepth` and `rrthreshold`, with the automatic light selection.
    pub fn new(max_depth: u32, rr_threshold: f32) -> Self {
        PathIntegrator {
            max_depth,
            rr_threshold,
            strategy: None,
            lights: None,
        }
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
        let mut l = Rgb::BLACK;
        let mut beta = Rgb::WHITE;
        let mut ray = *ray;
        let mut specular = false;
        let mut bounces = 0u32;
        let mut passes = 0u32;
        let uniform;
        let lights = match &self.lights {
            Some(l) => l,
            None => {
                uniform = LightSampler::uniform(scene.lights.len());
                &uniform
            }
        };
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
                passes += 1;
                if passes > MAX_PASS_THROUGH {
                    break;
                }
                ray = si.spawn_ray(ray.d);
                counts.secondary += 1;
                continue;
            };
            let wo = si.wo;
            if bsdf.num_components(flags::ALL & !flags::SPECULAR) > 0 {
                l += beta * sample_one_light(si, bsdf, wo, scene, lights, sampler, counts);
            }
            // pbrt-v4's lobes take a 1D sample first (as pbrt-v4 does).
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
            specular = bs.sampled & flags::SPECULAR != 0;
            ray = si.spawn_ray(bs.wi);
            counts.secondary += 1;
            bounces += 1;
            if bounces > 3 {
                let m = beta.max_component();
                if m < self.rr_threshold {
                    let q = (1.0 - m).max(0.05);
                    if sampler.get_1d() < q {
                        break;
                    }
                    beta = beta / (1.0 - q);
                }
            }
            if beta.is_black() {
                break;
            }
        }
        l
    }
}
