//! The report's findings: sentences computed from the run's data (and from
//! the samplers the study names), each with the numbers behind it and a
//! verdict. Nothing here is fixed prose about results: every sentence is
//! assembled from values measured in this run.
//!
//! - the (0,m,2)-net property of the (0,2)-sequence with
//!   Larcher–Pillichshammer's generator in the study's variant and the
//!   true-net variant, m = 1 … 12 (nyquist-lab's net check);
//! - the Pearson correlation of Hammersley dimensions 7 and 8 inside one
//!   pixel's pattern and across pixels, with and without Cranley–Patterson
//!   rotation, against the 95 % critical value for independent points;
//! - where the light samples of a Hammersley render sit (dimensions, prime
//!   bases) and how far each pixel's N values spread over [0, 1);
//! - the ranking of samplers per scene at each spp (ties where the 95 %
//!   intervals overlap) and where the worst 0.1 % of pixels own the relMSE;
//! - the timing comparisons of the seed study;
//! - the answers to the study's `[[question]]`s (listed first).

mod samplers;

pub use samplers::{circular_spread, critical_r, net_levels};

use nyquist_sampling::ParamValue;
use serde::Serialize;

use crate::plan::Plan;
use crate::report::captions::prose_list;
use crate::report::format::{opt_interval, percent};
use crate::report::measure::ConfigResult;
use crate::runner::RenderSet;
use crate::spec::{QuestionSpec, Study};
use crate::stats::ranks;
use samplers::{correlation_findings, light_findings, net_findings};

/// One finding.
#[derive(Clone, Debug, Serialize)]
pub struct Finding {
    /// `Some(true)`: the statement holds (✓); `Some(false)`: it does not (✗).
    pub ok: Option<bool>,
    /// The sentence, with its numbers.
    pub text: String,
    /// Anchor of the section with the data, if any.
    pub section: Option<String>,
}

pub(crate) fn finding(ok: bool, text: String, section: Option<&str>) -> Finding {
    Finding {
        ok: Some(ok),
        text,
        section: section.map(str::to_string),
    }
}

pub(crate) fn ranges(ms: &[u32]) -> String {
    if ms.is_empty() {
        return "none".into();
    }
    let mut out: Vec<String> = Vec::new();
    let mut start = ms[0];
    let mut prev = ms[0];
    for &m in &ms[1..] {
        if m != prev + 1 {
            out.push(if start == prev {
                start.to_string()
            } else {
                format!("{start}–{prev}")
            });
            start = m;
        }
        prev = m;
    }
    out.push(if start == prev {
        start.to_string()
    } else {
        format!("{start}–{prev}")
    });
    out.join(", ")
}

fn ranking_findings(configs: &[ConfigResult]) -> Vec<Finding> {
    let mut out = Vec::new();
    let mut groups: Vec<(String, u32, Option<u32>, Option<String>)> = Vec::new();
    for c in configs {
        let g = (c.scene.clone(), c.spp, c.light_samples, c.filter.clone());
        if !groups.contains(&g) {
            groups.push(g);
        }
    }
    for g in groups {
        // one configuration per sampler: the one with the most seeds
        let mut best: Vec<&ConfigResult> = Vec::new();
        for c in configs
            .iter()
            .filter(|c| (c.scene.clone(), c.spp, c.light_samples, c.filter.clone()) == g)
        {
            match best.iter_mut().find(|b| b.sampler == c.sampler) {
                Some(b) if b.seeds.len() < c.seeds.len() => *b = c,
                Some(_) => {}
                None => best.push(c),
            }
        }
        let rated: Vec<(&ConfigResult, crate::stats::Interval)> = best
            .iter()
            .filter_map(|c| c.summary.rel_mse_trimmed.map(|i| (*c, i)))
            .collect();
        if rated.len() < 2 {
            continue;
        }
        let r = ranks(&rated.iter().map(|x| x.1).collect::<Vec<_>>());
        let mut order: Vec<usize> = (0..rated.len()).collect();
        order.sort_by(|&a, &b| {
            r[a].cmp(&r[b])
                .then(rated[a].1.mean.total_cmp(&rated[b].1.mean))
        });
        let text: Vec<String> = order
            .iter()
            .map(|&k| {
                let tied = r.iter().filter(|&&x| x == r[k]).count() > 1;
                format!(
                    "{}{} {} ({})",
                    r[k],
                    if tied { "=" } else { "" },
                    rated[k].0.sampler,
                    opt_interval(&Some(rated[k].1))
                )
            })
            .collect();
        let winner = r.iter().filter(|&&x| x == 1).count() == 1;
        let seeds = rated.iter().map(|x| x.0.seeds.len()).min().unwrap_or(0);
        out.push(finding(
            winner,
            format!(
                "{}, {} spp{}{}: {} by relMSE without the worst 0.1 % of pixels ({} or more seeds; = marks overlapping 95 % intervals){}.",
                g.0,
                g.1,
                g.2.map(|n| format!(" × {n} light")).unwrap_or_default(),
                g.3.as_ref().map(|f| format!(", {f}")).unwrap_or_default(),
                text.join(", "),
                seeds,
                if winner { "" } else { "; no sampler is significantly best" }
            ),
            Some(&format!("exp-{}", rated[0].0.experiment)),
        ));
    }
    out
}

