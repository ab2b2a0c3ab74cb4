//! The findings about the samplers themselves: net property, correlation
//! of Hammersley dimensions 7 and 8, where a render's light samples sit
//! and how far they spread. They draw the samplers' points with
//! nyquist-lab, with the parameters the study names.

use nyquist_lab::metrics::{check_net_base2, pearson};
use nyquist_lab::points::{
    CollectSpec, Coords, PixelBlock, RequestPattern, collect_points, create_with_spp,
};
use nyquist_sampling::primes::PRIMES;
use nyquist_sampling::{ParamValue, SamplerParams};

use super::{Finding, finding, ranges};
use crate::params::PluginConfig;
use crate::plan::Plan;
use crate::report::format::{percent, sig};
use crate::runner::RenderSet;
use crate::spec::Study;

/// The m in 1..=12 for which the film samples of one pixel of `sampler`
/// with 2^m spp form a (0,m,2)-net.
pub fn net_levels(name: &str, params: &SamplerParams) -> Result<Vec<u32>, String> {
    let mut ok = Vec::new();
    for m in 1..=12u32 {
        let spp = 1u32 << m;
        let block = PixelBlock::block(1, 1);
        let mut s =
            create_with_spp(name, params, spp, block.context(0)).map_err(|e| e.to_string())?;
        let t = collect_points(
            s.as_mut(),
            &CollectSpec {
                pixels: block,
                dims: 2,
                pattern: RequestPattern::pairs(),
            },
        )
        .map_err(|e| e.to_string())?;
        let pts = t
            .projection(0, 1, Coords::Unit)
            .map_err(|e| e.to_string())?;
        if check_net_base2(&pts).map_err(|e| e.to_string())?.is_none() {
            ok.push(m);
        }
    }
    Ok(ok)
}

