//! Helpers shared by the integration tests.
#![allow(dead_code)]

use nyquist_sampling::{
    ParamDefault, ParamValue, Sampler, SamplerContext, SamplerParams, create_sampler, sampler_infos,
};

/// A configuration: registry name and the parameters that differ from the
/// declared defaults, in declaration order.
pub type Configuration = (&'static str, Vec<(&'static str, ParamValue)>);

/// Every configuration the property tests exercise, from the registry: for
/// each registered sampler, every combination of the values of its `bool` and
/// `string` (choice) parameters. A sampler registered tomorrow is in this list
/// without anyone editing it.
pub fn configurations() -> Vec<Configuration> {
    let mut out = Vec::new();
    for info in sampler_infos() {
        let mut configs: Vec<Vec<(&'static str, ParamValue)>> = vec![vec![]];
        for p in info.params {
            let alternatives: Vec<ParamValue> = match p.default {
                ParamDefault::Bool(d) => vec![ParamValue::Bool(!d)],
                ParamDefault::Str(d) => p
                    .choices
                    .iter()
                    .filter(|c| **c != d)
                    .map(|c| ParamValue::Str(c.to_string()))
                    .collect(),
                ParamDefault::Int(_) | ParamDefault::Derived(_) => continue,
            };
            let with: Vec<_> = configs
                .iter()
                .flat_map(|c| {
                    alternatives.iter().map(move |v| {
                        let mut c = c.clone();
                        c.push((p.name, v.clone()));
                        c
                    })
                })
                .collect();
            configs.extend(with);
        }
        out.extend(configs.into_iter().map(|c| (info.name, c)));
    }
    out
}

/// Whether a sampler's values in neighbouring pixels are independent.
#[derive(Clone, Copy, Debug)]
pub enum Decorrelated {
    /// In every configuration.
    Always,
    /// In none (one pattern over the image, or one set shared by all pixels).
    Never,
    /// When the parameter has this value.
    When(&'static str, &'static str),
}

/// What the property tests know about one registered sampler.
#[derive(Clone, Copy, Debug)]
pub struct Expectation {
    /// Registry name.
    pub sampler: &'static str,
    /// Randomised per pixel (tested by `randomised_samplers_decorrelate_neighbouring_pixels`).
    pub decorrelated: Decorrelated,
    /// The tests (in `tests/it/patterns.rs` or `samplers.rs`) that check
    /// this sampler's own structure (strata, nets, bases, tables), beyond the
    /// tests every configuration goes through; empty only with a reason.
    pub structure: &'static [&'static str],
    /// Why `structure` is empty.
    pub no_structure_because: &'static str,
}

/// One row per registered sampler; `every_registered_sampler_has_property_coverage`
/// fails while a registered sampler has no row here.
pub const EXPECTATIONS: &[Expectation] = &[
    Expectation {
        sampler: "random",
        decorrelated: Decorrelated::Always,
        structure: &[],
        no_structure_because: "independent uniform values: no structure beyond uniformity and independence, which every configuration is tested for",
    },
    Expectation {
        sampler: "stratified",
        decorrelated: Decorrelated::Always,
        structure: &["stratified_has_one_sample_per_stratum"],
        no_structure_because: "",
    },
    Expectation {
        sampler: "uniform",
        decorrelated: Decorrelated::Never,
        structure: &["stratified_has_one_sample_per_stratum"],
        no_structure_because: "",
    },
    Expectation {
        sampler: "bestcandidate",
        decorrelated: Decorrelated::Never,
        structure: &["best_candidate_counts_and_spacing"],
        no_structure_because: "",
    },
    Expectation {
        sampler: "lowdiscrepancy",
        decorrelated: Decorrelated::Always,
        structure: &["low_discrepancy_variants_state_which_are_nets"],
        no_structure_because: "",
    },
    Expectation {
        sampler: "hammersley",
        decorrelated: Decorrelated::When("decorrelate", "cranley-patterson"),
        structure: &["hammersley_dimensions_and_bases"],
        no_structure_because: "",
    },
    Expectation {
        sampler: "halton",
        decorrelated: Decorrelated::Never,
        structure: &[
            "halton_finds_its_pixels_and_stratifies_them",
            "halton_dimensions_beyond_the_stored_permutations_are_uniform",
        ],
        no_structure_because: "",
    },
    Expectation {
        sampler: "sobol",
        decorrelated: Decorrelated::Never,
        structure: &["sobol_family_pixels_are_nets"],
        no_structure_because: "",
    },
    Expectation {
        sampler: "maxmindist",
        decorrelated: Decorrelated::Never,
        structure: &["max_min_dist_nets_are_nets_with_larger_spacing"],
        no_structure_because: "",
    },
    Expectation {
        sampler: "zsobol",
        decorrelated: Decorrelated::Never,
        structure: &[
            "sobol_family_pixels_are_nets",
            "zsobol_spreads_error_as_blue_noise",
        ],
        no_structure_because: "",
    },
    Expectation {
        sampler: "paddedsobol",
        decorrelated: Decorrelated::Always,
        structure: &["sobol_family_pixels_are_nets"],
        no_structure_because: "",
    },
    Expectation {
        sampler: "pmj02",
        decorrelated: Decorrelated::Always,
        structure: &["pmj02_tables_are_progressive_02_sequences"],
        no_structure_because: "",
    },
];

