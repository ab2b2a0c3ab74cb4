//! Creating samplers by their pbrt names, the list of what exists, and the
//! one rule for how many samples per pixel a sampler takes.
//!
//! Samples per pixel: a sampler's count is set by its `pixelsamples`
//! parameter, or for a grid sampler (`stratified`, `uniform`; pbrt-v1/v2's
//! `random` too) by `xsamples` × `ysamples` ([`COUNT_PARAMS`]); where the
//! parameters are silent it is [`DEFAULT_SPP`]. A count N asked for from
//! outside (the command line's `--spp`, a study's sample counts, the lab's
//! `--spp`) replaces whatever the parameters say ([`set_spp`]): a grid
//! sampler gets the most nearly square grid `x × y = N` with `x ≥ y`, as
//! pbrt-v4 factors its `--spp` ([`most_square_grid`]); the
//! power-of-two samplers round N up ([`SampleCountRule`]).

use crate::best_candidate::BestCandidatePattern;
use crate::bluenoise_sobol::BlueNoiseSobolPattern;
use crate::halton::HaltonPattern;
use crate::hammersley::{Decorrelation, HammersleyPattern, RadicalInverseKind};
use crate::low_discrepancy::{LowDiscrepancyPattern, Scramble, Variant};
use crate::owen::Randomization;
use crate::padded_sobol::PaddedSobolPattern;
use crate::param_info::{BoolParam, ChoiceParam, IntParam, OptIntParam, ParamInfo};
use crate::params::{ParamValue, SamplerParams};
use crate::pattern::PatternSampler;
use crate::pmj02::Pmj02Pattern;
use crate::pmj02bn::{Pmj02bnPattern, Pmj02bnRandomization};
use crate::random::RandomSampler;
use crate::sampler::Sampler;
use crate::sobol_sampler::SobolPattern;
use crate::stratified::StratifiedPattern;
use crate::zsobol::ZSobolPattern;

/// Facts about the render that some samplers need when they are created.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SamplerContext {
    /// Film resolution in pixels (width, height); samplers that index the
    /// whole image (pbrt-v3's `sobol`, `zsobol`) need it.
    pub resolution: [u32; 2],
    /// Seed for all randomisation (scrambles, rotations, jitter).
    pub seed: u64,
}

impl Default for SamplerContext {
    fn default() -> Self {
        SamplerContext {
            resolution: [1, 1],
            seed: 0,
        }
    }
}

/// Why a sampler could not be created.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum SamplerError {
    /// No sampler has that name.
    #[error("unknown sampler \"{name}\"{hint} (known samplers: {known})")]
    UnknownSampler {
        /// The name asked for.
        name: String,
        /// `; did you mean "…"?` or empty ([`crate::suggest::did_you_mean`]).
        hint: String,
        /// The known names, comma-separated.
        known: String,
    },
    /// A parameter the sampler does not take.
    #[error("sampler \"{sampler}\" has no parameter \"{param}\"{hint} (its parameters: {known})")]
    UnknownParameter {
        /// The sampler.
        sampler: String,
        /// The parameter given.
        param: String,
        /// `; did you mean "…"?` or empty.
        hint: String,
        /// The sampler's parameters, comma-separated.
        known: String,
    },
    /// A parameter of the wrong type or out of range.
    #[error("sampler \"{sampler}\": parameter \"{param}\": {message}")]
    BadParameter {
        /// The sampler.
        sampler: String,
        /// The parameter.
        param: String,
        /// What is wrong.
        message: String,
    },
}

impl SamplerError {
    /// The parameter the error is about, if it is about one.
    pub fn param(&self) -> Option<&str> {
        match self {
            SamplerError::UnknownSampler { .. } => None,
            SamplerError::UnknownParameter { param, .. }
            | SamplerError::BadParameter { param, .. } => Some(param),
        }
    }
}

