//! The blend of two textures.

use std::sync::Arc;

use super::{TexValue, Texture, TextureEvalContext};

/// `(1 - amount) tex1 + amount tex2`.
#[derive(Debug)]
pub struct MixTexture<T> {
    /// Value at amount 0.
    pub tex1: Arc<dyn Texture<T>>,
    /// Value at amount 1.
    pub tex2: Arc<dyn Texture<T>>,
    /// Blend factor.
    pub amount: Arc<dyn Texture<f32>>,
}

impl<T: TexValue> Texture<T> for MixTexture<T> {
    fn evaluate(&self, ctx: &TextureEvalContext) -> T {
        let a = self.amount.evaluate(ctx);
        let t1 = if a != 1.0 {
            self.tex1.evaluate(ctx).scaled(1.0 - a)
        } else {
            T::splat(0.0)
        };
        let t2 = if a != 0.0 {
            self.tex2.evaluate(ctx).scaled(a)
        } else {
            T::splat(0.0)
        };
        t1.plus(t2)
    }
}
