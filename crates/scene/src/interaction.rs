//! The record of a ray hitting a surface, and robust spawning of rays from it.

use glam::{Vec3, Vec3A};

use crate::geometry::Ray;

/// Where and how a ray hit a surface.
///
/// `n` is the geometric normal, unit length, pointing to the shape's outside
/// (flipped when `ReverseOrientation` is in effect or the object-to-world
/// transform swaps handedness, as in pbrt). `shading_n` is the shading
/// normal (interpolated mesh normals), unit length, in the same hemisphere
/// as `n`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfaceInteraction {
    /// Hit point in world space.
    pub p: Vec3,
    /// Conservative bound on the absolute floating-point error of `p`, per
    /// axis (see [`SurfaceInteraction::spawn_ray`]).
    pub p_error: Vec3,
    /// Ray parameter of the hit.
    pub t: f32,
    /// Time of the ray.
    pub time: f32,
    /// Direction towards the ray origin (`-ray.d`, normalised).
    pub wo: Vec3,
    /// Geometric normal.
    pub n: Vec3,
    /// Shading normal.
    pub shading_n: Vec3,
    /// Surface parameterisation (u, v).
    pub uv: [f32; 2],
    /// ∂p/∂u.
    pub dpdu: Vec3,
    /// ∂p/∂v.
    pub dpdv: Vec3,
    /// Shading ∂p/∂u (orthogonalised against `shading_n` by whoever builds the BSDF frame).
    pub shading_dpdu: Vec3,
    /// ∂n/∂u of the (unit) shading normal: the surface's curvature along u
    /// for quadrics, the change of the interpolated normal for meshes with
    /// normals, zero for flat surfaces (bump mapping uses it).
    pub dndu: Vec3,
    /// ∂n/∂v of the shading normal.
    pub dndv: Vec3,
    /// Which shape was hit: the index of the shape in the list the
    /// acceleration structure was built from.
    pub shape_id: u32,
    /// Which part of the shape (the triangle index in a mesh; 0 otherwise).
    pub sub_index: u32,
}

impl Default for SurfaceInteraction {
    fn default() -> Self {
        SurfaceInteraction {
            p: Vec3::ZERO,
            p_error: Vec3::ZERO,
            t: 0.0,
            time: 0.0,
            wo: Vec3::ZERO,
            n: Vec3::Z,
            shading_n: Vec3::Z,
            uv: [0.0; 2],
            dpdu: Vec3::X,
            dpdv: Vec3::Y,
            shading_dpdu: Vec3::X,
            dndu: Vec3::ZERO,
            dndv: Vec3::ZERO,
            shape_id: 0,
            sub_index: 0,
        }
    }
}

/// Which optional parts of a hit's [`SurfaceInteraction`] a nearest-hit
/// query computes (what the scene's materials read); the others are left
/// zero. Every other field is the same either way.
// Four bytes aligned: passed as one 32-bit register (three bare bytes took
// shifts and ors to assemble on every query).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(C, align(4))]
pub struct HitDetail {
    /// The normal's derivatives `dndu`, `dndv` (only bump mapping reads them).
    pub normal_derivatives: bool,
    /// The quadrics' surface parameters `uv` (only texture lookups read
    /// them; their angles cost an `atan2` and an `acos`). Meshes' `uv` are
    /// always computed: they cost a few multiplies.
    pub uv: bool,
    /// The sphere's `dpdv` (two square roots and two divisions; only bump
    /// mapping and ray differentials read it). Other shapes' `dpdv` are
    /// always computed: a constant or a few multiplies.
    pub dpdv: bool,
}

impl HitDetail {
    /// Everything.
    pub const ALL: HitDetail = HitDetail {
        normal_derivatives: true,
        uv: true,
        dpdv: true,
    };
    /// Nothing optional (a query that reads only the hit's distance).
    pub const NONE: HitDetail = HitDetail {
        normal_derivatives: false,
        uv: false,
        dpdv: false,
    };
}

/// The next `f32` towards +∞ (−0 and +0 go to the smallest positive value).
#[inline]
pub fn next_float_up(v: f32) -> f32 {
    step_away(v, 1.0)
}

/// The next `f32` towards −∞ (+0 and −0 go to the smallest negative value).
#[inline]
pub fn next_float_down(v: f32) -> f32 {
    step_away(v, -1.0)
}