/// A sampler the registry can create.
#[derive(Clone, Debug)]
pub struct SamplerInfo {
    /// Registry name (pbrt's where pbrt has one).
    pub name: &'static str,
    /// Other accepted names.
    pub aliases: &'static [&'static str],
    /// One line of explanation.
    pub doc: &'static str,
    /// The parameters it takes.
    pub params: &'static [ParamInfo],
    /// How a sample count becomes its parameters.
    pub count: SampleCountRule,
}

/// How a sampler takes a sample count N.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SampleCountRule {
    /// `pixelsamples = N`, taken as given.
    Exact,
    /// `pixelsamples = N`, rounded up to a power of two by the sampler.
    PowerOfTwo,
    /// `xsamples × ysamples`: N becomes the [`most_square_grid`].
    Grid,
}

/// Samples per pixel of every sampler whose parameters do not say
/// (pbrt-v3's default; xsamples = ysamples = 4 for the grid samplers).
pub const DEFAULT_SPP: u32 = 16;

/// Every parameter that can set a sampler's samples per pixel.
pub const COUNT_PARAMS: [&str; 3] = ["pixelsamples", "xsamples", "ysamples"];

/// The largest samples per pixel a sampler is given.
pub const MAX_SPP: u32 = 1 << 24;

/// The largest side of a grid sampler's `xsamples × ysamples` grid.
pub const MAX_GRID_SIDE: u32 = 1 << 12;

const PIXELSAMPLES: IntParam = IntParam {
    name: "pixelsamples",
    default: 16,
    min: 1,
    doc: "samples per pixel",
};

const PIXELSAMPLES_POW2: IntParam = IntParam {
    doc: "samples per pixel (rounded up to a power of two)",
    ..PIXELSAMPLES
};

const SEED: OptIntParam = OptIntParam {
    name: "seed",
    derived: "(the render's seed)",
    min: i64::MIN,
    doc: "seed of all randomisation; overrides the render's seed",
};

const DIMENSIONS: IntParam = IntParam {
    name: "dimensions",
    default: 4,
    min: 1,
    doc: "accepted for pbrt-v3 compatibility; no effect (every dimension is computed on demand)",
};

const XSAMPLES: IntParam = IntParam {
    name: "xsamples",
    default: 4,
    min: 1,
    doc: "strata along x",
};

const YSAMPLES: IntParam = IntParam {
    name: "ysamples",
    doc: "strata along y",
    ..XSAMPLES
};

const RANDOM_XSAMPLES: IntParam = IntParam {
    doc: "pbrt-v1/v2 form: pixelsamples = xsamples × ysamples",
    ..XSAMPLES
};

const RANDOM_YSAMPLES: IntParam = IntParam {
    doc: "pbrt-v1/v2 form: pixelsamples = xsamples × ysamples",
    ..YSAMPLES
};

const STRAT_PIXELSAMPLES: OptIntParam = OptIntParam {
    name: "pixelsamples",
    derived: "xsamples × ysamples",
    min: 1,
    doc: "alternative to xsamples/ysamples: factored into the most square grid",
};

const JITTER: BoolParam = BoolParam {
    name: "jitter",
    default: true,
    doc: "jitter inside each stratum (false: cell centres, the study's \"uniform\")",
};

const SCRAMBLE: ChoiceParam = ChoiceParam {
    name: "scramble",
    choices: &["sobol", "larcher-pillichshammer"],
    default: 0,
    doc: "sobol | larcher-pillichshammer: generator of the second coordinate",
};

const VARIANT: ChoiceParam = ChoiceParam {
    name: "variant",
    choices: &["study", "net"],
    default: 0,
    doc: "study (first coordinate Van der Corput; with larcher-pillichshammer NOT a net) | net (first coordinate i/N: always a (0,m,2)-net)",
};

const RADICALINVERSE: ChoiceParam = ChoiceParam {
    name: "radicalinverse",
    choices: &["regular", "folded"],
    default: 0,
    doc: "regular | folded (Hammersley-Zaremba)",
};

const DECORRELATE: ChoiceParam = ChoiceParam {
    name: "decorrelate",
    choices: &["offset", "cranley-patterson"],
    default: 1,
    doc: "offset (index advances by pixelsamples per pixel) | cranley-patterson (random toroidal shift per pixel and dimension)",
};

