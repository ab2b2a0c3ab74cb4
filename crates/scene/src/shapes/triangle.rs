//! Triangle meshes in world space, the watertight ray–triangle test, and
//! single triangles as [`Shape`]s (for area lights).

use std::sync::Arc;

use glam::{Vec3, Vec3A, Vec4};

use super::{Shape, ShapeSample};
use crate::fp::gamma;
use crate::geometry::{Bounds3, Ray, Transform};
use crate::interaction::SurfaceInteraction;
use crate::mesh::{MeshData, MeshError};
use crate::warp::{coordinate_system, uniform_sample_triangle};

/// A triangle mesh with its vertices transformed to world space.
#[derive(Clone, Debug)]
pub struct TriangleMesh {
    positions: Vec<Vec3>,
    normals: Option<Vec<Vec3>>,
    tangents: Option<Vec<Vec3>>,
    uvs: Option<Vec<[f32; 2]>>,
    indices: Vec<u32>,
    /// ReverseOrientation XOR the transform swaps handedness.
    flip: bool,
    bounds: Bounds3,
}

impl TriangleMesh {
    /// Validates `data` and transforms it to world space.
    pub fn new(
        data: MeshData,
        object_to_world: &Transform,
        reverse_orientation: bool,
    ) -> Result<TriangleMesh, MeshError> {
        data.validate()?;
        let MeshData {
            mut positions,
            mut normals,
            mut tangents,
            uvs,
            indices,
        } = data;
        if !object_to_world.is_identity() {
            for p in &mut positions {
                *p = object_to_world.point(*p);
            }
            if let Some(ns) = normals.as_mut() {
                for n in ns {
                    *n = object_to_world.normal(*n);
                }
            }
            if let Some(ss) = tangents.as_mut() {
                for s in ss {
                    *s = object_to_world.vector(*s);
                }
            }
        }
        if let Some(i) = positions.iter().position(|p| !p.is_finite()) {
            return Err(MeshError::Invalid(format!(
                "vertex {i} is not finite after the transform"
            )));
        }
        let bounds = indices
            .iter()
            .fold(Bounds3::EMPTY, |b, &i| b.union_point(positions[i as usize]));
        Ok(TriangleMesh {
            positions,
            normals,
            tangents,
            uvs,
            indices,
            flip: reverse_orientation ^ object_to_world.swaps_handedness(),
            bounds,
        })
    }

