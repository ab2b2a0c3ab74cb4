//! Shapes: the quadrics (sphere, disk, cylinder), triangle meshes and the
//! mesh sources (`plymesh`, `objmesh`, `loopsubdiv`, `nurbs`), built from a
//! [`ShapeDesc`](crate::scene_desc::ShapeDesc) by [`create_shape`].

mod cylinder;
mod disk;
mod factory;
pub(crate) mod placement;
mod sphere;
mod triangle;

use std::sync::Arc;

use glam::Vec3;

use crate::geometry::{Bounds3, Ray};
use crate::interaction::{HitDetail, SurfaceInteraction};

pub use cylinder::Cylinder;
pub use disk::Disk;
pub use factory::{create_shape, loop_subdivision_of, shape_infos};
pub use sphere::Sphere;
pub(crate) use triangle::cyclic;
pub use triangle::{PreparedTriangle, TriRay, Triangle, TriangleMesh, intersect_triangle};

/// A point sampled on a shape.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShapeSample {
    /// The point (world space).
    pub p: Vec3,
    /// The surface normal there (oriented as the shape's `n`).
    pub n: Vec3,
    /// Error bound of `p` (for spawning shadow rays to it).
    pub p_error: Vec3,
    /// Density: per unit area from [`Shape::sample_area`], per unit solid
    /// angle from [`Shape::sample_toward`].
    pub pdf: f32,
}

/// A geometric shape in world space.
pub trait Shape: Send + Sync {
    /// World-space bounds.
    fn bounds(&self) -> Bounds3;
    /// The nearest hit with `0 < t < ray.t_max`.
    fn intersect(&self, ray: &Ray) -> Option<SurfaceInteraction>;
    /// [`Shape::intersect`] with only the optional parts `detail` asks for
    /// (the others zero); every other field the same.
    fn intersect_with(&self, ray: &Ray, detail: HitDetail) -> Option<SurfaceInteraction> {
        let _ = detail;
        self.intersect(ray)
    }
    /// True if the ray hits the shape at some `0 < t < ray.t_max`.
    fn intersect_p(&self, ray: &Ray) -> bool;
    /// World-space surface area.
    fn area(&self) -> f32;
    /// A point on the surface, density per unit area.
    fn sample_area(&self, u: [f32; 2]) -> ShapeSample;

    /// A point on the shape as seen from `p`, density per unit solid angle
    /// at `p`. The default converts [`Shape::sample_area`]'s density.
    fn sample_toward(&self, p: Vec3, u: [f32; 2]) -> Option<ShapeSample> {
        let mut s = self.sample_area(u);
        s.pdf = area_to_solid_angle(s.pdf, p, s.p, s.n)?;
        Some(s)
    }

    /// Solid-angle density of [`Shape::sample_toward`] for direction `wi`
    /// from `p` (0 if the ray `p + t wi` misses the shape).
    fn pdf_toward(&self, p: Vec3, wi: Vec3) -> f32 {
        pdf_toward_by_area(self, p, wi)
    }

    /// The shape as a mesh [`Triangle`], if it is one (for code that
    /// samples triangles itself, such as the lane path tracer).
    fn as_triangle(&self) -> Option<&Triangle> {
        None
    }
}

/// Converts an area density at `q` (normal `n`) to a solid-angle density as
/// seen from `p`; `None` if `q` is at `p` or seen edge-on.
#[inline]
pub fn area_to_solid_angle(pdf_area: f32, p: Vec3, q: Vec3, n: Vec3) -> Option<f32> {
    let d = q - p;
    let dist2 = d.length_squared();
    if dist2 == 0.0 {
        return None;
    }
    let cos = n.dot(d).abs() / dist2.sqrt();
    if cos == 0.0 {
        return None;
    }
    let pdf = pdf_area * dist2 / cos;
    pdf.is_finite().then_some(pdf)
}

/// The solid-angle density of area sampling, found by tracing `p + t wi`
/// against the shape (the area density is `1/area`).
pub fn pdf_toward_by_area<S: Shape + ?Sized>(shape: &S, p: Vec3, wi: Vec3) -> f32 {
    let ray = Ray::new(p, wi);
    let Some(hit) = shape.intersect(&ray) else {
        return 0.0;
    };
    area_to_solid_angle(1.0 / shape.area(), p, hit.p, hit.n).unwrap_or(0.0)
}

/// What [`create_shape`] returns: a triangle mesh (one BVH primitive per
/// triangle) or a single shape.
#[derive(Clone)]
pub enum BuiltShape {
    /// A triangle mesh.
    Mesh(Arc<TriangleMesh>),
    /// Any other shape (one BVH primitive).
    Single(Arc<dyn Shape>),
}

impl std::fmt::Debug for BuiltShape {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            BuiltShape::Mesh(m) => write!(f, "Mesh({} triangles)", m.triangle_count()),
            BuiltShape::Single(s) => write!(f, "Single({:?})", s.bounds()),
        }
    }
}

impl BuiltShape {
    /// Triangles of a mesh, 1 otherwise.
    pub fn part_count(&self) -> usize {
        match self {
            BuiltShape::Mesh(m) => m.triangle_count(),
            BuiltShape::Single(_) => 1,
        }
    }

    /// Part `i` as a shape: a mesh's triangle `i` (for area lights), or the
    /// single shape itself.
    ///
    /// # Panics
    /// If `i >= self.part_count()`.
    pub fn part(&self, i: usize) -> Arc<dyn Shape> {
        match self {
            BuiltShape::Mesh(m) => {
                assert!(i < m.triangle_count(), "triangle {i} out of range");
                Arc::new(Triangle::new(m.clone(), i as u32))
            }
            BuiltShape::Single(s) => s.clone(),
        }
    }

    /// World-space bounds.
    pub fn bounds(&self) -> Bounds3 {
        match self {
            BuiltShape::Mesh(m) => m.bounds(),
            BuiltShape::Single(s) => s.bounds(),
        }
    }

    /// Total world-space area.
    pub fn area(&self) -> f32 {
        match self {
            BuiltShape::Mesh(m) => (0..m.triangle_count())
                .map(|i| m.triangle_area(i as u32) as f64)
                .sum::<f64>() as f32,
            BuiltShape::Single(s) => s.area(),
        }
    }
}
