//! Bump mapping: a float texture displaces the surface along its normal,
//! which tilts the shading normal (pbrt's `Material::Bump`).

use std::sync::Arc;

use glam::Vec3;
use nyquist_scene::SurfaceInteraction;

use super::Material;
use crate::bxdf::Bsdf;
use crate::textures::{FloatTexture, TextureEvalContext};

/// A material whose shading normal is perturbed by the displacement
/// texture `bump`: the surface `p + d(u, v) n(u, v)` has
/// `∂p'/∂u = ∂p/∂u + (∂d/∂u) n + d ∂n/∂u` (and likewise in v), and its
/// normal is `∂p'/∂u × ∂p'/∂v`. As in pbrt, `∂d/∂u` and `∂d/∂v` are forward
/// differences over half the pixel footprint in u and v (`du = ½(|∂u/∂x| +
/// |∂u/∂y|)` from the ray differentials; 0.0005 without them), and
/// `∂n/∂u`, `∂n/∂v` are the shape's (its curvature for quadrics, the change
/// of the interpolated normal for meshes with normals, zero for flat
/// surfaces). `∂p/∂u` and `∂p/∂v` are taken in the shading tangent plane
/// (projected off the shading normal), so that a constant displacement
/// keeps an interpolated normal.
#[derive(Debug)]
pub struct Bumped {
    /// The material being bumped.
    pub inner: Arc<dyn Material>,
    /// Displacement along the normal.
    pub bump: FloatTexture,
}

/// Half the footprint of a pixel along one parameter (pbrt's bump step).
fn step(d_dx: f32, d_dy: f32) -> f32 {
    let d = 0.5 * (d_dx.abs() + d_dy.abs());
    if d == 0.0 { 0.0005 } else { d }
}

/// The interaction with the shading frame of the displaced surface.
pub fn bump_interaction(
    si: &SurfaceInteraction,
    ctx: &TextureEvalContext,
    bump: &FloatTexture,
) -> SurfaceInteraction {
    let [dudx, dudy, dvdx, dvdy] = ctx.duv;
    let (du, dv) = (step(dudx, dudy), step(dvdx, dvdy));
    let n = si.shading_n;
    let dpdu = si.shading_dpdu - n * n.dot(si.shading_dpdu);
    let dpdv = si.dpdv - n * n.dot(si.dpdv);
    let shifted = |dp: Vec3, dn: Vec3, duv: [f32; 2], h: f32| {
        let mut c = *ctx;
        c.p = ctx.p + dp * h;
        c.n = (ctx.n + dn * h).try_normalize().unwrap_or(ctx.n);
        c.uv = [ctx.uv[0] + duv[0], ctx.uv[1] + duv[1]];
        c
    };
    let d0 = bump.evaluate(ctx);
    let d_u = bump.evaluate(&shifted(dpdu, si.dndu, [du, 0.0], du));
    let d_v = bump.evaluate(&shifted(dpdv, si.dndv, [0.0, dv], dv));
    let dpdu2 = dpdu + n * ((d_u - d0) / du) + si.dndu * d0;
    let dpdv2 = dpdv + n * ((d_v - d0) / dv) + si.dndv * d0;
    let mut out = *si;
    let Some(mut ns) = dpdu2.cross(dpdv2).try_normalize() else {
        return out;
    };
    // On the side of the geometric normal (pbrt's SetShadingGeometry).
    if ns.dot(si.n) < 0.0 {
        ns = -ns;
    }
    out.shading_n = ns;
    out.shading_dpdu = dpdu2;
    out
}