    /// Number of triangles.
    pub fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }

    /// Bytes of the mesh: the struct and the data of its arrays (lengths,
    /// not capacities).
    pub fn memory_bytes(&self) -> usize {
        use std::mem::size_of;
        let opt = |v: &Option<Vec<Vec3>>| v.as_ref().map_or(0, |v| v.len() * size_of::<Vec3>());
        size_of::<Self>()
            + self.positions.len() * size_of::<Vec3>()
            + opt(&self.normals)
            + opt(&self.tangents)
            + self
                .uvs
                .as_ref()
                .map_or(0, |v| v.len() * size_of::<[f32; 2]>())
            + self.indices.len() * size_of::<u32>()
    }

    /// World-space vertex positions.
    pub fn positions(&self) -> &[Vec3] {
        &self.positions
    }

    /// World-space per-vertex normals, if given.
    pub fn normals(&self) -> Option<&[Vec3]> {
        self.normals.as_deref()
    }

    /// Per-vertex (u, v), if given.
    pub fn uvs(&self) -> Option<&[[f32; 2]]> {
        self.uvs.as_deref()
    }

    /// Three indices per triangle.
    pub fn indices(&self) -> &[u32] {
        &self.indices
    }

    /// True if normals are flipped (ReverseOrientation XOR handedness swap);
    /// only used when the mesh has no per-vertex normals.
    pub fn reverse_orientation(&self) -> bool {
        self.flip
    }

    /// Bounds of all triangles.
    pub fn bounds(&self) -> Bounds3 {
        self.bounds
    }

    /// The vertex indices of triangle `i`.
    #[inline]
    pub fn triangle_indices(&self, i: u32) -> [usize; 3] {
        let b = 3 * i as usize;
        [
            self.indices[b] as usize,
            self.indices[b + 1] as usize,
            self.indices[b + 2] as usize,
        ]
    }

    /// The world-space vertices of triangle `i`.
    #[inline]
    pub fn triangle_vertices(&self, i: u32) -> [Vec3; 3] {
        let [a, b, c] = self.triangle_indices(i);
        [self.positions[a], self.positions[b], self.positions[c]]
    }

    /// Area of triangle `i`.
    pub fn triangle_area(&self, i: u32) -> f32 {
        let [p0, p1, p2] = self.triangle_vertices(i);
        0.5 * (p1 - p0).cross(p2 - p0).length()
    }

    fn vertex_uvs(&self, v: [usize; 3]) -> [[f32; 2]; 3] {
        match &self.uvs {
            Some(uv) => [uv[v[0]], uv[v[1]], uv[v[2]]],
            None => [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]],
        }
    }

    /// The shading normal interpolated at barycentrics `b` of the triangle
    /// with vertex indices `v`, not normalised (`None` without normals).
    #[inline]
    fn interpolated_normal(&self, v: [usize; 3], b: [f32; 3]) -> Option<Vec3> {
        let ns = self.normals.as_ref()?;
        // In SIMD lanes: the same operations per component as `Vec3`'s.
        let n = v.map(|i| Vec3A::from(ns[i]));
        Some((n[0] * b[0] + n[1] * b[1] + n[2] * b[2]).into())
    }

    /// The unit geometric normal `n` of the triangle with vertex indices `v`
    /// oriented by pbrt-v3's rule (towards the interpolated shading normal
    /// if the mesh has normals, else flipped by the reverse/handedness
    /// rule), and the unit shading normal at barycentrics `b`.
    #[inline]
    fn orient(&self, n: Vec3, v: [usize; 3], b: [f32; 3]) -> (Vec3, Option<Vec3>) {
        let s = self.interpolated_normal(v, b).map(Vec3::normalize_or_zero);
        self.orient_unit(n, s)
    }

    /// [`TriangleMesh::orient`] given the normalised shading normal `s`
    /// (zero if it could not be normalised; `None` without normals).
    #[inline(always)]
    fn orient_unit(&self, mut n: Vec3, s: Option<Vec3>) -> (Vec3, Option<Vec3>) {
        match s {
            Some(s) if s != Vec3::ZERO => {
                if n.dot(s) < 0.0 {
                    n = -n;
                }
                (n, Some(s))
            }
            _ => {
                if self.flip {
                    n = -n;
                }
                (n, None)
            }
        }
    }

    /// The full surface interaction of triangle `i` hit by `ray` at `t`
    /// with barycentrics `b` (from [`intersect_triangle`]).
    pub fn interaction(&self, i: u32, ray: &Ray, t: f32, b: [f32; 3]) -> SurfaceInteraction {
        self.interaction_with(i, ray, t, b, true)
    }

    /// [`TriangleMesh::interaction`], with the shading normal's derivatives
    /// `dndu`, `dndv` (which only bump mapping reads) left zero unless
    /// `normal_derivatives`; every other field is the same.
    #[inline(always)]
    pub fn interaction_with(
        &self,
        i: u32,
        ray: &Ray,
        t: f32,
        b: [f32; 3],
        normal_derivatives: bool,
    ) -> SurfaceInteraction {
        let v = self.triangle_indices(i);
        let p = [
            self.positions[v[0]],
            self.positions[v[1]],
            self.positions[v[2]],
        ];
        let uv = self.vertex_uvs(v);
        // In SIMD lanes (`Vec3A`): the same operations per component as
        // `Vec3`'s, so the same bits.
        let pa = p.map(Vec3A::from);
        // Partial derivatives from the uv parameterisation.
        let duv02 = [uv[0][0] - uv[2][0], uv[0][1] - uv[2][1]];
        let duv12 = [uv[1][0] - uv[2][0], uv[1][1] - uv[2][1]];
        let dp02 = pa[0] - pa[2];
        let dp12 = pa[1] - pa[2];
        let det = duv02[0] * duv12[1] - duv02[1] * duv12[0];
        let mut dpdu = Vec3A::ZERO;
        let mut dpdv = Vec3A::ZERO;
        let mut ok = det.abs() >= 1e-8;
        if ok {
            let inv = 1.0 / det;
            dpdu = (dp02 * duv12[1] - dp12 * duv02[1]) * inv;
            dpdv = (dp12 * duv02[0] - dp02 * duv12[0]) * inv;
            ok = dpdu.cross(dpdv).length_squared() > 0.0 && dpdu.is_finite() && dpdv.is_finite();
        }
        let (dpdu, dpdv) = if ok {
            (Vec3::from(dpdu), Vec3::from(dpdv))
        } else {
            let ng = (p[2] - p[0]).cross(p[1] - p[0]).normalize_or_zero();
            coordinate_system(if ng == Vec3::ZERO { Vec3::Z } else { ng })
        };
        let (p_hit, abs_sum) = barycentric_point(p, b);
        let p_error = abs_sum * gamma(7);
        let uv_hit = [
            b[0] * uv[0][0] + b[1] * uv[1][0] + b[2] * uv[2][0],
            b[0] * uv[0][1] + b[1] * uv[1][1] + b[2] * uv[2][1],
        ];
        // The geometric normal, the shading normal and `wo` normalised
        // together (one square root and one division for the three).
        let raw_ns = self.interpolated_normal(v, b);
        let [ng, s, wo] =
            normalize3_or_zero([geometric_cross(p), raw_ns.unwrap_or(Vec3::ZERO), -ray.d]);
        let (n, ns) = self.orient_unit(ng, raw_ns.map(|_| s));
        let shading_n = ns.unwrap_or(n);
        let (dndu, dndv) = match (&self.normals, ns) {
            (Some(nv), Some(s)) if normal_derivatives && det.abs() >= 1e-8 => {
                // ∂N/∂u, ∂N/∂v of the interpolated normal N = Σ bᵢ nᵢ by
                // the same solve as ∂p/∂u, ∂p/∂v; then of N/|N|.
                let (n0, n1, n2) = (nv[v[0]], nv[v[1]], nv[v[2]]);
                let raw = n0 * b[0] + n1 * b[1] + n2 * b[2];
                let inv = 1.0 / det;
                let (dn02, dn12) = (n0 - n2, n1 - n2);
                let dndu = (dn02 * duv12[1] - dn12 * duv02[1]) * inv;
                let dndv = (dn12 * duv02[0] - dn02 * duv12[0]) * inv;
                let unit = |d: Vec3| (d - s * s.dot(d)) / raw.length();
                let (du, dv) = (unit(dndu), unit(dndv));
                if du.is_finite() && dv.is_finite() {
                    (du, dv)
                } else {
                    (Vec3::ZERO, Vec3::ZERO)
                }
            }
            _ => (Vec3::ZERO, Vec3::ZERO),
        };
        let shading_dpdu = match &self.tangents {
            Some(ss) => {
                let s = ss[v[0]] * b[0] + ss[v[1]] * b[1] + ss[v[2]] * b[2];
                if s.length_squared() > 0.0 { s } else { dpdu }
            }
            None => dpdu,
        };
        SurfaceInteraction {
            p: p_hit,
            p_error,
            t,
            time: ray.time,
            wo,
            n,
            shading_n,
            uv: uv_hit,
            dpdu,
            dpdv,
            shading_dpdu,
            dndu,
            dndv,
            shape_id: 0,
            sub_index: i,
        }
    }

    /// A point uniform in area on triangle `i`.
    pub fn sample_triangle(&self, i: u32, u: [f32; 2]) -> ShapeSample {
        self.sample_prepared(&self.prepare_triangle(i), u)
    }

    /// What sampling triangle `i` needs that does not depend on the sample
    /// (vertices, unit geometric normal, area), for a [`Triangle`] to keep.
    pub fn prepare_triangle(&self, i: u32) -> PreparedTriangle {
        let v = self.triangle_indices(i);
        let p = [
            self.positions[v[0]],
            self.positions[v[1]],
            self.positions[v[2]],
        ];
        let n = geometric_normal(p);
        PreparedTriangle {
            v,
            p,
            n,
            area: self.triangle_area(i),
            oriented: self.fixed_orientation(n, v),
        }
    }

    /// The oriented geometric normal of a triangle with unit normal `n` and
    /// vertex indices `v` when provably the same at every point: without
    /// vertex normals (the flip rule alone decides), or with three equal
    /// vertex normals `m` of length in [0.5, 2] that are not nearly
    /// perpendicular to `n` (|n·m̂| > 10⁻³). Then the interpolated normal
    /// Σ bᵢ m (bᵢ ≥ 0, Σ bᵢ ≈ 1, terms of one sign per component) is `m`
    /// scaled by a positive factor and perturbed by a few ulps, so its unit
    /// vector is m̂ within ~10⁻⁶ and the sign of `n·s` that
    /// [`TriangleMesh::orient`] tests cannot differ from that of `n·m̂`.
    fn fixed_orientation(&self, n: Vec3, v: [usize; 3]) -> Option<Vec3> {
        if n == Vec3::ZERO {
            return None;
        }
        let Some(ns) = &self.normals else {
            return Some(if self.flip { -n } else { n });
        };
        let m = ns[v[0]];
        let len = m.length();
        if ns[v[1]] != m || ns[v[2]] != m || !(0.5..=2.0).contains(&len) {
            return None;
        }
        let c = n.dot(m / len);
        if c.abs() <= 1e-3 {
            return None;
        }
        Some(if c < 0.0 { -n } else { n })
    }

    /// [`TriangleMesh::sample_triangle`] of a prepared triangle (the same
    /// values bit for bit: the prepared ones are computed the same way).
    #[inline]
    pub fn sample_prepared(&self, t: &PreparedTriangle, u: [f32; 2]) -> ShapeSample {
        let p = t.p;
        let [b0, b1] = uniform_sample_triangle(u);
        let b = [b0, b1, (1.0 - b0 - b1).max(0.0)];
        let (pt, abs_sum) = barycentric_point(p, b);
        let n = match t.oriented {
            Some(n) => n,
            None => self.orient(t.n, t.v, b).0,
        };
        ShapeSample {
            p: pt,
            n,
            p_error: abs_sum * gamma(6),
            pdf: 1.0 / t.area,
        }
    }
}

