//! NURBS patches (pbrt's `nurbs` shape) as triangle meshes.
//!
//! Order-2 (bilinear), non-rational patches are piecewise bilinear: they are
//! emitted exactly as one quad (two triangles) per knot cell inside
//! [u0, u1] × [v0, v1], with the surface's (u, v) at the corners. Any other
//! patch is evaluated on a uniform 30 × 30 grid of parameter values (as pbrt
//! dices it), with normals from the surface derivatives. (u, v) of the mesh
//! vertices are the patch's parameter values.

use glam::{DVec3, DVec4, Vec3};

use super::{MeshData, MeshError};

/// Grid size in u and v for patches that are not bilinear (pbrt's dicing).
pub const DICE: usize = 30;

/// A NURBS patch as read from the scene.
#[derive(Clone, Debug, PartialEq)]
pub struct NurbsPatch {
    /// Control points in u.
    pub nu: usize,
    /// Control points in v.
    pub nv: usize,
    /// Order in u (degree + 1).
    pub uorder: usize,
    /// Order in v.
    pub vorder: usize,
    /// Knots in u (`nu + uorder`, non-decreasing).
    pub uknots: Vec<f64>,
    /// Knots in v (`nv + vorder`).
    pub vknots: Vec<f64>,
    /// Parameter range in u (`u0`, `u1`).
    pub u_range: [f64; 2],
    /// Parameter range in v (`v0`, `v1`).
    pub v_range: [f64; 2],
    /// Homogeneous control points (x·w, y·w, z·w, w), u fastest (for `P`,
    /// w = 1).
    pub points: Vec<[f64; 4]>,
}

/// The knot span of `t`: `i` with `knots[i] ≤ t < knots[i+1]`, clamped to
/// the spline's domain `[order-1, n-1]`.
fn find_span(knots: &[f64], n: usize, order: usize, t: f64) -> usize {
    let lo = order - 1;
    let mut i = lo;
    while i + 1 < n && knots[i + 1] <= t {
        i += 1;
    }
    i
}

/// The `order` non-zero B-spline basis functions at `t` in span `i`, and
/// their derivatives (Cox–de Boor recursion). `vals[r]` is N_{i-order+1+r}.
fn basis(knots: &[f64], order: usize, i: usize, t: f64) -> (Vec<f64>, Vec<f64>) {
    let p = order - 1;
    let mut n = vec![0.0f64; order];
    n[0] = 1.0;
    let mut lower = vec![1.0f64];
    for d in 1..=p {
        // Degree d from degree d-1 values n[0..d].
        lower = n[..d].to_vec();
        let mut next = vec![0.0f64; d + 1];
        for r in 0..d {
            // Function index j = i - (d-1) + r over knots [j, j+d].
            let j = i + r + 1 - d; // N_{j,d-1} has support [k_j, k_{j+d}]
            let left_den = knots[j + d] - knots[j];
            let a = if left_den > 0.0 {
                (t - knots[j]) / left_den
            } else {
                0.0
            };
            // N_{j-1,d} gets (k_{j+d} - t)/(k_{j+d} - k_j) N_{j,d-1}; N_{j,d} gets a N_{j,d-1}.
            next[r] += (1.0 - a) * lower[r];
            next[r + 1] += a * lower[r];
        }
        n[..=d].copy_from_slice(&next);
    }
    let mut der = vec![0.0f64; order];
    if p > 0 {
        // N'_{j,p} = p (N_{j,p-1}/(k_{j+p}-k_j) - N_{j+1,p-1}/(k_{j+p+1}-k_{j+1})),
        // with j = i - p + r.
        for r in 0..order {
            let j = i + r - p;
            let mut v = 0.0;
            if r >= 1 {
                let den = knots[j + p] - knots[j];
                if den > 0.0 {
                    v += lower[r - 1] / den;
                }
            }
            if r < p {
                let den = knots[j + p + 1] - knots[j + 1];
                if den > 0.0 {
                    v -= lower[r] / den;
                }
            }
            der[r] = p as f64 * v;
        }
    } else {
        lower.clear();
    }
    (n, der)
}

