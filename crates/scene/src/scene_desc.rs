//! The plain-data description of a scene, as a scene reader produces it.
//!
//! Nothing here is checked or built: each entry is a pbrt-style (kind,
//! parameters) pair with its transform and source location. The renderer
//! builds shapes, materials, lights, … from these, reading the parameters
//! it knows and reporting unknown ones at their location.
//!
//! Conventions: transforms follow pbrt-v3 (camera space is left-handed,
//! looking down +z, +y up, +x to the image's right). A reader of pbrt-v1
//! files converts pbrt-v1's `LookAt` before filling `camera_to_world`.

use crate::geometry::Transform;
use crate::params::{ParamSet, SourceLoc};

/// A (kind, parameters) pair such as `Sampler "halton" "integer pixelsamples" [16]`.
#[derive(Clone, Debug, Default)]
pub struct NamedDesc {
    /// The implementation's name, e.g. `halton`.
    pub kind: String,
    /// Its parameters.
    pub params: ParamSet,
    /// Where the directive was written (`None` for defaults).
    pub loc: Option<SourceLoc>,
}

impl NamedDesc {
    /// A description with no parameters and no location.
    pub fn new(kind: &str) -> Self {
        NamedDesc {
            kind: kind.to_string(),
            params: ParamSet::new(),
            loc: None,
        }
    }

    /// Builder: sets the parameters.
    pub fn with_params(mut self, params: ParamSet) -> Self {
        self.params = params;
        self
    }
}

/// The camera and where it is.
#[derive(Clone, Debug, Default)]
pub struct CameraDesc {
    /// `perspective`, `orthographic`, …
    pub desc: NamedDesc,
    /// Camera space to world space (the inverse of the CTM at `Camera`).
    pub camera_to_world: Transform,
}

/// A named texture (`Texture "name" "color" "checkerboard" …`).
#[derive(Clone, Debug)]
pub struct TextureDesc {
    /// The name materials refer to it by.
    pub name: String,
    /// `float` or `spectrum` (the reader maps `color`/`rgb` to `spectrum`).
    pub value_type: String,
    /// The texture class (`checkerboard`, `imagemap`, …) and parameters.
    pub desc: NamedDesc,
    /// Texture space to world space (the CTM at the directive).
    pub texture_to_world: Transform,
}

/// A material: either an inline `Material` or a `MakeNamedMaterial`.
#[derive(Clone, Debug)]
pub struct MaterialDesc {
    /// For named materials, the name; `None` for an anonymous `Material`.
    pub name: Option<String>,
    /// The material type (`matte`, `plastic`, …; for named materials the
    /// reader takes it from the `string type` parameter) and parameters.
    pub desc: NamedDesc,
}

/// A light source that is not attached to a shape.
#[derive(Clone, Debug)]
pub struct LightDesc {
    /// `point`, `spot`, `distant`, `infinite`, …
    pub desc: NamedDesc,
    /// Light space to world space (the CTM at the directive).
    pub light_to_world: Transform,
}

/// One `Shape` with the graphics state that applied to it.
#[derive(Clone, Debug)]
pub struct ShapeDesc {
    /// `sphere`, `trianglemesh`, `plymesh`, `loopsubdiv`, `nurbs`, …
    pub desc: NamedDesc,
    /// Object space to world space.
    pub object_to_world: Transform,
    /// True if `ReverseOrientation` was in effect.
    pub reverse_orientation: bool,
    /// Index into [`SceneDescription::materials`].
    pub material: usize,
    /// The area light (`AreaLightSource`) in effect, if any.
    pub area_light: Option<NamedDesc>,
    /// The `MediumInterface` in effect (pbrt-v3/v4), if any.
    pub medium_interface: Option<MediumInterfaceDesc>,
}

/// The participating media on the two sides of a surface (`MediumInterface
/// "inside" "outside"`); `None` is vacuum.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct MediumInterfaceDesc {
    /// The medium the surface's normal points away from.
    pub inside: Option<String>,
    /// The medium the surface's normal points into.
    pub outside: Option<String>,
}

/// A named participating medium (`MakeNamedMedium "name" "string type" …`).
#[derive(Clone, Debug)]
pub struct MediumDesc {
    /// The name shapes and the camera refer to it by.
    pub name: String,
    /// The medium type (`homogeneous`, …; from `"string type"`) and its parameters.
    pub desc: NamedDesc,
    /// Medium space to world space (the CTM at the directive).
    pub medium_to_world: Transform,
}

/// A named object (`ObjectBegin "name" … ObjectEnd`).
#[derive(Clone, Debug)]
pub struct ObjectDesc {
    /// Its name.
    pub name: String,
    /// Its shapes; their transforms are relative to the instance transform.
    pub shapes: Vec<ShapeDesc>,
}

/// One `ObjectInstance`.
#[derive(Clone, Debug)]
pub struct InstanceDesc {
    /// Index into [`SceneDescription::objects`].
    pub object: usize,
    /// Instance space to world space.
    pub instance_to_world: Transform,
    /// Where the directive was written.
    pub loc: Option<SourceLoc>,
}

/// A scene file's content: options before `WorldBegin` and the world.
///
/// The reader fills in the defaults of the file's pbrt version where the file
/// is silent, so that every field says what will be rendered.
#[derive(Clone, Debug, Default)]
pub struct SceneDescription {
    /// The camera.
    pub camera: CameraDesc,
    /// `Film` (resolution, file name, crop window).
    pub film: NamedDesc,
    /// `Sampler`.
    pub sampler: NamedDesc,
    /// `PixelFilter` (`Filter` in v4).
    pub filter: NamedDesc,
    /// `SurfaceIntegrator` (v1/v2) or `Integrator` (v3).
    pub integrator: NamedDesc,
    /// `Accelerator` (read, checked and reported; nyquist always uses its BVH).
    pub accelerator: Option<NamedDesc>,
    /// Textures in declaration order; a later one of the same name and value
    /// type replaces an earlier one.
    pub textures: Vec<TextureDesc>,
    /// Materials; index 0 is the default (`matte`) material.
    pub materials: Vec<MaterialDesc>,
    /// Lights not attached to shapes.
    pub lights: Vec<LightDesc>,
    /// Shapes of the world (not inside `ObjectBegin`).
    pub shapes: Vec<ShapeDesc>,
    /// Named objects.
    pub objects: Vec<ObjectDesc>,
    /// Object instances.
    pub instances: Vec<InstanceDesc>,
    /// Named participating media, in declaration order (a later one of the
    /// same name replaces an earlier one).
    pub media: Vec<MediumDesc>,
    /// The medium the camera is in (the outside medium of the
    /// `MediumInterface` in effect at `Camera`), if any.
    pub camera_medium: Option<String>,
    /// Warnings the reader emitted (file:line: message), to show the user.
    pub warnings: Vec<String>,
}