/// The point of barycentrics `b` on the triangle `p`, Σ bᵢ pᵢ, and the sum
/// of the terms' magnitudes Σ |bᵢ pᵢ| that bounds its rounding error, in
/// SIMD lanes (the same operations per component as on `Vec3`).
#[inline(always)]
fn barycentric_point(p: [Vec3; 3], b: [f32; 3]) -> (Vec3, Vec3) {
    let t = [0, 1, 2].map(|i| Vec3A::from(p[i]) * b[i]);
    (
        (t[0] + t[1] + t[2]).into(),
        (t[0].abs() + t[1].abs() + t[2].abs()).into(),
    )
}

/// The unit geometric normal of a triangle (zero if degenerate), before
/// orientation.
#[inline]
fn geometric_normal(p: [Vec3; 3]) -> Vec3 {
    geometric_cross(p).normalize_or_zero()
}

/// The triangle's edge cross product, normal to it (not normalised).
#[inline(always)]
fn geometric_cross(p: [Vec3; 3]) -> Vec3 {
    // In SIMD lanes: the same products and differences per component as
    // `Vec3::cross`.
    let p = p.map(Vec3A::from);
    (p[0] - p[2]).cross(p[1] - p[2]).into()
}

/// `normalize_or_zero` of three vectors with one SIMD square root (the
/// compiler makes one `sqrtps` of the four lanes) and one SIMD division: the
/// same bits as three calls (square roots and quotients are correctly rounded
/// lane by lane), a third of the divider's work.
#[inline(always)]
fn normalize3_or_zero(v: [Vec3; 3]) -> [Vec3; 3] {
    let squares = Vec4::new(v[0].dot(v[0]), v[1].dot(v[1]), v[2].dot(v[2]), 1.0);
    let roots = Vec4::from_array(squares.to_array().map(f32::sqrt));
    let rcp4 = Vec4::ONE / roots;
    // Per lane: finite and positive (a NaN fails both comparisons).
    let usable = (rcp4.cmplt(Vec4::INFINITY) & rcp4.cmpgt(Vec4::ZERO)).bitmask();
    let rcp = rcp4.to_array();
    std::array::from_fn(|i| {
        if usable >> i & 1 == 1 {
            v[i] * rcp[i]
        } else {
            Vec3::ZERO
        }
    })
}

