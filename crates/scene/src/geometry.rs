//! Rays, bounding boxes and rigid/projective transforms (pbrt conventions:
//! left-handed camera space looking down +z, row-vector-free column-major
//! matrices from `glam`).

use glam::{Mat4, Vec3, Vec4};

/// A ray `o + t d` for `t` in `(0, t_max)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ray {
    /// Origin.
    pub o: Vec3,
    /// Direction (not necessarily normalised).
    pub d: Vec3,
    /// Upper end of the parametric range.
    pub t_max: f32,
    /// Time of the ray in [0, 1] (shutter interval).
    pub time: f32,
}

impl Ray {
    /// A ray with an infinite range at time 0.
    #[inline]
    pub fn new(o: Vec3, d: Vec3) -> Self {
        Ray {
            o,
            d,
            t_max: f32::INFINITY,
            time: 0.0,
        }
    }

    /// The point at parameter `t`.
    #[inline]
    pub fn at(&self, t: f32) -> Vec3 {
        self.o + self.d * t
    }
}

/// The origins and directions of the two rays offset by one pixel in raster
/// x and y from a camera ray (pbrt's ray differentials), in world space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RayDifferential {
    /// Origin of the ray one pixel to the right.
    pub rx_o: Vec3,
    /// Direction of the ray one pixel to the right.
    pub rx_d: Vec3,
    /// Origin of the ray one pixel down.
    pub ry_o: Vec3,
    /// Direction of the ray one pixel down.
    pub ry_d: Vec3,
}

impl RayDifferential {
    /// The differentials of the rays one pixel to the right (`rx`) and one
    /// pixel down (`ry`).
    #[inline]
    pub fn between(rx: &Ray, ry: &Ray) -> RayDifferential {
        RayDifferential {
            rx_o: rx.o,
            rx_d: rx.d,
            ry_o: ry.o,
            ry_d: ry.d,
        }
    }

    /// Scales the offsets from the main ray `r` by `s` (pbrt's
    /// `ScaleDifferentials`, used with `1/sqrt(samples per pixel)`).
    pub fn scaled(&self, r: &Ray, s: f32) -> RayDifferential {
        RayDifferential {
            rx_o: r.o + (self.rx_o - r.o) * s,
            rx_d: r.d + (self.rx_d - r.d) * s,
            ry_o: r.o + (self.ry_o - r.o) * s,
            ry_d: r.d + (self.ry_d - r.d) * s,
        }
    }
}

/// An axis-aligned bounding box; empty when `min > max`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bounds3 {
    /// Lower corner.
    pub min: Vec3,
    /// Upper corner.
    pub max: Vec3,
}

impl Default for Bounds3 {
    fn default() -> Self {
        Bounds3::EMPTY
    }
}

impl Bounds3 {
    /// The empty box (union identity).
    pub const EMPTY: Bounds3 = Bounds3 {
        min: Vec3::splat(f32::INFINITY),
        max: Vec3::splat(f32::NEG_INFINITY),
    };

    /// The box holding one point.
    #[inline]
    pub fn from_point(p: Vec3) -> Self {
        Bounds3 { min: p, max: p }
    }

    /// Smallest box holding both.
    #[inline]
    pub fn union(self, o: Bounds3) -> Bounds3 {
        Bounds3 {
            min: self.min.min(o.min),
            max: self.max.max(o.max),
        }
    }

    /// Smallest box holding `self` and `p`.
    #[inline]
    pub fn union_point(self, p: Vec3) -> Bounds3 {
        Bounds3 {
            min: self.min.min(p),
            max: self.max.max(p),
        }
    }

    /// True if the box holds no point.
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.min.x > self.max.x || self.min.y > self.max.y || self.min.z > self.max.z
    }

    /// `max - min`.
    #[inline]
    pub fn diagonal(&self) -> Vec3 {
        self.max - self.min
    }

    /// Centre point.
    #[inline]
    pub fn centroid(&self) -> Vec3 {
        (self.min + self.max) * 0.5
    }

    /// Surface area (0 for an empty box).
    #[inline]
    pub fn surface_area(&self) -> f32 {
        if self.is_empty() {
            return 0.0;
        }
        let d = self.diagonal();
        2.0 * (d.x * d.y + d.y * d.z + d.z * d.x)
    }

    /// Index of the longest axis (0, 1 or 2).
    #[inline]
    pub fn max_extent(&self) -> usize {
        let d = self.diagonal();
        if d.x > d.y && d.x > d.z {
            0
        } else if d.y > d.z {
            1
        } else {
            2
        }
    }

    /// Bounding sphere (centre, radius).
    pub fn bounding_sphere(&self) -> (Vec3, f32) {
        let c = self.centroid();
        (
            c,
            if self.is_empty() {
                0.0
            } else {
                (self.max - c).length()
            },
        )
    }
}

/// A 4×4 transform with its inverse (pbrt's `Transform`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transform {
    /// The matrix.
    pub m: Mat4,
    /// Its inverse.
    pub inv: Mat4,
}

impl Default for Transform {
    fn default() -> Self {
        Transform::IDENTITY
    }
}

impl Transform {
    /// The identity.
    pub const IDENTITY: Transform = Transform {
        m: Mat4::IDENTITY,
        inv: Mat4::IDENTITY,
    };

    /// From a matrix (computes the inverse). `None` if it is singular.
    pub fn from_matrix(m: Mat4) -> Option<Self> {
        let det = m.determinant();
        if det == 0.0 || !det.is_finite() {
            return None;
        }
        Some(Transform {
            m,
            inv: m.inverse(),
        })
    }

