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
//! - the timing comparisons of the seed study.

use nyquist_lab::metrics::{check_net_base2, pearson};
use nyquist_lab::points::{CollectSpec, Coords, PixelBlock, RequestPattern, collect_points, create_with_spp};
use nyquist_sampling::primes::PRIMES;
use nyquist_sampling::{ParamValue, SamplerParams};
use serde::Serialize;

use crate::params::PluginConfig;
use crate::plan::Plan;
use crate::report::captions::prose_list;
use crate::report::format::{opt_interval, percent, sig};
use crate::report::measure::ConfigResult;
use crate::runner::RenderSet;
use crate::spec::Study;
use crate::stats::ranks;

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

fn finding(ok: bool, text: String, section: Option<&str>) -> Finding {
    Finding { ok: Some(ok), text, section: section.map(str::to_string) }
}

fn ranges(ms: &[u32]) -> String {
    if ms.is_empty() {
        return "none".into();
    }
    let mut out: Vec<String> = Vec::new();
    let mut start = ms[0];
    let mut prev = ms[0];
    for &m in &ms[1..] {
        if m != prev + 1 {
            out.push(if start == prev { start.to_string() } else { format!("{start}–{prev}") });
            start = m;
        }
        prev = m;
    }
    out.push(if start == prev { start.to_string() } else { format!("{start}–{prev}") });
    out.join(", ")
}

/// The m in 1..=12 for which the film samples of one pixel of `sampler`
/// with 2^m spp form a (0,m,2)-net.
pub fn net_levels(name: &str, params: &SamplerParams) -> Result<Vec<u32>, String> {
    let mut ok = Vec::new();
    for m in 1..=12u32 {
        let spp = 1u32 << m;
        let block = PixelBlock::block(1, 1);
        let mut s = create_with_spp(name, params, spp, block.context(0)).map_err(|e| e.to_string())?;
        let t = collect_points(s.as_mut(), &CollectSpec { pixels: block, dims: 2, pattern: RequestPattern::pairs() })
            .map_err(|e| e.to_string())?;
        let pts = t.projection(0, 1, Coords::Unit).map_err(|e| e.to_string())?;
        if check_net_base2(&pts).map_err(|e| e.to_string())?.is_none() {
            ok.push(m);
        }
    }
    Ok(ok)
}

fn net_findings() -> Vec<Finding> {
    let mut out = Vec::new();
    for (variant, what) in [("study", "the study's Larcher–Pillichshammer variant (Van der Corput, LP)"), ("net", "the true-net variant (i/2^m, LP)")] {
        let p = SamplerParams::new()
            .with("scramble", ParamValue::Str("larcher-pillichshammer".into()))
            .with("variant", ParamValue::Str(variant.into()));
        match net_levels("lowdiscrepancy", &p) {
            Ok(ok) => {
                let fail: Vec<u32> = (1..=12).filter(|m| !ok.contains(m)).collect();
                out.push(finding(
                    fail.is_empty(),
                    format!(
                        "The film samples of one pixel of {what} form a (0,m,2)-net for m = {} and not for m = {} (2^m samples, m = 1 … 12, nyquist-lab's net check).",
                        ranges(&ok),
                        ranges(&fail)
                    ),
                    None,
                ));
            }
            Err(e) => out.push(finding(false, format!("Net check of {what}: {e}"), None)),
        }
    }
    out
}

/// `tanh(1.96 / √(n − 3))`: the 95 % two-sided critical |r| of Pearson's r
/// for `n` independent points (Fisher's z-transformation).
pub fn critical_r(n: usize) -> f64 {
    (1.959_964 / ((n as f64 - 3.0).max(1.0)).sqrt()).tanh()
}

/// Correlation of dimensions 7 and 8: (share of pixels whose own |r|
/// exceeds the critical value, pooled r over the block).
fn correlation_7_8(sampler: &PluginConfig, spp: u32, px: u32) -> Result<(f64, f64), String> {
    let block = PixelBlock::block(px, px);
    let params = PluginConfig { name: sampler.name.clone(), params: crate::job::sampler_params_for_spp(&sampler.name, &sampler.params, spp) }.sampler_params();
    let mut s = create_with_spp(&sampler.name, &params, spp, block.context(0)).map_err(|e| e.to_string())?;
    let t = collect_points(s.as_mut(), &CollectSpec { pixels: block.clone(), dims: 9, pattern: RequestPattern::pairs() }).map_err(|e| e.to_string())?;
    let crit = critical_r(spp as usize);
    let mut above = 0usize;
    let mut count = 0usize;
    for p in block.pixels() {
        let ps = t.pixel_rows(p).point_set(&[7, 8], Coords::Unit).map_err(|e| e.to_string())?;
        if let Ok(r) = pearson(&ps, 0, 1) {
            count += 1;
            if r.abs() > crit {
                above += 1;
            }
        }
    }
    let pooled = pearson(&t.point_set(&[7, 8], Coords::Unit).map_err(|e| e.to_string())?, 0, 1).map_err(|e| e.to_string())?;
    Ok((above as f64 / count.max(1) as f64, pooled))
}