/// The row of a registered sampler (panics, naming it, when it has none).
pub fn expectation(name: &str) -> &'static Expectation {
    EXPECTATIONS
        .iter()
        .find(|e| e.sampler == name)
        .unwrap_or_else(|| panic!("sampler \"{name}\" has no row in common::EXPECTATIONS"))
}

/// Whether the configuration is randomised per pixel (values of neighbouring
/// pixels independent).
pub fn decorrelated_across_pixels(name: &str, params: &[(&str, ParamValue)]) -> bool {
    match expectation(name).decorrelated {
        Decorrelated::Always => true,
        Decorrelated::Never => false,
        Decorrelated::When(k, v) => {
            let given = params.iter().find(|(n, _)| *n == k).map(|(_, p)| p.clone());
            let declared = sampler_infos()
                .iter()
                .find(|i| i.name == name)
                .and_then(|i| i.params.iter().find(|p| p.name == k))
                .and_then(|p| p.default.value());
            given.or(declared) == Some(ParamValue::Str(v.into()))
        }
    }
}

/// Creates a sampler, panicking with the error (test helper).
pub fn make(
    name: &str,
    params: &[(&str, ParamValue)],
    spp: i64,
    resolution: [u32; 2],
    seed: u64,
) -> Box<dyn Sampler> {
    let mut p = SamplerParams::new();
    for (k, v) in params {
        p.set(k, v.clone());
    }
    if spp > 0 {
        p.set("pixelsamples", ParamValue::Int(spp));
    }
    create_sampler(name, &p, SamplerContext { resolution, seed })
        .unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// A readable label.
pub fn label(name: &str, params: &[(&str, ParamValue)]) -> String {
    let mut s = name.to_string();
    for (k, v) in params {
        s.push_str(&format!(" {k}={v:?}"));
    }
    s
}

/// Whether the configuration places samples at fixed cell centres (no
/// jitter): its values are a grid, not uniformly distributed.
pub fn cell_centred(name: &str, params: &[(&str, ParamValue)]) -> bool {
    name == "uniform"
        || params
            .iter()
            .any(|(n, v)| *n == "jitter" && *v == ParamValue::Bool(false))
}

/// Whether every pixel gets the same unrandomised points, only their order
/// shuffled (pbrt-v4's padded Sobol' with `randomization none`): the first
/// 2^k Sobol' points of each dimension are exactly the multiples of 2^-k.
pub fn unrandomised_per_pixel(name: &str, params: &[(&str, ParamValue)]) -> bool {
    name == "paddedsobol"
        && params
            .iter()
            .any(|(n, v)| *n == "randomization" && *v == ParamValue::Str("none".into()))
}

/// The study's first Hammersley attempt (index offset per pixel), whose
/// high-base dimensions are correlated.
pub fn hammersley_offset(name: &str, params: &[(&str, ParamValue)]) -> bool {
    name == "hammersley"
        && params
            .iter()
            .any(|(_, v)| *v == ParamValue::Str("offset".into()))
}
