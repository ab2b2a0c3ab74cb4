//! Diffuse area lights.

use std::sync::Arc;

use glam::Vec3;
use nyquist_scene::{Rgb, Shape};

use super::{Light, LightSample, Visibility};

/// Uniform emitted radiance `L` from one shape (or one mesh triangle), on
/// the side its normal points to unless two-sided. Sampled with the
/// shape's [`Shape::sample_toward`] (solid-angle density). A mesh's
/// triangles are lights of the concrete [`Triangle`] type, whose sampling
/// then compiles into the light's (one square root for the distance that
/// both the density and the direction need); other shapes are `dyn Shape`.
///
/// [`Triangle`]: nyquist_scene::shapes::Triangle
pub struct DiffuseAreaLight<S: ?Sized = dyn Shape> {
    /// The emitter.
    pub shape: Arc<S>,
    /// Emitted radiance.
    pub l: Rgb,
    /// Emits on both sides.
    pub two_sided: bool,
    /// Samples per shading point.
    pub n_samples: u32,
}

// By hand: derived, it would ask for `S: Clone`, which `dyn Shape` is not.
impl<S: ?Sized> Clone for DiffuseAreaLight<S> {
    fn clone(&self) -> Self {
        DiffuseAreaLight {
            shape: self.shape.clone(),
            l: self.l,
            two_sided: self.two_sided,
            n_samples: self.n_samples,
        }
    }
}

impl<S: Shape + ?Sized> std::fmt::Debug for DiffuseAreaLight<S> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("DiffuseAreaLight")
            .field("l", &self.l)
            .field("two_sided", &self.two_sided)
            .field("n_samples", &self.n_samples)
            .field("area", &self.shape.area())
            .finish()
    }
}

impl<S: Shape + ?Sized> Light for DiffuseAreaLight<S> {
    fn is_delta(&self) -> bool {
        false
    }
    fn emitting_triangle(&self) -> Option<(&nyquist_scene::shapes::Triangle, Rgb, bool)> {
        self.shape
            .as_triangle()
            .map(|t| (t, self.l, self.two_sided))
    }
    fn n_samples(&self) -> u32 {
        self.n_samples
    }
    fn sample_li(&self, p: Vec3, u: [f32; 2]) -> Option<LightSample> {
        let s = self.shape.sample_toward(p, u)?;
        let d = s.p - p;
        let len = d.length();
        if s.pdf.is_nan() || s.pdf <= 0.0 || len == 0.0 || !s.pdf.is_finite() {
            return None;
        }
        let wi = d / len;
        Some(LightSample {
            wi,
            li: self.l_emit(s.n, -wi),
            pdf: s.pdf,
            vis: Visibility::Point {
                p: s.p,
                p_error: s.p_error,
                n: s.n,
            },
        })
    }
    fn pdf_li(&self, p: Vec3, wi: Vec3) -> f32 {
        self.shape.pdf_toward(p, wi)
    }
    fn power(&self, _scene_radius: f32) -> Rgb {
        let sides = if self.two_sided { 2.0 } else { 1.0 };
        self.l * (sides * std::f32::consts::PI * self.shape.area())
    }
    fn l_emit(&self, n: Vec3, w: Vec3) -> Rgb {
        if self.two_sided || n.dot(w) > 0.0 {
            self.l
        } else {
            Rgb::BLACK
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lights_of_any_shape_type_clone() {
        fn clones<T: Clone>() {}
        clones::<DiffuseAreaLight>();
        clones::<DiffuseAreaLight<nyquist_scene::shapes::Triangle>>();
    }
}