/// A mesh triangle's sample-independent data: vertex indices, world
/// vertices, unit geometric normal (unoriented), area, and the oriented
/// normal where it does not depend on the point.
#[derive(Clone, Copy, Debug)]
pub struct PreparedTriangle {
    v: [usize; 3],
    p: [Vec3; 3],
    n: Vec3,
    area: f32,
    oriented: Option<Vec3>,
}

/// A ray prepared for the watertight ray–triangle test (Woop, Benthin and
/// Wald 2013): the axis permutation that makes z the dominant direction and
/// the shear that maps the ray to +z.
#[derive(Clone, Copy, Debug)]
pub struct TriRay {
    o: Vec3,
    k: [usize; 3],
    shear: Vec3,
}

impl TriRay {
    /// Prepares `ray` (its direction must be non-zero).
    #[inline]
    pub fn new(ray: &Ray) -> TriRay {
        let a = ray.d.abs();
        // The dominant axis (x if it beats both, else y if it beats z, else
        // z) and the cyclic order after it, chosen without branches: the
        // axis is a different one for each bounce ray.
        let x_max = a.x > a.y && a.x > a.z;
        let y_max = !x_max && a.y > a.z;
        let kz = 2 - y_max as usize - 2 * x_max as usize;
        let kx = [1, 2, 0][kz];
        let ky = [2, 0, 1][kz];
        let d = cyclic(ray.d, kz);
        TriRay {
            o: ray.o,
            k: [kx, ky, kz],
            shear: Vec3::new(-d.x / d.z, -d.y / d.z, 1.0 / d.z),
        }
    }

