//! Leaves stored as groups of four primitives whose triangles are tested by
//! one SIMD pass of the watertight test: the same floating-point operations
//! as [`intersect_triangle`] in each lane, so the same hits and the same
//! distances and barycentrics to the bit. Lanes that the scalar test would
//! decide in double precision (an edge function exactly zero) and lanes
//! holding other shapes are tested one at a time. The lanes are resolved in
//! primitive order with the shrinking `t_max`, as the scalar loop over the
//! leaf does.

use glam::{BVec4A, Vec3, Vec4};

use super::{PackedPrim, SINGLE};
use crate::fp::gamma;
use crate::shapes::{TriRay, cyclic, intersect_triangle};

/// Four consecutive primitives of a leaf (160 bytes): the triangles'
/// vertices as SIMD lanes (`v[i][a]`: coordinate `a` of vertex `i`), the
/// first lane's primitive index (lane `l` holds primitive `first + l`), and
/// which lanes hold a triangle or another shape (the rest are padding).
#[derive(Clone, Copy, Debug)]
#[repr(C, align(16))]
pub(super) struct Tri4 {
    v: [[Vec4; 3]; 3],
    first: u32,
    triangles: u8,
    others: u8,
}

impl Tri4 {
    /// The primitives `start..start + count` of `prims` (at most 4).
    fn new(prims: &[PackedPrim], start: usize, count: usize) -> Tri4 {
        debug_assert!(count <= 4);
        let mut g = Tri4 {
            v: [[Vec4::ZERO; 3]; 3],
            first: start as u32,
            triangles: 0,
            others: 0,
        };
        for lane in 0..count {
            let p = &prims[start + lane];
            if p.id.sub == SINGLE {
                g.others |= 1 << lane;
            } else {
                g.triangles |= 1 << lane;
                for i in 0..3 {
                    for a in 0..3 {
                        g.v[i][a][lane] = p.v[i][a];
                    }
                }
            }
        }
        g
    }

    /// The vertices of the triangle in `lane`.
    fn vertices(&self, lane: usize) -> [Vec3; 3] {
        let l = lane & 3;
        self.v.map(|c| Vec3::new(c[0][l], c[1][l], c[2][l]))
    }

    /// The primitive index of `lane`.
    pub(super) fn prim(&self, lane: usize) -> usize {
        self.first as usize + lane
    }

    /// Lanes holding shapes other than mesh triangles.
    pub(super) fn others(&self) -> u32 {
        self.others as u32
    }

    /// Lanes holding mesh triangles.
    pub(super) fn triangles(&self) -> u32 {
        self.triangles as u32
    }
}

/// Groups every leaf of the binary tree `leaves` (primitive start and
/// count, in any order) into [`Tri4`]s, and returns them with, per
/// primitive index that starts a leaf, the index of its first group
/// (`u32::MAX` elsewhere). A leaf of `count` primitives owns
/// `count.div_ceil(4)` consecutive groups.
pub(super) fn group_leaves(
    prims: &[PackedPrim],
    leaves: impl Iterator<Item = (usize, usize)>,
) -> (Vec<Tri4>, Vec<u32>) {
    let mut groups = Vec::with_capacity(prims.len().div_ceil(4));
    let mut first = vec![u32::MAX; prims.len()];
    for (start, count) in leaves {
        first[start] = groups.len() as u32;
        for s in (start..start + count).step_by(4) {
            groups.push(Tri4::new(prims, s, (start + count - s).min(4)));
        }
    }
    (groups, first)
}

/// A ray prepared for the four-lane test: [`TriRay`]'s permuted origin and
/// shear splatted across lanes.
pub(super) struct TriRay4 {
    o: [Vec4; 3],
    k: [usize; 3],
    shear: [Vec4; 3],
    scalar: TriRay,
}

