//! Self-description of components (shapes, cameras, and the renderer's
//! materials, lights, …) for `nyquist list`, and the typed parameter
//! declarations their factories read.
//!
//! Each parameter is declared once: a [`FloatParam`], [`IntParam`],
//! [`BoolParam`], [`StrParam`], [`RgbParam`] or [`PointParam`] constant
//! (name, type, default, doc) whose `read` is how the factory gets the value,
//! and whose [`ParamDoc`] (`decl()`) is what the component's [`ComponentInfo`]
//! lists; parameters without a plain default (required, optional, derived
//! from others) are declared as a [`ParamDoc`] directly.

use std::fmt;
use std::path::Path;

use glam::Vec3;

use crate::params::{ParamData, ParamError, ParamSet};
use crate::spectrum::Rgb;

/// A value of a required parameter that the component accepts, for tests
/// and documentation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Example {
    /// `float` values.
    Floats(&'static [f64]),
    /// `integer` values.
    Ints(&'static [i64]),
    /// `point3` values.
    Points(&'static [[f64; 3]]),
    /// A `string`.
    Str(&'static str),
    /// A file name, relative to the repository's root folder.
    File(&'static str),
}

impl Example {
    /// As parameter data, with [`Example::File`] names resolved against `root`
    /// (the repository's root folder).
    pub fn data(&self, root: &Path) -> ParamData {
        match *self {
            Example::Floats(v) => ParamData::Float(v.to_vec()),
            Example::Ints(v) => ParamData::Int(v.to_vec()),
            Example::Points(v) => ParamData::Point3(v.to_vec()),
            Example::Str(v) => ParamData::Str(vec![v.to_string()]),
            Example::File(v) => ParamData::Str(vec![root.join(v).to_string_lossy().into_owned()]),
        }
    }
}

/// What a parameter is when a scene does not give it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ParamDefault {
    /// It must be given; the example is an accepted value.
    Required(Example),
    /// Optional: absent means "none" (no bump map, no per-vertex normals, …).
    Absent,
    /// A `float`.
    Float(f32),
    /// An `integer`.
    Int(i64),
    /// A `bool`.
    Bool(bool),
    /// A `string`.
    Str(&'static str),
    /// An `rgb` (or `rgb texture`) value.
    Rgb([f32; 3]),
    /// A `point`.
    Point([f32; 3]),
    /// Computed from other parameters or the scene, as described.
    Derived(&'static str),
}

impl ParamDefault {
    /// The default as parameter data a scene could give explicitly (the
    /// example for a required parameter, files resolved against `root`, the
    /// repository's root folder); `None` when absent or derived.
    pub fn data(&self, root: &Path) -> Option<ParamData> {
        Some(match *self {
            ParamDefault::Required(e) => e.data(root),
            ParamDefault::Absent | ParamDefault::Derived(_) => return None,
            ParamDefault::Float(v) => ParamData::Float(vec![v as f64]),
            ParamDefault::Int(v) => ParamData::Int(vec![v]),
            ParamDefault::Bool(v) => ParamData::Bool(vec![v]),
            ParamDefault::Str(v) => ParamData::Str(vec![v.to_string()]),
            ParamDefault::Rgb(v) => ParamData::Rgb(vec![v.map(|c| c as f64)]),
            ParamDefault::Point(v) => ParamData::Point3(vec![v.map(|c| c as f64)]),
        })
    }

    /// True for a parameter that must be given.
    pub fn is_required(&self) -> bool {
        matches!(self, ParamDefault::Required(_))
    }
}

/// A float as listed: at most six significant digits, no trailing zeros.
fn short(v: f32) -> String {
    if v != 0.0 && (v.abs() >= 1e6 || v.abs() < 1e-4) {
        return format!("{v:e}");
    }
    let s = format!("{v:.6}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    s.to_string()
}

impl fmt::Display for ParamDefault {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ParamDefault::Required(_) => f.write_str("required"),
            ParamDefault::Absent => f.write_str("none"),
            ParamDefault::Float(v) => f.write_str(&short(*v)),
            ParamDefault::Int(v) => write!(f, "{v}"),
            ParamDefault::Bool(v) => write!(f, "{v}"),
            ParamDefault::Str(v) | ParamDefault::Derived(v) => f.write_str(v),
            ParamDefault::Rgb([r, g, b]) if r == g && g == b => f.write_str(&short(*r)),
            ParamDefault::Rgb(v) | ParamDefault::Point(v) => {
                write!(f, "{} {} {}", short(v[0]), short(v[1]), short(v[2]))
            }
        }
    }
}

/// One parameter a component reads, by its pbrt name.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParamDoc {
    /// The pbrt parameter name, e.g. `radius`.
    pub name: &'static str,
    /// The pbrt type, e.g. `float`, `point3[]`, `rgb texture`.
    pub ty: &'static str,
    /// The default.
    pub default: ParamDefault,
    /// What it does.
    pub doc: &'static str,
}

impl ParamDoc {
    /// A parameter that must be given (`example` is an accepted value).
    pub const fn required(
        name: &'static str,
        ty: &'static str,
        example: Example,
        doc: &'static str,
    ) -> Self {
        ParamDoc {
            name,
            ty,
            default: ParamDefault::Required(example),
            doc,
        }
    }

    /// An optional parameter whose absence means "none".
    pub const fn optional(name: &'static str, ty: &'static str, doc: &'static str) -> Self {
        ParamDoc {
            name,
            ty,
            default: ParamDefault::Absent,
            doc,
        }
    }

    /// A parameter whose default the factory computes, as `derived` says.
    pub const fn derived(
        name: &'static str,
        ty: &'static str,
        derived: &'static str,
        doc: &'static str,
    ) -> Self {
        ParamDoc {
            name,
            ty,
            default: ParamDefault::Derived(derived),
            doc,
        }
    }
}

/// A component (e.g. `Shape "sphere"`) and the parameters it accepts.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ComponentInfo {
    /// The name used in scene files, e.g. `sphere`.
    pub name: &'static str,
    /// One line on what it is.
    pub doc: &'static str,
    /// Its parameters.
    pub params: &'static [ParamDoc],
}

impl ComponentInfo {
    /// The parameter names, for [`crate::ParamSet::check_all_used`].
    pub fn param_names(&self) -> Vec<&'static str> {
        self.params.iter().map(|p| p.name).collect()
    }

    /// The info called `name` in `infos`.
    pub fn find(infos: &'static [ComponentInfo], name: &str) -> Option<&'static ComponentInfo> {
        infos.iter().find(|i| i.name == name)
    }
}

/// Declares a typed parameter kind: the struct, its `ParamDoc` and its read.
macro_rules! typed_param {
    ($(#[$m:meta])* $name:ident, $value:ty => $ret:ty, $ty:expr, $variant:ident, |$ps:ident, $p:ident| $read:expr) => {
        $(#[$m])*
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub struct $name {
            /// pbrt name.
            pub name: &'static str,
            /// pbrt type as listed (e.g. with `texture` where a texture is accepted).
            pub ty: &'static str,
            /// The value when absent.
            pub default: $value,
            /// What it does.
            pub doc: &'static str,
        }

        impl $name {
            /// A parameter of the plain type.
            pub const fn new(name: &'static str, default: $value, doc: &'static str) -> Self {
                $name { name, ty: $ty, default, doc }
            }

            /// The same parameter listed with another type text (e.g. `float texture`).
            pub const fn listed_as(self, ty: &'static str) -> Self {
                $name { ty, ..self }
            }

            /// The same parameter with another default.
            pub const fn with_default(self, default: $value) -> Self {
                $name { default, ..self }
            }

            /// The same parameter under another name.
            pub const fn with_name(self, name: &'static str) -> Self {
                $name { name, ..self }
            }

            /// The same parameter with another doc.
            pub const fn with_doc(self, doc: &'static str) -> Self {
                $name { doc, ..self }
            }

            /// What the component's info lists.
            pub const fn decl(&self) -> ParamDoc {
                ParamDoc {
                    name: self.name,
                    ty: self.ty,
                    default: ParamDefault::$variant(self.default),
                    doc: self.doc,
                }
            }

            /// The value given in `ps`, or the default.
            pub fn read(&self, $ps: &ParamSet) -> Result<$ret, ParamError> {
                let $p = self;
                $read
            }
        }
    };
}

typed_param!(
    /// A `float` parameter.
    FloatParam, f32 => f32, "float", Float, |ps, p| ps.float(p.name, p.default)
);
typed_param!(
    /// An `integer` parameter.
    IntParam, i64 => i64, "integer", Int, |ps, p| ps.int(p.name, p.default)
);
typed_param!(
    /// A `bool` parameter.
    BoolParam, bool => bool, "bool", Bool, |ps, p| ps.bool(p.name, p.default)
);
typed_param!(
    /// A `string` parameter.
    StrParam, &'static str => String, "string", Str, |ps, p| ps.string(p.name, p.default)
);
typed_param!(
    /// An `rgb` parameter.
    RgbParam, [f32; 3] => Rgb, "rgb", Rgb, |ps, p| {
        let [r, g, b] = p.default;
        ps.rgb(p.name, Rgb::new(r, g, b))
    }
);
typed_param!(
    /// A `point` parameter.
    PointParam, [f32; 3] => Vec3, "point", Point, |ps, p| ps.vec3(p.name, Vec3::from_array(p.default))
);

impl RgbParam {
    /// The default as a colour.
    pub fn default_rgb(&self) -> Rgb {
        let [r, g, b] = self.default;
        Rgb::new(r, g, b)
    }
}

/// The message for a component name that is not among `infos`:
/// `unknown WHAT "NAME"; did you mean "…"? (known: a, b, …)`, the suggestion
/// only where a known name is near ([`crate::suggest::did_you_mean`]).
pub fn unknown_component(what: &str, name: &str, infos: &[ComponentInfo]) -> String {
    let names: Vec<&str> = infos.iter().map(|i| i.name).collect();
    format!(
        "unknown {what} \"{name}\"{} (known: {})",
        crate::suggest::did_you_mean(name, names.iter().copied()),
        names.join(", ")
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_listed_as_scene_files_write_them() {
        assert_eq!(ParamDefault::Float(0.5).to_string(), "0.5");
        assert_eq!(ParamDefault::Float(2.0).to_string(), "2");
        assert_eq!(ParamDefault::Float(1.0 / 3.0).to_string(), "0.333333");
        assert_eq!(ParamDefault::Float(1e-3).to_string(), "0.001");
        assert_eq!(ParamDefault::Float(1e30).to_string(), "1e30");
        assert_eq!(ParamDefault::Float(f32::INFINITY).to_string(), "inf");
        assert_eq!(ParamDefault::Rgb([0.25; 3]).to_string(), "0.25");
        assert_eq!(ParamDefault::Point([0.0, 0.0, 1.0]).to_string(), "0 0 1");
        assert_eq!(ParamDefault::Absent.to_string(), "none");
        let p = ParamDoc::required("P", "point3[]", Example::Points(&[[1.0, 2.0, 3.0]]), "");
        assert_eq!(p.default.to_string(), "required");
        assert_eq!(
            p.default.data(Path::new("/r")),
            Some(ParamData::Point3(vec![[1.0, 2.0, 3.0]]))
        );
        let f = Example::File("a/b.ply").data(Path::new("/r"));
        assert_eq!(f, ParamData::Str(vec!["/r/a/b.ply".into()]));
    }

    #[test]
    fn typed_reads_use_the_declared_default() {
        const R: FloatParam = FloatParam::new("radius", 1.5, "r");
        let empty = ParamSet::new();
        assert_eq!(R.read(&empty).unwrap(), 1.5);
        assert_eq!(R.decl().default, ParamDefault::Float(1.5));
        let given = ParamSet::new().with("radius", ParamData::Float(vec![4.0]));
        assert_eq!(R.read(&given).unwrap(), 4.0);
        let wrong = ParamSet::new().with("radius", ParamData::Str(vec!["x".into()]));
        assert!(R.read(&wrong).unwrap_err().message.contains("radius"));
        const C: RgbParam = RgbParam::new("Kd", [0.5; 3], "");
        assert_eq!(C.read(&empty).unwrap(), Rgb::new(0.5, 0.5, 0.5));
        assert_eq!(C.listed_as("rgb texture").decl().ty, "rgb texture");
    }
}