    /// Translation by `d`.
    pub fn translate(d: Vec3) -> Self {
        Transform {
            m: Mat4::from_translation(d),
            inv: Mat4::from_translation(-d),
        }
    }

    /// Non-uniform scale. `None` if a factor is zero.
    pub fn scale(s: Vec3) -> Option<Self> {
        if s.x == 0.0 || s.y == 0.0 || s.z == 0.0 {
            return None;
        }
        Some(Transform {
            m: Mat4::from_scale(s),
            inv: Mat4::from_scale(Vec3::ONE / s),
        })
    }

    /// Rotation by `degrees` about `axis` (pbrt's `Rotate`). `None` for a zero axis.
    pub fn rotate(degrees: f32, axis: Vec3) -> Option<Self> {
        let a = axis.try_normalize()?;
        let m = Mat4::from_axis_angle(a, degrees.to_radians());
        Some(Transform {
            m,
            inv: m.transpose(),
        })
    }

    /// pbrt-v2/v3's `LookAt`: the *world-to-camera* transform of a camera at
    /// `eye` looking at `look` with `up` (left-handed: camera x = up × dir).
    /// `None` if `up` is parallel to the viewing direction.
    pub fn look_at(eye: Vec3, look: Vec3, up: Vec3) -> Option<Self> {
        let dir = (look - eye).try_normalize()?;
        let right = up.try_normalize()?.cross(dir).try_normalize()?;
        let new_up = dir.cross(right);
        let camera_to_world = Mat4::from_cols(
            right.extend(0.0),
            new_up.extend(0.0),
            dir.extend(0.0),
            eye.extend(1.0),
        );
        Some(Transform {
            m: camera_to_world.inverse(),
            inv: camera_to_world,
        })
    }

    /// The inverse transform.
    #[inline]
    pub fn inverse(&self) -> Transform {
        Transform {
            m: self.inv,
            inv: self.m,
        }
    }

    /// `self ∘ o`: applies `o` first, then `self`.
    #[inline]
    pub fn then_after(&self, o: &Transform) -> Transform {
        Transform {
            m: self.m * o.m,
            inv: o.inv * self.inv,
        }
    }

    /// Transforms a point (with homogeneous divide).
    #[inline]
    pub fn point(&self, p: Vec3) -> Vec3 {
        let v = self.m * Vec4::new(p.x, p.y, p.z, 1.0);
        if v.w == 1.0 {
            v.truncate()
        } else {
            v.truncate() / v.w
        }
    }

    /// Transforms a direction.
    #[inline]
    pub fn vector(&self, v: Vec3) -> Vec3 {
        self.m.transform_vector3(v)
    }

    /// Transforms a surface normal (by the inverse transpose).
    #[inline]
    pub fn normal(&self, n: Vec3) -> Vec3 {
        self.inv.transpose().transform_vector3(n)
    }

    /// Transforms a ray (origin and direction; keeps `t_max` and `time`).
    #[inline]
    pub fn ray(&self, r: &Ray) -> Ray {
        Ray {
            o: self.point(r.o),
            d: self.vector(r.d),
            t_max: r.t_max,
            time: r.time,
        }
    }

    /// Bounds of the transformed box (all eight corners).
    pub fn bounds(&self, b: &Bounds3) -> Bounds3 {
        if b.is_empty() {
            return *b;
        }
        let mut out = Bounds3::EMPTY;
        for i in 0..8 {
            let c = Vec3::new(
                if i & 1 == 0 { b.min.x } else { b.max.x },
                if i & 2 == 0 { b.min.y } else { b.max.y },
                if i & 4 == 0 { b.min.z } else { b.max.z },
            );
            out = out.union_point(self.point(c));
        }
        out
    }

    /// True if the transform flips handedness (negative determinant of the
    /// upper 3×3), which flips the orientation of shapes' normals.
    pub fn swaps_handedness(&self) -> bool {
        glam::Mat3::from_mat4(self.m).determinant() < 0.0
    }

    /// True if this is the identity.
    pub fn is_identity(&self) -> bool {
        self.m == Mat4::IDENTITY
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn look_at_maps_eye_to_origin_and_look_to_plus_z() {
        let t = Transform::look_at(Vec3::new(1.0, 2.0, 3.0), Vec3::new(1.0, 2.0, 10.0), Vec3::Y)
            .unwrap();
        assert!(t.point(Vec3::new(1.0, 2.0, 3.0)).length() < 1e-6);
        let p = t.point(Vec3::new(1.0, 2.0, 10.0));
        assert!((p - Vec3::new(0.0, 0.0, 7.0)).length() < 1e-5);
        // Up stays +y in camera space; camera x = up × dir (left-handed).
        let up = t.vector(Vec3::Y);
        assert!((up - Vec3::Y).length() < 1e-6);
        let right = t.vector(Vec3::Y.cross(Vec3::Z));
        assert!((right - Vec3::X).length() < 1e-6);
    }

    #[test]
    fn rotate_and_inverse_compose_to_identity() {
        let r = Transform::rotate(37.0, Vec3::new(1.0, 2.0, 3.0)).unwrap();
        let t = Transform::translate(Vec3::new(4.0, 5.0, 6.0));
        let c = t.then_after(&r);
        let p = Vec3::new(0.3, -0.7, 2.0);
        let back = c.inverse().point(c.point(p));
        assert!((back - p).length() < 1e-5);
        assert!(!c.swaps_handedness());
        assert!(
            Transform::scale(Vec3::new(-1.0, 1.0, 1.0))
                .unwrap()
                .swaps_handedness()
        );
    }
}