fn is_hammersley(study: &Study, label: &str, decorrelate: &str) -> bool {
    study.sampler(label).is_some_and(|s| {
        s.name == "hammersley" && s.params.get("decorrelate") == Some(&ParamValue::Str(decorrelate.into()))
    })
}

fn correlation_findings(study: &Study) -> Vec<Finding> {
    let spp = study.spec.patterns.as_ref().map_or(16, |p| p.spp);
    let px = 16;
    let find = |d: &str| study.spec.samplers.iter().find(|s| is_hammersley(study, &s.label, d) && s.params.get("radicalinverse") != Some(&ParamValue::Str("folded".into())));
    let (Some(off), Some(cp)) = (find("offset"), find("cranley-patterson")) else {
        return Vec::new();
    };
    let iid = PluginConfig::new("random");
    let (Ok(o), Ok(c), Ok(r)) = (correlation_7_8(&off.plugin(), spp, px), correlation_7_8(&cp.plugin(), spp, px), correlation_7_8(&iid, spp, px)) else {
        return vec![finding(false, "The correlation of dimensions 7 and 8 could not be measured.".into(), None)];
    };
    let n = (px * px * spp) as usize;
    let crit_in = critical_r(spp as usize);
    let crit_all = critical_r(n);
    vec![
        finding(
            c.1.abs() <= crit_all && o.1.abs() > crit_all,
            format!(
                "Across pixels, Cranley–Patterson rotation removes the correlation of Hammersley dimensions 7 and 8 (bases 17, 19): Pearson r over the {n} samples of {px}×{px} pixels at {spp} spp is {} with the per-pixel offset ({}) and {} with rotation ({}), independent points {}; the 95 % critical |r| for independent points is {}.",
                sig(o.1, 3), off.label, sig(c.1, 3), cp.label, sig(r.1, 3), sig(crit_all, 2)
            ),
            Some("patterns"),
        ),
        finding(
            c.0 <= 2.0 * r.0.max(0.05),
            format!(
                "Inside one pixel's pattern, rotation does not change how dimensions 7 and 8 of the {spp} points are correlated (a toroidal shift keeps the points' arrangement): |r| exceeds the 95 % critical value {} in {} of the pixels with rotation, {} with the offset, and {} for independent points (5 % expected).",
                sig(crit_in, 2), percent(c.0), percent(o.0), percent(r.0)
            ),
            Some("patterns"),
        ),
    ]
}

/// The smallest arc of the circle [0, 1) that holds all `v`.
pub fn circular_spread(v: &mut [f32]) -> f64 {
    if v.len() < 2 {
        return 0.0;
    }
    v.sort_by(f32::total_cmp);
    let mut gap = (1.0 - v[v.len() - 1] as f64) + v[0] as f64;
    for w in v.windows(2) {
        gap = gap.max((w[1] - w[0]) as f64);
    }
    1.0 - gap
}

/// Median over pixels of the spread of each pixel's `spp` values in every
/// dimension of a 2D array of `n` elements: `(dimension, spread)`.
fn array_spreads(sampler: &PluginConfig, spp: u32, n: u32, px: u32) -> Result<(u32, Vec<(u32, f64)>), String> {
    let params = PluginConfig { name: sampler.name.clone(), params: crate::job::sampler_params_for_spp(&sampler.name, &sampler.params, spp) }.sampler_params();
    let block = PixelBlock::block(px, px);
    let mut s = create_with_spp(&sampler.name, &params, spp, block.context(0)).map_err(|e| e.to_string())?;
    let id = s.request_2d_array(n);
    let dims = s.array_dimensions(id);
    let spp = s.samples_per_pixel();
    let mut per_dim: Vec<Vec<f64>> = vec![Vec::new(); 2 * n as usize];
    for p in block.pixels() {
        s.start_pixel(p);
        let mut vals: Vec<Vec<f32>> = vec![Vec::new(); 2 * n as usize];
        for i in 0..spp {
            s.start_sample(i);
            let a = s.array_2d(id).to_vec();
            for (k, v) in a.iter().enumerate() {
                vals[2 * k].push(v[0]);
                vals[2 * k + 1].push(v[1]);
            }
        }
        for (d, v) in vals.iter_mut().enumerate() {
            per_dim[d].push(circular_spread(v));
        }
    }
    let out = per_dim
        .into_iter()
        .enumerate()
        .map(|(d, mut v)| {
            v.sort_by(f64::total_cmp);
            (dims.start + d as u32, v.get(v.len() / 2).copied().unwrap_or(0.0))
        })
        .collect();
    Ok((dims.start, out))
}

