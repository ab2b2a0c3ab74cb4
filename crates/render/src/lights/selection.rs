//! Choosing one light for next-event estimation (pbrt-v3's
//! `LightDistribution`, `lightsamplestrategy`):
//!
//! - `uniform`: every light with probability 1/n;
//! - `power`: in proportion to the luminance of each light's power Φ
//!   ([`Light::power`]);
//! - `spatial`: per voxel of a grid over the scene's bounds (64 voxels
//!   along the widest axis, cube-shaped), in proportion to an estimate of
//!   each light's contribution inside the voxel: the mean over 128 Halton
//!   points of the voxel of `luminance(Li) / pdf` of one light sample
//!   (Halton dimensions 4 and 5), visibility ignored; every light keeps at
//!   least 0.001 of the mean contribution, so none has probability zero.
//!   A voxel's distribution is computed the first time a shading point
//!   falls in it; it depends on the voxel only, so images do not depend
//!   on the thread count.
//!
//! With one light every strategy is `uniform` (as in pbrt-v3). The choice
//! uses one value `u`; the estimator divides by the chosen light's
//! probability, so all strategies are unbiased and differ in variance.
//!
//! nyquist's `path` without a `lightsamplestrategy` uses
//! [`LightStrategyKind::automatic`]: pbrt-v3's default `spatial` up to
//! [`SPATIAL_MAX_LIGHTS`] lights, `power` above. A voxel's distribution
//! costs 128 light samples of every light, so a scene whose mesh emitter has
//! thousands of triangles (one light each) would spend minutes building
//! distributions (a 4800-triangle emitter at 64×64 pixels, 4 spp: stopped
//! after 9 minutes, against 0.1 s with `power`), while `power` alone is poor
//! where lights of equal power differ in reach: on pbrt-v4's Veach MIS
//! scene (a room light 200× the power of the four plate lights) at 16 spp,
//! 8×8-block relative L1 against pbrt-v4's render is 4.42 % with `power`,
//! 1.64 % with `spatial` and 1.61 % with `uniform`.

use std::sync::{Arc, OnceLock};

use glam::Vec3;
use nyquist_sampling::radical_inverse::radical_inverse_f32;
use nyquist_scene::Bounds3;

use super::{DiscreteDistribution, Light};

/// Which light-selection strategy.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LightStrategyKind {
    /// Probability 1/n.
    Uniform,
    /// Proportional to the lights' power.
    Power,
    /// Proportional to the lights' estimated contribution per voxel.
    Spatial,
}

/// Most lights for which [`LightStrategyKind::automatic`] picks `spatial`.
pub const SPATIAL_MAX_LIGHTS: usize = 64;

impl LightStrategyKind {
    /// The strategy when none is asked for: `spatial` for at most
    /// [`SPATIAL_MAX_LIGHTS`] lights, else `power`.
    pub fn automatic(light_count: usize) -> Self {
        if light_count <= SPATIAL_MAX_LIGHTS {
            LightStrategyKind::Spatial
        } else {
            LightStrategyKind::Power
        }
    }

    /// The strategy named by pbrt-v3's `lightsamplestrategy` (`uniform`,
    /// `power`, `spatial`; pbrt-v4's `bvh` is taken as `spatial`).
    pub fn from_name(name: &str) -> Option<Self> {
        Some(match name {
            "uniform" => LightStrategyKind::Uniform,
            "power" => LightStrategyKind::Power,
            "spatial" | "bvh" => LightStrategyKind::Spatial,
            _ => return None,
        })
    }
}

/// Samples per voxel of the spatial strategy (pbrt-v3's).
const SPATIAL_SAMPLES: u32 = 128;
/// Voxels along the scene's widest axis (pbrt-v3's `maxVoxels`).
const SPATIAL_MAX_VOXELS: f32 = 64.0;

