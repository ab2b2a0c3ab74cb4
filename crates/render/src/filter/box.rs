//! The box filter.

use super::Filter;

/// Weight 1 inside the radius, 0 outside (pbrt's `BoxFilter`).
#[derive(Clone, Copy, Debug)]
pub struct BoxFilter {
    radius: [f32; 2],
}

impl BoxFilter {
    /// A box of the given radius (half-width) in pixels.
    pub fn new(radius: [f32; 2]) -> Self {
        BoxFilter { radius }
    }
}

impl Filter for BoxFilter {
    fn name(&self) -> &'static str {
        "box"
    }
    fn radius(&self) -> [f32; 2] {
        self.radius
    }
    fn eval_x(&self, x: f32) -> f32 {
        if x.abs() <= self.radius[0] { 1.0 } else { 0.0 }
    }
    fn eval_y(&self, y: f32) -> f32 {
        if y.abs() <= self.radius[1] { 1.0 } else { 0.0 }
    }
    fn is_pixel_box(&self) -> bool {
        self.radius == [0.5, 0.5]
    }
}
