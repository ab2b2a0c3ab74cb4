//! The product of two textures.

use std::sync::Arc;

use super::{TexValue, Texture, TextureEvalContext};

/// `tex1 * tex2` (component-wise).
#[derive(Debug)]
pub struct ScaleTexture<T> {
    /// First factor.
    pub tex1: Arc<dyn Texture<T>>,
    /// Second factor.
    pub tex2: Arc<dyn Texture<T>>,
}

impl<T: TexValue> Texture<T> for ScaleTexture<T> {
    fn evaluate(&self, ctx: &TextureEvalContext) -> T {
        self.tex1.evaluate(ctx).times(self.tex2.evaluate(ctx))
    }
}

/// A float texture used where values `T` are expected (pbrt-v4's `scale`
/// texture scales any texture by a float texture).
#[derive(Debug)]
pub struct FloatAs<T> {
    /// The float texture.
    pub tex: Arc<dyn Texture<f32>>,
    /// The value type.
    pub _t: std::marker::PhantomData<fn() -> T>,
}

impl<T: TexValue> Texture<T> for FloatAs<T> {
    fn evaluate(&self, ctx: &TextureEvalContext) -> T {
        T::splat(self.tex.evaluate(ctx))
    }
}
