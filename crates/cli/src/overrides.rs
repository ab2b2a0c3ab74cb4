//! `--set key=value` overrides for sampler, filter and integrator parameters.
//!
//! A key may name its target (`sampler.jitter=false`, `filter.B=0.5`,
//! `integrator.maxdepth=3`) or stand alone (`jitter=false`); a bare key goes to
//! whichever of the chosen sampler, filter and integrator takes a parameter of
//! that name, and is an error if none or several do. Values are typed by the
//! parameter's declared pbrt type.

use std::fmt;

/// Which component a `--set` applies to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Target {
    /// The sampler.
    Sampler,
    /// The reconstruction filter.
    Filter,
    /// The integrator.
    Integrator,
}

impl fmt::Display for Target {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Target::Sampler => "sampler",
            Target::Filter => "filter",
            Target::Integrator => "integrator",
        })
    }
}

/// One `--set` as written.
#[derive(Clone, Debug, PartialEq)]
pub struct SetArg {
    /// Explicit target, if the key had a `sampler.`/`filter.`/`integrator.` prefix.
    pub target: Option<Target>,
    /// Parameter name.
    pub key: String,
    /// Value as written.
    pub value: String,
}

/// Parses `key=value` (with an optional target prefix on the key).
pub fn parse_set(arg: &str) -> Result<SetArg, String> {
    let (k, v) = arg
        .split_once('=')
        .ok_or_else(|| format!("--set {arg:?}: expected key=value"))?;
    let (target, key) = match k.split_once('.') {
        Some(("sampler", key)) => (Some(Target::Sampler), key),
        Some(("filter", key)) => (Some(Target::Filter), key),
        Some(("integrator", key)) => (Some(Target::Integrator), key),
        Some((t, _)) => {
            return Err(format!(
                "--set {arg:?}: unknown target \"{t}\" (use sampler., filter. or integrator.)"
            ));
        }
        None => (None, k),
    };
    if key.is_empty() {
        return Err(format!("--set {arg:?}: empty parameter name"));
    }
    Ok(SetArg {
        target,
        key: key.to_string(),
        value: v.to_string(),
    })
}

/// A value converted to its parameter's pbrt type.
#[derive(Clone, Debug, PartialEq)]
pub enum TypedValue {
    /// integer
    Int(i64),
    /// float
    Float(f64),
    /// bool
    Bool(bool),
    /// string
    Str(String),
}

/// Converts `value` to the pbrt type `ty` (`integer`, `float`, `bool`, `string`).
pub fn typed_value(key: &str, ty: &str, value: &str) -> Result<TypedValue, String> {
    match ty {
        "integer" => value
            .parse::<i64>()
            .map(TypedValue::Int)
            .map_err(|_| format!("--set {key}={value}: \"{key}\" takes an integer")),
        "float" => match value.parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(TypedValue::Float(v)),
            _ => Err(format!(
                "--set {key}={value}: \"{key}\" takes a finite number"
            )),
        },
        "bool" => match value {
            "true" => Ok(TypedValue::Bool(true)),
            "false" => Ok(TypedValue::Bool(false)),
            _ => Err(format!(
                "--set {key}={value}: \"{key}\" takes true or false"
            )),
        },
        "string" => Ok(TypedValue::Str(value.to_string())),
        other => Err(format!(
            "--set {key}={value}: parameters of type {other} cannot be set from the command line"
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_prefixed_and_bare_keys() {
        assert_eq!(
            parse_set("sampler.jitter=false").unwrap(),
            SetArg {
                target: Some(Target::Sampler),
                key: "jitter".into(),
                value: "false".into()
            }
        );
        assert_eq!(parse_set("B=0.5").unwrap().target, None);
        assert!(
            parse_set("nokey")
                .unwrap_err()
                .contains("expected key=value")
        );
        assert!(
            parse_set("camera.fov=3")
                .unwrap_err()
                .contains("unknown target")
        );
    }

    #[test]
    fn types_values_by_declared_type() {
        assert_eq!(
            typed_value("n", "integer", "4").unwrap(),
            TypedValue::Int(4)
        );
        assert_eq!(
            typed_value("n", "integer", "4.5").unwrap_err().to_string(),
            "--set n=4.5: \"n\" takes an integer"
        );
        assert_eq!(
            typed_value("b", "float", "0.25").unwrap(),
            TypedValue::Float(0.25)
        );
        assert_eq!(
            typed_value("b", "float", "nan").unwrap_err().to_string(),
            "--set b=nan: \"b\" takes a finite number"
        );
        assert_eq!(
            typed_value("j", "bool", "true").unwrap(),
            TypedValue::Bool(true)
        );
        assert_eq!(
            typed_value("j", "bool", "yes").unwrap_err().to_string(),
            "--set j=yes: \"j\" takes true or false"
        );
    }
}
