//! Self-description of components (shapes, cameras, and the renderer's
//! materials, lights, …) for `nyquist list` and for documentation.

/// One parameter a component reads, by its pbrt name.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ParamDoc {
    /// The pbrt parameter name, e.g. `radius`.
    pub name: &'static str,
    /// The pbrt type, e.g. `float`, `point3[]`.
    pub ty: &'static str,
    /// The default as text: empty if the parameter is required, `none` if it
    /// is optional without a default value.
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