/// The answers to the study's `[[question]]`s: per experiment, spp level,
/// light samples and filter, the samplers outside the baseline whose
/// relMSE without the worst 0.1 % of pixels lies significantly below every
/// baseline sampler's (95 % intervals apart).
fn question_findings(study: &Study, configs: &[ConfigResult]) -> Vec<Finding> {
    study
        .spec
        .questions
        .iter()
        .flat_map(|q| {
            question_groups(q, configs)
                .into_iter()
                .map(move |g| answer(q, &g))
        })
        .collect()
}

/// The configurations of one experiment at one spp level (with its light
/// sample count and filter): where a question gets one answer.
struct QuestionGroup<'a> {
    experiment: &'a str,
    spp: u32,
    light_samples: Option<u32>,
    filter: Option<String>,
    configs: Vec<&'a ConfigResult>,
}

impl QuestionGroup<'_> {
    /// "buddha, 4 spp × 16 light, box".
    fn place(&self) -> String {
        format!(
            "{}, {} spp{}{}",
            self.experiment,
            self.spp,
            self.light_samples
                .map(|n| format!(" × {n} light"))
                .unwrap_or_default(),
            self.filter
                .as_ref()
                .map(|f| format!(", {f}"))
                .unwrap_or_default()
        )
    }

    /// (sampler, trimmed relMSE) of the group's configurations that `keep`
    /// accepts, where measured.
    fn rated(&self, keep: impl Fn(&str) -> bool) -> Vec<(String, crate::stats::Interval)> {
        self.configs
            .iter()
            .filter(|c| keep(&c.sampler))
            .filter_map(|c| c.summary.rel_mse_trimmed.map(|i| (c.sampler.clone(), i)))
            .collect()
    }
}

/// The groups a question is asked of, in the order the configurations come.
fn question_groups<'a>(q: &'a QuestionSpec, configs: &'a [ConfigResult]) -> Vec<QuestionGroup<'a>> {
    let mut groups: Vec<QuestionGroup<'a>> = Vec::new();
    for id in &q.experiments {
        for c in configs.iter().filter(|c| &c.experiment == id) {
            if !(q.spp.is_empty() || q.spp.contains(&c.spp)) {
                continue;
            }
            let same = |g: &QuestionGroup| {
                g.experiment == id.as_str()
                    && (g.spp, g.light_samples, &g.filter) == (c.spp, c.light_samples, &c.filter)
            };
            match groups.iter_mut().find(|g| same(g)) {
                Some(g) => g.configs.push(c),
                None => groups.push(QuestionGroup {
                    experiment: id,
                    spp: c.spp,
                    light_samples: c.light_samples,
                    filter: c.filter.clone(),
                    configs: vec![c],
                }),
            }
        }
    }
    groups
}

