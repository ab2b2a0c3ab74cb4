//! The checkerboard texture, 2D and 3D.

use std::sync::Arc;

use super::mapping::{TextureMapping2D, TextureMapping3D};
use super::{TexValue, Texture, TextureEvalContext};

/// How the 2D checkerboard is antialiased.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AaMode {
    /// Point-sample the checks (the study's aliasing case).
    None,
    /// Box-filter the checks over the footprint `[s ± Δs] × [t ± Δt]`,
    /// `Δ = max(|∂/∂x|, |∂/∂y|)`, in closed form (pbrt's `closedform`).
    ClosedForm,
}

/// Checks of `tex1` (where ⌊s⌋ + ⌊t⌋ is even) and `tex2`.
#[derive(Debug)]
pub struct Checkerboard2D<T> {
    /// The (s, t) mapping.
    pub mapping: TextureMapping2D,
    /// Even checks.
    pub tex1: Arc<dyn Texture<T>>,
    /// Odd checks.
    pub tex2: Arc<dyn Texture<T>>,
    /// Antialiasing.
    pub aa: AaMode,
}

/// The integral of the 1D square wave that is 0 on [2k, 2k+1) and 1 on
/// [2k+1, 2k+2), from 0 to x.
fn bump_integral(x: f32) -> f32 {
    let h = (x / 2.0).floor();
    h + 2.0 * (x / 2.0 - h - 0.5).max(0.0)
}

impl<T: TexValue> Texture<T> for Checkerboard2D<T> {
    fn evaluate(&self, ctx: &TextureEvalContext) -> T {
        let c = self.mapping.map(ctx);
        let [s, t] = c.st;
        let point = || {
            if ((s.floor() as i64) + (t.floor() as i64)).rem_euclid(2) == 0 {
                self.tex1.evaluate(ctx)
            } else {
                self.tex2.evaluate(ctx)
            }
        };
        match self.aa {
            AaMode::None => point(),
            AaMode::ClosedForm => {
                let ds = c.dstdx[0].abs().max(c.dstdy[0].abs());
                let dt = c.dstdx[1].abs().max(c.dstdy[1].abs());
                let (s0, s1, t0, t1) = (s - ds, s + ds, t - dt, t + dt);
                if s0.floor() == s1.floor() && t0.floor() == t1.floor() {
                    return point();
                }
                // Fraction of the footprint in odd checks: with a(x) the odd
                // fraction along one axis, the 2D odd fraction is
                // a_s + a_t - 2 a_s a_t.
                let si = (bump_integral(s1) - bump_integral(s0)) / (2.0 * ds);
                let ti = (bump_integral(t1) - bump_integral(t0)) / (2.0 * dt);
                let si = if ds > 0.0 {
                    si
                } else if ((s.floor() as i64).rem_euclid(2)) == 1 {
                    1.0
                } else {
                    0.0
                };
                let ti = if dt > 0.0 {
                    ti
                } else if ((t.floor() as i64).rem_euclid(2)) == 1 {
                    1.0
                } else {
                    0.0
                };
                let mut area2 = si + ti - 2.0 * si * ti;
                if ds > 1.0 || dt > 1.0 {
                    area2 = 0.5;
                }
                self.tex1
                    .evaluate(ctx)
                    .scaled(1.0 - area2)
                    .plus(self.tex2.evaluate(ctx).scaled(area2))
            }
        }
    }
}

/// Solid 3D checks of unit size in texture space.
#[derive(Debug)]
pub struct Checkerboard3D<T> {
    /// Texture-space point.
    pub mapping: TextureMapping3D,
    /// Even cells.
    pub tex1: Arc<dyn Texture<T>>,
    /// Odd cells.
    pub tex2: Arc<dyn Texture<T>>,
}

