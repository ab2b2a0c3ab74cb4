//! pbrt's cylinder: radius, `zmin`..`zmax` along the z axis, swept to
//! `phimax`; normals point away from the axis.

use std::f64::consts::PI;

use glam::DVec3;

use super::placement::{Placement, world_area};
use super::sphere::solve_quadratic;
use super::{Shape, ShapeSample};
use crate::geometry::{Bounds3, Ray, Transform};
use crate::interaction::{HitDetail, SurfaceInteraction};

/// An open cylinder (no caps).
#[derive(Clone, Debug)]
pub struct Cylinder {
    radius: f64,
    z_min: f64,
    z_max: f64,
    phi_max: f64,
    placement: Placement,
    area: f32,
}

impl Cylinder {
    /// A cylinder of `radius` between `z_min` and `z_max`, swept to
    /// `phi_max_degrees`.
    pub fn new(
        object_to_world: &Transform,
        reverse_orientation: bool,
        radius: f32,
        z_min: f32,
        z_max: f32,
        phi_max_degrees: f32,
    ) -> Cylinder {
        let radius = radius as f64;
        let (a, b) = (z_min as f64, z_max as f64);
        let phi_max = (phi_max_degrees as f64).clamp(0.0, 360.0).to_radians();
        let placement = Placement::new(object_to_world, reverse_orientation);
        let object_area = (b - a).abs() * radius * phi_max;
        let area = world_area(&placement, object_area, |u| {
            let phi = u[1] as f64 * phi_max;
            DVec3::new(phi.cos(), phi.sin(), 0.0)
        }) as f32;
        Cylinder {
            radius,
            z_min: a.min(b),
            z_max: a.max(b),
            phi_max,
            placement,
            area,
        }
    }

    #[inline]
    fn hit(&self, ray: &Ray) -> Option<(DVec3, f64)> {
        let (o, d) = self.placement.ray_to_object(ray);
        let a = d.x * d.x + d.y * d.y;
        let b = 2.0 * (d.x * o.x + d.y * o.y);
        let c = o.x * o.x + o.y * o.y - self.radius * self.radius;
        let (t0, t1) = solve_quadratic(a, b, c)?;
        let t_max = ray.t_max as f64;
        for t in [t0, t1] {
            if t <= 0.0 || t >= t_max {
                continue;
            }
            let mut p = o + d * t;
            let hr = (p.x * p.x + p.y * p.y).sqrt();
            p.x *= self.radius / hr;
            p.y *= self.radius / hr;
            if p.z < self.z_min || p.z > self.z_max {
                continue;
            }
            if self.phi_max < 2.0 * PI && phi_of(p) > self.phi_max {
                continue;
            }
            return Some((p, t));
        }
        None
    }
}

#[inline]
fn phi_of(p: DVec3) -> f64 {
    let phi = p.y.atan2(p.x);
    if phi < 0.0 { phi + 2.0 * PI } else { phi }
}

impl Shape for Cylinder {
    fn bounds(&self) -> Bounds3 {
        let r = self.radius;
        self.placement
            .bounds(DVec3::new(-r, -r, self.z_min), DVec3::new(r, r, self.z_max))
    }

    fn intersect(&self, ray: &Ray) -> Option<SurfaceInteraction> {
        self.intersect_with(ray, HitDetail::ALL)
    }

    fn intersect_with(&self, ray: &Ray, detail: HitDetail) -> Option<SurfaceInteraction> {
        let (p, t) = self.hit(ray)?;
        let uv = if detail.uv {
            [
                phi_of(p) / self.phi_max,
                (p.z - self.z_min) / (self.z_max - self.z_min),
            ]
        } else {
            [0.0; 2]
        };
        let dpdu = DVec3::new(-self.phi_max * p.y, self.phi_max * p.x, 0.0);
        let dpdv = DVec3::new(0.0, 0.0, self.z_max - self.z_min);
        // n = (x, y, 0) / r changes around the axis only.
        let dn = if detail.normal_derivatives {
            [dpdu / self.radius, DVec3::ZERO]
        } else {
            [DVec3::ZERO; 2]
        };
        Some(self.placement.interaction(
            p,
            DVec3::new(p.x, p.y, 0.0) / self.radius,
            dpdu,
            dpdv,
            dn,
            uv,
            t,
            ray,
        ))
    }

    fn intersect_p(&self, ray: &Ray) -> bool {
        self.hit(ray).is_some()
    }

    fn area(&self) -> f32 {
        self.area
    }

    /// Uniform in area: z and φ uniform.
    fn sample_area(&self, u: [f32; 2]) -> ShapeSample {
        let z = self.z_min + u[0] as f64 * (self.z_max - self.z_min);
        let phi = u[1] as f64 * self.phi_max;
        let n_obj = DVec3::new(phi.cos(), phi.sin(), 0.0);
        let p = DVec3::new(self.radius * n_obj.x, self.radius * n_obj.y, z);
        let (pw, p_error) = self.placement.point_to_world(p);
        let object_area = (self.z_max - self.z_min) * self.radius * self.phi_max;
        ShapeSample {
            p: pw,
            n: self.placement.normal_to_world(n_obj),
            p_error,
            pdf: (1.0 / (object_area * self.placement.area_factor(n_obj))) as f32,
        }
    }
}
