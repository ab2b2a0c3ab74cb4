//! The triangle (tent) filter.

use super::Filter;

/// `max(0, r - |x|)` per axis (pbrt's `TriangleFilter`).
#[derive(Clone, Copy, Debug)]
pub struct TriangleFilter {
    radius: [f32; 2],
}

impl TriangleFilter {
    /// A tent of the given radius in pixels.
    pub fn new(radius: [f32; 2]) -> Self {
        TriangleFilter { radius }
    }
}

impl Filter for TriangleFilter {
    fn name(&self) -> &'static str {
        "triangle"
    }
    fn radius(&self) -> [f32; 2] {
        self.radius
    }
    fn eval_x(&self, x: f32) -> f32 {
        (self.radius[0] - x.abs()).max(0.0)
    }
    fn eval_y(&self, y: f32) -> f32 {
        (self.radius[1] - y.abs()).max(0.0)
    }
}