/// The per-voxel distributions of the spatial strategy.
struct Spatial {
    bounds: Bounds3,
    /// `bounds.diagonal()`.
    diagonal: Vec3,
    n_voxels: [usize; 3],
    /// One small allocation per voxel (a choice reads the voxel's slot and
    /// its table: two cache misses on a large scene, not four).
    voxels: Vec<OnceLock<DiscreteDistribution>>,
    lights: Vec<Arc<dyn Light>>,
}

impl Spatial {
    fn new(lights: &[Arc<dyn Light>], bounds: Bounds3) -> Self {
        let diag = bounds.diagonal();
        let widest = diag.max_element();
        let mut n_voxels = [1usize; 3];
        if widest > 0.0 && widest.is_finite() {
            for (i, n) in n_voxels.iter_mut().enumerate() {
                *n = ((diag[i] / widest * SPATIAL_MAX_VOXELS).round() as usize).max(1);
            }
        }
        let count = n_voxels[0] * n_voxels[1] * n_voxels[2];
        Spatial {
            bounds,
            diagonal: diag,
            n_voxels,
            voxels: (0..count).map(|_| OnceLock::new()).collect(),
            lights: lights.to_vec(),
        }
    }

    fn voxel_of(&self, p: Vec3) -> [usize; 3] {
        let d = self.diagonal;
        let mut v = [0usize; 3];
        for i in 0..3 {
            let o = if d[i] > 0.0 {
                (p[i] - self.bounds.min[i]) / d[i]
            } else {
                0.0
            };
            let n = self.n_voxels[i];
            v[i] = if o.is_nan() {
                0
            } else {
                ((o * n as f32) as isize).clamp(0, n as isize - 1) as usize
            };
        }
        v
    }

    fn distribution(&self, p: Vec3) -> &DiscreteDistribution {
        let v = self.voxel_of(p);
        let index = (v[2] * self.n_voxels[1] + v[1]) * self.n_voxels[0] + v[0];
        self.voxels[index].get_or_init(|| self.compute(v))
    }

    fn compute(&self, v: [usize; 3]) -> DiscreteDistribution {
        let d = self.diagonal;
        let lo = |i: usize, t: f32| {
            self.bounds.min[i] + d[i] * (v[i] as f32 + t) / self.n_voxels[i] as f32
        };
        let mut contrib = vec![0.0f64; self.lights.len()];
        for s in 0..SPATIAL_SAMPLES as u64 {
            let p = Vec3::new(
                lo(0, radical_inverse_f32(0, s)),
                lo(1, radical_inverse_f32(1, s)),
                lo(2, radical_inverse_f32(2, s)),
            );
            let u = [radical_inverse_f32(3, s), radical_inverse_f32(4, s)];
            for (c, light) in contrib.iter_mut().zip(&self.lights) {
                if let Some(ls) = light.sample_li(p, u) {
                    if ls.pdf > 0.0 {
                        let y = (ls.li.luminance() / ls.pdf) as f64;
                        if y.is_finite() && y > 0.0 {
                            *c += y;
                        }
                    }
                }
            }
        }
        let mean = contrib.iter().sum::<f64>() / (SPATIAL_SAMPLES as f64 * contrib.len() as f64);
        let floor = if mean > 0.0 { 0.001 * mean } else { 1.0 };
        let func: Vec<f32> = contrib.iter().map(|&c| c.max(floor) as f32).collect();
        DiscreteDistribution::new(&func)
    }
}

enum Strategy {
    Uniform,
    Power(DiscreteDistribution),
    Spatial(Box<Spatial>),
}

/// Chooses one light of a scene for a shading point.
pub struct LightSampler {
    n: usize,
    strategy: Strategy,
}

impl std::fmt::Debug for LightSampler {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("LightSampler")
            .field("lights", &self.n)
            .field("kind", &self.kind())
            .finish()
    }
}

