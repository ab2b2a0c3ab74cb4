//! Surface differentials from ray differentials (pbrt-v3 §10.1.1).
//!
//! Given the camera ray's differentials (one-pixel offsets in x and y), the
//! offset rays are intersected with the tangent plane at the hit point; the
//! offsets of those points are `∂p/∂x`, `∂p/∂y`, and solving
//! `∂p/∂x = ∂p/∂u ∂u/∂x + ∂p/∂v ∂v/∂x` in the two best-conditioned axes gives
//! `∂u/∂x`, `∂v/∂x` (and likewise for y). Textures use them to filter
//! (the checkerboard's closed-form box filter, MIP level selection).

use glam::Vec3;
use nyquist_scene::SurfaceInteraction;
use nyquist_scene::geometry::RayDifferential;

/// Everything a texture may look at: the hit point, its parameterisation,
/// and how both change from one pixel to the next.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TextureEvalContext {
    /// World-space point.
    pub p: Vec3,
    /// Geometric normal.
    pub n: Vec3,
    /// Surface (u, v).
    pub uv: [f32; 2],
    /// ∂p/∂u.
    pub dpdu: Vec3,
    /// ∂p/∂v.
    pub dpdv: Vec3,
    /// ∂p/∂x (one pixel to the right).
    pub dpdx: Vec3,
    /// ∂p/∂y (one pixel down).
    pub dpdy: Vec3,
    /// ∂u/∂x, ∂u/∂y, ∂v/∂x, ∂v/∂y.
    pub duv: [f32; 4],
}

impl TextureEvalContext {
    /// A context without differentials (point sampling).
    pub fn from_interaction(si: &SurfaceInteraction) -> Self {
        TextureEvalContext {
            p: si.p,
            n: si.n,
            uv: si.uv,
            dpdu: si.dpdu,
            dpdv: si.dpdv,
            ..Default::default()
        }
    }

    /// The context with differentials computed from `rd` (the ray's
    /// one-pixel offset rays); degenerate configurations give zero
    /// differentials, as in pbrt.
    pub fn with_differentials(si: &SurfaceInteraction, rd: Option<&RayDifferential>) -> Self {
        let mut ctx = Self::from_interaction(si);
        let Some(rd) = rd else { return ctx };
        let n = si.n;
        let d = n.dot(si.p);
        let hit = |o: Vec3, dir: Vec3| -> Option<Vec3> {
            let den = n.dot(dir);
            if den == 0.0 {
                return None;
            }
            let t = (d - n.dot(o)) / den;
            if !t.is_finite() {
                return None;
            }
            Some(o + dir * t)
        };
        let (Some(px), Some(py)) = (hit(rd.rx_o, rd.rx_d), hit(rd.ry_o, rd.ry_d)) else {
            return ctx;
        };
        ctx.dpdx = px - si.p;
        ctx.dpdy = py - si.p;
        // Choose the two axes along which the normal is smallest.
        let a = n.abs();
        let dim = if a.x > a.y && a.x > a.z {
            [1, 2]
        } else if a.y > a.z {
            [0, 2]
        } else {
            [0, 1]
        };
        let m = [
            [si.dpdu[dim[0]], si.dpdv[dim[0]]],
            [si.dpdu[dim[1]], si.dpdv[dim[1]]],
        ];
        let solve = |b: [f32; 2]| -> Option<[f32; 2]> {
            let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
            if det.abs() < 1e-23 {
                return None;
            }
            let x0 = (m[1][1] * b[0] - m[0][1] * b[1]) / det;
            let x1 = (m[0][0] * b[1] - m[1][0] * b[0]) / det;
            (x0.is_finite() && x1.is_finite()).then_some([x0, x1])
        };
        let [dudx, dvdx] = solve([ctx.dpdx[dim[0]], ctx.dpdx[dim[1]]]).unwrap_or([0.0, 0.0]);
        let [dudy, dvdy] = solve([ctx.dpdy[dim[0]], ctx.dpdy[dim[1]]]).unwrap_or([0.0, 0.0]);
        ctx.duv = [dudx, dudy, dvdx, dvdy];
        ctx
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plane_seen_from_above_has_the_expected_differentials() {
        // Plane z = 0 with u = x / 2, v = y / 4; rays straight down from z = 1,
        // offset rays shifted by 0.1 in x and 0.2 in y.
        let si = SurfaceInteraction {
            p: Vec3::new(1.0, 1.0, 0.0),
            n: Vec3::Z,
            dpdu: Vec3::new(2.0, 0.0, 0.0),
            dpdv: Vec3::new(0.0, 4.0, 0.0),
            uv: [0.5, 0.25],
            ..Default::default()
        };
        let rd = RayDifferential {
            rx_o: Vec3::new(1.1, 1.0, 1.0),
            rx_d: -Vec3::Z,
            ry_o: Vec3::new(1.0, 1.2, 1.0),
            ry_d: -Vec3::Z,
        };
        let c = TextureEvalContext::with_differentials(&si, Some(&rd));
        assert!((c.dpdx - Vec3::new(0.1, 0.0, 0.0)).length() < 1e-6);
        assert!((c.dpdy - Vec3::new(0.0, 0.2, 0.0)).length() < 1e-6);
        let [dudx, dudy, dvdx, dvdy] = c.duv;
        assert!((dudx - 0.05).abs() < 1e-6 && dudy.abs() < 1e-6);
        assert!(dvdx.abs() < 1e-6 && (dvdy - 0.05).abs() < 1e-6);
    }
}
