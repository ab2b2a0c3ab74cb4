//! Titles and captions: minijinja templates of the study file filled with
//! the configuration that was rendered (see [`crate::spec`]), so that every
//! number they state comes from the run.

use minijinja::{Environment, UndefinedBehavior, Value, context};

use crate::error::StudyError;
use crate::spec::{ExperimentSpec, PatternSpec, Study, TimingSpec};

/// A list of numbers or words in prose: "1", "1 and 4", "1, 4 and 16".
pub fn prose_list<T: ToString>(items: &[T]) -> String {
    let v: Vec<String> = items.iter().map(ToString::to_string).collect();
    match v.len() {
        0 => String::new(),
        1 => v[0].clone(),
        n => format!("{} and {}", v[..n - 1].join(", "), v[n - 1]),
    }
}

/// `w×h`.
pub fn size(r: [u32; 2]) -> String {
    format!("{}×{}", r[0], r[1])
}

/// The variables of an experiment's title and caption.
pub fn experiment_context(study: &Study, e: &ExperimentSpec) -> Value {
    let scene = study.scene(&e.scene);
    let reference = scene.map(|s| &s.reference);
    context! {
        spp => prose_list(&e.spp),
        light_samples => if e.light_samples.is_empty() { "the scene's".to_string() } else { prose_list(&e.light_samples) },
        resolution => scene.and_then(|s| s.resolution).map(size).unwrap_or_else(|| "the scene's".into()),
        seeds => e.seeds.len(),
        filters => prose_list(&e.filters),
        samplers => e.samplers.len(),
        reference_spp => reference.map(|r| r.spp).unwrap_or(0),
        reference_light_samples => reference.and_then(|r| r.light_samples).map(|n| n.to_string()).unwrap_or_else(|| "the scene's".into()),
        reference_sampler => reference.map(|r| r.sampler.clone()).unwrap_or_default(),
    }
}

/// The variables of the timing caption.
pub fn timing_context(study: &Study, t: &TimingSpec) -> Value {
    let res = t
        .resolution
        .or_else(|| study.scene(&t.scene).and_then(|s| s.resolution));
    context! {
        resolution => res.map(size).unwrap_or_else(|| "the scene's".into()),
        spp => prose_list(&t.spp),
        samplers => t.samplers.len(),
    }
}

/// The variables of the sample-pattern caption.
pub fn patterns_context(p: &PatternSpec) -> Value {
    context! {
        spp => p.spp,
        pixels => size(p.pixels),
        dimensions => prose_list(&p.dimensions.iter().map(|d| format!("{} and {}", d[0], d[1])).collect::<Vec<_>>()),
    }
}

/// Fills template `text` with `ctx`; `what` names it in the error (an
/// unknown variable is an error, not an empty string).
pub fn fill(study: &Study, what: &str, text: &str, ctx: &Value) -> Result<String, StudyError> {
    let mut env = Environment::new();
    env.set_undefined_behavior(UndefinedBehavior::Strict);
    env.render_str(text, ctx).map_err(|e| StudyError::Invalid {
        path: study.path.clone(),
        message: format!("{what}: {e}"),
    })
}

/// Splits text into paragraphs at blank lines.
pub fn paragraphs(text: &str) -> Vec<String> {
    text.split("\n\n")
        .map(str::trim)
        .filter(|p| !p.is_empty())
        .map(|p| p.replace('\n', " "))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lists_read_as_prose() {
        assert_eq!(prose_list(&[1]), "1");
        assert_eq!(prose_list(&[1, 4]), "1 and 4");
        assert_eq!(prose_list(&[1, 4, 16]), "1, 4 and 16");
        assert_eq!(
            paragraphs("a\nb\n\n c "),
            vec!["a b".to_string(), "c".to_string()]
        );
    }
}