    /// The ray's origin.
    pub fn origin(&self) -> Vec3 {
        self.o
    }

    /// The axes (kx, ky, kz) that the test maps to x, y and z: z the
    /// direction's dominant axis, then the cyclic order.
    pub fn axes(&self) -> [usize; 3] {
        self.k
    }

    /// The shear (sx, sy, sz): x += sx·z, y += sy·z, z *= sz maps the ray
    /// to the +z axis.
    pub fn shear(&self) -> Vec3 {
        self.shear
    }
}

/// `v`'s components in the cyclic order (kx, ky, kz) = (kz+1, kz+2, kz)
/// mod 3 of [`TriRay::axes`]: a branch on `kz`, which is the same for every
/// triangle of a ray, rather than indexing by a run-time axis.
#[inline(always)]
pub(crate) fn cyclic(v: Vec3, kz: usize) -> Vec3 {
    match kz {
        0 => Vec3::new(v.y, v.z, v.x),
        1 => Vec3::new(v.z, v.x, v.y),
        _ => v,
    }
}

/// Watertight ray–triangle intersection: `Some((t, [b0, b1, b2]))` for a hit
/// with a conservatively positive `t < t_max` (the `t` error bound of
/// pbrt-v3 §3.9.6 keeps spawned rays from re-hitting their own triangle).
#[inline(always)]
pub fn intersect_triangle(r: &TriRay, t_max: f32, p: &[Vec3; 3]) -> Option<(f32, [f32; 3])> {
    let kz = r.k[2];
    let perm = |v: Vec3| cyclic(v - r.o, kz);
    let mut p0 = perm(p[0]);
    let mut p1 = perm(p[1]);
    let mut p2 = perm(p[2]);
    let s = r.shear;
    p0.x += s.x * p0.z;
    p0.y += s.y * p0.z;
    p1.x += s.x * p1.z;
    p1.y += s.y * p1.z;
    p2.x += s.x * p2.z;
    p2.y += s.y * p2.z;
    let mut e0 = p1.x * p2.y - p1.y * p2.x;
    let mut e1 = p2.x * p0.y - p2.y * p0.x;
    let mut e2 = p0.x * p1.y - p0.y * p1.x;
    if e0 == 0.0 || e1 == 0.0 || e2 == 0.0 {
        // Edge exactly through the ray: decide in double precision.
        e0 = (p1.x as f64 * p2.y as f64 - p1.y as f64 * p2.x as f64) as f32;
        e1 = (p2.x as f64 * p0.y as f64 - p2.y as f64 * p0.x as f64) as f32;
        e2 = (p0.x as f64 * p1.y as f64 - p0.y as f64 * p1.x as f64) as f32;
    }
    if (e0 < 0.0 || e1 < 0.0 || e2 < 0.0) && (e0 > 0.0 || e1 > 0.0 || e2 > 0.0) {
        return None;
    }
    let det = e0 + e1 + e2;
    if det == 0.0 {
        return None;
    }
    p0.z *= s.z;
    p1.z *= s.z;
    p2.z *= s.z;
    let t_scaled = e0 * p0.z + e1 * p1.z + e2 * p2.z;
    if det < 0.0 && (t_scaled >= 0.0 || t_scaled < t_max * det) {
        return None;
    }
    if det > 0.0 && (t_scaled <= 0.0 || t_scaled > t_max * det) {
        return None;
    }
    let inv_det = 1.0 / det;
    let t = t_scaled * inv_det;
    // Conservative lower bound on t (error analysis of pbrt-v3 §3.9.6).
    let max_zt = p0.z.abs().max(p1.z.abs()).max(p2.z.abs());
    let delta_z = gamma(3) * max_zt;
    let max_xt = p0.x.abs().max(p1.x.abs()).max(p2.x.abs());
    let max_yt = p0.y.abs().max(p1.y.abs()).max(p2.y.abs());
    let delta_x = gamma(5) * (max_xt + max_zt);
    let delta_y = gamma(5) * (max_yt + max_zt);
    let delta_e = 2.0 * (gamma(2) * max_xt * max_yt + delta_y * max_xt + delta_x * max_yt);
    let max_e = e0.abs().max(e1.abs()).max(e2.abs());
    let delta_t =
        3.0 * (gamma(3) * max_e * max_zt + delta_e * max_zt + delta_z * max_e) * inv_det.abs();
    if t <= delta_t || t >= t_max {
        return None;
    }
    Some((t, [e0 * inv_det, e1 * inv_det, e2 * inv_det]))
}

