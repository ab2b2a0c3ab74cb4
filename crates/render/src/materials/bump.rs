//! Bump mapping: a float texture displaces the surface along its normal,
//! which tilts the shading normal (pbrt's `Material::Bump`).

use std::sync::Arc;

use nyquist_scene::SurfaceInteraction;

use super::Material;
use crate::bxdf::Bsdf;
use crate::textures::{FloatTexture, TextureEvalContext};

/// A material whose shading normal is perturbed by the displacement
/// texture `bump`. The displacement's derivatives are forward differences
/// over half the pixel footprint in u and v (0.0005 without differentials),
/// as in pbrt; the normal's own change over the surface (∂n/∂u, ∂n/∂v) is
/// not available from the shapes and is taken as zero, which is exact for
/// flat surfaces and a small error on curved ones.
#[derive(Debug)]
pub struct Bumped {
    /// The material being bumped.
    pub inner: Arc<dyn Material>,
    /// Displacement along the normal.
    pub bump: FloatTexture,
}

/// The interaction with the shading frame of the displaced surface.
pub fn bump_interaction(
    si: &SurfaceInteraction,
    ctx: &TextureEvalContext,
    bump: &FloatTexture,
) -> SurfaceInteraction {
    let [dudx, dudy, dvdx, dvdy] = ctx.duv;
    let mut du = 0.5 * (dudx.abs() + dudy.abs());
    if du == 0.0 {
        du = 0.0005;
    }
    let mut dv = 0.5 * (dvdx.abs() + dvdy.abs());
    if dv == 0.0 {
        dv = 0.0005;
    }
    let dpdu = si.shading_dpdu;
    let dpdv = si.dpdv;
    let n = si.shading_n;
    let mut cu = *ctx;
    cu.p = ctx.p + dpdu * du;
    cu.uv = [ctx.uv[0] + du, ctx.uv[1]];
    let mut cv = *ctx;
    cv.p = ctx.p + dpdv * dv;
    cv.uv = [ctx.uv[0], ctx.uv[1] + dv];
    let d0 = bump.evaluate(ctx);
    let dpdu2 = dpdu + n * ((bump.evaluate(&cu) - d0) / du);
    let dpdv2 = dpdv + n * ((bump.evaluate(&cv) - d0) / dv);
    let mut out = *si;
    let Some(mut ns) = dpdu2.cross(dpdv2).try_normalize() else {
        return out;
    };
    // Keep the original shading side.
    if ns.dot(n) < 0.0 {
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
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::textures::Texture;
    use glam::Vec3;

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
}
