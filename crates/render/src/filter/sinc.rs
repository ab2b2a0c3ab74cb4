//! The Lanczos-windowed sinc filter.

use super::Filter;

/// `sinc(x) · sinc(x / tau)` inside the radius, 0 outside, with
/// `sinc(x) = sin(πx)/(πx)` (pbrt-v3's `LanczosSincFilter`).
#[derive(Clone, Copy, Debug)]
pub struct LanczosSincFilter {
    radius: [f32; 2],
    tau: f32,
}

fn sinc(x: f32) -> f32 {
    let x = x.abs();
    if x < 1e-5 {
        1.0
    } else {
        let px = std::f32::consts::PI * x;
        px.sin() / px
    }
}

impl LanczosSincFilter {
    /// A windowed sinc of the given radius and window parameter `tau`.
    pub fn new(radius: [f32; 2], tau: f32) -> Self {
        LanczosSincFilter { radius, tau }
    }

    fn windowed(&self, x: f32, r: f32) -> f32 {
        if x.abs() > r {
            0.0
        } else {
            sinc(x) * sinc(x / self.tau)
        }
    }
}

impl Filter for LanczosSincFilter {
    fn name(&self) -> &'static str {
        "sinc"
    }
    fn radius(&self) -> [f32; 2] {
        self.radius
    }
    fn eval_x(&self, x: f32) -> f32 {
        self.windowed(x, self.radius[0])
    }
    fn eval_y(&self, y: f32) -> f32 {
        self.windowed(y, self.radius[1])
    }
}