/// Surface point and partial derivatives at (u, v).
fn evaluate(s: &NurbsPatch, u: f64, v: f64) -> (DVec3, DVec3, DVec3) {
    let iu = find_span(&s.uknots, s.nu, s.uorder, u);
    let iv = find_span(&s.vknots, s.nv, s.vorder, v);
    let (bu, du) = basis(&s.uknots, s.uorder, iu, u);
    let (bv, dv) = basis(&s.vknots, s.vorder, iv, v);
    let mut a = DVec4::ZERO;
    let mut au = DVec4::ZERO;
    let mut av = DVec4::ZERO;
    for (rv, (&nv, &ndv)) in bv.iter().zip(&dv).enumerate() {
        let j = iv + rv + 1 - s.vorder;
        for (ru, (&nu, &ndu)) in bu.iter().zip(&du).enumerate() {
            let i = iu + ru + 1 - s.uorder;
            let cp = DVec4::from_array(s.points[j * s.nu + i]);
            a += cp * (nu * nv);
            au += cp * (ndu * nv);
            av += cp * (nu * ndv);
        }
    }
    let w = if a.w != 0.0 { a.w } else { 1.0 };
    let p = a.truncate() / w;
    let dpdu = (au.truncate() - p * au.w) / w;
    let dpdv = (av.truncate() - p * av.w) / w;
    (p, dpdu, dpdv)
}

/// Parameter values where an order-2 spline has its corners inside [t0, t1].
fn break_values(knots: &[f64], t0: f64, t1: f64) -> Vec<f64> {
    let mut out = vec![t0];
    for &k in knots {
        if k > t0 && k < t1 && out.last() != Some(&k) {
            out.push(k);
        }
    }
    out.push(t1);
    out
}

/// Tessellates the patch.
pub fn tessellate(s: &NurbsPatch) -> Result<MeshData, MeshError> {
    if s.points.len() != s.nu * s.nv
        || s.uknots.len() != s.nu + s.uorder
        || s.vknots.len() != s.nv + s.vorder
        || s.uorder == 0
        || s.vorder == 0
        || s.uorder > s.nu
        || s.vorder > s.nv
    {
        return Err(MeshError::Invalid(
            "inconsistent NURBS patch (counts of points, knots and orders)".into(),
        ));
    }
    let [u0, u1] = s.u_range;
    let [v0, v1] = s.v_range;
    let (udom, vdom) = (
        [s.uknots[s.uorder - 1], s.uknots[s.nu]],
        [s.vknots[s.vorder - 1], s.vknots[s.nv]],
    );
    if !(u0 < u1 && v0 < v1) {
        return Err(MeshError::Invalid(format!(
            "empty NURBS parameter range u [{u0}, {u1}] × v [{v0}, {v1}]"
        )));
    }
    if u0 < udom[0] || u1 > udom[1] || v0 < vdom[0] || v1 > vdom[1] {
        return Err(MeshError::Invalid(format!(
            "NURBS range u [{u0}, {u1}] × v [{v0}, {v1}] exceeds the knots' domain u [{}, {}] × v [{}, {}]",
            udom[0], udom[1], vdom[0], vdom[1]
        )));
    }
    let rational = s.points.iter().any(|p| p[3] != 1.0);
    let bilinear = s.uorder == 2 && s.vorder == 2 && !rational;
    let (us, vs) = if bilinear {
        (
            break_values(&s.uknots, u0, u1),
            break_values(&s.vknots, v0, v1),
        )
    } else {
        let grid = |a: f64, b: f64| -> Vec<f64> {
            (0..DICE)
                .map(|i| a + (b - a) * i as f64 / (DICE - 1) as f64)
                .collect()
        };
        (grid(u0, u1), grid(v0, v1))
    };
    let (nu, nv) = (us.len(), vs.len());
    let mut mesh = MeshData {
        positions: Vec::with_capacity(nu * nv),
        uvs: Some(Vec::with_capacity(nu * nv)),
        ..Default::default()
    };
    let mut normals = Vec::with_capacity(nu * nv);
    for &v in &vs {
        for &u in &us {
            let (p, dpdu, dpdv) = evaluate(s, u, v);
            mesh.positions.push(p.as_vec3());
            if let Some(uv) = mesh.uvs.as_mut() {
                uv.push([u as f32, v as f32]);
            }
            normals.push(dpdu.cross(dpdv).normalize_or_zero().as_vec3());
        }
    }
    if !bilinear {
        // Where derivatives vanish (degenerate edges), use a neighbour's normal.
        let fallback = normals.iter().copied().find(|n| *n != Vec3::ZERO);
        for n in normals.iter_mut() {
            if *n == Vec3::ZERO {
                *n = fallback.unwrap_or(Vec3::Z);
            }
        }
        mesh.normals = Some(normals);
    }
    let at = |i: usize, j: usize| (j * nu + i) as u32;
    for j in 0..nv - 1 {
        for i in 0..nu - 1 {
            mesh.indices
                .extend_from_slice(&[at(i, j), at(i + 1, j), at(i + 1, j + 1)]);
            mesh.indices
                .extend_from_slice(&[at(i, j), at(i + 1, j + 1), at(i, j + 1)]);
        }
    }
    mesh.validate()?;
    Ok(mesh)
}