/// One triangle of a mesh as a [`Shape`] (what area lights on meshes use),
/// with its sampling data prepared once.
#[derive(Clone, Debug)]
pub struct Triangle {
    mesh: Arc<TriangleMesh>,
    index: u32,
    prepared: PreparedTriangle,
}

impl Triangle {
    /// Triangle `index` of `mesh`.
    pub fn new(mesh: Arc<TriangleMesh>, index: u32) -> Triangle {
        let prepared = mesh.prepare_triangle(index);
        Triangle {
            mesh,
            index,
            prepared,
        }
    }

    /// Its index in the mesh.
    pub fn index(&self) -> u32 {
        self.index
    }

    /// What [`Shape::sample_area`] uses when the triangle's orientation is
    /// the same at every point: the vertices, the oriented unit normal and
    /// the area; `None` if the normal must be found per sample point.
    pub fn fixed_sampling_data(&self) -> Option<([Vec3; 3], Vec3, f32)> {
        let t = &self.prepared;
        t.oriented.map(|n| (t.p, n, t.area))
    }
}

impl Shape for Triangle {
    fn as_triangle(&self) -> Option<&Triangle> {
        Some(self)
    }

    fn bounds(&self) -> Bounds3 {
        let [a, b, c] = self.prepared.p;
        Bounds3::from_point(a).union_point(b).union_point(c)
    }