const RANDOMIZATION: ChoiceParam = ChoiceParam {
    name: "randomization",
    choices: &Randomization::NAMES,
    default: 2,
    doc: "none | permutedigits | fastowen | owen (pbrt-v4's names)",
};

const PMJ02BN_RANDOMIZATION: ChoiceParam = ChoiceParam {
    name: "randomization",
    choices: &Pmj02bnRandomization::NAMES,
    default: 0,
    doc: "rotation (Cranley-Patterson, as pbrt-v4: unbiased, strata shifted) | symmetry (one of 32 net- and distance-preserving symmetries: nets kept, 256 variants, biased)",
};

/// Every sampler the registry knows, with its parameters.
pub fn sampler_infos() -> &'static [SamplerInfo] {
    SAMPLER_INFOS
}

static SAMPLER_INFOS: &[SamplerInfo] = &[
    SamplerInfo {
        name: "random",
        aliases: &["independent"],
        doc: "independent uniform random samples",
        params: &[
            PIXELSAMPLES.info(),
            RANDOM_XSAMPLES.info(),
            RANDOM_YSAMPLES.info(),
            SEED.info(),
        ],
        count: SampleCountRule::Exact,
    },
    SamplerInfo {
        name: "stratified",
        aliases: &["jittered"],
        doc: "stratified samples in an xsamples × ysamples grid, jittered or at cell centres; Latin hypercube arrays",
        params: &[
            XSAMPLES.info(),
            YSAMPLES.info(),
            JITTER.info(),
            STRAT_PIXELSAMPLES.info(),
            DIMENSIONS.info(),
            SEED.info(),
        ],
        count: SampleCountRule::Grid,
    },
    SamplerInfo {
        name: "uniform",
        aliases: &[],
        doc: "the study's uniform sampling: stratified with jitter = false (cell centres)",
        params: &[
            XSAMPLES.info(),
            YSAMPLES.info(),
            STRAT_PIXELSAMPLES.info(),
            DIMENSIONS.info(),
            SEED.info(),
        ],
        count: SampleCountRule::Grid,
    },
    SamplerInfo {
        name: "bestcandidate",
        aliases: &[],
        doc: "pbrt-v1 best-candidate pattern tiled over the image; pixels receive pixelsamples on average",
        params: &[PIXELSAMPLES.info(), SEED.info()],
        count: SampleCountRule::Exact,
    },
    SamplerInfo {
        name: "lowdiscrepancy",
        aliases: &["02sequence", "ldsampler"],
        doc: "scrambled, shuffled (0,2)-sequence per pixel (pbrt-v1 LDSampler), with the study's Larcher-Pillichshammer option",
        params: &[
            PIXELSAMPLES_POW2.info(),
            SCRAMBLE.info(),
            VARIANT.info(),
            DIMENSIONS.info(),
            SEED.info(),
        ],
        count: SampleCountRule::PowerOfTwo,
    },
    SamplerInfo {
        name: "hammersley",
        aliases: &["hammersleyld"],
        doc: "the study's n-dimensional Hammersley sampler: (i/N, Φ2, Φ3, Φ5, …) over all dimensions",
        params: &[
            PIXELSAMPLES.info(),
            RADICALINVERSE.info(),
            DECORRELATE.info(),
            SEED.info(),
        ],
        count: SampleCountRule::Exact,
    },
    SamplerInfo {
        name: "halton",
        aliases: &[],
        doc: "pbrt-v3 Halton: one digit-permuted Halton sequence over the image",
        params: &[PIXELSAMPLES.info(), SEED.info()],
        count: SampleCountRule::Exact,
    },
    SamplerInfo {
        name: "sobol",
        aliases: &[],
        doc: "pbrt-v3 global Sobol' sequence over the image (unscrambled; the seed has no effect)",
        params: &[PIXELSAMPLES_POW2.info(), SEED.info()],
        count: SampleCountRule::PowerOfTwo,
    },
    SamplerInfo {
        name: "maxmindist",
        aliases: &[],
        doc: "pbrt-v3 max-min-distance (0,m,2)-net film samples, (0,2)-sequence elsewhere",
        params: &[PIXELSAMPLES_POW2.info(), DIMENSIONS.info(), SEED.info()],
        count: SampleCountRule::PowerOfTwo,
    },
    SamplerInfo {
        name: "zsobol",
        aliases: &[],
        doc: "pbrt-v4 ZSobol: Morton-ordered, digit-permuted, Owen-scrambled Sobol' (blue-noise error)",
        params: &[PIXELSAMPLES_POW2.info(), RANDOMIZATION.info(), SEED.info()],
        count: SampleCountRule::PowerOfTwo,
    },
    SamplerInfo {
        name: "paddedsobol",
        aliases: &[],
        doc: "pbrt-v4 padded Sobol': per-pixel, per-dimension shuffled and Owen-scrambled (0,2) points",
        params: &[PIXELSAMPLES_POW2.info(), RANDOMIZATION.info(), SEED.info()],
        count: SampleCountRule::PowerOfTwo,
    },
    SamplerInfo {
        name: "pmj02",
        aliases: &[],
        doc: "progressive multi-jittered (0,2) sequences (Christensen et al. 2018), per pixel and dimension a hashed table, digitally shifted",
        params: &[PIXELSAMPLES_POW2.info(), SEED.info()],
        count: SampleCountRule::PowerOfTwo,
    },
    SamplerInfo {
        name: "bluenoisesobol",
        aliases: &[],
        doc: "Heitz et al. 2019: Owen-scrambled Sobol' (0,2)-sequences, one per dimension pair, read through per-pixel ranking and scrambling keys optimised over a 128x128 tile for blue-noise error",
        params: &[PIXELSAMPLES_POW2.info(), SEED.info()],
        count: SampleCountRule::PowerOfTwo,
    },
    SamplerInfo {
        name: "pmj02bn",
        aliases: &[],
        doc: "blue-noise pmj02 (Christensen et al. 2018): best candidates inside the pmj02 strata; per pixel and dimension a hashed table, randomised",
        params: &[
            PIXELSAMPLES_POW2.info(),
            PMJ02BN_RANDOMIZATION.info(),
            SEED.info(),
        ],
        count: SampleCountRule::PowerOfTwo,
    },
];

