//! The graphics state pbrt keeps while reading: what `AttributeBegin`
//! saves and `AttributeEnd` restores.

use std::collections::HashMap;
use std::rc::Rc;

use glam::DMat4;
use nyquist_scene::SourceLoc;
use nyquist_scene::Transform;
use nyquist_scene::params::ParamSet;
use nyquist_scene::scene_desc::{MediumInterfaceDesc, NamedDesc};

/// Attribute state (scoped by `AttributeBegin`/`AttributeEnd`).
#[derive(Clone, Debug)]
pub(crate) struct GraphicsState {
    /// `ReverseOrientation` in effect.
    pub reverse_orientation: bool,
    /// Index into the scene's materials.
    pub material: usize,
    /// The `AreaLightSource` in effect.
    pub area_light: Option<NamedDesc>,
    /// `MakeNamedMaterial` names → material index (scoped as in pbrt-v3;
    /// shared until changed, so deep nesting copies nothing).
    pub named_materials: Rc<HashMap<String, usize>>,
    /// The `MediumInterface` in effect.
    pub medium_interface: Option<MediumInterfaceDesc>,
    /// pbrt-v4's `Attribute` defaults, by target (`shape`, `light`,
    /// `material`, `medium`, `texture`).
    pub attributes: Rc<HashMap<String, ParamSet>>,
}

impl Default for GraphicsState {
    fn default() -> Self {
        GraphicsState {
            reverse_orientation: false,
            material: 0,
            area_light: None,
            named_materials: Rc::new(HashMap::new()),
            medium_interface: None,
            attributes: Rc::new(HashMap::new()),
        }
    }
}

/// Which transform(s) the transform directives change (`ActiveTransform`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum ActiveTransform {
    /// Both (the default).
    All,
    /// The shutter-open transform, the one nyquist uses.
    Start,
    /// The shutter-close transform: ignored (no motion blur).
    End,
}

/// The kind of a nested block.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum BlockKind {
    /// `AttributeBegin`: transform and attributes.
    Attribute,
    /// `TransformBegin`: transform only.
    Transform,
    /// `ObjectBegin`: an attribute block that defines an object.
    Object,
}

impl BlockKind {
    /// The directive that opens the block.
    pub fn opener(self) -> &'static str {
        match self {
            BlockKind::Attribute => "AttributeBegin",
            BlockKind::Transform => "TransformBegin",
            BlockKind::Object => "ObjectBegin",
        }
    }

    /// The directive that closes the block.
    pub fn closer(self) -> &'static str {
        match self {
            BlockKind::Attribute => "AttributeEnd",
            BlockKind::Transform => "TransformEnd",
            BlockKind::Object => "ObjectEnd",
        }
    }
}

/// What a nested block saved.
#[derive(Clone, Debug)]
pub(crate) struct Saved {
    /// The block's kind.
    pub kind: BlockKind,
    /// Where it was opened.
    pub loc: SourceLoc,
    /// The CTM at the opening.
    pub ctm: DMat4,
    /// `ActiveTransform` at the opening.
    pub active: ActiveTransform,
    /// The attributes at the opening (attribute and object blocks).
    pub attributes: Option<GraphicsState>,
}

/// A matrix as a [`Transform`] with its inverse, or `None` if singular or
/// not finite.
pub(crate) fn to_transform(m: &DMat4) -> Option<Transform> {
    if !m.is_finite() {
        return None;
    }
    let det = m.determinant();
    if det == 0.0 || !det.is_finite() {
        return None;
    }
    let inv = m.inverse();
    if !inv.is_finite() {
        return None;
    }
    Some(Transform {
        m: m.as_mat4(),
        inv: inv.as_mat4(),
    })
}