impl LightSampler {
    /// The strategy `kind` over `lights`; `bounds` (the scene's geometry)
    /// sizes the voxel grid of `spatial` and the disc through which lights
    /// at infinity deliver their power.
    pub fn new(kind: LightStrategyKind, lights: &[Arc<dyn Light>], bounds: Bounds3) -> Self {
        let n = lights.len();
        let strategy = if n <= 1 {
            Strategy::Uniform
        } else {
            match kind {
                LightStrategyKind::Uniform => Strategy::Uniform,
                LightStrategyKind::Power => {
                    let (_, radius) = if bounds.is_empty() {
                        (Vec3::ZERO, 0.0)
                    } else {
                        bounds.bounding_sphere()
                    };
                    let func: Vec<f32> = lights
                        .iter()
                        .map(|l| {
                            let y = l.power(radius).luminance();
                            if y.is_finite() { y.max(0.0) } else { 0.0 }
                        })
                        .collect();
                    Strategy::Power(DiscreteDistribution::new(&func))
                }
                LightStrategyKind::Spatial => {
                    Strategy::Spatial(Box::new(Spatial::new(lights, bounds)))
                }
            }
        };
        LightSampler { n, strategy }
    }

    /// Uniform choice among `n` lights (no precomputation).
    pub fn uniform(n: usize) -> Self {
        LightSampler {
            n,
            strategy: Strategy::Uniform,
        }
    }

    /// The strategy in effect (uniform for fewer than two lights).
    pub fn kind(&self) -> LightStrategyKind {
        match self.strategy {
            Strategy::Uniform => LightStrategyKind::Uniform,
            Strategy::Power(_) => LightStrategyKind::Power,
            Strategy::Spatial(_) => LightStrategyKind::Spatial,
        }
    }

    /// A light for the shading point `p` from `u` in [0, 1): its index and
    /// the inverse of its probability (`n` for uniform choice). `None` if
    /// there is no light.
    #[inline]
    pub fn sample(&self, p: Vec3, u: f32) -> Option<(usize, f32)> {
        let n = self.n;
        if n == 0 {
            return None;
        }
        // The uniform choice where the caller is; the tables out of line.
        match &self.strategy {
            Strategy::Uniform => Some(self.uniform_choice(u)),
            _ => self.sample_by_table(p, u),
        }
    }

    /// The uniform strategy's choice for `u` (with `n` > 0 lights).
    #[inline(always)]
    fn uniform_choice(&self, u: f32) -> (usize, f32) {
        let n = self.n;
        (((u * n as f32) as usize).min(n - 1), n as f32)
    }

    /// [`LightSampler::sample`] by the power or spatial strategy's table.
    #[inline(never)]
    fn sample_by_table(&self, p: Vec3, u: f32) -> Option<(usize, f32)> {
        let (i, pmf, inv_pmf) = match &self.strategy {
            Strategy::Uniform => return Some(self.uniform_choice(u)),
            Strategy::Power(d) => d.sample(u),
            Strategy::Spatial(s) => s.distribution(p).sample(u),
        };
        (pmf > 0.0).then_some((i, inv_pmf))
    }