impl TriRay4 {
    /// Prepares `r`.
    #[inline(always)]
    pub(super) fn new(r: TriRay) -> TriRay4 {
        let k = r.axes();
        let o = cyclic(r.origin(), k[2]);
        let s = r.shear();
        TriRay4 {
            o: [Vec4::splat(o.x), Vec4::splat(o.y), Vec4::splat(o.z)],
            k,
            shear: [Vec4::splat(s.x), Vec4::splat(s.y), Vec4::splat(s.z)],
            scalar: r,
        }
    }
}

/// The four lanes' test against `t_max`: which lanes hit (`hit`), which the
/// scalar test would decide in double precision (`exact`), and per lane the
/// values that the hit's acceptance under a smaller `t_max` depends on.
pub(super) struct Lanes {
    pub(super) hit: u32,
    pub(super) exact: u32,
    t_scaled: [f32; 4],
    det: [f32; 4],
    t: [f32; 4],
    b: [[f32; 4]; 3],
}

impl Lanes {
    /// No lane hits (a group without triangles).
    pub(super) const NONE: Lanes = Lanes {
        hit: 0,
        exact: 0,
        t_scaled: [0.0; 4],
        det: [0.0; 4],
        t: [0.0; 4],
        b: [[0.0; 4]; 3],
    };

    /// True if the hit in `lane` (found with a larger or equal `t_max`)
    /// passes the scalar test with `t_max`: its only conditions that depend
    /// on `t_max` (each rejects more as `t_max` shrinks).
    #[inline(always)]
    pub(super) fn accepts(&self, lane: usize, t_max: f32) -> bool {
        let l = lane & 3;
        let (t_scaled, det, t) = (self.t_scaled[l], self.det[l], self.t[l]);
        let beyond = if det < 0.0 {
            t_scaled < t_max * det
        } else {
            t_scaled > t_max * det
        };
        !beyond && t < t_max
    }

    /// The distance and barycentrics of the hit in `lane`.
    #[inline(always)]
    pub(super) fn hit_of(&self, lane: usize) -> (f32, [f32; 3]) {
        let l = lane & 3;
        (self.t[l], [self.b[0][l], self.b[1][l], self.b[2][l]])
    }
}

