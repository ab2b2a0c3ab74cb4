//! Naming a sampler with parameters on the command line.
//!
//! `--sampler NAME` with repeated `--set key=value`, or for commands that
//! compare several samplers a spec `NAME[:key=value[:key=value…]]`, e.g.
//! `hammersley:decorrelate=offset:radicalinverse=folded`. Values are typed
//! by the sampler's declared parameter types (`nyquist list`).

use nyquist_sampling::suggest::did_you_mean;
use nyquist_sampling::{ParamValue, SamplerParams, find_sampler};

use crate::overrides::{TypedValue, typed_value};

/// A sampler name with its parameters and a label for tables and legends.
#[derive(Clone, Debug)]
pub struct SamplerSpec {
    /// Registry name.
    pub name: String,
    /// Parameters.
    pub params: SamplerParams,
    /// What to call it in output (the spec as written).
    pub label: String,
}

/// Builds sampler parameters from `key=value` strings, typed by `name`'s
/// declared parameters.
pub fn sampler_params(name: &str, sets: &[String]) -> Result<SamplerParams, String> {
    let info = find_sampler(name).map_err(|e| e.to_string())?;
    let mut params = SamplerParams::new();
    for s in sets {
        let (k, v) = s
            .split_once('=')
            .ok_or_else(|| format!("{s:?}: expected key=value"))?;
        let k = k.strip_prefix("sampler.").unwrap_or(k);
        let p = info.params.iter().find(|p| p.name == k).ok_or_else(|| {
            let known: Vec<&str> = info.params.iter().map(|p| p.name).collect();
            format!(
                "sampler \"{}\" has no parameter \"{k}\"{} (its parameters: {})",
                info.name,
                did_you_mean(k, known.iter().copied()),
                known.join(", ")
            )
        })?;
        let value = match typed_value(k, p.ty, v)? {
            TypedValue::Int(x) => ParamValue::Int(x),
            TypedValue::Float(x) => ParamValue::Float(x),
            TypedValue::Bool(x) => ParamValue::Bool(x),
            TypedValue::Str(x) => ParamValue::Str(x),
        };
        params.set(k, value);
    }
    Ok(params)
}

/// Parses `NAME[:key=value…]`.
pub fn parse_spec(spec: &str) -> Result<SamplerSpec, String> {
    let mut parts = spec.trim().split(':');
    let name = parts.next().unwrap_or_default().trim().to_string();
    if name.is_empty() {
        return Err(format!("sampler spec {spec:?}: empty sampler name"));
    }
    let sets: Vec<String> = parts.map(|s| s.trim().to_string()).collect();
    let params = sampler_params(&name, &sets)?;
    Ok(SamplerSpec {
        name,
        params,
        label: spec.trim().to_string(),
    })
}

/// Parses a comma-separated list of specs.
pub fn parse_spec_list(list: &str) -> Result<Vec<SamplerSpec>, String> {
    let specs: Vec<SamplerSpec> = list
        .split(',')
        .filter(|s| !s.trim().is_empty())
        .map(parse_spec)
        .collect::<Result<_, _>>()?;
    if specs.is_empty() {
        return Err("no sampler given".into());
    }
    Ok(specs)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spec_with_parameters() {
        let s = parse_spec("hammersley:decorrelate=offset:radicalinverse=folded").unwrap();
        assert_eq!(s.name, "hammersley");
        assert_eq!(
            s.params.get("decorrelate"),
            Some(&ParamValue::Str("offset".into()))
        );
        assert_eq!(
            s.label,
            "hammersley:decorrelate=offset:radicalinverse=folded"
        );
    }

    #[test]
    fn typed_by_declaration() {
        let p = sampler_params("stratified", &["jitter=false".into()]).unwrap();
        assert_eq!(p.get("jitter"), Some(&ParamValue::Bool(false)));
        assert_eq!(
            sampler_params("stratified", &["jitter=3".into()])
                .unwrap_err()
                .to_string(),
            "--set jitter=3: \"jitter\" takes true or false"
        );
        assert!(
            sampler_params("stratified", &["wobble=3".into()])
                .unwrap_err()
                .contains("wobble")
        );
        assert!(
            sampler_params("nosuch", &[])
                .unwrap_err()
                .contains("unknown sampler")
        );
    }

    #[test]
    fn list_of_specs() {
        let v = parse_spec_list("random, stratified:jitter=false").unwrap();
        assert_eq!(v.len(), 2);
        assert_eq!(v[1].name, "stratified");
    }
}
