//! Building a [`SceneDescription`] in code, as the examples and tests do
//! (a scene file reader fills the same structure).
//!
//! ```
//! use glam::Vec3;
//! use nyquist_render::builder::{SceneBuilder, params};
//! use nyquist_render::nyquist_scene::Transform;
//! use nyquist_render::nyquist_scene::params::ParamData;
//! let mut b = SceneBuilder::new();
//! b.film(32, 16).look_at(Vec3::new(0.0, 1.0, -5.0), Vec3::ZERO, Vec3::Y).perspective(40.0);
//! let m = b.material("matte", params(&[("Kd", ParamData::Rgb(vec![[0.5, 0.5, 0.5]]))]));
//! b.shape("sphere", params(&[]), Transform::IDENTITY, m);
//! b.light("point", params(&[("from", ParamData::Point3(vec![[0.0, 4.0, -4.0]]))]), Transform::IDENTITY);
//! let scene = nyquist_render::Scene::build(&b.build()).unwrap();
//! assert_eq!(scene.lights.len(), 1);
//! ```

use glam::Vec3;
use nyquist_scene::params::{ParamData, ParamSet};
use nyquist_scene::scene_desc::{
    CameraDesc, LightDesc, MaterialDesc, NamedDesc, ShapeDesc, TextureDesc,
};
use nyquist_scene::{SceneDescription, Transform};

/// A parameter set from (name, value) pairs.
pub fn params(list: &[(&str, ParamData)]) -> ParamSet {
    let mut p = ParamSet::new();
    for (n, d) in list {
        p = p.with(n, d.clone());
    }
    p
}

/// A float parameter value.
pub fn float(v: f64) -> ParamData {
    ParamData::Float(vec![v])
}

/// An integer parameter value.
pub fn int(v: i64) -> ParamData {
    ParamData::Int(vec![v])
}

/// An RGB parameter value.
pub fn rgb(r: f64, g: f64, b: f64) -> ParamData {
    ParamData::Rgb(vec![[r, g, b]])
}

/// A string parameter value.
pub fn string(s: &str) -> ParamData {
    ParamData::Str(vec![s.to_string()])
}

/// Builds a [`SceneDescription`] step by step. Defaults: pbrt-v3's (box
/// filter, `path` integrator) except where set; the sampler defaults to
/// `random` with 4 samples per pixel.
#[derive(Debug)]
pub struct SceneBuilder {
    desc: SceneDescription,
    world_to_camera: Transform,
}

impl Default for SceneBuilder {
    fn default() -> Self {
        Self::new()
    }
}

impl SceneBuilder {
    /// An empty scene with a default matte material (index 0).
    pub fn new() -> Self {
        let mut desc = SceneDescription {
            film: NamedDesc::new("image"),
            sampler: NamedDesc::new("random").with_params(params(&[("pixelsamples", int(4))])),
            filter: NamedDesc::new("box"),
            integrator: NamedDesc::new("path"),
            camera: CameraDesc {
                desc: NamedDesc::new("perspective"),
                camera_to_world: Transform::IDENTITY,
            },
            ..Default::default()
        };
        desc.materials.push(MaterialDesc {
            name: None,
            desc: NamedDesc::new("matte"),
        });
        SceneBuilder {
            desc,
            world_to_camera: Transform::IDENTITY,
        }
    }

    /// Film resolution.
    pub fn film(&mut self, w: u32, h: u32) -> &mut Self {
        self.desc.film = NamedDesc::new("image").with_params(params(&[
            ("xresolution", int(w as i64)),
            ("yresolution", int(h as i64)),
        ]));
        self
    }

    /// pbrt-v3's `LookAt` (before the camera).
    pub fn look_at(&mut self, eye: Vec3, look: Vec3, up: Vec3) -> &mut Self {
        self.world_to_camera = Transform::look_at(eye, look, up).expect("valid look-at");
        self
    }

    /// Any world-to-camera transform (e.g. pbrt-v1's mirrored LookAt).
    pub fn world_to_camera(&mut self, t: Transform) -> &mut Self {
        self.world_to_camera = t;
        self
    }

    /// A perspective camera with `fov` degrees.
    pub fn perspective(&mut self, fov: f64) -> &mut Self {
        self.camera("perspective", params(&[("fov", float(fov))]))
    }

    /// A camera of any kind.
    pub fn camera(&mut self, kind: &str, p: ParamSet) -> &mut Self {
        self.desc.camera = CameraDesc {
            desc: NamedDesc::new(kind).with_params(p),
            camera_to_world: self.world_to_camera.inverse(),
        };
        self
    }

    /// The sampler.
    pub fn sampler(&mut self, kind: &str, p: ParamSet) -> &mut Self {
        self.desc.sampler = NamedDesc::new(kind).with_params(p);
        self
    }

    /// The pixel filter.
    pub fn filter(&mut self, kind: &str, p: ParamSet) -> &mut Self {
        self.desc.filter = NamedDesc::new(kind).with_params(p);
        self
    }

    /// The integrator.
    pub fn integrator(&mut self, kind: &str, p: ParamSet) -> &mut Self {
        self.desc.integrator = NamedDesc::new(kind).with_params(p);
        self
    }

    /// A named texture of value type `float` or `spectrum`.
    pub fn texture(
        &mut self,
        name: &str,
        value_type: &str,
        kind: &str,
        p: ParamSet,
        to_world: Transform,
    ) -> &mut Self {
        self.desc.textures.push(TextureDesc {
            name: name.into(),
            value_type: value_type.into(),
            desc: NamedDesc::new(kind).with_params(p),
            texture_to_world: to_world,
        });
        self
    }

    /// A material; returns its index for [`SceneBuilder::shape`].
    pub fn material(&mut self, kind: &str, p: ParamSet) -> usize {
        self.desc.materials.push(MaterialDesc {
            name: None,
            desc: NamedDesc::new(kind).with_params(p),
        });
        self.desc.materials.len() - 1
    }

    /// A shape with material index `material`.
    pub fn shape(
        &mut self,
        kind: &str,
        p: ParamSet,
        to_world: Transform,
        material: usize,
    ) -> &mut Self {
        self.shape_full(kind, p, to_world, material, None, false)
    }

    /// A shape with every option: an `AreaLightSource` and `ReverseOrientation`.
    pub fn shape_full(
        &mut self,
        kind: &str,
        p: ParamSet,
        to_world: Transform,
        material: usize,
        area_light: Option<ParamSet>,
        reverse_orientation: bool,
    ) -> &mut Self {
        self.desc.shapes.push(ShapeDesc {
            desc: NamedDesc::new(kind).with_params(p),
            object_to_world: to_world,
            reverse_orientation,
            material,
            area_light: area_light.map(|a| NamedDesc::new("area").with_params(a)),
            medium_interface: None,
        });
        self
    }

    /// A light source.
    pub fn light(&mut self, kind: &str, p: ParamSet, to_world: Transform) -> &mut Self {
        self.desc.lights.push(LightDesc {
            desc: NamedDesc::new(kind).with_params(p),
            light_to_world: to_world,
        });
        self
    }

    /// The description.
    pub fn build(&self) -> SceneDescription {
        self.desc.clone()
    }
}