    /// The probability that [`LightSampler::sample`] picks light `i` at `p`.
    pub fn pmf(&self, p: Vec3, i: usize) -> f32 {
        if i >= self.n {
            return 0.0;
        }
        match &self.strategy {
            Strategy::Uniform => 1.0 / self.n as f32,
            Strategy::Power(d) => d.pmf(i),
            Strategy::Spatial(s) => s.distribution(p).pmf(i),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::builder::{SceneBuilder, params, rgb};
    use crate::integrators::{RayCounts, estimate_direct};
    use crate::scene::Scene;
    use nyquist_scene::params::ParamData;
    use nyquist_scene::{Ray, Transform};

    /// A matte plane z = 0, |x|, |y| ≤ 5, under point lights (position, I).
    fn plane_scene(lights: &[(Vec3, f64)]) -> Scene {
        let mut b = SceneBuilder::new();
        b.film(8, 8)
            .look_at(Vec3::new(0.0, 0.0, 10.0), Vec3::ZERO, Vec3::Y)
            .perspective(60.0);
        let m = b.material("matte", params(&[("Kd", rgb(0.5, 0.5, 0.5))]));
        b.shape(
            "trianglemesh",
            params(&[
                (
                    "P",
                    ParamData::Point3(vec![
                        [-5.0, -5.0, 0.0],
                        [5.0, -5.0, 0.0],
                        [5.0, 5.0, 0.0],
                        [-5.0, 5.0, 0.0],
                    ]),
                ),
                ("indices", ParamData::Int(vec![0, 1, 2, 0, 2, 3])),
            ]),
            Transform::IDENTITY,
            m,
        );
        for &(p, i) in lights {
            b.light(
                "point",
                params(&[
                    ("I", rgb(i, i, i)),
                    (
                        "from",
                        ParamData::Point3(vec![[p.x as f64, p.y as f64, p.z as f64]]),
                    ),
                ]),
                Transform::IDENTITY,
            );
        }
        Scene::build(&b.build()).unwrap()
    }

    /// Per shading point on the plane: the exact direct light (every point
    /// light once), the mean of the one-light estimator `f_i / pmf_i` over
    /// `n` stratified choices `u = (k + ½)/n`, and its exact variance. Checks
    /// that each light is chosen as often as its probability says (to one
    /// stratum) and that the mean is the exact value within what that
    /// rounding allows: the estimator is unbiased.
    fn estimates(scene: &Scene, kind: LightStrategyKind, n: u32) -> Vec<(f64, f64, f64)> {
        let ls = LightSampler::new(kind, &scene.lights, scene.bounds());
        let mut counts = RayCounts::default();
        let mut out = Vec::new();
        for ix in -4..=4 {
            for iy in [-3, 0, 2] {
                let target = Vec3::new(ix as f32, iy as f32 * 1.1, 0.0);
                let o = Vec3::new(0.1, 0.2, 10.0);
                let si = scene.intersect(&Ray::new(o, target - o)).unwrap();
                let bsdf = scene.bsdf(&si, None).unwrap();
                let mut direct = |i: usize| {
                    estimate_direct(
                        &si,
                        &bsdf,
                        si.wo,
                        i,
                        scene.lights[i].as_ref(),
                        [0.5, 0.5],
                        [0.5, 0.5],
                        None,
                        scene,
                        &mut counts,
                    )
                    .g as f64
                };
                let f: Vec<f64> = (0..scene.lights.len()).map(&mut direct).collect();
                let exact: f64 = f.iter().sum();
                let mut chosen = vec![0u32; f.len()];
                let mut s = 0.0f64;
                for k in 0..n {
                    let u = (k as f32 + 0.5) / n as f32;
                    let (i, inv_pmf) = ls.sample(si.p, u).unwrap();
                    assert!((inv_pmf * ls.pmf(si.p, i) - 1.0).abs() < 1e-5);
                    chosen[i] += 1;
                    let e = f[i] * inv_pmf as f64;
                    s += e;
                }
                let mut slack = 0.0;
                for (i, &c) in chosen.iter().enumerate() {
                    let pmf = ls.pmf(si.p, i) as f64;
                    assert!(
                        (c as f64 / n as f64 - pmf).abs() <= 1.5 / n as f64,
                        "{kind:?}: light {i} chosen {c}/{n} times, pmf {pmf}"
                    );
                    slack += 1.5 / n as f64 * f[i] / pmf;
                }
                let mean = s / n as f64;
                assert!(
                    (mean - exact).abs() <= slack + 1e-5 * exact,
                    "{kind:?} at {target:?}: mean {mean} vs exact {exact}"
                );
                // The estimator's variance, exactly: Σ f_i² / pmf_i − (Σ f_i)².
                let var: f64 = f
                    .iter()
                    .enumerate()
                    .map(|(i, &fi)| fi * fi / ls.pmf(si.p, i) as f64)
                    .sum::<f64>()
                    - exact * exact;
                out.push((exact, mean, var.max(0.0)));
            }
        }
        out
    }

    /// The relative variance of the estimator summed over the points.
    fn check(scene: &Scene, kind: LightStrategyKind, n: u32) -> f64 {
        estimates(scene, kind, n)
            .iter()
            .map(|&(exact, _, var)| var / (exact * exact))
            .sum()
    }

    #[test]
    fn power_and_spatial_choice_stay_unbiased_and_cut_the_variance() {
        // Two lights a thousand times apart in power, the strong one
        // dominating everywhere: power ≈ the ideal choice.
        let a = plane_scene(&[
            (Vec3::new(-1.0, 0.0, 2.0), 1000.0),
            (Vec3::new(1.5, 0.5, 2.0), 1.0),
        ]);
        let uniform = check(&a, LightStrategyKind::Uniform, 4000);
        let power = check(&a, LightStrategyKind::Power, 4000);
        let spatial = check(&a, LightStrategyKind::Spatial, 4000);
        eprintln!(
            "A: relative variance uniform {uniform:.4}, power {power:.4}, spatial {spatial:.4}"
        );
        assert!(power < 0.01 * uniform, "power {power} vs uniform {uniform}");
        assert!(
            spatial < 0.01 * uniform,
            "spatial {spatial} vs uniform {uniform}"
        );

        // A strong distant light and a weak one close to part of the plane:
        // by power the weak light is almost never chosen where it matters;
        // the spatial distribution sees it.
        let b = plane_scene(&[
            (Vec3::new(0.0, 0.0, 100.0), 1.0e4),
            (Vec3::new(3.0, 0.0, 0.5), 1.0),
        ]);
        let uniform = check(&b, LightStrategyKind::Uniform, 4000);
        let power = check(&b, LightStrategyKind::Power, 4000);
        let spatial = check(&b, LightStrategyKind::Spatial, 4000);
        eprintln!(
            "B: relative variance uniform {uniform:.4}, power {power:.4}, spatial {spatial:.4}"
        );
        assert!(
            spatial < 0.5 * uniform,
            "spatial {spatial} vs uniform {uniform}"
        );
        assert!(spatial < 0.5 * power, "spatial {spatial} vs power {power}");
    }

    #[test]
    fn power_pmf_follows_the_lights_power_and_one_light_is_uniform() {
        let s = plane_scene(&[
            (Vec3::new(0.0, 0.0, 3.0), 3.0),
            (Vec3::new(1.0, 0.0, 3.0), 1.0),
        ]);
        let ls = LightSampler::new(LightStrategyKind::Power, &s.lights, s.bounds());
        assert_eq!(ls.kind(), LightStrategyKind::Power);
        assert!((ls.pmf(Vec3::ZERO, 0) - 0.75).abs() < 1e-6);
        assert!((ls.pmf(Vec3::ZERO, 1) - 0.25).abs() < 1e-6);
        assert_eq!(ls.sample(Vec3::ZERO, 0.74).unwrap().0, 0);
        assert_eq!(ls.sample(Vec3::ZERO, 0.76).unwrap().0, 1);
        // 4π I for a point light.
        let phi = s.lights[0].power(1.0);
        assert!((phi.g - 12.0 * std::f32::consts::PI).abs() < 1e-4);
        // One light: every strategy is uniform.
        let one = plane_scene(&[(Vec3::new(0.0, 0.0, 3.0), 3.0)]);
        for k in [LightStrategyKind::Power, LightStrategyKind::Spatial] {
            let ls = LightSampler::new(k, &one.lights, one.bounds());
            assert_eq!(ls.kind(), LightStrategyKind::Uniform);
            assert_eq!(ls.sample(Vec3::ZERO, 0.3), Some((0, 1.0)));
        }
        // Spatial probabilities sum to one in every voxel and never vanish.
        let ls = LightSampler::new(LightStrategyKind::Spatial, &s.lights, s.bounds());
        for x in [-4.9f32, -1.0, 0.3, 4.9] {
            let p = Vec3::new(x, 0.2 * x, 0.0);
            let sum = ls.pmf(p, 0) + ls.pmf(p, 1);
            assert!((sum - 1.0).abs() < 1e-5 && ls.pmf(p, 1) > 0.0, "{x}: {sum}");
        }
    }
}
