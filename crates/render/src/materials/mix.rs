//! The `mix` material as pbrt-v4 defines it: at each hit one of two
//! materials is chosen at random, the second with probability `amount`,
//! by a hash of the hit point and the outgoing direction (deterministic,
//! and the same for every ray through that point and direction). The
//! expected BSDF is `(1 − amount) m₁ + amount m₂`, which is also pbrt-v3's
//! blended `mix` with its materials' roles taken into account (pbrt-v3
//! weights `namedmaterial1` by `amount`).

use std::sync::Arc;

use nyquist_sampling::rng::mix64;
use nyquist_scene::SurfaceInteraction;

use super::Material;
use super::Varies;
use crate::bxdf::Bsdf;
use crate::textures::{FloatTexture, TextureEvalContext};

/// A stochastic choice between two materials.
#[derive(Debug)]
pub struct MixMaterial {
    /// Chosen with probability `1 − amount`.
    pub first: Arc<dyn Material>,
    /// Chosen with probability `amount`.
    pub second: Arc<dyn Material>,
    /// The probability of `second`.
    pub amount: FloatTexture,
}

/// A uniform value in [0, 1) from the hit point and direction.
fn hash_float(si: &SurfaceInteraction) -> f32 {
    let b = |v: f32| v.to_bits() as u64;
    let h = mix64(
        mix64(b(si.p.x) << 32 | b(si.p.y))
            ^ mix64(b(si.p.z) << 32 | b(si.wo.x))
            ^ mix64(b(si.wo.y) << 32 | b(si.wo.z)).rotate_left(17),
    );
    (h >> 40) as f32 / (1u64 << 24) as f32
}

impl MixMaterial {
    /// The material used at this hit.
    pub fn choose(&self, si: &SurfaceInteraction, ctx: &TextureEvalContext) -> &Arc<dyn Material> {
        let a = self.amount.evaluate(ctx);
        if a <= 0.0 {
            return &self.first;
        }
        if a >= 1.0 {
            return &self.second;
        }
        if hash_float(si) < a {
            &self.second
        } else {
            &self.first
        }
    }
}

impl Material for MixMaterial {
    fn uses_differentials(&self) -> bool {
        self.amount.varies() || self.first.uses_differentials() || self.second.uses_differentials()
    }
    fn bsdf(&self, si: &SurfaceInteraction, ctx: &TextureEvalContext) -> Option<Bsdf> {
        self.choose(si, ctx).bsdf(si, ctx)
    }
    fn uses_normal_derivatives(&self) -> bool {
        self.first.uses_normal_derivatives() || self.second.uses_normal_derivatives()
    }
}
