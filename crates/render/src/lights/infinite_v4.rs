//! pbrt-v4's image infinite light: an environment map stored as a square
//! image in the equal-area octahedral parameterisation of the sphere
//! (Clarberg, "Fast Equal-Area Mapping of the (Hemi)Sphere using SIMD",
//! JGT 2008), sampled in proportion to its luminance. Equal area means a
//! texel covers 4π / (w h) steradians wherever it is, so the solid-angle
//! density is the image-space density over 4π.

use std::f32::consts::PI;

use glam::Vec3;
use nyquist_scene::{Rgb, Transform};

use super::distribution::Distribution2D;
use super::{Light, LightSample, Visibility};
use crate::image_io::Image;

/// The point of the unit square for a unit direction (its inverse is
/// [`equal_area_square_to_sphere`]).
pub fn equal_area_sphere_to_square(d: Vec3) -> [f32; 2] {
    let (x, y, z) = (d.x.abs(), d.y.abs(), d.z.abs());
    let r = (1.0 - z).max(0.0).sqrt();
    let a = x.max(y);
    let b = if a == 0.0 { 0.0 } else { x.min(y) / a };
    let mut phi = b.atan() * 2.0 / PI;
    if x < y {
        phi = 1.0 - phi;
    }
    let mut v = phi * r;
    let mut u = r - v;
    if d.z < 0.0 {
        std::mem::swap(&mut u, &mut v);
        u = 1.0 - u;
        v = 1.0 - v;
    }
    u = u.copysign(d.x);
    v = v.copysign(d.y);
    [0.5 * (u + 1.0), 0.5 * (v + 1.0)]
}

/// The unit direction of a point of the unit square.
pub fn equal_area_square_to_sphere(p: [f32; 2]) -> Vec3 {
    let u = 2.0 * p[0] - 1.0;
    let v = 2.0 * p[1] - 1.0;
    let (up, vp) = (u.abs(), v.abs());
    let signed = 1.0 - (up + vp);
    let d = signed.abs();
    let r = 1.0 - d;
    let phi = if r == 0.0 { 1.0 } else { (vp - up) / r + 1.0 } * PI / 4.0;
    let z = (1.0 - r * r).copysign(signed);
    let cos_phi = phi.cos().copysign(u);
    let sin_phi = phi.sin().copysign(v);
    let s = r * (2.0 - r * r).max(0.0).sqrt();
    Vec3::new(cos_phi * s, sin_phi * s, z)
}

/// An environment light from an equal-area octahedral image (pbrt-v4's
/// `infinite` with `filename`).
#[derive(Debug)]
pub struct EqualAreaInfiniteLight {
    world_to_light: Transform,
    light_to_world: Transform,
    scale: Rgb,
    size: usize,
    texels: Vec<[f32; 3]>,
    distribution: Distribution2D,
    n_samples: u32,
}

impl EqualAreaInfiniteLight {
    /// From a square image (rows from the top, as stored), times `scale`.
    pub fn new(light_to_world: Transform, scale: Rgb, img: &Image, n_samples: u32) -> Self {
        let size = img.width;
        let texels: Vec<[f32; 3]> = img
            .pixels
            .iter()
            .map(|p| [p[0].max(0.0), p[1].max(0.0), p[2].max(0.0)])
            .collect();
        let func: Vec<f32> = texels
            .iter()
            .map(|t| Rgb::from(*t).luminance().max(0.0))
            .collect();
        EqualAreaInfiniteLight {
            world_to_light: light_to_world.inverse(),
            light_to_world,
            scale,
            size,
            distribution: Distribution2D::new(&func, size, size),
            texels,
            n_samples,
        }
    }

    /// The texel (x, y), wrapped across the square's edges as the
    /// octahedral layout joins them (a step past an edge mirrors the other
    /// coordinate).
    fn texel(&self, mut x: i64, mut y: i64) -> Rgb {
        let n = self.size as i64;
        if x < 0 {
            x = -x - 1;
            y = n - 1 - y;
        } else if x >= n {
            x = 2 * n - 1 - x;
            y = n - 1 - y;
        }
        if y < 0 {
            x = n - 1 - x;
            y = -y - 1;
        } else if y >= n {
            x = n - 1 - x;
            y = 2 * n - 1 - y;
        }
        let (x, y) = (x.clamp(0, n - 1) as usize, y.clamp(0, n - 1) as usize);
        Rgb::from(self.texels[y * self.size + x])
    }

    /// Bilinear lookup at `st` in [0, 1]² (x right, y down).
    fn lookup(&self, st: [f32; 2]) -> Rgb {
        let n = self.size as f32;
        let (x, y) = (st[0] * n - 0.5, st[1] * n - 0.5);
        let (x0, y0) = (x.floor(), y.floor());
        let (dx, dy) = (x - x0, y - y0);
        let (x0, y0) = (x0 as i64, y0 as i64);
        self.texel(x0, y0) * ((1.0 - dx) * (1.0 - dy))
            + self.texel(x0 + 1, y0) * (dx * (1.0 - dy))
            + self.texel(x0, y0 + 1) * ((1.0 - dx) * dy)
            + self.texel(x0 + 1, y0 + 1) * (dx * dy)
    }

