//! pbrt's disk: an annulus in the plane `z = height`, optionally swept to
//! `phimax`. Its normal is +z in object space.

use std::f64::consts::PI;

use glam::DVec3;

use super::placement::{Placement, world_area};
use super::{Shape, ShapeSample};
use crate::geometry::{Bounds3, Ray, Transform};
use crate::interaction::{HitDetail, SurfaceInteraction};

/// A disk or annulus.
#[derive(Clone, Debug)]
pub struct Disk {
    height: f64,
    radius: f64,
    inner_radius: f64,
    phi_max: f64,
    placement: Placement,
    area: f32,
}

impl Disk {
    /// A disk at `z = height` between `inner_radius` and `radius`, swept to
    /// `phi_max_degrees`.
    pub fn new(
        object_to_world: &Transform,
        reverse_orientation: bool,
        height: f32,
        radius: f32,
        inner_radius: f32,
        phi_max_degrees: f32,
    ) -> Disk {
        let radius = radius as f64;
        let inner_radius = (inner_radius as f64).clamp(0.0, radius);
        let phi_max = (phi_max_degrees as f64).clamp(0.0, 360.0).to_radians();
        let placement = Placement::new(object_to_world, reverse_orientation);
        let object_area = 0.5 * phi_max * (radius * radius - inner_radius * inner_radius);
        let area = world_area(&placement, object_area, |_| DVec3::Z) as f32;
        Disk {
            height: height as f64,
            radius,
            inner_radius,
            phi_max,
            placement,
            area,
        }
    }

    #[inline]
    fn hit(&self, ray: &Ray) -> Option<(DVec3, f64)> {
        let (o, d) = self.placement.ray_to_object(ray);
        if d.z == 0.0 {
            return None;
        }
        let t = (self.height - o.z) / d.z;
        if t <= 0.0 || t >= ray.t_max as f64 {
            return None;
        }
        let mut p = o + d * t;
        p.z = self.height;
        let dist2 = p.x * p.x + p.y * p.y;
        if dist2 > self.radius * self.radius || dist2 < self.inner_radius * self.inner_radius {
            return None;
        }
        if self.phi_max < 2.0 * PI && phi_of(p) > self.phi_max {
            return None;
        }
        Some((p, t))
    }
}

#[inline]
fn phi_of(p: DVec3) -> f64 {
    let phi = p.y.atan2(p.x);
    if phi < 0.0 { phi + 2.0 * PI } else { phi }
}

impl Shape for Disk {
    fn bounds(&self) -> Bounds3 {
        let r = self.radius;
        self.placement.bounds(
            DVec3::new(-r, -r, self.height),
            DVec3::new(r, r, self.height),
        )
    }

    fn intersect(&self, ray: &Ray) -> Option<SurfaceInteraction> {
        self.intersect_with(ray, HitDetail::ALL)
    }

    fn intersect_with(&self, ray: &Ray, detail: HitDetail) -> Option<SurfaceInteraction> {
        let (p, t) = self.hit(ray)?;
        let r_hit = (p.x * p.x + p.y * p.y).sqrt();
        let uv = if detail.uv {
            [
                phi_of(p) / self.phi_max,
                (self.radius - r_hit) / (self.radius - self.inner_radius),
            ]
        } else {
            [0.0; 2]
        };
        let dpdu = DVec3::new(-self.phi_max * p.y, self.phi_max * p.x, 0.0);
        let dpdv = if r_hit > 0.0 {
            DVec3::new(p.x, p.y, 0.0) * ((self.inner_radius - self.radius) / r_hit)
        } else {
            DVec3::new(self.inner_radius - self.radius, 0.0, 0.0)
        };
        Some(
            self.placement
                .interaction(p, DVec3::Z, dpdu, dpdv, [DVec3::ZERO; 2], uv, t, ray),
        )
    }

    fn intersect_p(&self, ray: &Ray) -> bool {
        self.hit(ray).is_some()
    }

    fn area(&self) -> f32 {
        self.area
    }

    /// Uniform in area: r² uniform between the radii, φ uniform in the sweep.
    fn sample_area(&self, u: [f32; 2]) -> ShapeSample {
        let (r0, r1) = (self.inner_radius, self.radius);
        let r = (r0 * r0 + u[0] as f64 * (r1 * r1 - r0 * r0)).sqrt();
        let phi = u[1] as f64 * self.phi_max;
        let p = DVec3::new(r * phi.cos(), r * phi.sin(), self.height);
        let (pw, p_error) = self.placement.point_to_world(p);
        let object_area = 0.5 * self.phi_max * (r1 * r1 - r0 * r0);
        ShapeSample {
            p: pw,
            n: self.placement.normal_to_world(DVec3::Z),
            p_error,
            pdf: (1.0 / (object_area * self.placement.area_factor(DVec3::Z))) as f32,
        }
    }
}