/// The question's answer for one group: is some sampler outside the
/// baseline significantly below every baseline sampler?
fn answer(q: &QuestionSpec, g: &QuestionGroup) -> Finding {
    let where_ = g.place();
    let section = Some(format!("exp-{}", g.experiment));
    let baseline = g.rated(|s| q.baseline.iter().any(|b| b == s));
    let missing: Vec<&String> = q
        .baseline
        .iter()
        .filter(|l| !baseline.iter().any(|b| &b.0 == *l))
        .collect();
    if !missing.is_empty() {
        return Finding {
            ok: None,
            text: format!(
                "{} {where_}: not answered, {} not measured in this run.",
                q.text,
                prose_list(&missing)
            ),
            section,
        };
    }
    let (best_name, best) = baseline
        .iter()
        .min_by(|a, b| a.1.mean.total_cmp(&b.1.mean))
        .cloned()
        .expect("the baseline is not empty");
    let mut others = g.rated(|s| !q.baseline.iter().any(|b| b == s));
    others.sort_by(|a, b| a.1.mean.total_cmp(&b.1.mean));
    let winners: Vec<String> = others
        .iter()
        .filter(|(_, i)| baseline.iter().all(|(_, b)| i.significantly_below(b)))
        .map(|(l, i)| {
            format!(
                "{l} ({}, {:.3}× the baseline's best)",
                opt_interval(&Some(*i)),
                i.mean / best.mean
            )
        })
        .collect();
    let base = format!(
        "the baseline's best is {best_name} ({})",
        opt_interval(&Some(best))
    );
    let text = if !winners.is_empty() {
        format!(
            "{} {where_}: yes — {} below every baseline sampler (95 % intervals apart; relMSE without the worst 0.1 % of pixels); {base}.",
            q.text,
            prose_list(&winners)
        )
    } else if let Some((l, i)) = others.first() {
        let relation = if i.significantly_below(&best) {
            "below the baseline's best but not below every baseline sampler"
        } else if best.significantly_below(i) {
            "significantly above it"
        } else {
            "not significantly different from it (95 % intervals overlap)"
        };
        format!(
            "{} {where_}: no — the best other sampler, {l} ({}, {:.3}× the baseline's best), is {relation}; {base}.",
            q.text,
            opt_interval(&Some(*i)),
            i.mean / best.mean
        )
    } else {
        format!(
            "{} {where_}: no sampler outside the baseline was measured; {base}.",
            q.text
        )
    };
    Finding {
        ok: Some(!winners.is_empty()),
        text,
        section,
    }
}

fn outlier_findings(configs: &[ConfigResult]) -> Vec<Finding> {
    let owned: Vec<&ConfigResult> = configs
        .iter()
        .filter(|c| c.summary.rel_mse_worst_share.is_some_and(|s| s.mean > 0.5))
        .collect();
    let worst = configs
        .iter()
        .filter_map(|c| c.summary.rel_mse_worst_share.map(|s| (c, s.mean)))
        .max_by(|a, b| a.1.total_cmp(&b.1));
    let Some((w, share)) = worst else {
        return Vec::new();
    };
    vec![finding(
        owned.is_empty(),
        format!(
            "The worst 0.1 % of pixels hold more than half of the relative MSE in {} of {} configurations{}; the largest share is {} ({}, {}). The tables therefore also give the relMSE without those pixels.",
            owned.len(),
            configs.len(),
            if owned.is_empty() {
                String::new()
            } else {
                format!(
                    " (experiments {})",
                    prose_list(&owned.iter().map(|c| c.experiment.clone()).fold(
                        Vec::new(),
                        |mut v, e| {
                            if !v.contains(&e) {
                                v.push(e)
                            }
                            v
                        }
                    ))
                )
            },
            percent(share),
            w.experiment,
            w.label()
        ),
        Some(&format!("exp-{}", w.experiment)),
    )]
}

fn timing_findings(study: &Study, rows: &[(String, Vec<Option<f64>>)]) -> Vec<Finding> {
    let Some(t) = &study.spec.timing else {
        return Vec::new();
    };
    let find = |ri: &str, dec: &str| {
        rows.iter().find(|(l, _)| {
            study.sampler(l).is_some_and(|s| {
                s.name == "hammersley"
                    && s.params
                        .get("radicalinverse")
                        .is_none_or(|v| v == &ParamValue::Str(ri.into()))
                    && s.params.get("decorrelate") == Some(&ParamValue::Str(dec.into()))
            })
        })
    };
    let ratio =
        |a: &(String, Vec<Option<f64>>), b: &(String, Vec<Option<f64>>)| -> Vec<(u32, f64)> {
            t.spp
                .iter()
                .zip(a.1.iter().zip(&b.1))
                .filter_map(|(&s, (x, y))| Some((s, (*x)? / (*y)?)))
                .collect()
        };
    let mut out = Vec::new();
    let text = |v: &[(u32, f64)]| {
        v.iter()
            .map(|(s, r)| format!("{:.2}× at {s} spp", r))
            .collect::<Vec<_>>()
            .join(", ")
    };
    if let (Some(f), Some(r)) = (find("folded", "offset"), find("regular", "offset")) {
        let v = ratio(f, r);
        if let Some(&(_, last)) = v.last() {
            out.push(finding(last > 1.0, format!("As in the seed study, the folded radical inverse costs more than the regular one: {} takes {} the time of {} (single renders, indicative).", f.0, text(&v), r.0), Some("timing")));
        }
    }
    if let (Some(c), Some(o)) = (
        find("regular", "cranley-patterson"),
        find("regular", "offset"),
    ) {
        let v = ratio(c, o);
        if let Some(&(_, last)) = v.last() {
            out.push(finding(last < 1.0, format!("The seed study found Cranley–Patterson rotation cheaper than the per-pixel offset: here {} takes {} the time of {} (single renders, indicative).", c.0, text(&v), o.0), Some("timing")));
        }
    }
    out
}

