//! The infinite (environment) light.

use std::f32::consts::PI;

use glam::Vec3;
use nyquist_scene::warp::uniform_sample_sphere;
use nyquist_scene::{Rgb, Transform};

use super::distribution::Distribution2D;
use super::{Light, LightSample, Visibility};
use crate::image_io::Image;
use crate::textures::{MipMap, WrapMode};

/// Radiance from every direction: `L`, or `L` times a lat-long map with
/// (s, t) = (φ/2π, θ/π) of the light-space direction (θ from +z), sampled
/// in proportion to the map's luminance times sin θ.
#[derive(Debug)]
pub struct InfiniteLight {
    world_to_light: Transform,
    light_to_world: Transform,
    l: Rgb,
    map: Option<(MipMap, Distribution2D)>,
    /// The map's mean texel (white without a map).
    mean: Rgb,
    n_samples: u32,
}

impl InfiniteLight {
    /// A light of radiance `l`, optionally modulated by `map` (rows top to bottom, θ = 0 at the top).
    pub fn new(light_to_world: Transform, l: Rgb, map: Option<&Image>, n_samples: u32) -> Self {
        // The map's plain texel mean (pbrt-v3's top MIP level), for `power`.
        let mean = map.map_or(Rgb::WHITE, |img| {
            let m = img.block_mean(0, 0, img.width, img.height);
            Rgb::new(m[0] as f32, m[1] as f32, m[2] as f32).map(|v| v.max(0.0))
        });
        let map = map.map(|img| {
            let (w, h) = (img.width, img.height);
            // MipMap rows go bottom to top: row 0 is θ = π.
            let mut texels = Vec::with_capacity(w * h);
            for y in (0..h).rev() {
                for x in 0..w {
                    let p = img.get(x, y);
                    texels.push([p[0].max(0.0), p[1].max(0.0), p[2].max(0.0)]);
                }
            }
            // Sampling density over (s, t) with t = θ/π running top (0) to bottom.
            let mut func = vec![0.0f32; w * h];
            for y in 0..h {
                let sin_t = (PI * (y as f32 + 0.5) / h as f32).sin();
                for x in 0..w {
                    let p = img.get(x, y);
                    func[y * w + x] = Rgb::new(p[0], p[1], p[2]).luminance().max(0.0) * sin_t;
                }
            }
            (
                MipMap::single(w, h, texels),
                Distribution2D::new(&func, w, h),
            )
        });
        InfiniteLight {
            world_to_light: light_to_world.inverse(),
            light_to_world,
            l,
            map,
            mean,
            n_samples,
        }
    }

    fn map_value(&self, st: [f32; 2]) -> Rgb {
        match &self.map {
            None => Rgb::WHITE,
            // MipMap t runs bottom-up; θ/π runs top-down.
            Some((m, _)) => Rgb::from(m.bilinear(0, [st[0], 1.0 - st[1]], WrapMode::Clamp)),
        }
    }

    fn dir_to_st(&self, d: Vec3) -> [f32; 2] {
        let w = self.world_to_light.vector(d).normalize_or_zero();
        let theta = w.z.clamp(-1.0, 1.0).acos();
        let mut phi = w.y.atan2(w.x);
        if phi < 0.0 {
            phi += 2.0 * PI;
        }
        [phi / (2.0 * PI), theta / PI]
    }
}

impl Light for InfiniteLight {
    fn is_delta(&self) -> bool {
        false
    }
    fn n_samples(&self) -> u32 {
        self.n_samples
    }
    fn is_infinite(&self) -> bool {
        true
    }
    fn le(&self, d: Vec3) -> Rgb {
        if self.map.is_none() {
            return self.l;
        }
        self.l * self.map_value(self.dir_to_st(d))
    }
    fn sample_li(&self, _p: Vec3, u: [f32; 2]) -> Option<LightSample> {
        match &self.map {
            None => {
                let wi = uniform_sample_sphere(u);
                Some(LightSample {
                    wi,
                    li: self.l,
                    pdf: 1.0 / (4.0 * PI),
                    vis: Visibility::Infinite,
                })
            }
            Some((_, dist)) => {
                let (st, pdf_st) = dist.sample(u);
                if pdf_st == 0.0 {
                    return None;
                }
                let theta = st[1] * PI;
                let phi = st[0] * 2.0 * PI;
                let sin_t = theta.sin();
                if sin_t == 0.0 {
                    return None;
                }
                let wl = Vec3::new(sin_t * phi.cos(), sin_t * phi.sin(), theta.cos());
                let wi = self.light_to_world.vector(wl).normalize();
                let pdf = pdf_st / (2.0 * PI * PI * sin_t);
                Some(LightSample {
                    wi,
                    li: self.l * self.map_value(st),
                    pdf,
                    vis: Visibility::Infinite,
                })
            }
        }
    }
    /// pbrt-v3's: the mean radiance over the disc of the scene's bounding sphere.
    fn power(&self, scene_radius: f32) -> Rgb {
        self.l * self.mean * (PI * scene_radius * scene_radius)
    }
    fn pdf_li(&self, _p: Vec3, wi: Vec3) -> f32 {
        match &self.map {
            None => 1.0 / (4.0 * PI),
            Some((_, dist)) => {
                let st = self.dir_to_st(wi);
                let sin_t = (st[1] * PI).sin();
                if sin_t == 0.0 {
                    return 0.0;
                }
                dist.pdf(st) / (2.0 * PI * PI * sin_t)
            }
        }
    }
}