fn spp_param(info: &SamplerInfo, params: &SamplerParams) -> Result<u32, SamplerError> {
    Ok(PIXELSAMPLES.read(info.name, params)?.min(MAX_SPP as i64) as u32)
}

/// xsamples × ysamples, or a pixelsamples count factored into the most square grid.
fn strata_params(
    info: &SamplerInfo,
    params: &SamplerParams,
    [x, y]: [&IntParam; 2],
) -> Result<(u32, u32), SamplerError> {
    let has_xy = params.iter().any(|(n, _)| n == x.name || n == y.name);
    let xs = x.read(info.name, params)?.min(MAX_GRID_SIDE as i64) as u32;
    let ys = y.read(info.name, params)?.min(MAX_GRID_SIDE as i64) as u32;
    match STRAT_PIXELSAMPLES.read(info.name, params)? {
        None => Ok((xs, ys)),
        Some(n) => {
            let n = n.min(1 << 24) as u32;
            if has_xy && xs * ys != n {
                return Err(SamplerError::BadParameter {
                    sampler: info.name.into(),
                    param: "pixelsamples".into(),
                    message: format!("{n} disagrees with xsamples × ysamples = {xs} × {ys}"),
                });
            }
            if has_xy {
                return Ok((xs, ys));
            }
            let [x, y] = most_square_grid(n);
            Ok((x, y))
        }
    }
}

fn check_unused(info: &SamplerInfo, params: &SamplerParams) -> Result<(), SamplerError> {
    if let Some(p) = params.unused().first() {
        let names = info.params.iter().map(|p| p.name);
        return Err(SamplerError::UnknownParameter {
            sampler: info.name.into(),
            param: p.to_string(),
            hint: crate::suggest::did_you_mean(p, names.clone()),
            known: names.collect::<Vec<_>>().join(", "),
        });
    }
    Ok(())
}

