//! Texture-coordinate generation (pbrt's `TextureMapping2D`/`3D`).

use std::f32::consts::PI;

use glam::Vec3;
use nyquist_scene::Transform;
use nyquist_scene::params::ParamSet;

use super::TextureEvalContext;
use crate::error::RenderError;

/// Texture coordinates (s, t) and their screen-space derivatives.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TexCoord {
    /// (s, t).
    pub st: [f32; 2],
    /// (∂s/∂x, ∂t/∂x).
    pub dstdx: [f32; 2],
    /// (∂s/∂y, ∂t/∂y).
    pub dstdy: [f32; 2],
}

/// A map from a surface point to 2D texture coordinates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TextureMapping2D {
    /// `s = su u + du`, `t = sv v + dv`.
    Uv {
        /// uscale, vscale.
        scale: [f32; 2],
        /// udelta, vdelta.
        delta: [f32; 2],
    },
    /// (θ/π, φ/2π) of the direction from the texture-space origin.
    Spherical {
        /// World to texture space.
        world_to_texture: Transform,
    },
    /// ((π + atan2(y, x))/2π, z) in texture space.
    Cylindrical {
        /// World to texture space.
        world_to_texture: Transform,
    },
    /// `s = ds + p·v1`, `t = dt + p·v2` with the world-space point p (as pbrt).
    Planar {
        /// The s axis.
        vs: Vec3,
        /// The t axis.
        vt: Vec3,
        /// udelta, vdelta.
        delta: [f32; 2],
    },
}

impl TextureMapping2D {
    /// Reads `mapping`, `uscale`, `vscale`, `udelta`, `vdelta`, `v1`, `v2`.
    pub fn from_params(p: &ParamSet, texture_to_world: &Transform) -> Result<Self, RenderError> {
        use super::mapping_params::{MAPPING, UDELTA, USCALE, V1, V2, VDELTA, VSCALE};
        let mapping = MAPPING.read(p)?;
        let m = match mapping.as_str() {
            "uv" => TextureMapping2D::Uv {
                scale: [USCALE.read(p)?, VSCALE.read(p)?],
                delta: [UDELTA.read(p)?, VDELTA.read(p)?],
            },
            "spherical" => TextureMapping2D::Spherical {
                world_to_texture: texture_to_world.inverse(),
            },
            "cylindrical" => TextureMapping2D::Cylindrical {
                world_to_texture: texture_to_world.inverse(),
            },
            "planar" => TextureMapping2D::Planar {
                vs: V1.read(p)?,
                vt: V2.read(p)?,
                delta: [UDELTA.read(p)?, VDELTA.read(p)?],
            },
            other => {
                return Err(p
                    .error_at(MAPPING.name, format!(
                        "unknown texture mapping \"{other}\"{} (known: uv, spherical, cylindrical, planar)",
                        nyquist_scene::suggest::did_you_mean(other, ["uv", "spherical", "cylindrical", "planar"])
                    ))
                    .into());
            }
        };
        // Parameters that belong to other mappings are accepted silently, as pbrt does.
        for n in [USCALE, VSCALE, UDELTA, VDELTA]
            .map(|d| d.name)
            .into_iter()
            .chain([V1.name, V2.name])
        {
            p.mark_used(n);
        }
        Ok(m)
    }

    /// Texture coordinates and derivatives at `ctx`.
    pub fn map(&self, ctx: &TextureEvalContext) -> TexCoord {
        match *self {
            TextureMapping2D::Uv { scale, delta } => {
                let [dudx, dudy, dvdx, dvdy] = ctx.duv;
                TexCoord {
                    st: [
                        scale[0] * ctx.uv[0] + delta[0],
                        scale[1] * ctx.uv[1] + delta[1],
                    ],
                    dstdx: [scale[0] * dudx, scale[1] * dvdx],
                    dstdy: [scale[0] * dudy, scale[1] * dvdy],
                }
            }
            TextureMapping2D::Planar { vs, vt, delta } => TexCoord {
                st: [delta[0] + ctx.p.dot(vs), delta[1] + ctx.p.dot(vt)],
                dstdx: [ctx.dpdx.dot(vs), ctx.dpdx.dot(vt)],
                dstdy: [ctx.dpdy.dot(vs), ctx.dpdy.dot(vt)],
            },
            TextureMapping2D::Spherical { world_to_texture } => {
                let f = |p: Vec3| -> [f32; 2] {
                    let v = world_to_texture.point(p).normalize_or_zero();
                    let theta = v.z.clamp(-1.0, 1.0).acos();
                    let phi = v.y.atan2(v.x);
                    let phi = if phi < 0.0 { phi + 2.0 * PI } else { phi };
                    [theta / PI, phi / (2.0 * PI)]
                };
                forward_differences(f, ctx)
            }
            TextureMapping2D::Cylindrical { world_to_texture } => {
                let f = |p: Vec3| -> [f32; 2] {
                    let v = world_to_texture.point(p);
                    [(PI + v.y.atan2(v.x)) / (2.0 * PI), v.z]
                };
                forward_differences(f, ctx)
            }
        }
    }
}

