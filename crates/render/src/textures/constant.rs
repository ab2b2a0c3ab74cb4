//! The constant texture.

use super::{TexValue, Texture, TextureEvalContext};

/// The same value everywhere.
#[derive(Clone, Copy, Debug)]
pub struct ConstantTexture<T>(pub T);

impl<T: TexValue> Texture<T> for ConstantTexture<T> {
    fn evaluate(&self, _ctx: &TextureEvalContext) -> T {
        self.0
    }
    fn constant_value(&self) -> Option<T> {
        Some(self.0)
    }
}