/// The sampler called `name` or one of its aliases; an unknown name is an
/// error listing the known ones, with a "did you mean" where one is near.
pub fn find_sampler(name: &str) -> Result<&'static SamplerInfo, SamplerError> {
    let infos = sampler_infos();
    infos
        .iter()
        .find(|i| i.name == name || i.aliases.contains(&name))
        .ok_or_else(|| SamplerError::UnknownSampler {
            name: name.into(),
            hint: crate::suggest::did_you_mean(
                name,
                infos
                    .iter()
                    .flat_map(|i| std::iter::once(i.name).chain(i.aliases.iter().copied())),
            ),
            known: infos.iter().map(|i| i.name).collect::<Vec<_>>().join(", "),
        })
}

/// The most nearly square grid of `n` cells, `[x, y]` with `x · y = n`,
/// `x ≥ y` and `y` the largest divisor of `n` not above `√n` (pbrt-v4's
/// factoring of `--spp` for its stratified sampler): 8 → 4 × 2, 12 → 4 × 3,
/// 16 → 4 × 4, 7 → 7 × 1. `n = 0` is treated as 1.
pub fn most_square_grid(n: u32) -> [u32; 2] {
    let n = n.max(1);
    let mut y = n.isqrt();
    while n % y != 0 {
        y -= 1;
    }
    [n / y, y]
}

/// What a sample count N means for one sampler: the count it takes and, for
/// a grid sampler, the grid. From [`SamplerInfo::layout`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SampleLayout {
    /// The sampler's name.
    pub sampler: &'static str,
    /// The count asked for.
    pub requested: u32,
    /// The count the sampler takes (`requested`, or the next power of two).
    pub spp: u32,
    /// `[xsamples, ysamples]` for a grid sampler.
    pub grid: Option<[u32; 2]>,
}

impl SampleLayout {
    /// The parameters that give the sampler this count: `xsamples` and
    /// `ysamples` for a grid, else `pixelsamples`.
    pub fn params(&self) -> Vec<(&'static str, i64)> {
        match self.grid {
            Some([x, y]) => vec![("xsamples", x as i64), ("ysamples", y as i64)],
            None => vec![("pixelsamples", self.requested as i64)],
        }
    }

    /// A line telling the user how N was taken when it was not simply N
    /// samples in a square grid or a plain count: the grid chosen for a
    /// non-square N, or the rounding up to a power of two.
    pub fn note(&self) -> Option<String> {
        let n = self.requested;
        match self.grid {
            Some([x, y]) if x != y => Some(format!(
                "sampler \"{}\": {n} samples per pixel as a {x} × {y} grid (xsamples × ysamples; {n} is not a square)",
                self.sampler
            )),
            None if self.spp != n => Some(format!(
                "sampler \"{}\": {n} samples per pixel rounded up to {} (a power of two)",
                self.sampler, self.spp
            )),
            _ => None,
        }
    }
}

impl SamplerInfo {
    /// Whether it takes a parameter called `param`.
    pub fn takes(&self, param: &str) -> bool {
        self.params.iter().any(|p| p.name == param)
    }

