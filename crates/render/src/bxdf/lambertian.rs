//! Lambertian (ideal diffuse) reflection.

use glam::Vec3;
use nyquist_scene::Rgb;

use super::INV_PI;

/// `f = R / π` on wo's side.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lambertian {
    /// Reflectance (albedo).
    pub r: Rgb,
}

impl Lambertian {
    /// `f(wo, wi)`; the BSDF only asks for reflection pairs.
    #[inline]
    pub fn f(&self, _wo: Vec3, _wi: Vec3) -> Rgb {
        self.r * INV_PI
    }
}