impl<T: TexValue> Texture<T> for Checkerboard3D<T> {
    fn evaluate(&self, ctx: &TextureEvalContext) -> T {
        let (p, _, _) = self.mapping.map(ctx);
        let sum = p.x.floor() as i64 + p.y.floor() as i64 + p.z.floor() as i64;
        if sum.rem_euclid(2) == 0 {
            self.tex1.evaluate(ctx)
        } else {
            self.tex2.evaluate(ctx)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::ConstantTexture;
    use super::*;
    use glam::Vec3;
    use nyquist_scene::Transform;

    fn board(aa: AaMode) -> Checkerboard2D<f32> {
        Checkerboard2D {
            mapping: TextureMapping2D::Uv {
                scale: [1.0, 1.0],
                delta: [0.0, 0.0],
            },
            tex1: Arc::new(ConstantTexture(1.0)),
            tex2: Arc::new(ConstantTexture(0.0)),
            aa,
        }
    }

    fn ctx(u: f32, v: f32, du: f32, dv: f32) -> TextureEvalContext {
        TextureEvalContext {
            uv: [u, v],
            duv: [du, 0.0, 0.0, dv],
            ..Default::default()
        }
    }

    #[test]
    fn point_sampled_checks() {
        let b = board(AaMode::None);
        assert_eq!(b.evaluate(&ctx(0.5, 0.5, 0.0, 0.0)), 1.0);
        assert_eq!(b.evaluate(&ctx(1.5, 0.5, 0.0, 0.0)), 0.0);
        assert_eq!(b.evaluate(&ctx(-0.5, 0.5, 0.0, 0.0)), 0.0);
        assert_eq!(b.evaluate(&ctx(-0.5, -0.5, 0.0, 0.0)), 1.0);
        // Large footprints are ignored without filtering.
        assert_eq!(b.evaluate(&ctx(0.5, 0.5, 10.0, 10.0)), 1.0);
    }

    #[test]
    fn closed_form_is_the_box_filtered_average() {
        let b = board(AaMode::ClosedForm);
        // Footprint inside one check: the point value.
        assert_eq!(b.evaluate(&ctx(0.5, 0.5, 0.2, 0.2)), 1.0);
        // Footprint [0.5, 1.5] x [0.4, 0.6]: half even, half odd.
        assert!((b.evaluate(&ctx(1.0, 0.5, 0.5, 0.1)) - 0.5).abs() < 1e-6);
        // Footprint [0.75, 1.25] x [0.25, 0.75]: 0.5 in each; [0.8, 1.4] x inside t: 1/3 even.
        let v = b.evaluate(&ctx(1.1, 0.5, 0.3, 0.1));
        assert!((v - 0.2 / 0.6).abs() < 1e-5, "{v}");
        // Very large footprints average to 1/2.
        assert_eq!(b.evaluate(&ctx(0.3, 0.3, 5.0, 5.0)), 0.5);
        // Compare with a brute-force box average.
        let (s, t, ds, dt) = (2.3f32, -0.7f32, 0.45f32, 0.8f32);
        let n = 400;
        let mut acc = 0.0f64;
        for i in 0..n {
            for j in 0..n {
                let x = s - ds + 2.0 * ds * (i as f32 + 0.5) / n as f32;
                let y = t - dt + 2.0 * dt * (j as f32 + 0.5) / n as f32;
                acc += if (x.floor() as i64 + y.floor() as i64).rem_euclid(2) == 0 {
                    1.0
                } else {
                    0.0
                };
            }
        }
        let brute = acc / (n * n) as f64;
        let v = b.evaluate(&ctx(s, t, ds, dt)) as f64;
        assert!((v - brute).abs() < 5e-3, "{v} vs {brute}");
    }

    #[test]
    fn solid_checks() {
        let b = Checkerboard3D {
            mapping: TextureMapping3D::new(&Transform::IDENTITY),
            tex1: Arc::new(ConstantTexture(1.0f32)),
            tex2: Arc::new(ConstantTexture(0.0f32)),
        };
        let at = |x, y, z| {
            b.evaluate(&TextureEvalContext {
                p: Vec3::new(x, y, z),
                ..Default::default()
            })
        };
        assert_eq!(at(0.5, 0.5, 0.5), 1.0);
        assert_eq!(at(1.5, 0.5, 0.5), 0.0);
        assert_eq!(at(1.5, 1.5, 0.5), 1.0);
        assert_eq!(at(-0.5, 0.5, 0.5), 0.0);
    }
}
