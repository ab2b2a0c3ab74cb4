//! Creating samplers by their pbrt names, and the list of what exists.

use crate::params::{ParamValue, SamplerParams};
use crate::random::RandomSampler;
use crate::sampler::Sampler;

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
    #[error("unknown sampler \"{name}\" (known samplers: {known})")]
    UnknownSampler {
        /// The name asked for.
        name: String,
        /// The known names, comma-separated.
        known: String,
    },
    /// A parameter the sampler does not take.
    #[error("sampler \"{sampler}\" has no parameter \"{param}\" (its parameters: {known})")]
    UnknownParameter {
        /// The sampler.
        sampler: String,
        /// The parameter given.
        param: String,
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

/// One parameter a sampler takes.
#[derive(Clone, Debug)]
pub struct ParamInfo {
    /// pbrt name.
    pub name: &'static str,
    /// pbrt type (`integer`, `float`, `bool`, `string`).
    pub ty: &'static str,
    /// Default value as written in a scene file.
    pub default: &'static str,
    /// One line of explanation.
    pub doc: &'static str,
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
}

const PIXELSAMPLES: ParamInfo = ParamInfo {
    name: "pixelsamples",
    ty: "integer",
    default: "16",
    doc: "samples per pixel",
};

/// Every sampler the registry knows, with its parameters.
pub fn sampler_infos() -> &'static [SamplerInfo] {
    &[SamplerInfo {
        name: "random",
        aliases: &["independent"],
        doc: "independent uniform random samples",
        params: &[PIXELSAMPLES],
    }]
}

/// Reads an integer parameter, checking its type and a lower bound.
pub fn int_param(
    sampler: &str,
    params: &SamplerParams,
    name: &str,
    default: i64,
    min: i64,
) -> Result<i64, SamplerError> {
    match params.get(name) {
        None => Ok(default),
        Some(ParamValue::Int(v)) if *v >= min => Ok(*v),
        Some(ParamValue::Int(v)) => Err(SamplerError::BadParameter {
            sampler: sampler.into(),
            param: name.into(),
            message: format!("must be at least {min}, got {v}"),
        }),
        Some(other) => Err(SamplerError::BadParameter {
            sampler: sampler.into(),
            param: name.into(),
            message: format!("expected integer, got {}", other.type_name()),
        }),
    }
}

fn check_unused(info: &SamplerInfo, params: &SamplerParams) -> Result<(), SamplerError> {
    if let Some(p) = params.unused().first() {
        return Err(SamplerError::UnknownParameter {
            sampler: info.name.into(),
            param: p.to_string(),
            known: info
                .params
                .iter()
                .map(|p| p.name)
                .collect::<Vec<_>>()
                .join(", "),
        });
    }
    Ok(())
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
    let info = sampler_infos()
        .iter()
        .find(|i| i.name == name || i.aliases.contains(&name))
        .ok_or_else(|| SamplerError::UnknownSampler {
            name: name.into(),
            known: sampler_infos()
                .iter()
                .map(|i| i.name)
                .collect::<Vec<_>>()
                .join(", "),
        })?;
    let sampler: Box<dyn Sampler> = match info.name {
        "random" => {
            let spp = int_param(info.name, params, "pixelsamples", 16, 1)?;
            Box::new(RandomSampler::new(spp as u32, ctx.seed))
        }
        _ => unreachable!("registry entry without constructor"),
    };
    check_unused(info, params)?;
    Ok(sampler)
}