fn light_findings(study: &Study, plan: &Plan, renders: &RenderSet) -> Vec<Finding> {
    // The first rotated-Hammersley render with more light samples than spp.
    let Some(run) = plan.runs.iter().find(|r| is_hammersley(study, &r.sampler, "cranley-patterson") && r.light_samples.is_some_and(|l| l > r.spp)) else {
        return Vec::new();
    };
    let l = run.light_samples.unwrap_or(1);
    let recorded = renders.image(&run.job).ok().and_then(|r| r.array_dimensions.first().copied());
    let Some(sampler) = study.sampler(&run.sampler) else {
        return Vec::new();
    };
    let (Ok((first, h)), Some(j)) = (array_spreads(&sampler.plugin(), run.spp, l, 8), study.spec.samplers.iter().find(|s| s.name == "stratified")) else {
        return Vec::new();
    };
    let jit = array_spreads(&j.plugin(), run.spp, l, 8).map(|x| x.1).unwrap_or_default();
    let n = run.spp;
    let within = h.iter().filter(|(d, s)| {
        let b = PRIMES[(*d as usize).saturating_sub(1)] as f64;
        b <= n as f64 || *s <= n as f64 / b + 1e-6
    }).count();
    let bases: Vec<u32> = h.iter().map(|(d, _)| PRIMES[(*d as usize).saturating_sub(1)]).collect();
    let med = |v: &[(u32, f64)]| {
        let mut s: Vec<f64> = v.iter().map(|x| x.1).collect();
        s.sort_by(f64::total_cmp);
        s.get(s.len() / 2).copied().unwrap_or(0.0)
    };
    let where_ = match recorded {
        Some([a, b]) if a == first => format!("dimensions {a}–{} (recorded by the render)", b - 1),
        Some([a, b]) => format!("dimensions {a}–{} in the render (the check below uses {first}–{})", b - 1, first + 2 * l - 1),
        None => format!("dimensions {first}–{} (the render recorded none: from the sampler)", first + 2 * l - 1),
    };
    vec![finding(
        within == h.len(),
        format!(
            "Why Hammersley loses with few samples and many dimensions: in {} ({} spp × {l} light samples) the first light's samples take {where_}, radical-inverse bases {} to {}. For a base b > N = {n} the N values of a pixel lie within N/b of each other ({} at most); measured over 8×8 pixels, the median spread of a pixel's {n} values per dimension is {} here (within N/b in {within} of {} dimensions), against {} for {} — so the image samples of a pixel reuse nearly the same {l} light positions.",
            run.experiment, run.spp, bases.first().unwrap_or(&0), bases.last().unwrap_or(&0), sig(n as f64 / *bases.first().unwrap_or(&1) as f64, 2), sig(med(&h), 2), h.len(), sig(med(&jit), 2), j.label
        ),
        Some(&format!("exp-{}", run.experiment)),
    )]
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
        for c in configs.iter().filter(|c| (c.scene.clone(), c.spp, c.light_samples, c.filter.clone()) == g) {
            match best.iter_mut().find(|b| b.sampler == c.sampler) {
                Some(b) if b.seeds.len() < c.seeds.len() => *b = c,
                Some(_) => {}
                None => best.push(c),
            }
        }
        let rated: Vec<(&ConfigResult, crate::stats::Interval)> = best.iter().filter_map(|c| c.summary.rel_mse_trimmed.map(|i| (*c, i))).collect();
        if rated.len() < 2 {
            continue;
        }
        let r = ranks(&rated.iter().map(|x| x.1).collect::<Vec<_>>());
        let mut order: Vec<usize> = (0..rated.len()).collect();
        order.sort_by(|&a, &b| r[a].cmp(&r[b]).then(rated[a].1.mean.total_cmp(&rated[b].1.mean)));
        let text: Vec<String> = order
            .iter()
            .map(|&k| {
                let tied = r.iter().filter(|&&x| x == r[k]).count() > 1;
                format!("{}{} {} ({})", r[k], if tied { "=" } else { "" }, rated[k].0.sampler, opt_interval(&Some(rated[k].1)))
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

fn outlier_findings(configs: &[ConfigResult]) -> Vec<Finding> {
    let owned: Vec<&ConfigResult> = configs.iter().filter(|c| c.summary.rel_mse_worst_share.is_some_and(|s| s.mean > 0.5)).collect();
    let worst = configs.iter().filter_map(|c| c.summary.rel_mse_worst_share.map(|s| (c, s.mean))).max_by(|a, b| a.1.total_cmp(&b.1));
    let Some((w, share)) = worst else {
        return Vec::new();
    };
    vec![finding(
        owned.is_empty(),
        format!(
            "The worst 0.1 % of pixels hold more than half of the relative MSE in {} of {} configurations{}; the largest share is {} ({}, {}). The tables therefore also give the relMSE without those pixels.",
            owned.len(),
            configs.len(),
            if owned.is_empty() { String::new() } else { format!(" (experiments {})", prose_list(&owned.iter().map(|c| c.experiment.clone()).fold(Vec::new(), |mut v, e| { if !v.contains(&e) { v.push(e) } v }))) },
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
                    && s.params.get("radicalinverse").is_none_or(|v| v == &ParamValue::Str(ri.into()))
                    && s.params.get("decorrelate") == Some(&ParamValue::Str(dec.into()))
            })
        })
    };
    let ratio = |a: &(String, Vec<Option<f64>>), b: &(String, Vec<Option<f64>>)| -> Vec<(u32, f64)> {
        t.spp.iter().zip(a.1.iter().zip(&b.1)).filter_map(|(&s, (x, y))| Some((s, (*x)? / (*y)?))).collect()
    };
    let mut out = Vec::new();
    let text = |v: &[(u32, f64)]| v.iter().map(|(s, r)| format!("{:.2}× at {s} spp", r)).collect::<Vec<_>>().join(", ");
    if let (Some(f), Some(r)) = (find("folded", "offset"), find("regular", "offset")) {
        let v = ratio(f, r);
        if let Some(&(_, last)) = v.last() {
            out.push(finding(last > 1.0, format!("As in the seed study, the folded radical inverse costs more than the regular one: {} takes {} the time of {} (single renders, indicative).", f.0, text(&v), r.0), Some("timing")));
        }
    }
    if let (Some(c), Some(o)) = (find("regular", "cranley-patterson"), find("regular", "offset")) {
        let v = ratio(c, o);
        if let Some(&(_, last)) = v.last() {
            out.push(finding(last < 1.0, format!("The seed study found Cranley–Patterson rotation cheaper than the per-pixel offset: here {} takes {} the time of {} (single renders, indicative).", c.0, text(&v), o.0), Some("timing")));
        }
    }
    out
}

/// Every finding of a run.
pub fn findings(study: &Study, plan: &Plan, renders: &RenderSet, configs: &[ConfigResult], timing: &[(String, Vec<Option<f64>>)]) -> Vec<Finding> {
    let mut out = net_findings();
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

    #[test]
    fn spreads_and_critical_values() {
        assert!((circular_spread(&mut [0.0, 0.25, 0.5, 0.75]) - 0.75).abs() < 1e-9);
        // values across the wrap: 0.95 and 0.05 are 0.1 apart
        assert!((circular_spread(&mut [0.95, 0.05]) - 0.1).abs() < 1e-6);
        // Fisher: n = 16 → tanh(1.96/√13) = 0.4958
        assert!((critical_r(16) - 0.4958).abs() < 1e-3);
        assert_eq!(ranges(&[1, 2, 3, 5, 7, 8]), "1–3, 5, 7–8");
    }

    #[test]
    fn the_studys_lp_variant_is_a_net_only_for_small_m_and_the_true_net_always() {
        let p = |v: &str| SamplerParams::new().with("scramble", ParamValue::Str("larcher-pillichshammer".into())).with("variant", ParamValue::Str(v.into()));
        assert_eq!(net_levels("lowdiscrepancy", &p("net")).unwrap(), (1..=12).collect::<Vec<_>>());
        let study = net_levels("lowdiscrepancy", &p("study")).unwrap();
        assert_eq!(study, vec![1, 2], "the sampling crate documents: not a net for 2^m ≥ 8");
    }
}
