//! The Mitchell–Netravali filter.

use super::Filter;

/// The Mitchell–Netravali piecewise cubic with parameters B and C
/// (Mitchell and Netravali, "Reconstruction Filters in Computer Graphics",
/// SIGGRAPH 1988), whose natural support [-2, 2] is stretched to the radius:
/// `f(x) = k(2x / r)`, as pbrt's `MitchellFilter`.
#[derive(Clone, Copy, Debug)]
pub struct MitchellFilter {
    radius: [f32; 2],
    /// The cubic's coefficients on |t| < 1 (t³, t², 1), from B and C.
    inner: [f32; 3],
    /// The cubic's coefficients on 1 ≤ |t| < 2 (t³, t², t, 1).
    outer: [f32; 4],
}

impl MitchellFilter {
    /// A Mitchell filter of the given radius and (B, C).
    pub fn new(radius: [f32; 2], b: f32, c: f32) -> Self {
        MitchellFilter {
            radius,
            inner: [
                12.0 - 9.0 * b - 6.0 * c,
                -18.0 + 12.0 * b + 6.0 * c,
                6.0 - 2.0 * b,
            ],
            outer: [
                -b - 6.0 * c,
                6.0 * b + 30.0 * c,
                -12.0 * b - 48.0 * c,
                8.0 * b + 24.0 * c,
            ],
        }
    }

    /// The cubic `k(t)` on its natural support, `|t| ≤ 2`.
    #[inline]
    pub fn cubic(&self, t: f32) -> f32 {
        let t = t.abs();
        let v = if t < 1.0 {
            let [k3, k2, k0] = self.inner;
            k3 * t * t * t + k2 * t * t + k0
        } else if t < 2.0 {
            let [k3, k2, k1, k0] = self.outer;
            k3 * t * t * t + k2 * t * t + k1 * t + k0
        } else {
            0.0
        };
        v / 6.0
    }
}

impl Filter for MitchellFilter {
    fn name(&self) -> &'static str {
        "mitchell"
    }
    fn radius(&self) -> [f32; 2] {
        self.radius
    }
    fn eval_x(&self, x: f32) -> f32 {
        if x.abs() >= self.radius[0] {
            0.0
        } else {
            self.cubic(2.0 * x / self.radius[0])
        }
    }
    fn eval_y(&self, y: f32) -> f32 {
        if y.abs() >= self.radius[1] {
            0.0
        } else {
            self.cubic(2.0 * y / self.radius[1])
        }
    }
}