    fn to_square(&self, w: Vec3) -> [f32; 2] {
        equal_area_sphere_to_square(self.world_to_light.vector(w).normalize_or_zero())
    }
}

impl Light for EqualAreaInfiniteLight {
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
        self.scale * self.lookup(self.to_square(d))
    }
    /// π r² times the mean radiance: the texels of an equal-area map cover
    /// equal solid angles, so their plain mean is the mean over directions.
    fn power(&self, scene_radius: f32) -> Rgb {
        let n = self.texels.len().max(1) as f64;
        let mut sum = [0.0f64; 3];
        for t in &self.texels {
            for c in 0..3 {
                sum[c] += t[c] as f64;
            }
        }
        let mean = Rgb::new(
            (sum[0] / n) as f32,
            (sum[1] / n) as f32,
            (sum[2] / n) as f32,
        );
        self.scale * mean * (std::f32::consts::PI * scene_radius * scene_radius)
    }
    fn sample_li(&self, _p: Vec3, u: [f32; 2]) -> Option<LightSample> {
        let (st, pdf_st) = self.distribution.sample(u);
        if pdf_st == 0.0 {
            return None;
        }
        let wl = equal_area_square_to_sphere(st);
        let wi = self.light_to_world.vector(wl).normalize();
        Some(LightSample {
            wi,
            li: self.scale * self.lookup(st),
            pdf: pdf_st / (4.0 * PI),
            vis: Visibility::Infinite,
        })
    }
    fn pdf_li(&self, _p: Vec3, wi: Vec3) -> f32 {
        self.distribution.pdf(self.to_square(wi)) / (4.0 * PI)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mapping_round_trips_and_preserves_area() {
        let mut rng = nyquist_sampling::rng::Pcg32::new(4, 4);
        for _ in 0..2000 {
            let p = [rng.uniform_f32(), rng.uniform_f32()];
            let d = equal_area_square_to_sphere(p);
            assert!((d.length() - 1.0).abs() < 1e-5);
            let q = equal_area_sphere_to_square(d);
            assert!(
                (q[0] - p[0]).abs() < 1e-4 && (q[1] - p[1]).abs() < 1e-4,
                "{p:?} {q:?}"
            );
        }
        // Equal area: the fraction of uniform square points with z > 0.5
        // equals the sphere's (1 - 0.5) / 2 = 0.25.
        let n = 200;
        let mut count = 0;
        for i in 0..n {
            for j in 0..n {
                let d = equal_area_square_to_sphere([
                    (i as f32 + 0.5) / n as f32,
                    (j as f32 + 0.5) / n as f32,
                ]);
                count += (d.z > 0.5) as usize;
            }
        }
        let f = count as f64 / (n * n) as f64;
        assert!((f - 0.25).abs() < 0.005, "{f}");
    }

    #[test]
    fn sampling_density_matches_pdf_and_radiance() {
        // A 16x16 map, bright in one texel.
        let mut img = Image::new(16, 16, false);
        for p in img.pixels.iter_mut() {
            *p = [0.1, 0.1, 0.1, 1.0];
        }
        img.pixels[5 * 16 + 3] = [20.0, 20.0, 20.0, 1.0];
        let light = EqualAreaInfiniteLight::new(Transform::IDENTITY, Rgb::WHITE, &img, 1);
        let mut rng = nyquist_sampling::rng::Pcg32::new(1, 8);
        // E[Le/pdf] over the sphere = ∫ Le dω.
        let n = 200000;
        let mut est = 0.0f64;
        let mut mismatched = 0;
        for _ in 0..n {
            let s = light
                .sample_li(Vec3::ZERO, [rng.uniform_f32(), rng.uniform_f32()])
                .unwrap();
            // (round-off can move a sample on a texel border into the neighbour)
            if (light.pdf_li(Vec3::ZERO, s.wi) - s.pdf).abs() > 1e-3 * s.pdf {
                mismatched += 1;
            }
            est += (s.li.g / s.pdf) as f64;
        }
        assert!(mismatched < n / 1000, "{mismatched}");
        est /= n as f64;
        // ∫ Le dω by a uniform grid over the square (equal area: dω = 4π/N²).
        let m = 400;
        let mut exact = 0.0f64;
        for i in 0..m {
            for j in 0..m {
                let d = equal_area_square_to_sphere([
                    (i as f32 + 0.5) / m as f32,
                    (j as f32 + 0.5) / m as f32,
                ]);
                exact += light.le(d).g as f64;
            }
        }
        exact *= 4.0 * std::f64::consts::PI / (m * m) as f64;
        assert!((est - exact).abs() < 0.02 * exact, "{est} vs {exact}");
    }
}