/// Tests the triangles of `g` against `r` with `0 < t < t_max`, lane by
/// lane as [`intersect_triangle`] does (the lanes without a triangle never
/// hit; a group of other shapes only is not tested).
#[inline(always)]
pub(super) fn intersect4(r: &TriRay4, t_max: f32, g: &Tri4) -> Lanes {
    if g.triangles == 0 {
        return Lanes::NONE;
    }
    let [sx, sy, sz] = r.shear;
    // Translate, permute (the per-ray axis choice picks arrays, not lanes:
    // a branch that is the same for every group of the ray) and shear, as
    // intersect_triangle does for one triangle.
    let kz = r.k[2];
    let vert = |i: usize| {
        let v = &g.v[i];
        let (vx, vy, vz) = match kz {
            0 => (v[1], v[2], v[0]),
            1 => (v[2], v[0], v[1]),
            _ => (v[0], v[1], v[2]),
        };
        let z = vz - r.o[2];
        let x = (vx - r.o[0]) + sx * z;
        let y = (vy - r.o[1]) + sy * z;
        (x, y, z)
    };
    let (p0x, p0y, p0z) = vert(0);
    let (p1x, p1y, p1z) = vert(1);
    let (p2x, p2y, p2z) = vert(2);
    let e0 = p1x * p2y - p1y * p2x;
    let e1 = p2x * p0y - p2y * p0x;
    let e2 = p0x * p1y - p0y * p1x;
    let zero = Vec4::ZERO;
    let exact = e0.cmpeq(zero) | e1.cmpeq(zero) | e2.cmpeq(zero);
    let outside = (e0.cmplt(zero) | e1.cmplt(zero) | e2.cmplt(zero))
        & (e0.cmpgt(zero) | e1.cmpgt(zero) | e2.cmpgt(zero));
    let det = e0 + e1 + e2;
    let exact_lanes = exact.bitmask() & g.triangles as u32;
    if (!(outside | det.cmpeq(zero)).bitmask() & g.triangles as u32) == 0 && exact_lanes == 0 {
        // No lane's edge functions enclose the ray (the common case): skip
        // the distance and its error bound.
        return Lanes::NONE;
    }
    let (p0z, p1z, p2z) = (p0z * sz, p1z * sz, p2z * sz);
    let t_scaled = e0 * p0z + e1 * p1z + e2 * p2z;
    let t_max_det = Vec4::splat(t_max) * det;
    let beyond_neg = det.cmplt(zero) & (t_scaled.cmpge(zero) | t_scaled.cmplt(t_max_det));
    let beyond_pos = det.cmpgt(zero) & (t_scaled.cmple(zero) | t_scaled.cmpgt(t_max_det));
    let inv_det = Vec4::ONE / det;
    let t = t_scaled * inv_det;
    let max_zt = p0z.abs().max(p1z.abs()).max(p2z.abs());
    let delta_z = Vec4::splat(gamma(3)) * max_zt;
    let max_xt = p0x.abs().max(p1x.abs()).max(p2x.abs());
    let max_yt = p0y.abs().max(p1y.abs()).max(p2y.abs());
    let delta_x = Vec4::splat(gamma(5)) * (max_xt + max_zt);
    let delta_y = Vec4::splat(gamma(5)) * (max_yt + max_zt);
    let delta_e = Vec4::splat(2.0)
        * (Vec4::splat(gamma(2)) * max_xt * max_yt + delta_y * max_xt + delta_x * max_yt);
    let max_e = e0.abs().max(e1.abs()).max(e2.abs());
    let delta_t = Vec4::splat(3.0)
        * (Vec4::splat(gamma(3)) * max_e * max_zt + delta_e * max_zt + delta_z * max_e)
        * inv_det.abs();
    let near_or_far = t.cmple(delta_t) | t.cmpge(Vec4::splat(t_max));
    let miss: BVec4A = exact | outside | det.cmpeq(zero) | beyond_neg | beyond_pos | near_or_far;
    Lanes {
        hit: !miss.bitmask() & g.triangles as u32,
        exact: exact_lanes,
        t_scaled: t_scaled.to_array(),
        det: det.to_array(),
        t: t.to_array(),
        b: [
            (e0 * inv_det).to_array(),
            (e1 * inv_det).to_array(),
            (e2 * inv_det).to_array(),
        ],
    }
}