/// Moves `p` off its surface along `n` far enough that a ray leaving in
/// direction `w` cannot re-hit the surface it starts on, given the error
/// bound `p_error` of `p` (the method of pbrt-v3 §3.9.5: offset by the error
/// box projected on the normal, then round away from the surface).
#[inline(always)]
pub fn offset_ray_origin(p: Vec3, p_error: Vec3, n: Vec3, w: Vec3) -> Vec3 {
    // In SIMD lanes (`Vec3A`): the same operations per component as
    // `Vec3`'s, so the same bits.
    let n = Vec3A::from(n);
    let d = n.abs().dot(p_error.into());
    let mut offset = n * d;
    if Vec3A::from(w).dot(n) < 0.0 {
        offset = -offset;
    }
    let po = Vec3A::from(p) + offset;
    step_away_lanes(po, offset).into()
}

/// [`step_away`] of each lane of `v` by the same lane of `o`: the same
/// rule on each lane's bits, written branch-free over four lanes so that
/// the compiler can keep them in one SIMD register (x86-64's SSE2 integer
/// lanes).
#[inline(always)]
fn step_away_lanes(v: Vec3A, o: Vec3A) -> Vec3A {
    let out = step_away_each(v.extend(0.0).to_array(), o.extend(0.0).to_array());
    Vec3A::new(out[0], out[1], out[2])
}

/// [`next_float_up`] of each lane of `v` where the same lane of `o` is
/// positive, [`next_float_down`] where it is negative, the value itself
/// where it is zero or NaN: the ray-offset rounding of `N` values at once,
/// branch-free (the lane path tracer rounds one component of its rays'
/// origins with one call).
#[inline(always)]
pub fn step_away_each<const N: usize>(v: [f32; N], o: [f32; N]) -> [f32; N] {
    let mut out = [0u32; N];
    for l in 0..N {
        let bits = v[l].to_bits();
        // All ones where true, as a SIMD comparison gives.
        let mask = |c: bool| 0u32.wrapping_sub(c as u32);
        let up = mask(o[l] > 0.0);
        let offset = up | mask(o[l] < 0.0);
        let outward = !(mask(v[l] > 0.0) ^ up);
        let infinite = mask(bits & 0x7fff_ffff == 0x7f80_0000);
        // +1 outward (0 for an infinity), −1 (all ones) inward.
        let step = (outward & !infinite & 1) | !outward;
        let zero = mask(v[l] == 0.0);
        let from_zero = (up & 1) | (!up & 0x8000_0001);
        let moved = (zero & from_zero) | (!zero & bits.wrapping_add(step));
        out[l] = (offset & moved) | (!offset & bits);
    }
    out.map(f32::from_bits)
}

/// `v` moved to the next `f32` in the direction of `o`'s sign (kept if `o`
/// is zero or NaN; infinities in their own direction stay), with selects
/// rather than branches, since the sign of a ray's offset is unpredictable:
/// a step away from zero adds one to the bits, a step towards it subtracts
/// one, and a zero steps to the smallest value of the step's sign.
#[inline(always)]
fn step_away(v: f32, o: f32) -> f32 {
    let bits = v.to_bits();
    let up = o > 0.0;
    let outward = (v > 0.0) == up;
    let step = match (outward, v.is_infinite()) {
        (true, true) => 0,
        (true, false) => 1,
        (false, _) => u32::MAX,
    };
    let moved = if v == 0.0 {
        if up { 1 } else { 0x8000_0001 }
    } else {
        bits.wrapping_add(step)
    };
    // Not `o != 0.0`: a NaN offset keeps `v`.
    #[allow(clippy::double_comparisons)]
    let offset = o > 0.0 || o < 0.0;
    f32::from_bits(if offset { moved } else { bits })
}

/// Fraction of a shadow ray's length kept, so that it stops just short of
/// the point it aims at.
pub const SHADOW_EPSILON: f32 = 1e-4;

impl SurfaceInteraction {
    /// A ray leaving the surface in direction `d`.
    #[inline]
    pub fn spawn_ray(&self, d: Vec3) -> Ray {
        let o = offset_ray_origin(self.p, self.p_error, self.n, d);
        Ray {
            o,
            d,
            t_max: f32::INFINITY,
            time: self.time,
        }
    }

    /// A ray from the surface towards `target`, stopping just short of it
    /// (`t` in (0, 1 − ε) with the direction `target − origin`).
    #[inline]
    pub fn spawn_ray_to(&self, target: Vec3) -> Ray {
        let o = offset_ray_origin(self.p, self.p_error, self.n, target - self.p);
        Ray {
            o,
            d: target - o,
            t_max: 1.0 - SHADOW_EPSILON,
            time: self.time,
        }
    }