/// Derivatives by forward differences with step 0.1 of the pixel offset
/// (pbrt's choice), handling the wrap-around of the periodic coordinate.
fn forward_differences(f: impl Fn(Vec3) -> [f32; 2], ctx: &TextureEvalContext) -> TexCoord {
    const DELTA: f32 = 0.1;
    let st = f(ctx.p);
    let diff = |q: Vec3| -> [f32; 2] {
        let s2 = f(q);
        let mut d = [(s2[0] - st[0]) / DELTA, (s2[1] - st[1]) / DELTA];
        for v in &mut d {
            if *v > 0.5 / DELTA {
                *v = (*v * DELTA - 1.0) / DELTA;
            } else if *v < -0.5 / DELTA {
                *v = (*v * DELTA + 1.0) / DELTA;
            }
        }
        d
    };
    TexCoord {
        st,
        dstdx: diff(ctx.p + ctx.dpdx * DELTA),
        dstdy: diff(ctx.p + ctx.dpdy * DELTA),
    }
}

/// A map from a surface point to a texture-space point (pbrt's identity 3D
/// mapping: the world-to-texture transform).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TextureMapping3D {
    world_to_texture: Transform,
}

impl TextureMapping3D {
    /// The mapping of a texture declared with CTM `texture_to_world`.
    pub fn new(texture_to_world: &Transform) -> Self {
        TextureMapping3D {
            world_to_texture: texture_to_world.inverse(),
        }
    }

    /// Texture-space point and its x and y derivatives.
    pub fn map(&self, ctx: &TextureEvalContext) -> (Vec3, Vec3, Vec3) {
        (
            self.world_to_texture.point(ctx.p),
            self.world_to_texture.vector(ctx.dpdx),
            self.world_to_texture.vector(ctx.dpdy),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nyquist_scene::params::ParamData;

    #[test]
    fn uv_and_planar_mappings() {
        let p = ParamSet::new()
            .with("uscale", ParamData::Float(vec![4.0]))
            .with("vscale", ParamData::Float(vec![2.0]))
            .with("udelta", ParamData::Float(vec![0.5]));
        let m = TextureMapping2D::from_params(&p, &Transform::IDENTITY).unwrap();
        let mut ctx = TextureEvalContext {
            uv: [0.25, 0.5],
            ..Default::default()
        };
        ctx.duv = [0.1, 0.0, 0.0, 0.2];
        let c = m.map(&ctx);
        assert_eq!(c.st, [1.5, 1.0]);
        assert_eq!(c.dstdx, [0.4, 0.0]);
        assert_eq!(c.dstdy, [0.0, 0.4]);

        let p = ParamSet::new()
            .with("mapping", ParamData::Str(vec!["planar".into()]))
            .with("v1", ParamData::Vector3(vec![[1.0, 0.0, 0.0]]))
            .with("v2", ParamData::Vector3(vec![[0.0, 0.0, 1.0]]));
        let m = TextureMapping2D::from_params(&p, &Transform::IDENTITY).unwrap();
        let ctx = TextureEvalContext {
            p: Vec3::new(3.0, -1.0, 7.0),
            dpdx: Vec3::new(0.5, 0.0, 0.25),
            ..Default::default()
        };
        let c = m.map(&ctx);
        assert_eq!(c.st, [3.0, 7.0]);
        assert_eq!(c.dstdx, [0.5, 0.25]);
    }

    #[test]
    fn spherical_mapping_of_the_poles_and_equator() {
        let p = ParamSet::new().with("mapping", ParamData::Str(vec!["spherical".into()]));
        let m = TextureMapping2D::from_params(&p, &Transform::IDENTITY).unwrap();
        let c = m.map(&TextureEvalContext {
            p: Vec3::new(0.0, 0.0, 2.0),
            ..Default::default()
        });
        assert!(c.st[0].abs() < 1e-6);
        let c = m.map(&TextureEvalContext {
            p: Vec3::new(0.0, 3.0, 0.0),
            ..Default::default()
        });
        assert!((c.st[0] - 0.5).abs() < 1e-6 && (c.st[1] - 0.25).abs() < 1e-6);
    }
}
