//! pbrt's sphere: radius, z clipping (`zmin`, `zmax`) and a sweep `phimax`.

use std::f64::consts::PI;

use glam::{DVec3, Vec3};

use super::placement::{Placement, world_area};
use super::{Shape, ShapeSample, area_to_solid_angle};
use crate::geometry::{Bounds3, Ray, Transform};
use crate::interaction::{HitDetail, SurfaceInteraction};
use crate::warp::{coordinate_system, uniform_cone_pdf};

/// A (possibly partial) sphere centred on the object-space origin.
#[derive(Clone, Debug)]
pub struct Sphere {
    radius: f64,
    z_min: f64,
    z_max: f64,
    theta_z_min: f64,
    theta_z_max: f64,
    phi_max: f64,
    placement: Placement,
    area: f32,
}

/// The two roots of `a t² + b t + c` in increasing order, computed stably.
#[inline]
pub(crate) fn solve_quadratic(a: f64, b: f64, c: f64) -> Option<(f64, f64)> {
    let disc = b * b - 4.0 * a * c;
    if disc < 0.0 || a == 0.0 {
        return None;
    }
    let root = disc.sqrt();
    let q = if b < 0.0 {
        -0.5 * (b - root)
    } else {
        -0.5 * (b + root)
    };
    let (t0, t1) = if q == 0.0 { (0.0, 0.0) } else { (q / a, c / q) };
    Some(if t0 <= t1 { (t0, t1) } else { (t1, t0) })
}

impl Sphere {
    /// A sphere of `radius`, kept where `z_min ≤ z ≤ z_max` and
    /// `φ ≤ phi_max_degrees` (pbrt clamps these to the sphere).
    pub fn new(
        object_to_world: &Transform,
        reverse_orientation: bool,
        radius: f32,
        z_min: f32,
        z_max: f32,
        phi_max_degrees: f32,
    ) -> Sphere {
        let r = radius as f64;
        let (a, b) = (z_min as f64, z_max as f64);
        let z_min = a.min(b).clamp(-r, r);
        let z_max = a.max(b).clamp(-r, r);
        let phi_max = (phi_max_degrees as f64).clamp(0.0, 360.0).to_radians();
        let placement = Placement::new(object_to_world, reverse_orientation);
        let object_area = phi_max * r * (z_max - z_min);
        let mut s = Sphere {
            radius: r,
            z_min,
            z_max,
            theta_z_min: (z_min / r).clamp(-1.0, 1.0).acos(),
            theta_z_max: (z_max / r).clamp(-1.0, 1.0).acos(),
            phi_max,
            placement,
            area: 0.0,
        };
        s.area = world_area(&s.placement, object_area, |u| s.object_point(u) / r) as f32;
        s
    }

    /// True if this is a whole sphere (no clipping, no sweep limit).
    pub fn is_full(&self) -> bool {
        self.z_min <= -self.radius && self.z_max >= self.radius && self.phi_max >= 2.0 * PI
    }

    /// Object-space point, uniform in area, for `u` in the unit square
    /// (Archimedes: area is uniform in z).
    fn object_point(&self, u: [f32; 2]) -> DVec3 {
        let z = self.z_min + (u[0] as f64) * (self.z_max - self.z_min);
        let phi = (u[1] as f64) * self.phi_max;
        let rr = (self.radius * self.radius - z * z).max(0.0).sqrt();
        DVec3::new(rr * phi.cos(), rr * phi.sin(), z)
    }

    /// Nearest valid hit (object-space point and t). Always inlined into
    /// its two callers (the nearest-hit and the any-hit query).
    #[inline(always)]
    fn hit(&self, ray: &Ray) -> Option<(DVec3, f64)> {
        let (o, d) = self.placement.ray_to_object(ray);
        let a = d.length_squared();
        let b = 2.0 * d.dot(o);
        let c = o.length_squared() - self.radius * self.radius;
        // An origin outside (c > 0) with the ray heading away (b > 0): both
        // roots are negative (product c/a > 0, sum −b/a < 0; so are their
        // rounded quotients below), no hit — as the roots' test concludes,
        // without the square root and divisions (rays leaving the sphere).
        if c > 0.0 && b > 0.0 {
            return None;
        }
        let (t0, t1) = solve_quadratic(a, b, c)?;
        let t_max = ray.t_max as f64;
        for t in [t0, t1] {
            if t <= 0.0 || t >= t_max {
                continue;
            }
            let mut p = o + d * t;
            p *= self.radius / p.length();
            if p.x == 0.0 && p.y == 0.0 {
                p.x = 1e-5 * self.radius;
            }
            if self.inside_clip(p) {
                return Some((p, t));
            }
        }
        None
    }

    #[inline]
    fn inside_clip(&self, p: DVec3) -> bool {
        if (self.z_min > -self.radius && p.z < self.z_min)
            || (self.z_max < self.radius && p.z > self.z_max)
        {
            return false;
        }
        self.phi_max >= 2.0 * PI || phi_of(p) <= self.phi_max
    }

