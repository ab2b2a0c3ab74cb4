//! `results.json`: every configuration, seed, metric and time of a run, for
//! re-plotting elsewhere. The fields are documented in the crate README
//! ("results.json"); `schema` names the version of that description.

use serde::Serialize;

use crate::findings::Finding;
use crate::metrics::{RELMSE_EPSILON, WORST_FRACTION};
use crate::report::measure::ConfigResult;
use crate::report::model::Machine;
use crate::spec::Study;

/// The schema tag of `results.json`.
pub const SCHEMA: &str = "nyquist-study-results/2";

/// One row of the timing table.
#[derive(Clone, Debug, Serialize)]
pub struct TimingRow {
    /// Sampler label.
    pub sampler: String,
    /// Seconds per spp column (`null`: failed).
    pub seconds: Vec<Option<f64>>,
}

/// The timing table.
#[derive(Clone, Debug, Serialize)]
pub struct Timing {
    /// The scene's id.
    pub scene: String,
    /// Resolution of the timed renders.
    pub resolution: Option<[u32; 2]>,
    /// Column spp.
    pub spp: Vec<u32>,
    /// Rows.
    pub rows: Vec<TimingRow>,
}

/// The whole file.
#[derive(Clone, Debug, Serialize)]
pub struct Results<'a> {
    /// [`SCHEMA`].
    pub schema: &'static str,
    /// The study's name.
    pub study: &'a str,
    /// True for a `--quick` run.
    pub quick: bool,
    /// What `--quick` changed.
    pub reductions: &'a [String],
    /// The experiments of an `--experiment` run (empty: all of them).
    pub subset: &'a [String],
    /// The backend's id.
    pub backend: &'a str,
    /// Where the renders ran.
    pub machine: &'a Machine,
    /// ε of the relative MSE.
    pub relmse_epsilon: f64,
    /// The worst fraction of pixels whose share is given (0.001).
    pub worst_fraction: f64,
    /// How intervals are computed.
    pub interval: &'static str,
    /// Every configuration of every experiment with its seeds.
    pub configurations: &'a [ConfigResult],
    /// The timing table.
    pub timing: Option<Timing>,
    /// The findings.
    pub findings: &'a [Finding],
}

impl<'a> Results<'a> {
    /// Collects the results of a run.
    pub fn new(
        study: &'a Study,
        backend: &'a str,
        machine: &'a Machine,
        configurations: &'a [ConfigResult],
        timing: &[(String, Vec<Option<f64>>)],
        findings: &'a [Finding],
    ) -> Self {
        let timing = study.spec.timing.as_ref().map(|t| Timing {
            scene: t.scene.clone(),
            resolution: t
                .resolution
                .or_else(|| study.scene(&t.scene).and_then(|s| s.resolution)),
            spp: t.spp.clone(),
            rows: timing
                .iter()
                .map(|(s, c)| TimingRow {
                    sampler: s.clone(),
                    seconds: c.clone(),
                })
                .collect(),
        });
        Results {
            schema: SCHEMA,
            study: &study.spec.study.name,
            quick: study.quick,
            reductions: &study.reductions,
            subset: &study.subset,
            backend,
            machine,
            relmse_epsilon: RELMSE_EPSILON,
            worst_fraction: WORST_FRACTION,
            interval: "mean ± half-width of the 95 % Student-t interval over seeds (t₀.₉₇₅,S−1 · s/√S)",
            configurations,
            timing,
            findings,
        }
    }
}

/// Keys of `results.json` whose values a clock measured: `seconds` and
/// `efficiency` (1 / (RMSE² × seconds)) wherever they appear.
pub const CLOCK_KEYS: &[&str] = &["seconds", "efficiency"];

/// A parsed `results.json` without what a clock measured: the `machine`
/// block, every [`CLOCK_KEYS`] value and the findings of the timing section
/// (ratios of seconds). Two runs of one study, on one machine or sharded over
/// many, agree on the rest exactly; `tools/compare-results` applies the same
/// rule from the shell.
pub fn without_clock(results: &serde_json::Value) -> serde_json::Value {
    use serde_json::Value;
    fn strip(v: &Value) -> Value {
        match v {
            Value::Object(m) => Value::Object(
                m.iter()
                    .filter(|(k, _)| !CLOCK_KEYS.contains(&k.as_str()))
                    .map(|(k, v)| (k.clone(), strip(v)))
                    .collect(),
            ),
            Value::Array(a) => Value::Array(a.iter().map(strip).collect()),
            other => other.clone(),
        }
    }
    let mut out = strip(results);
    if let Value::Object(m) = &mut out {
        m.remove("machine");
        if let Some(Value::Array(f)) = m.get_mut("findings") {
            f.retain(|x| x["section"] != "timing");
        }
    }
    out
}