/// The scalar test of the triangle in `lane` (for lanes in `exact`).
#[inline(never)]
pub(super) fn intersect_lane(
    r: &TriRay4,
    t_max: f32,
    g: &Tri4,
    lane: usize,
) -> Option<(f32, [f32; 3])> {
    intersect_triangle(&r.scalar, t_max, &g.vertices(lane))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::accel::PrimId;
    use crate::geometry::Ray;

    /// A small deterministic generator (xorshift), so the test needs no
    /// dependency.
    struct Xs(u64);
    impl Xs {
        fn next(&mut self) -> f32 {
            self.0 ^= self.0 << 13;
            self.0 ^= self.0 >> 7;
            self.0 ^= self.0 << 17;
            (self.0 >> 40) as f32 / (1u64 << 24) as f32
        }
        fn v(&mut self, scale: f32) -> Vec3 {
            Vec3::new(self.next(), self.next(), self.next()) * 2.0 * scale - scale
        }
    }

    fn prim(v: [Vec3; 3], sub: u32) -> PackedPrim {
        PackedPrim {
            v,
            id: PrimId { shape: 0, sub },
        }
    }

    /// Every lane gives the scalar test's answer bit for bit: random
    /// triangles and rays, triangles sharing edges with the ray through
    /// them, axis-aligned rays and triangles (exact zeros), many `t_max`.
    #[test]
    fn lanes_match_the_scalar_test_bit_for_bit() {
        let mut rng = Xs(0x9e37_79b9_7f4a_7c15);
        let (mut hits, mut exact) = (0, 0);
        for case in 0..40_000 {
            let o = rng.v(2.0);
            let mut d = rng.v(1.0);
            if case % 5 == 0 {
                d = Vec3::new(0.0, 0.0, if case % 10 == 0 { 1.0 } else { -1.0 });
            }
            if d == Vec3::ZERO {
                continue;
            }
            let ray = Ray::new(o, d);
            let tr = TriRay::new(&ray);
            let r4 = TriRay4::new(tr);
            let target = o + d * (0.5 + rng.next() * 2.0);
            let mut tris = [[Vec3::ZERO; 3]; 4];
            for t in tris.iter_mut() {
                *t = [
                    target + rng.v(0.7),
                    target + rng.v(0.7),
                    target + rng.v(0.7),
                ];
            }
            if case % 3 == 0 {
                // Two triangles sharing an edge that the ray crosses.
                let (a, b) = (target + rng.v(0.5), target + rng.v(0.5));
                let c = target + target - a;
                tris[1] = [a, b, c];
                tris[2] = [b, a, target + target - b];
            }
            if case % 7 == 0 {
                // Grid-aligned vertices: exact zero edge functions.
                for t in tris.iter_mut() {
                    for p in t.iter_mut() {
                        *p = (*p * 4.0).round() / 4.0;
                    }
                }
            }
            let prims: Vec<PackedPrim> = tris.iter().map(|&v| prim(v, 0)).collect();
            let g = Tri4::new(&prims, 0, 4);
            for t_max in [f32::INFINITY, 3.0, 1.0, 0.6] {
                let lanes = intersect4(&r4, t_max, &g);
                for (lane, tri) in tris.iter().enumerate() {
                    let want = intersect_triangle(&tr, t_max, tri);
                    if lanes.exact >> lane & 1 == 1 {
                        exact += 1;
                        assert_eq!(intersect_lane(&r4, t_max, &g, lane), want);
                        continue;
                    }
                    let got = (lanes.hit >> lane & 1 == 1).then(|| lanes.hit_of(lane));
                    let bits = |h: Option<(f32, [f32; 3])>| {
                        h.map(|(t, b)| (t.to_bits(), b.map(f32::to_bits)))
                    };
                    assert_eq!(
                        bits(got),
                        bits(want),
                        "case {case} lane {lane} t_max {t_max}"
                    );
                    if let Some((t, _)) = want {
                        hits += 1;
                        // Accepting under a smaller t_max is the scalar
                        // test's answer with that t_max.
                        for smaller in [t, t * 1.0000001, t_max.min(t * 2.0)] {
                            assert_eq!(
                                lanes.accepts(lane, smaller),
                                intersect_triangle(&tr, smaller, tri).is_some(),
                                "case {case} lane {lane} t_max {smaller}"
                            );
                        }
                    }
                }
            }
        }
        assert!(hits > 10_000, "{hits} hits");
        assert!(exact > 100, "{exact} exact lanes");
    }

    /// Padding lanes and other shapes' lanes never hit.
    #[test]
    fn padding_and_other_shapes_never_hit() {
        let t = [
            Vec3::new(-1.0, -1.0, 1.0),
            Vec3::new(1.0, -1.0, 1.0),
            Vec3::new(0.0, 1.0, 1.0),
        ];
        let prims = vec![prim(t, SINGLE), prim(t, 0)];
        let g = Tri4::new(&prims, 0, 2);
        let r4 = TriRay4::new(TriRay::new(&Ray::new(Vec3::ZERO, Vec3::Z)));
        let lanes = intersect4(&r4, f32::INFINITY, &g);
        assert_eq!(lanes.hit, 0b10);
        assert_eq!(g.others(), 0b01);
        assert_eq!(g.prim(1), 1);
    }
}