    fn intersect(&self, ray: &Ray) -> Option<SurfaceInteraction> {
        let (t, b) = intersect_triangle(&TriRay::new(ray), ray.t_max, &self.prepared.p)?;
        Some(self.mesh.interaction(self.index, ray, t, b))
    }

    fn intersect_p(&self, ray: &Ray) -> bool {
        intersect_triangle(&TriRay::new(ray), ray.t_max, &self.prepared.p).is_some()
    }

    fn area(&self) -> f32 {
        self.prepared.area
    }

    fn sample_area(&self, u: [f32; 2]) -> ShapeSample {
        self.mesh.sample_prepared(&self.prepared, u)
    }

    /// [`pdf_toward_by_area`](super::pdf_toward_by_area) without building
    /// the hit's surface interaction: only the hit point and the normal's
    /// line matter (the density uses |cos|, the same for either
    /// orientation), computed as [`TriangleMesh::interaction`] does.
    fn pdf_toward(&self, p: Vec3, wi: Vec3) -> f32 {
        let ray = Ray::new(p, wi);
        let v = &self.prepared.p;
        let Some((_, b)) = intersect_triangle(&TriRay::new(&ray), ray.t_max, v) else {
            return 0.0;
        };
        let q = barycentric_point(*v, b).0;
        super::area_to_solid_angle(1.0 / self.prepared.area, p, q, self.prepared.n).unwrap_or(0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The permutation by one branch is the ray's axis order: component
    /// `i` of `cyclic(v, kz)` is `v[axes()[i]]`, for each dominant axis.
    #[test]
    fn cyclic_order_is_the_rays_axis_order() {
        let v = Vec3::new(1.0, 2.0, 3.0);
        for (d, kz) in [
            (Vec3::X, 0),
            (Vec3::NEG_Y, 1),
            (Vec3::new(0.1, 0.2, -0.9), 2),
        ] {
            let r = TriRay::new(&Ray::new(Vec3::ZERO, d));
            let k = r.axes();
            assert_eq!(k[2], kz);
            assert_eq!(cyclic(v, kz), Vec3::new(v[k[0]], v[k[1]], v[k[2]]), "{d:?}");
            assert_eq!(r.shear().z, 1.0 / d[kz]);
        }
    }

    /// Uniform values in [-1, 1) from a xorshift64 stream started at `state`.
    fn signed_uniforms(mut state: u64) -> impl FnMut() -> f32 {
        move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 40) as f32 / (1u64 << 24) as f32 * 2.0 - 1.0
        }
    }

    /// A vector's bits, for comparisons that tell -0 from 0 and NaN from NaN.
    fn bits(v: Vec3) -> [u32; 3] {
        v.to_array().map(f32::to_bits)
    }

    #[test]
    fn three_normalisations_at_once_give_glams_bits() {
        // Random directions over many magnitudes, and the edge cases: zero,
        // underflowing and overflowing squares, infinities and NaN.
        let mut next = signed_uniforms(0x2545_f491_4f6c_dd1d);
        let mut cases: Vec<Vec3> = (0..30_000)
            .map(|i| {
                let scale = 10f32.powi(i % 90 - 45);
                Vec3::new(next(), next(), next()) * scale
            })
            .collect();
        cases.extend([
            Vec3::ZERO,
            Vec3::new(1e-30, 0.0, 0.0),
            Vec3::new(3e38, 3e38, 0.0),
            Vec3::new(f32::INFINITY, 0.0, 0.0),
            Vec3::new(f32::NAN, 1.0, 0.0),
            Vec3::new(-0.0, 0.0, -1.0),
        ]);
        for w in cases.chunks_exact(3) {
            let got = normalize3_or_zero([w[0], w[1], w[2]]);
            for (g, v) in got.iter().zip(w) {
                assert_eq!(bits(*g), bits(v.normalize_or_zero()), "{v:?}");
            }
        }
    }

