//! pbrt-v4's `volpath`: path tracing through participating media.

use nyquist_sampling::Sampler;
use nyquist_scene::{Ray, RayDifferential, Rgb};

use super::{Integrator, PathIntegrator, RayCounts};
use crate::scene::Scene;

/// Volumetric path tracing (pbrt-v4's default integrator). Without media it
/// is the `path` integrator.
#[derive(Debug)]
pub struct VolPathIntegrator {
    path: PathIntegrator,
}

impl VolPathIntegrator {
    /// With `maxdepth`.
    pub fn new(max_depth: u32) -> Self {
        VolPathIntegrator {
            path: PathIntegrator::new(max_depth, 1.0),
        }
    }
}

impl Integrator for VolPathIntegrator {
    fn name(&self) -> &'static str {
        "volpath"
    }
    fn preprocess(&mut self, scene: &Scene, sampler: &mut dyn Sampler) {
        self.path.preprocess(scene, sampler)
    }
    fn li(
        &self,
        ray: &Ray,
        rd: Option<&RayDifferential>,
        scene: &Scene,
        sampler: &mut dyn Sampler,
        counts: &mut RayCounts,
    ) -> Rgb {
        self.path.li(ray, rd, scene, sampler, counts)
    }
}
