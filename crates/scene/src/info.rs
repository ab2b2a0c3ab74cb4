//! Self-description of components (shapes, cameras, and the renderer's
//! materials, lights, …) for `nyquist list` and for documentation.

/// One parameter a component reads, by its pbrt name.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ParamDoc {
    /// The pbrt parameter name, e.g. `radius`.
    pub name: &'static str,
    /// The pbrt type, e.g. `float`, `point3[]`.
    pub ty: &'static str,
    /// The default as text (empty if required).
    pub default: &'static str,
    /// What it does.
    pub doc: &'static str,
}

/// A component (e.g. `Shape "sphere"`) and the parameters it accepts.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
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
}

/// Shorthand for building `ParamDoc` tables.
macro_rules! param_doc {
    ($name:expr, $ty:expr, $default:expr, $doc:expr) => {
        $crate::info::ParamDoc {
            name: $name,
            ty: $ty,
            default: $default,
            doc: $doc,
        }
    };
}
pub(crate) use param_doc;