    /// The interaction at the hit `p`, `t`, with the optional parts
    /// `detail` asks for.
    fn interaction(&self, p: DVec3, t: f64, ray: &Ray, detail: HitDetail) -> SurfaceInteraction {
        let cos_theta = (p.z / self.radius).clamp(-1.0, 1.0);
        let dtheta = self.theta_z_max - self.theta_z_min;
        // The angles φ and θ give only (u, v).
        let uv = if detail.uv {
            let u = phi_of(p) / self.phi_max;
            let v = (cos_theta.acos() - self.theta_z_min) / dtheta;
            [u, v]
        } else {
            [0.0; 2]
        };
        let dpdu = DVec3::new(-self.phi_max * p.y, self.phi_max * p.x, 0.0);
        let dpdv = if detail.dpdv || detail.normal_derivatives {
            let z_radius = (p.x * p.x + p.y * p.y).sqrt();
            let (cos_phi, sin_phi) = (p.x / z_radius, p.y / z_radius);
            let sin_theta = (1.0 - cos_theta * cos_theta).max(0.0).sqrt();
            dtheta * DVec3::new(p.z * cos_phi, p.z * sin_phi, -self.radius * sin_theta)
        } else {
            DVec3::ZERO
        };
        // n = p / r: its derivatives are the position's over r.
        let dn = if detail.normal_derivatives {
            [dpdu / self.radius, dpdv / self.radius]
        } else {
            [DVec3::ZERO; 2]
        };
        self.placement
            .interaction(p, p / self.radius, dpdu, dpdv, dn, uv, t, ray)
    }

    /// World centre and radius if the sphere is whole and uniformly scaled.
    fn world_sphere(&self) -> Option<(Vec3, f32)> {
        if !self.is_full() {
            return None;
        }
        let s = self.placement.uniform_scale()?;
        Some((self.placement.origin().as_vec3(), (self.radius * s) as f32))
    }
}

#[inline]
fn phi_of(p: DVec3) -> f64 {
    let phi = p.y.atan2(p.x);
    if phi < 0.0 { phi + 2.0 * PI } else { phi }
}

impl Shape for Sphere {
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
        Some(self.interaction(p, t, ray, detail))
    }

    fn intersect_p(&self, ray: &Ray) -> bool {
        self.hit(ray).is_some()
    }

    fn area(&self) -> f32 {
        self.area
    }

    fn sample_area(&self, u: [f32; 2]) -> ShapeSample {
        let p = self.object_point(u);
        let n_obj = p / self.radius;
        let (pw, p_error) = self.placement.point_to_world(p);
        let object_area = self.phi_max * self.radius * (self.z_max - self.z_min);
        ShapeSample {
            p: pw,
            n: self.placement.normal_to_world(n_obj),
            p_error,
            pdf: (1.0 / (object_area * self.placement.area_factor(n_obj))) as f32,
        }
    }

    /// Uniform sampling of the cone of directions subtended by a whole,
    /// uniformly scaled sphere when `p` is outside it; area sampling otherwise.
    fn sample_toward(&self, p: Vec3, u: [f32; 2]) -> Option<ShapeSample> {
        let Some((c, r)) = self.world_sphere() else {
            let mut s = self.sample_area(u);
            s.pdf = area_to_solid_angle(s.pdf, p, s.p, s.n)?;
            return Some(s);
        };
        let to_c = c - p;
        let dc2 = to_c.length_squared() as f64;
        let r64 = r as f64;
        if dc2 <= r64 * r64 * (1.0 + 1e-5) {
            let mut s = self.sample_area(u);
            s.pdf = area_to_solid_angle(s.pdf, p, s.p, s.n)?;
            return Some(s);
        }
        let dc = dc2.sqrt();
        let wc = (to_c.as_dvec3() / dc).as_vec3();
        let (wx, wy) = coordinate_system(wc);
        let sin2_max = r64 * r64 / dc2;
        let cos_max = (1.0 - sin2_max).max(0.0).sqrt();
        let cos_theta = (1.0 - u[0] as f64) + u[0] as f64 * cos_max;
        let sin2 = (1.0 - cos_theta * cos_theta).max(0.0);
        // Distance to the near intersection along the sampled direction, then
        // the angle at the centre between -wc and the hit point.
        let ds = dc * cos_theta - (r64 * r64 - dc2 * sin2).max(0.0).sqrt();
        let cos_alpha = ((dc2 + r64 * r64 - ds * ds) / (2.0 * dc * r64)).clamp(-1.0, 1.0);
        let sin_alpha = (1.0 - cos_alpha * cos_alpha).max(0.0).sqrt();
        let phi = u[1] as f64 * 2.0 * PI;
        let n_world_out = (-wx * (sin_alpha * phi.cos()) as f32)
            + (-wy * (sin_alpha * phi.sin()) as f32)
            + (-wc * cos_alpha as f32);
        let n_world_out = n_world_out.normalize();
        // Point and error bound through the object-space sphere.
        let p_obj = self.placement.point_to_object(c + n_world_out * r);
        let p_obj = p_obj * (self.radius / p_obj.length());
        let (pw, p_error) = self.placement.point_to_world(p_obj);
        let n = self.placement.normal_to_world(p_obj / self.radius);
        Some(ShapeSample {
            p: pw,
            n,
            p_error,
            pdf: uniform_cone_pdf(cos_max as f32),
        })
    }

    fn pdf_toward(&self, p: Vec3, wi: Vec3) -> f32 {
        let Some((c, r)) = self.world_sphere() else {
            return super::pdf_toward_by_area(self, p, wi);
        };
        let dc2 = (c - p).length_squared() as f64;
        let r64 = r as f64;
        if dc2 <= r64 * r64 * (1.0 + 1e-5) {
            return super::pdf_toward_by_area(self, p, wi);
        }
        // The cone density applies to directions that hit the sphere.
        let d = wi.normalize_or_zero().as_dvec3();
        let to_c = (c - p).as_dvec3();
        let along = to_c.dot(d);
        let perp2 = (to_c - d * along).length_squared();
        if along <= 0.0 || perp2 > r64 * r64 {
            return 0.0;
        }
        let cos_max = (1.0 - r64 * r64 / dc2).max(0.0).sqrt();
        uniform_cone_pdf(cos_max as f32)
    }
}