    /// The parameters of [`COUNT_PARAMS`] it takes: the ones that set its
    /// samples per pixel.
    pub fn count_params(&self) -> Vec<&'static str> {
        COUNT_PARAMS.into_iter().filter(|p| self.takes(p)).collect()
    }

    /// What a count of `n` samples per pixel means for this sampler. Errors
    /// when `n` is 0, above [`MAX_SPP`], or needs a grid side above
    /// [`MAX_GRID_SIDE`] (a large prime N is an N × 1 grid).
    pub fn layout(&self, n: u32) -> Result<SampleLayout, SamplerError> {
        let bad = |message: String| SamplerError::BadParameter {
            sampler: self.name.into(),
            param: "pixelsamples".into(),
            message,
        };
        if n == 0 || n > MAX_SPP {
            return Err(bad(format!(
                "{n} samples per pixel: must be between 1 and {MAX_SPP}"
            )));
        }
        let (spp, grid) = match self.count {
            SampleCountRule::Exact => (n, None),
            SampleCountRule::PowerOfTwo => (n.next_power_of_two(), None),
            SampleCountRule::Grid => {
                let [x, y] = most_square_grid(n);
                if x > MAX_GRID_SIDE {
                    return Err(bad(format!(
                        "{n} samples per pixel need a {x} × {y} grid, wider than {MAX_GRID_SIDE} (use a count with a divisor nearer its square root)"
                    )));
                }
                (n, Some([x, y]))
            }
        };
        Ok(SampleLayout {
            sampler: self.name,
            requested: n,
            spp,
            grid,
        })
    }

    /// The samples per pixel `params` ask of this sampler: `pixelsamples`,
    /// or `xsamples × ysamples` where it takes them (each defaulting to 4),
    /// or [`DEFAULT_SPP`] where they are silent; before any rounding up
    /// ([`SamplerInfo::spp`] gives the count taken). Errors as
    /// [`create_sampler`] does on a count of the wrong type or out of range.
    pub fn requested_spp(&self, params: &SamplerParams) -> Result<u32, SamplerError> {
        if self.takes("xsamples") {
            // Silent parameters give the default grid 4 × 4 = DEFAULT_SPP.
            let (x, y) = strata_params(self, params, [&XSAMPLES, &YSAMPLES])?;
            Ok(x * y)
        } else {
            spp_param(self, params)
        }
    }

    /// The samples per pixel the sampler created from `params` takes
    /// ([`Sampler::samples_per_pixel`] without creating it).
    pub fn spp(&self, params: &SamplerParams) -> Result<u32, SamplerError> {
        let n = self.requested_spp(params)?;
        Ok(match self.count {
            SampleCountRule::PowerOfTwo => n.next_power_of_two(),
            _ => n,
        })
    }
}

/// Gives sampler `name` `n` samples per pixel: removes every count
/// parameter of `params` ([`COUNT_PARAMS`]) and sets the ones of
/// [`SamplerInfo::layout`]. This is how `--spp` overrides a scene's
/// `pixelsamples` or `xsamples`/`ysamples`.
///
/// ```
/// use nyquist_sampling::{set_spp, ParamValue, SamplerParams};
/// let mut p = SamplerParams::new()
///     .with("xsamples", ParamValue::Int(4))
///     .with("ysamples", ParamValue::Int(4));
/// let layout = set_spp("stratified", &mut p, 8).unwrap();
/// assert_eq!(layout.grid, Some([4, 2]));
/// assert_eq!(p.get("xsamples"), Some(&ParamValue::Int(4)));
/// assert_eq!(p.get("ysamples"), Some(&ParamValue::Int(2)));
/// assert!(layout.note().unwrap().contains("4 × 2 grid"));
/// ```
pub fn set_spp(
    name: &str,
    params: &mut SamplerParams,
    n: u32,
) -> Result<SampleLayout, SamplerError> {
    let layout = find_sampler(name)?.layout(n)?;
    for p in COUNT_PARAMS {
        params.remove(p);
    }
    for (p, v) in layout.params() {
        params.set(p, ParamValue::Int(v));
    }
    Ok(layout)
}