    /// A shadow ray between this surface and a point on another surface
    /// (both ends offset by their error bounds).
    #[inline(always)]
    pub fn spawn_ray_to_surface(&self, target: Vec3, target_error: Vec3, target_n: Vec3) -> Ray {
        let o = offset_ray_origin(self.p, self.p_error, self.n, target - self.p);
        let t = offset_ray_origin(target, target_error, target_n, o - target);
        Ray {
            o,
            d: t - o,
            t_max: 1.0 - SHADOW_EPSILON,
            time: self.time,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// pbrt's definitions of the next float up and down, by branches: the
    /// reference for the branch-free [`step_away`].
    fn reference_up(v: f32) -> f32 {
        if v.is_infinite() && v > 0.0 {
            return v;
        }
        let v = if v == -0.0 { 0.0 } else { v };
        let bits = v.to_bits();
        f32::from_bits(if v >= 0.0 { bits + 1 } else { bits - 1 })
    }

    fn reference_down(v: f32) -> f32 {
        if v.is_infinite() && v < 0.0 {
            return v;
        }
        let v = if v == 0.0 { -0.0 } else { v };
        let bits = v.to_bits();
        f32::from_bits(if v > 0.0 { bits - 1 } else { bits + 1 })
    }

    /// Zeros of both signs, ±1, the smallest normal and subnormal values,
    /// the largest finite ones and the infinities: where a step's rule has
    /// its cases.
    fn edge_values() -> Vec<f32> {
        vec![
            0.0,
            -0.0,
            1.0,
            -1.0,
            f32::MIN_POSITIVE,
            -f32::MIN_POSITIVE,
            f32::from_bits(1),
            f32::from_bits(0x8000_0001),
            f32::MAX,
            f32::MIN,
            f32::INFINITY,
            f32::NEG_INFINITY,
        ]
    }

    #[test]
    fn step_away_is_next_float_up_or_down_by_the_offset_sign() {
        let mut vs = edge_values();
        let mut u = 0x9e37_79b9u32;
        for _ in 0..20_000 {
            u = u.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
            let v = f32::from_bits(u);
            if !v.is_nan() {
                vs.push(v);
            }
        }
        for v in vs {
            for o in [1e-7f32, -1e-7, 0.0, -0.0] {
                let want = if o > 0.0 {
                    reference_up(v)
                } else if o < 0.0 {
                    reference_down(v)
                } else {
                    v
                };
                assert_eq!(step_away(v, o).to_bits(), want.to_bits(), "{v:e} by {o}");
                assert_eq!(next_float_up(v).to_bits(), reference_up(v).to_bits());
                assert_eq!(next_float_down(v).to_bits(), reference_down(v).to_bits());
            }
        }
    }

    #[test]
    fn lane_steps_are_the_scalar_steps() {
        let mut vs = edge_values();
        vs.extend([f32::NAN, -f32::NAN]);
        let mut u = 0x2545_f491u32;
        for _ in 0..30_000 {
            u ^= u << 13;
            u ^= u >> 17;
            u ^= u << 5;
            vs.push(f32::from_bits(u));
        }
        let offsets = [
            1e-7f32,
            -1e-7,
            0.0,
            -0.0,
            f32::NAN,
            f32::INFINITY,
            f32::NEG_INFINITY,
        ];
        for (i, w) in vs.windows(3).enumerate() {
            let v = Vec3A::new(w[0], w[1], w[2]);
            let o = Vec3A::new(offsets[i % 7], offsets[(i / 7) % 7], offsets[(i / 49) % 7]);
            let got = step_away_lanes(v, o);
            for a in 0..3 {
                assert_eq!(
                    got[a].to_bits(),
                    step_away(v[a], o[a]).to_bits(),
                    "{:e} by {}",
                    v[a],
                    o[a]
                );
            }
        }
    }

    #[test]
    fn next_float_steps_one_ulp() {
        assert!(next_float_up(1.0) > 1.0);
        assert_eq!(next_float_up(1.0), 1.0 + f32::EPSILON);
        assert!(next_float_down(1.0) < 1.0);
        assert!(next_float_up(0.0) > 0.0);
        assert!(next_float_down(0.0) < 0.0);
        assert!(next_float_up(-1.0) > -1.0);
    }

    #[test]
    fn offset_moves_to_the_side_of_the_outgoing_direction() {
        let p = Vec3::new(0.0, 0.0, 0.0);
        let err = Vec3::splat(1e-6);
        let n = Vec3::Z;
        assert!(offset_ray_origin(p, err, n, Vec3::Z).z > 0.0);
        assert!(offset_ray_origin(p, err, n, -Vec3::Z).z < 0.0);
    }
}
