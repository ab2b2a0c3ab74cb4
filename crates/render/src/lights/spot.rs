//! The spot light.

use glam::Vec3;
use nyquist_scene::Rgb;

use super::{Light, LightSample, Visibility};

/// A point light inside a cone: full intensity within `coneangle −
/// conedelta` of the axis, none beyond `coneangle`, a `δ⁴` falloff between
/// (δ the normalised cosine; pbrt-v3's spot light), or pbrt-v4's smoothstep
/// `δ²(3 − 2δ)`.
#[derive(Clone, Copy, Debug)]
pub struct SpotLight {
    p: Vec3,
    axis: Vec3,
    i: Rgb,
    cos_total: f32,
    cos_falloff: f32,
    /// pbrt-v4's smoothstep falloff instead of pbrt-v3's δ⁴.
    pub smoothstep: bool,
}

impl SpotLight {
    /// A spot at `p` pointing along unit `axis`, angles in degrees.
    pub fn new(p: Vec3, axis: Vec3, i: Rgb, cone_angle: f32, cone_delta: f32) -> Self {
        SpotLight {
            p,
            axis,
            i,
            cos_total: cone_angle.to_radians().cos(),
            cos_falloff: (cone_angle - cone_delta).to_radians().cos(),
            smoothstep: false,
        }
    }

    /// Intensity factor for a direction `w` (unit) leaving the light.
    pub fn falloff(&self, w: Vec3) -> f32 {
        let c = w.dot(self.axis);
        if c < self.cos_total {
            0.0
        } else if c >= self.cos_falloff {
            1.0
        } else {
            let d = (c - self.cos_total) / (self.cos_falloff - self.cos_total);
            if self.smoothstep {
                d * d * (3.0 - 2.0 * d)
            } else {
                d * d * d * d
            }
        }
    }
}

impl Light for SpotLight {
    fn is_delta(&self) -> bool {
        true
    }
    fn sample_li(&self, p: Vec3, _u: [f32; 2]) -> Option<LightSample> {
        let d = self.p - p;
        let r2 = d.length_squared();
        if r2 == 0.0 {
            return None;
        }
        let wi = d / r2.sqrt();
        Some(LightSample {
            wi,
            li: self.i * (self.falloff(-wi) / r2),
            pdf: 1.0,
            vis: Visibility::Point {
                p: self.p,
                p_error: Vec3::ZERO,
                n: Vec3::ZERO,
            },
        })
    }
    fn pdf_li(&self, _p: Vec3, _wi: Vec3) -> f32 {
        0.0
    }
    /// pbrt-v3's approximation: the cone's solid angle at the middle of the falloff.
    fn power(&self, _scene_radius: f32) -> Rgb {
        self.i * (2.0 * std::f32::consts::PI * (1.0 - 0.5 * (self.cos_falloff + self.cos_total)))
    }
}