    /// The interaction's arithmetic in SIMD lanes (`Vec3A`) gives what the
    /// same expressions on `Vec3` give, bit for bit: the edge cross product,
    /// the interpolated normal, and the barycentric point with its error
    /// sum (hit points and light samples), over many magnitudes and with
    /// signed zeros, infinities and NaN among the inputs.
    #[test]
    fn simd_lane_arithmetic_gives_vec3s_bits() {
        let mut next = signed_uniforms(0x9e37_79b9_7f4a_7c15);
        let specials = [0.0, -0.0, 1e-30, 3e38, f32::INFINITY, f32::NAN];
        for i in 0..20_000usize {
            let scale = 10f32.powi((i % 80) as i32 - 40);
            let mut p = [0; 3].map(|_| Vec3::new(next(), next(), next()) * scale);
            if i % 50 == 0 {
                p[i / 50 % 3][i / 150 % 3] = specials[i / 450 % specials.len()];
            }
            let b = [next().abs(), next().abs(), next().abs()];
            let want = (p[0] - p[2]).cross(p[1] - p[2]);
            assert_eq!(bits(geometric_cross(p)), bits(want), "{p:?}");
            let data = MeshData {
                positions: p.to_vec(),
                normals: Some(p.to_vec()),
                indices: vec![0, 1, 2],
                ..Default::default()
            };
            let Ok(m) = TriangleMesh::new(data, &Transform::IDENTITY, false) else {
                continue;
            };
            let want = m
                .normals
                .as_ref()
                .map(|n| n[0] * b[0] + n[1] * b[1] + n[2] * b[2]);
            assert_eq!(
                m.interpolated_normal([0, 1, 2], b).map(bits),
                want.map(bits)
            );
            let (sum, abs) = barycentric_point(p, b);
            assert_eq!(bits(sum), bits(p[0] * b[0] + p[1] * b[1] + p[2] * b[2]));
            let want = (p[0] * b[0]).abs() + (p[1] * b[1]).abs() + (p[2] * b[2]).abs();
            assert_eq!(bits(abs), bits(want));
        }
    }

    /// The prepared orientation, where there is one, is the one
    /// [`TriangleMesh::orient`] finds at every sampled point: flat-shaded,
    /// smooth-shaded and unshaded triangles, both orientations.
    #[test]
    fn fixed_orientation_matches_orient_everywhere() {
        let positions = vec![
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::new(1.0, 0.0, 0.0),
            Vec3::new(0.0, 1.0, 0.0),
            Vec3::new(1.0, 1.0, 0.3),
        ];
        let up = Vec3::Z;
        let tilted = Vec3::new(0.3, -0.2, -0.9).normalize();
        let cases: [(Option<Vec<Vec3>>, bool, bool); 6] = [
            (None, false, true),
            (None, true, true),
            (Some(vec![up; 4]), false, true),
            (Some(vec![-up; 4]), false, true),
            (Some(vec![tilted; 4]), true, true),
            (Some(vec![up, -up, up, tilted]), false, false),
        ];
        for (normals, reverse, fixed) in cases {
            let data = MeshData {
                positions: positions.clone(),
                normals,
                indices: vec![0, 1, 2, 1, 3, 2],
                ..Default::default()
            };
            let mesh = TriangleMesh::new(data, &Transform::IDENTITY, reverse).unwrap();
            for i in 0..2 {
                let t = mesh.prepare_triangle(i);
                assert_eq!(t.oriented.is_some(), fixed, "triangle {i}");
                for k in 0..1000u32 {
                    let u = [
                        (k as f32 + 0.5) / 1000.0,
                        ((k * 7919) % 1000) as f32 / 1000.0,
                    ];
                    let [b0, b1] = uniform_sample_triangle(u);
                    let b = [b0, b1, (1.0 - b0 - b1).max(0.0)];
                    let n = mesh.orient(t.n, t.v, b).0;
                    assert_eq!(mesh.sample_prepared(&t, u).n, n);
                }
            }
        }
    }
}