/// Creates the sampler called `name` (or one of its aliases) from pbrt-named
/// parameters. Every parameter must be known to that sampler.
///
/// ```
/// use nyquist_sampling::{create_sampler, ParamValue, SamplerContext, SamplerParams};
/// let params = SamplerParams::new().with("pixelsamples", ParamValue::Int(4));
/// let mut s = create_sampler("random", &params, SamplerContext::default()).unwrap();
/// s.start_pixel([3, 7]);
/// s.start_sample(0);
/// let cs = s.camera_sample();
/// assert!(cs.film[0] >= 0.0 && cs.film[0] < 1.0);
/// ```
pub fn create_sampler(
    name: &str,
    params: &SamplerParams,
    ctx: SamplerContext,
) -> Result<Box<dyn Sampler>, SamplerError> {
    let info = find_sampler(name)?;
    let seed = match SEED.read(info.name, params)? {
        Some(v) => v as u64,
        None => ctx.seed,
    };
    // pbrt-v3's "dimensions" only sizes precomputed tables; read it to accept it.
    if info.params.iter().any(|p| p.name == DIMENSIONS.name) {
        DIMENSIONS.read(info.name, params)?;
    }
    let sampler: Box<dyn Sampler> = match info.name {
        "random" => {
            // pixelsamples, or pbrt-v1/v2's xsamples × ysamples (checked to agree).
            let (xs, ys) = strata_params(info, params, [&RANDOM_XSAMPLES, &RANDOM_YSAMPLES])?;
            Box::new(RandomSampler::new(xs * ys, seed))
        }
        "stratified" | "uniform" => {
            let (xs, ys) = strata_params(info, params, [&XSAMPLES, &YSAMPLES])?;
            let jitter = info.name == "stratified" && JITTER.read(info.name, params)?;
            let mut p = StratifiedPattern::new(xs, ys, jitter, seed);
            if info.name == "stratified" {
                p = p.named("stratified");
            }
            Box::new(PatternSampler::new(p))
        }
        "bestcandidate" => Box::new(PatternSampler::new(BestCandidatePattern::new(
            spp_param(info, params)?,
            seed,
        ))),
        "lowdiscrepancy" => {
            let scramble = match SCRAMBLE.read(info.name, params)? {
                0 => Scramble::Sobol,
                _ => Scramble::LarcherPillichshammer,
            };
            let variant = match VARIANT.read(info.name, params)? {
                0 => Variant::Study,
                _ => Variant::Net,
            };
            Box::new(PatternSampler::new(LowDiscrepancyPattern::new(
                spp_param(info, params)?,
                scramble,
                variant,
                seed,
            )))
        }
        "hammersley" => {
            let kind = match RADICALINVERSE.read(info.name, params)? {
                0 => RadicalInverseKind::Regular,
                _ => RadicalInverseKind::Folded,
            };
            let decorrelate = match DECORRELATE.read(info.name, params)? {
                0 => Decorrelation::Offset,
                _ => Decorrelation::CranleyPatterson,
            };
            Box::new(PatternSampler::new(HammersleyPattern::new(
                spp_param(info, params)?,
                kind,
                decorrelate,
                ctx.resolution[0],
                seed,
            )))
        }
        "halton" => Box::new(PatternSampler::new(HaltonPattern::new(
            spp_param(info, params)?,
            ctx.resolution,
            seed,
        ))),
        "sobol" => Box::new(PatternSampler::new(SobolPattern::new(
            spp_param(info, params)?,
            ctx.resolution,
            seed,
        ))),
        "maxmindist" => Box::new(PatternSampler::new(LowDiscrepancyPattern::max_min_dist(
            spp_param(info, params)?,
            seed,
        ))),
        "zsobol" | "paddedsobol" => {
            let r = Randomization::from_index(RANDOMIZATION.read(info.name, params)?);
            let spp = spp_param(info, params)?;
            if info.name == "zsobol" {
                Box::new(PatternSampler::new(ZSobolPattern::new(
                    spp,
                    ctx.resolution,
                    r,
                    seed,
                )))
            } else {
                Box::new(PatternSampler::new(PaddedSobolPattern::new(spp, r, seed)))
            }
        }
        "pmj02" => Box::new(PatternSampler::new(Pmj02Pattern::new(
            spp_param(info, params)?,
            seed,
        ))),
        "bluenoisesobol" => Box::new(PatternSampler::new(BlueNoiseSobolPattern::new(
            spp_param(info, params)?,
            seed,
        ))),
        "pmj02bn" => {
            let r =
                Pmj02bnRandomization::from_index(PMJ02BN_RANDOMIZATION.read(info.name, params)?);
            Box::new(PatternSampler::new(Pmj02bnPattern::new(
                spp_param(info, params)?,
                r,
                seed,
            )))
        }
        _ => unreachable!("registry entry without constructor"),
    };
    check_unused(info, params)?;
    Ok(sampler)
}