/// Every finding of a run.
pub fn findings(
    study: &Study,
    plan: &Plan,
    renders: &RenderSet,
    configs: &[ConfigResult],
    timing: &[(String, Vec<Option<f64>>)],
) -> Vec<Finding> {
    let mut out = question_findings(study, configs);
    out.extend(net_findings());
    out.extend(correlation_findings(study));
    out.extend(light_findings(study, plan, renders));
    out.extend(outlier_findings(configs));
    out.extend(timing_findings(study, timing));
    out.extend(ranking_findings(configs));
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    use crate::report::measure::{SeedResult, Summary, summarise};

    fn config(sampler: &str, spp: u32, values: &[f64]) -> ConfigResult {
        let seeds: Vec<SeedResult> = values
            .iter()
            .enumerate()
            .map(|(i, &v)| SeedResult {
                rel_mse_trimmed: Some(v),
                ..SeedResult::unmeasured(i as u64, String::new())
            })
            .collect();
        let mut c = ConfigResult {
            experiment: "shadow".into(),
            scene: "board".into(),
            sampler: sampler.into(),
            filter: None,
            spp,
            light_samples: Some(16),
            seeds,
            summary: Summary::default(),
        };
        c.summary = summarise(&c.seeds);
        c
    }

    #[test]
    fn questions_are_answered_from_the_intervals() {
        let text = r#"
[study]
name = "t"
title = "T"
[[sampler]]
label = "a"
name = "random"
[[sampler]]
label = "b"
name = "stratified"
[[sampler]]
label = "c"
name = "zsobol"
[[scene]]
id = "board"
path = "board.pbrt"
pbrt_version = 1
reference = { sampler = "a", spp = 64 }
[[experiment]]
id = "shadow"
title = "S"
scene = "board"
samplers = ["a", "b", "c"]
spp = [4, 16]
[[question]]
text = "Does c beat a and b?"
experiments = ["shadow"]
baseline = ["a", "b"]
"#;
        let study = Study::from_toml(std::path::Path::new("t.toml"), text).unwrap();
        // Seeds: mean 1.0 ± t(2)·0.1/√3 = 1.0 ± 0.2484 for [0.9, 1.0, 1.1].
        let configs = vec![
            config("a", 4, &[1.9, 2.0, 2.1]),
            config("b", 4, &[0.9, 1.0, 1.1]),
            config("c", 4, &[0.5, 0.6, 0.7]), // 0.6 ± 0.2484 reaches into b's interval
            config("a", 16, &[1.9, 2.0, 2.1]),
            config("b", 16, &[0.95, 1.0, 1.05]),
            config("c", 16, &[0.45, 0.5, 0.55]),
        ];
        let f = question_findings(&study, &configs);
        assert_eq!(f.len(), 2);
        // 4 spp: c's interval [0.3516, 0.8484] overlaps b's [0.7516, 1.2484]
        assert_eq!(f[0].ok, Some(false));
        assert!(
            f[0].text.starts_with("Does c beat a and b? shadow, 4 spp × 16 light: no — the best other sampler, c (")
                && f[0].text.contains("0.600× the baseline's best), is not significantly different from it (95 % intervals overlap); the baseline's best is b ("),
            "{}",
            f[0].text
        );
        // 16 spp: c [0.3758, 0.6242] lies below b [0.8758, 1.1242] and a
        assert_eq!(f[1].ok, Some(true));
        assert!(
            f[1].text.contains("shadow, 16 spp × 16 light: yes — c (")
                && f[1]
                    .text
                    .contains("0.500× the baseline's best) below every baseline sampler"),
            "{}",
            f[1].text
        );
        // a baseline sampler that was not measured leaves the question open
        let f = question_findings(&study, &configs[1..3]);
        assert_eq!(f[0].ok, None);
        assert!(
            f[0].text.contains("not answered, a not measured"),
            "{}",
            f[0].text
        );
    }

    #[test]
    fn ranges_read_as_runs() {
        assert_eq!(ranges(&[1, 2, 3, 5, 7, 8]), "1–3, 5, 7–8");
        assert_eq!(ranges(&[]), "none");
    }
}