impl Material for Bumped {
    fn bsdf(&self, si: &SurfaceInteraction, ctx: &TextureEvalContext) -> Option<Bsdf> {
        let b = bump_interaction(si, ctx, &self.bump);
        self.inner.bsdf(&b, ctx)
    }
    fn uses_normal_derivatives(&self) -> bool {
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::textures::Texture;

    #[derive(Debug)]
    struct Ramp(f32);
    impl Texture<f32> for Ramp {
        fn evaluate(&self, ctx: &TextureEvalContext) -> f32 {
            self.0 * ctx.uv[0]
        }
    }

    #[test]
    fn a_linear_ramp_tilts_the_normal_by_its_slope() {
        let si = SurfaceInteraction {
            n: Vec3::Z,
            shading_n: Vec3::Z,
            dpdu: Vec3::X,
            dpdv: Vec3::Y,
            shading_dpdu: Vec3::X,
            uv: [0.3, 0.4],
            ..Default::default()
        };
        let ctx = TextureEvalContext::from_interaction(&si);
        let b = bump_interaction(&si, &ctx, &(Arc::new(Ramp(0.1)) as FloatTexture));
        // dp/du' = (1, 0, 0.1): n' = normalize(-0.1, 0, 1).
        assert!(
            (b.shading_n - Vec3::new(-0.1, 0.0, 1.0).normalize()).length() < 1e-4,
            "{:?}",
            b.shading_n
        );
        assert_eq!(b.n, Vec3::Z);
        let flat = bump_interaction(&si, &ctx, &(Arc::new(Ramp(0.0)) as FloatTexture));
        assert!((flat.shading_n - Vec3::Z).length() < 1e-6);
    }

    /// `d = a sin(k u)`.
    #[derive(Debug)]
    struct Sine {
        a: f32,
        k: f32,
    }
    impl Texture<f32> for Sine {
        fn evaluate(&self, ctx: &TextureEvalContext) -> f32 {
            self.a * (self.k * ctx.uv[0]).sin()
        }
    }

    #[derive(Debug)]
    struct Constant(f32);
    impl Texture<f32> for Constant {
        fn evaluate(&self, _ctx: &TextureEvalContext) -> f32 {
            self.0
        }
    }

    /// The plane z = 0 with (u, v) = (x, y), hit at (u, v) by a ray straight
    /// down whose differential rays are `h` apart in x and y.
    fn plane_hit(u: f32, v: f32, h: f32) -> (SurfaceInteraction, TextureEvalContext) {
        use nyquist_scene::geometry::RayDifferential;
        let si = SurfaceInteraction {
            p: Vec3::new(u, v, 0.0),
            n: Vec3::Z,
            shading_n: Vec3::Z,
            dpdu: Vec3::X,
            dpdv: Vec3::Y,
            shading_dpdu: Vec3::X,
            uv: [u, v],
            ..Default::default()
        };
        let rd = RayDifferential {
            rx_o: Vec3::new(u + h, v, 1.0),
            rx_d: -Vec3::Z,
            ry_o: Vec3::new(u, v + h, 1.0),
            ry_d: -Vec3::Z,
        };
        let ctx = TextureEvalContext::with_differentials(&si, Some(&rd));
        (si, ctx)
    }

    #[test]
    fn a_sine_bump_on_a_plane_tilts_the_normal_as_its_closed_form() {
        // d = a sin(k u) on z = 0: the displaced surface (u, v, d) has the
        // normal (−a k cos(k u), 0, 1) / |…|. pbrt's scheme takes ∂d/∂u as a
        // forward difference over du = ½(|∂u/∂x| + |∂u/∂y|), here h/2 from
        // the ray differentials, so it is off by at most a k² du / 2 in slope.
        let (a, k) = (0.05f32, 20.0f32);
        let bump: FloatTexture = Arc::new(Sine { a, k });
        for h in [0.02f32, 0.002, 0.0002] {
            let du = 0.5 * h;
            let mut worst = 0.0f32;
            for i in 0..50 {
                let u = 0.013 + i as f32 * 0.0417;
                let (si, ctx) = plane_hit(u, 0.3, h);
                assert!((ctx.duv[0] - h).abs() < 1e-6 * h.max(1.0) && ctx.duv[1] == 0.0);
                let b = bump_interaction(&si, &ctx, &bump);
                let slope = a * k * (k * u).cos();
                let exact = Vec3::new(-slope, 0.0, 1.0).normalize();
                // The forward difference itself, in f64.
                let fd = (a as f64) * (((k * (u + du)) as f64).sin() - ((k * u) as f64).sin())
                    / du as f64;
                let want = Vec3::new(-fd as f32, 0.0, 1.0).normalize();
                // f32 rounding of u + du changes the step by up to an ulp of u.
                let rounding = a * k * (u * 1.2e-7) / du + 1e-5;
                assert!(
                    (b.shading_n - want).length() < rounding,
                    "u {u}, h {h}: {:?} vs the forward difference's {want:?}",
                    b.shading_n
                );
                // Against the closed form, within the forward difference's error.
                let bound = 0.5 * a * k * k * du + rounding;
                let tilt = (b.shading_n.x / b.shading_n.z + slope).abs();
                assert!(tilt <= bound, "u {u}, h {h}: slope error {tilt} > {bound}");
                worst = worst.max((b.shading_n - exact).length());
                assert_eq!(b.n, Vec3::Z);
                assert!(b.shading_n.y.abs() < 1e-6);
            }
            eprintln!("h {h}: worst normal error {worst}");
            // First order: the error shrinks with the footprint.
            assert!(worst <= 0.5 * a * k * k * du + 2e-3, "h {h}: {worst}");
            assert!(h > 0.001 || worst < 0.01, "h {h}: {worst}");
        }
    }

    #[test]
    fn a_ramp_on_a_sphere_uses_the_normals_derivative() {
        // Unit sphere at θ = π/2, φ = 0 with pbrt's parameterisation
        // (u = φ / 2π, v from θ = π down to 0): p = n = (1, 0, 0),
        // ∂p/∂u = (0, 2π, 0), ∂p/∂v = (0, 0, π), ∂n/∂u = ∂p/∂u, ∂n/∂v = ∂p/∂v.
        // Displacement d = c u: the surface (1 + c u) n(u, v) has
        // ∂p'/∂u = (1 + c u) ∂p/∂u + c n and ∂p'/∂v = (1 + c u) ∂p/∂v, so its
        // normal tilts towards −∂p/∂u by c / ((1 + c u) 2π): the (1 + c u)
        // comes from d ∂n/∂u. A ramp's forward difference is exact.
        let (c, u) = (0.8f32, 0.6f32);
        let tau = 2.0 * std::f32::consts::PI;
        let si = SurfaceInteraction {
            p: Vec3::X,
            n: Vec3::X,
            shading_n: Vec3::X,
            dpdu: Vec3::new(0.0, tau, 0.0),
            dpdv: Vec3::new(0.0, 0.0, std::f32::consts::PI),
            shading_dpdu: Vec3::new(0.0, tau, 0.0),
            dndu: Vec3::new(0.0, tau, 0.0),
            dndv: Vec3::new(0.0, 0.0, std::f32::consts::PI),
            uv: [u, 0.5],
            ..Default::default()
        };
        let ctx = TextureEvalContext::from_interaction(&si);
        let b = bump_interaction(&si, &ctx, &(Arc::new(Ramp(c)) as FloatTexture));
        let s = 1.0 + c * u;
        let dpdu = si.dpdu * s + Vec3::X * c;
        let dpdv = si.dpdv * s;
        let exact = dpdu.cross(dpdv).normalize();
        assert!(exact.x > 0.0);
        assert!(
            (b.shading_n - exact).length() < 1e-5,
            "{:?} vs {exact:?}",
            b.shading_n
        );
        let tilt = -b.shading_n.y / b.shading_n.x;
        assert!((tilt - c / (s * tau)).abs() < 1e-5, "tilt {tilt}");
        // Without the d ∂n/∂u term the tilt would be c / 2π, 48 % larger.
        assert!((tilt - c / tau).abs() > 0.3 * tilt);
    }

    #[test]
    fn a_constant_displacement_keeps_an_interpolated_normal() {
        // A mesh hit whose shading normal is tilted off the geometric one,
        // with the mesh's ∂p/∂u, ∂p/∂v in the geometric plane: a constant
        // displacement (and no normal change) leaves the shading normal.
        let ns = Vec3::new(0.3, -0.2, 1.0).normalize();
        let si = SurfaceInteraction {
            n: Vec3::Z,
            shading_n: ns,
            dpdu: Vec3::new(2.0, 0.0, 0.0),
            dpdv: Vec3::new(0.5, 1.5, 0.0),
            shading_dpdu: Vec3::new(2.0, 0.0, 0.0),
            ..Default::default()
        };
        let ctx = TextureEvalContext::from_interaction(&si);
        let b = bump_interaction(&si, &ctx, &(Arc::new(Constant(0.3)) as FloatTexture));
        assert!((b.shading_n - ns).length() < 1e-6, "{:?}", b.shading_n);
    }
}