pub(super) fn net_findings() -> Vec<Finding> {
    let mut out = Vec::new();
    for (variant, what) in [
        (
            "study",
            "The study's Larcher–Pillichshammer variant (Van der Corput, LP)",
        ),
        ("net", "The true-net variant (i/2^m, LP)"),
    ] {
        let p = SamplerParams::new()
            .with("scramble", ParamValue::Str("larcher-pillichshammer".into()))
            .with("variant", ParamValue::Str(variant.into()));
        match net_levels("lowdiscrepancy", &p) {
            Ok(ok) => {
                let fail: Vec<u32> = (1..=12).filter(|m| !ok.contains(m)).collect();
                let verdict = if fail.is_empty() {
                    format!("for every m = {}", ranges(&ok))
                } else if ok.is_empty() {
                    format!("for no m (fails for m = {})", ranges(&fail))
                } else {
                    format!(
                        "for m = {} only, not for m = {}",
                        ranges(&ok),
                        ranges(&fail)
                    )
                };
                out.push(finding(
                    fail.is_empty(),
                    format!(
                        "{what} keeps the (0,m,2)-net property: its 2^m film samples of one pixel form a (0,m,2)-net {verdict} (m = 1 … 12, nyquist-lab's net check)."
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

/// Pearson r of two coordinate lists.
fn pearson_of(a: &[f64], b: &[f64]) -> Result<f64, String> {
    let pts: Vec<[f64; 2]> = a.iter().zip(b).map(|(x, y)| [*x, *y]).collect();
    let ps = nyquist_lab::PointSet::from_2d(&pts).map_err(|e| e.to_string())?;
    pearson(&ps, 0, 1).map_err(|e| e.to_string())
}

/// The correlation of Hammersley-style dimensions 7 and 8 of `sampler`
/// over `px × px` pixels at `spp`:
/// - inside a pixel: the share of pixels whose own r(dim 7, dim 8) over
///   their `spp` samples exceeds the 95 % critical value for independent
///   points;
/// - across pixels: r between the value of a dimension (7, then 8) of
///   sample i in pixel (x, y) and in its right neighbour (x + 1, y), over
///   all such pairs — the neighbouring-pixel correlation behind the
///   study's shadow artefacts. Returns (inside share, [r₇, r₈]).
fn correlation_7_8(sampler: &PluginConfig, spp: u32, px: u32) -> Result<(f64, [f64; 2]), String> {
    let block = PixelBlock::block(px, px);
    let params = sampler.sampler_params();
    let mut s = create_with_spp(&sampler.name, &params, spp, block.context(0))
        .map_err(|e| e.to_string())?;
    let t = collect_points(
        s.as_mut(),
        &CollectSpec {
            pixels: block,
            dims: 9,
            pattern: RequestPattern::pairs(),
        },
    )
    .map_err(|e| e.to_string())?;
    let crit = critical_r(spp as usize);
    let mut above = 0usize;
    let mut count = 0usize;
    for p in block.pixels() {
        let ps = t
            .pixel_rows(p)
            .point_set(&[7, 8], Coords::Unit)
            .map_err(|e| e.to_string())?;
        if let Ok(r) = pearson(&ps, 0, 1) {
            count += 1;
            if r.abs() > crit {
                above += 1;
            }
        }
    }
    let mut across = [0.0; 2];
    for (k, d) in [7usize, 8].into_iter().enumerate() {
        let (mut a, mut b) = (Vec::new(), Vec::new());
        for p in block
            .pixels()
            .filter(|p| p[0] + 1 < block.origin[0] + px as i32)
        {
            let here = t.pixel_rows(p);
            let right = t.pixel_rows([p[0] + 1, p[1]]);
            for r in 0..here.len().min(right.len()) {
                a.push(here.row(r)[d] as f64);
                b.push(right.row(r)[d] as f64);
            }
        }
        across[k] = pearson_of(&a, &b)?;
    }
    Ok((above as f64 / count.max(1) as f64, across))
}

fn is_hammersley(study: &Study, label: &str, decorrelate: &str) -> bool {
    study.sampler(label).is_some_and(|s| {
        s.name == "hammersley"
            && s.params.get("decorrelate") == Some(&ParamValue::Str(decorrelate.into()))
    })
}

pub(super) fn correlation_findings(study: &Study) -> Vec<Finding> {
    let spp = study.spec.patterns.as_ref().map_or(16, |p| p.spp);
    let px = 16;
    let find = |d: &str| {
        study.spec.samplers.iter().find(|s| {
            is_hammersley(study, &s.label, d)
                && s.params.get("radicalinverse") != Some(&ParamValue::Str("folded".into()))
        })
    };
    let (Some(off), Some(cp)) = (find("offset"), find("cranley-patterson")) else {
        return Vec::new();
    };
    let iid = PluginConfig::new("random");
    let (Ok(o), Ok(c), Ok(r)) = (
        correlation_7_8(&off.plugin(), spp, px),
        correlation_7_8(&cp.plugin(), spp, px),
        correlation_7_8(&iid, spp, px),
    ) else {
        return vec![finding(
            false,
            "The correlation of dimensions 7 and 8 could not be measured.".into(),
            None,
        )];
    };
    let pairs = ((px - 1) * px * spp) as usize;
    let crit_in = critical_r(spp as usize);
    let crit_all = critical_r(pairs);
    let big = |v: [f64; 2]| v[0].abs().max(v[1].abs());
    let inside_removed = c.0 <= 2.0 * r.0.max(0.05);
    vec![
        finding(
            big(c.1) <= crit_all && big(o.1) > crit_all,
            format!(
                "Cranley–Patterson rotation removes the correlation of Hammersley dimensions 7 and 8 (bases 17, 19) across pixels: between a sample's value and the same sample's value in the right-hand neighbour pixel ({pairs} pairs over {px}×{px} pixels at {spp} spp), Pearson r is {} (dimension 7) and {} (dimension 8) with the per-pixel offset ({}), {} and {} with rotation ({}), {} and {} for independent points; the 95 % critical |r| for independent points is {}.",
                sig(o.1[0], 3),
                sig(o.1[1], 3),
                off.label,
                sig(c.1[0], 3),
                sig(c.1[1], 3),
                cp.label,
                sig(r.1[0], 3),
                sig(r.1[1], 3),
                sig(crit_all, 2)
            ),
            Some("patterns"),
        ),
        finding(
            inside_removed,
            format!(
                "Cranley–Patterson rotation removes the correlation of dimensions 7 and 8 inside one pixel's pattern: the {spp} points' |r| exceeds the 95 % critical value {} in {} of the pixels with rotation, {} with the offset and {} for independent points (5 % expected){}.",
                sig(crit_in, 2),
                percent(c.0),
                percent(o.0),
                percent(r.0),
                if inside_removed {
                    ""
                } else {
                    " — a toroidal shift keeps the points' arrangement"
                }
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
fn array_spreads(
    sampler: &PluginConfig,
    spp: u32,
    n: u32,
    px: u32,
) -> Result<(u32, Vec<(u32, f64)>), String> {
    let params = sampler.sampler_params();
    let block = PixelBlock::block(px, px);
    let mut s = create_with_spp(&sampler.name, &params, spp, block.context(0))
        .map_err(|e| e.to_string())?;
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
            (
                dims.start + d as u32,
                v.get(v.len() / 2).copied().unwrap_or(0.0),
            )
        })
        .collect();
    Ok((dims.start, out))
}

pub(super) fn light_findings(study: &Study, plan: &Plan, renders: &RenderSet) -> Vec<Finding> {
    // The first rotated-Hammersley render with more light samples than spp.
    let Some(run) = plan.runs.iter().find(|r| {
        is_hammersley(study, &r.sampler, "cranley-patterson")
            && r.light_samples.is_some_and(|l| l > r.spp)
    }) else {
        return Vec::new();
    };
    let l = run.light_samples.unwrap_or(1);
    let recorded = renders
        .image(&run.job)
        .ok()
        .and_then(|r| r.array_dimensions.first().copied());
    let Some(sampler) = study.sampler(&run.sampler) else {
        return Vec::new();
    };
    let (Ok((first, h)), Some(j)) = (
        array_spreads(&sampler.plugin(), run.spp, l, 8),
        study.spec.samplers.iter().find(|s| s.name == "stratified"),
    ) else {
        return Vec::new();
    };
    let jit = array_spreads(&j.plugin(), run.spp, l, 8)
        .map(|x| x.1)
        .unwrap_or_default();
    let n = run.spp;
    let within = h
        .iter()
        .filter(|(d, s)| {
            let b = PRIMES[(*d as usize).saturating_sub(1)] as f64;
            b <= n as f64 || *s <= n as f64 / b + 1e-6
        })
        .count();
    let bases: Vec<u32> = h
        .iter()
        .map(|(d, _)| PRIMES[(*d as usize).saturating_sub(1)])
        .collect();
    let med = |v: &[(u32, f64)]| {
        let mut s: Vec<f64> = v.iter().map(|x| x.1).collect();
        s.sort_by(f64::total_cmp);
        s.get(s.len() / 2).copied().unwrap_or(0.0)
    };
    let where_ = match recorded {
        Some([a, b]) if a == first => format!("dimensions {a}–{} (recorded by the render)", b - 1),
        Some([a, b]) => format!(
            "dimensions {a}–{} in the render (the check below uses {first}–{})",
            b - 1,
            first + 2 * l - 1
        ),
        None => format!(
            "dimensions {first}–{} (the render recorded none: from the sampler)",
            first + 2 * l - 1
        ),
    };
    let holds = within == h.len() && med(&h) < 0.5 * med(&jit);
    let tail = if holds {
        format!(" — so the image samples of a pixel reuse nearly the same {l} light positions")
    } else {
        String::new()
    };
    vec![finding(
        holds,
        format!(
            "Why Hammersley loses with few samples and many dimensions: in {} ({} spp × {l} light samples) the first light's samples take {where_}, radical-inverse bases {} to {}. For a base b > N = {n} the N values of a pixel lie within N/b of each other ({} at most); measured over 8×8 pixels, the median spread of a pixel's {n} values per dimension is {} here (within N/b in {within} of {} dimensions), against {} for {}{tail}.",
            run.experiment,
            run.spp,
            bases.first().unwrap_or(&0),
            bases.last().unwrap_or(&0),
            sig(n as f64 / *bases.first().unwrap_or(&1) as f64, 2),
            sig(med(&h), 2),
            h.len(),
            sig(med(&jit), 2),
            j.label
        ),
        Some(&format!("exp-{}", run.experiment)),
    )]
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
    }

    #[test]
    fn the_studys_lp_variant_is_a_net_only_for_small_m_and_the_true_net_always() {
        let p = |v: &str| {
            SamplerParams::new()
                .with("scramble", ParamValue::Str("larcher-pillichshammer".into()))
                .with("variant", ParamValue::Str(v.into()))
        };
        assert_eq!(
            net_levels("lowdiscrepancy", &p("net")).unwrap(),
            (1..=12).collect::<Vec<_>>()
        );
        let study = net_levels("lowdiscrepancy", &p("study")).unwrap();
        assert_eq!(
            study,
            vec![1, 2],
            "the sampling crate documents: not a net for 2^m ≥ 8"
        );
    }
}
