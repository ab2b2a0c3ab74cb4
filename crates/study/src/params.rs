//! Plugin parameters as a study file writes them (`jitter = true`,
//! `xwidth = 2.0`, `scramble = "sobol"`): nyquist-sampling's
//! [`ParamValue`] in a sorted map, with the serde form the study file and
//! the cache keys use (a bare TOML/JSON value: boolean, integer, float or
//! string).

use std::collections::BTreeMap;
use std::fmt;

use serde::{Deserialize, Deserializer, Serialize, Serializer};

pub use nyquist_sampling::ParamValue;

/// Parameters by pbrt name, in a canonical (sorted) order.
pub type Params = BTreeMap<String, ParamValue>;

/// The serde form of one value: untagged, so `true`, `4`, `2.0` and
/// `"sobol"` read as bool, integer, float and string.
#[derive(Serialize, Deserialize)]
#[serde(untagged)]
enum Bare {
    Bool(bool),
    Int(i64),
    Float(f64),
    Str(String),
}

/// `#[serde(with = "params::serde_map")]` for a [`Params`] field.
pub mod serde_map {
    use super::*;

    /// Writes the map with bare values.
    pub fn serialize<S: Serializer>(p: &Params, s: S) -> Result<S::Ok, S::Error> {
        let bare: BTreeMap<&str, Bare> = p
            .iter()
            .map(|(k, v)| {
                let b = match v {
                    ParamValue::Bool(b) => Bare::Bool(*b),
                    ParamValue::Int(i) => Bare::Int(*i),
                    ParamValue::Float(x) => Bare::Float(*x),
                    ParamValue::Str(t) => Bare::Str(t.clone()),
                };
                (k.as_str(), b)
            })
            .collect();
        bare.serialize(s)
    }

    /// Reads a map of bare values.
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Params, D::Error> {
        let bare = BTreeMap::<String, Bare>::deserialize(d)?;
        Ok(bare
            .into_iter()
            .map(|(k, b)| {
                let v = match b {
                    Bare::Bool(b) => ParamValue::Bool(b),
                    Bare::Int(i) => ParamValue::Int(i),
                    Bare::Float(x) => ParamValue::Float(x),
                    Bare::Str(t) => ParamValue::Str(t),
                };
                (k, v)
            })
            .collect())
    }
}

/// A value as a study file writes it (strings quoted).
pub fn display_value(v: &ParamValue) -> String {
    match v {
        ParamValue::Bool(b) => b.to_string(),
        ParamValue::Int(i) => i.to_string(),
        ParamValue::Float(x) => x.to_string(),
        ParamValue::Str(s) => format!("\"{s}\""),
    }
}

/// A named plugin with parameters: a sampler, a filter or an integrator.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PluginConfig {
    /// The pbrt name (`stratified`, `mitchell`, `directlighting`, …).
    pub name: String,
    /// Its parameters by pbrt name.
    #[serde(default, with = "serde_map")]
    pub params: Params,
}

impl PluginConfig {
    /// A plugin with no parameters.
    pub fn new(name: &str) -> Self {
        PluginConfig {
            name: name.to_string(),
            params: Params::new(),
        }
    }

    /// Builder: adds a parameter.
    pub fn with(mut self, key: &str, value: ParamValue) -> Self {
        self.params.insert(key.to_string(), value);
        self
    }

    /// The parameters as nyquist-sampling's list (for sample patterns).
    pub fn sampler_params(&self) -> nyquist_sampling::SamplerParams {
        let mut out = nyquist_sampling::SamplerParams::new();
        for (k, v) in &self.params {
            out.set(k, v.clone());
        }
        out
    }
}

impl fmt::Display for PluginConfig {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.name)?;
        for (k, v) in &self.params {
            write!(f, " {k}={}", display_value(v))?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bare_values_round_trip_through_json() {
        let p = PluginConfig::new("stratified")
            .with("jitter", ParamValue::Bool(true))
            .with("xsamples", ParamValue::Int(4))
            .with("B", ParamValue::Float(0.5))
            .with("scramble", ParamValue::Str("sobol".into()));
        let text = serde_json::to_string(&p).unwrap();
        assert_eq!(
            text,
            r#"{"name":"stratified","params":{"B":0.5,"jitter":true,"scramble":"sobol","xsamples":4}}"#
        );
        let back: PluginConfig = serde_json::from_str(&text).unwrap();
        assert_eq!(back, p);
        assert_eq!(
            p.to_string(),
            "stratified B=0.5 jitter=true scramble=\"sobol\" xsamples=4"
        );
    }
}
