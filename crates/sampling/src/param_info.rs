//! Typed declarations of sampler parameters: each parameter is declared once
//! (name, type, default, doc) as an [`IntParam`], [`OptIntParam`],
//! [`BoolParam`] or [`ChoiceParam`] constant; the sampler factory reads
//! values through that constant and [`crate::sampler_infos`] lists its
//! [`ParamInfo`], so the default a sampler uses and the one `nyquist list`
//! shows are the same value.

use std::fmt;

use crate::params::{ParamValue, SamplerParams};
use crate::registry::SamplerError;

/// A parameter's default as listed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ParamDefault {
    /// An integer.
    Int(i64),
    /// A bool.
    Bool(bool),
    /// A string (one of the parameter's choices).
    Str(&'static str),
    /// Computed from other parameters or the render when absent, as described.
    Derived(&'static str),
}

impl ParamDefault {
    /// The default as a parameter value, unless it is derived.
    pub fn value(&self) -> Option<ParamValue> {
        match *self {
            ParamDefault::Int(v) => Some(ParamValue::Int(v)),
            ParamDefault::Bool(v) => Some(ParamValue::Bool(v)),
            ParamDefault::Str(v) => Some(ParamValue::Str(v.to_string())),
            ParamDefault::Derived(_) => None,
        }
    }
}

impl fmt::Display for ParamDefault {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ParamDefault::Int(v) => write!(f, "{v}"),
            ParamDefault::Bool(v) => write!(f, "{v}"),
            ParamDefault::Str(v) | ParamDefault::Derived(v) => f.write_str(v),
        }
    }
}

/// One parameter a sampler takes, as listed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ParamInfo {
    /// pbrt name.
    pub name: &'static str,
    /// pbrt type (`integer`, `bool`, `string`).
    pub ty: &'static str,
    /// Default.
    pub default: ParamDefault,
    /// The accepted values of a `string` parameter (empty for the others).
    pub choices: &'static [&'static str],
    /// One line of explanation.
    pub doc: &'static str,
}

fn bad(sampler: &str, param: &str, message: String) -> SamplerError {
    SamplerError::BadParameter {
        sampler: sampler.into(),
        param: param.into(),
        message,
    }
}

fn expected(sampler: &str, param: &str, ty: &str, got: &ParamValue) -> SamplerError {
    bad(
        sampler,
        param,
        format!("expected {ty}, got {}", got.type_name()),
    )
}

/// An `integer` parameter with a default and a lower bound.
#[derive(Clone, Copy, Debug)]
pub struct IntParam {
    /// pbrt name.
    pub name: &'static str,
    /// Value when absent.
    pub default: i64,
    /// Smallest accepted value.
    pub min: i64,
    /// One line of explanation.
    pub doc: &'static str,
}

impl IntParam {
    /// The listed declaration.
    pub const fn info(&self) -> ParamInfo {
        ParamInfo {
            name: self.name,
            ty: "integer",
            default: ParamDefault::Int(self.default),
            choices: &[],
            doc: self.doc,
        }
    }

    /// The value given for `sampler`, or the default.
    pub fn read(&self, sampler: &str, params: &SamplerParams) -> Result<i64, SamplerError> {
        let opt = OptIntParam {
            name: self.name,
            derived: "",
            min: self.min,
            doc: self.doc,
        };
        Ok(opt.read(sampler, params)?.unwrap_or(self.default))
    }
}

/// An `integer` parameter whose absence means a value computed elsewhere
/// (from other parameters, or the render's seed), described in `derived`.
#[derive(Clone, Copy, Debug)]
pub struct OptIntParam {
    /// pbrt name.
    pub name: &'static str,
    /// What the value is when absent.
    pub derived: &'static str,
    /// Smallest accepted value.
    pub min: i64,
    /// One line of explanation.
    pub doc: &'static str,
}

impl OptIntParam {
    /// The listed declaration.
    pub const fn info(&self) -> ParamInfo {
        ParamInfo {
            name: self.name,
            ty: "integer",
            default: ParamDefault::Derived(self.derived),
            choices: &[],
            doc: self.doc,
        }
    }

    /// The value given for `sampler`, if any.
    pub fn read(&self, sampler: &str, params: &SamplerParams) -> Result<Option<i64>, SamplerError> {
        match params.get(self.name) {
            None => Ok(None),
            Some(ParamValue::Int(v)) if *v >= self.min => Ok(Some(*v)),
            Some(ParamValue::Int(v)) => Err(bad(
                sampler,
                self.name,
                format!("must be at least {}, got {v}", self.min),
            )),
            Some(other) => Err(expected(sampler, self.name, "integer", other)),
        }
    }
}

/// A `bool` parameter.
#[derive(Clone, Copy, Debug)]
pub struct BoolParam {
    /// pbrt name.
    pub name: &'static str,
    /// Value when absent.
    pub default: bool,
    /// One line of explanation.
    pub doc: &'static str,
}

impl BoolParam {
    /// The listed declaration.
    pub const fn info(&self) -> ParamInfo {
        ParamInfo {
            name: self.name,
            ty: "bool",
            default: ParamDefault::Bool(self.default),
            choices: &[],
            doc: self.doc,
        }
    }

    /// The value given for `sampler`, or the default.
    pub fn read(&self, sampler: &str, params: &SamplerParams) -> Result<bool, SamplerError> {
        match params.get(self.name) {
            None => Ok(self.default),
            Some(ParamValue::Bool(v)) => Ok(*v),
            Some(other) => Err(expected(sampler, self.name, "bool", other)),
        }
    }
}

/// A `string` parameter that must be one of `choices`.
#[derive(Clone, Copy, Debug)]
pub struct ChoiceParam {
    /// pbrt name.
    pub name: &'static str,
    /// The accepted values.
    pub choices: &'static [&'static str],
    /// Index in `choices` of the value when absent.
    pub default: usize,
    /// One line of explanation.
    pub doc: &'static str,
}

impl ChoiceParam {
    /// The listed declaration.
    pub const fn info(&self) -> ParamInfo {
        ParamInfo {
            name: self.name,
            ty: "string",
            default: ParamDefault::Str(self.choices[self.default]),
            choices: self.choices,
            doc: self.doc,
        }
    }

    /// The index in `choices` of the value given for `sampler`, or the default's.
    pub fn read(&self, sampler: &str, params: &SamplerParams) -> Result<usize, SamplerError> {
        match params.get(self.name) {
            None => Ok(self.default),
            Some(ParamValue::Str(v)) => self.choices.iter().position(|c| c == v).ok_or_else(|| {
                bad(
                    sampler,
                    self.name,
                    format!("\"{v}\" is not one of {}", self.choices.join(", ")),
                )
            }),
            Some(other) => Err(expected(sampler, self.name, "string", other)),
        }
    }
}
