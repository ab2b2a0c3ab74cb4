//! The truncated Gaussian filter.

use super::Filter;

/// `exp(-alpha x²) - exp(-alpha r²)` per axis, clamped at 0, so that it
/// reaches zero at the radius (pbrt's `GaussianFilter`).
#[derive(Clone, Copy, Debug)]
pub struct GaussianFilter {
    radius: [f32; 2],
    alpha: f32,
    edge: [f32; 2],
}

impl GaussianFilter {
    /// A Gaussian of falloff `alpha`, truncated at `radius` pixels.
    pub fn new(radius: [f32; 2], alpha: f32) -> Self {
        let edge = [
            (-alpha * radius[0] * radius[0]).exp(),
            (-alpha * radius[1] * radius[1]).exp(),
        ];
        GaussianFilter {
            radius,
            alpha,
            edge,
        }
    }

    fn g(&self, d: f32, edge: f32) -> f32 {
        ((-self.alpha * d * d).exp() - edge).max(0.0)
    }
}

impl Filter for GaussianFilter {
    fn name(&self) -> &'static str {
        "gaussian"
    }
    fn radius(&self) -> [f32; 2] {
        self.radius
    }
    fn eval_x(&self, x: f32) -> f32 {
        if x.abs() > self.radius[0] {
            0.0
        } else {
            self.g(x, self.edge[0])
        }
    }
    fn eval_y(&self, y: f32) -> f32 {
        if y.abs() > self.radius[1] {
            0.0
        } else {
            self.g(y, self.edge[1])
        }
    }
}
