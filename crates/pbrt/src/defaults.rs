//! What each pbrt version renders when a scene file is silent.
//!
//! pbrt-v1 (api.cpp of release 1.05): camera `perspective`, film `image`
//! 640×480 `pbrt.exr`, sampler `bestcandidate` (4 pixel samples), filter
//! `mitchell` (xwidth = ywidth = 2, B = C = 1/3), surface integrator
//! `directlighting` (maxdepth 5, strategy `all`).
//! pbrt-v2: sampler `lowdiscrepancy` (4), filter `box` (0.5), integrator
//! `directlighting` (maxdepth 5, strategy `all`).
//! pbrt-v3: sampler `halton` (16), filter `box` (0.5), integrator `path`
//! (maxdepth 5).
//! pbrt-v4 (`src/pbrt/scene.cpp`, `options.h` of the public source): film
//! `rgb` 1280×720 `pbrt.exr`, sampler `zsobol` (16), filter `gaussian`
//! (radius 1.5, sigma 0.5), integrator `volpath` (maxdepth 5), default
//! material `diffuse` (reflectance 0.5); its path tracers (`path`,
//! `volpath`, `simplepath`, `simplevolpath`) pair light and BSDF samples
//! and play Russian roulette as pbrt-v4 does (nyquist's `"string mis"` and
//! `"string roulette"` `"pbrt-v4"`, see [`complete_integrator`]).

use nyquist_scene::params::{ParamData, ParamSet};
use nyquist_scene::scene_desc::NamedDesc;

use crate::version::PbrtVersion;

fn named(kind: &str, params: ParamSet) -> NamedDesc {
    NamedDesc::new(kind).with_params(params)
}

fn float(v: f64) -> ParamData {
    ParamData::Float(vec![v])
}

fn int(v: i64) -> ParamData {
    ParamData::Int(vec![v])
}

/// The default sampler.
pub fn sampler(version: PbrtVersion) -> NamedDesc {
    match version {
        PbrtVersion::V1 => named(
            "bestcandidate",
            ParamSet::new().with("pixelsamples", int(4)),
        ),
        PbrtVersion::V2 => named(
            "lowdiscrepancy",
            ParamSet::new().with("pixelsamples", int(4)),
        ),
        PbrtVersion::V3 => named("halton", ParamSet::new().with("pixelsamples", int(16))),
        PbrtVersion::V4 => named("zsobol", ParamSet::new().with("pixelsamples", int(16))),
    }
}

/// The default pixel filter.
pub fn filter(version: PbrtVersion) -> NamedDesc {
    match version {
        PbrtVersion::V1 => named(
            "mitchell",
            ParamSet::new()
                .with("xwidth", float(2.0))
                .with("ywidth", float(2.0))
                .with("B", float(1.0 / 3.0))
                .with("C", float(1.0 / 3.0)),
        ),
        PbrtVersion::V2 | PbrtVersion::V3 => named(
            "box",
            ParamSet::new()
                .with("xwidth", float(0.5))
                .with("ywidth", float(0.5)),
        ),
        PbrtVersion::V4 => {
            let mut f = named("gaussian", ParamSet::new());
            complete_filter(version, &mut f);
            f
        }
    }
}

/// Adds pbrt-v4's filter defaults where a pbrt-v4 `PixelFilter` names a
/// filter but not its parameters (they differ from pbrt-v3's): `gaussian`
/// xradius = yradius = 1.5, sigma 0.5; `box` 0.5; `triangle` 2; `mitchell`
/// 2, B = C = 1/3; `lanczos` 4, tau 3. Other versions: nothing.
pub fn complete_filter(version: PbrtVersion, filter: &mut NamedDesc) {
    if version != PbrtVersion::V4 {
        return;
    }
    let add: &[(&str, f64)] = match filter.kind.as_str() {
        "gaussian" => &[("xradius", 1.5), ("yradius", 1.5), ("sigma", 0.5)],
        "box" => &[("xradius", 0.5), ("yradius", 0.5)],
        "triangle" => &[("xradius", 2.0), ("yradius", 2.0)],
        "mitchell" => &[
            ("xradius", 2.0),
            ("yradius", 2.0),
            ("B", 1.0 / 3.0),
            ("C", 1.0 / 3.0),
        ],
        "lanczos" | "sinc" => &[("xradius", 4.0), ("yradius", 4.0), ("tau", 3.0)],
        _ => &[],
    };
    for &(name, v) in add {
        let spelled_v3 = match name {
            "xradius" => filter.params.contains("xwidth"),
            "yradius" => filter.params.contains("ywidth"),
            "sigma" => filter.params.contains("alpha"),
            _ => false,
        };
        if !filter.params.contains(name) && !spelled_v3 {
            filter
                .params
                .add(nyquist_scene::params::Param::new(name, float(v), None));
        }
    }
}

/// The default (surface) integrator.
pub fn integrator(version: PbrtVersion) -> NamedDesc {
    match version {
        PbrtVersion::V1 | PbrtVersion::V2 => named(
            "directlighting",
            ParamSet::new()
                .with("maxdepth", int(5))
                .with("strategy", ParamData::Str(vec!["all".into()])),
        ),
        PbrtVersion::V3 => named("path", ParamSet::new().with("maxdepth", int(5))),
        PbrtVersion::V4 => {
            let mut i = named("volpath", ParamSet::new().with("maxdepth", int(5)));
            complete_integrator(version, &mut i);
            i
        }
    }
}

/// Adds pbrt-v4's path-tracing rules to a pbrt-v4 file's path tracer
/// (`path`, `volpath`, `simplepath`, `simplevolpath`) where the file does
/// not choose them: `"string mis" "pbrt-v4"` (the continuation ray is the
/// BSDF side of next-event estimation's MIS) and `"string roulette"
/// "pbrt-v4"` (Russian roulette after the first bounce). Other versions and
/// integrators: nothing.
pub fn complete_integrator(version: PbrtVersion, integrator: &mut NamedDesc) {
    if version != PbrtVersion::V4
        || !matches!(
            integrator.kind.as_str(),
            "path" | "volpath" | "simplepath" | "simplevolpath"
        )
    {
        return;
    }
    for name in ["mis", "roulette"] {
        if !integrator.params.contains(name) {
            integrator.params.add(nyquist_scene::params::Param::new(
                name,
                ParamData::Str(vec!["pbrt-v4".into()]),
                None,
            ));
        }
    }
}

/// The default camera (all versions).
pub fn camera() -> NamedDesc {
    named("perspective", ParamSet::new().with("fov", float(90.0)))
}

/// The default film: `image` (pbrt-v1–v3), `rgb` (pbrt-v4).
pub fn film(version: PbrtVersion) -> NamedDesc {
    let kind = if version == PbrtVersion::V4 {
        "rgb"
    } else {
        "image"
    };
    let mut f = named(kind, ParamSet::new());
    complete_film(version, &mut f.params);
    f
}

/// Adds the film parameters the version defaults, where the file did not
/// give them: 640×480 (pbrt-v1–v3) or 1280×720 (pbrt-v4), `pbrt.exr`.
pub fn complete_film(version: PbrtVersion, params: &mut ParamSet) {
    let (w, h) = if version == PbrtVersion::V4 {
        (1280, 720)
    } else {
        (640, 480)
    };
    for (name, data) in [
        ("xresolution", int(w)),
        ("yresolution", int(h)),
        ("filename", ParamData::Str(vec!["pbrt.exr".into()])),
    ] {
        if !params.contains(name) {
            params.add(nyquist_scene::params::Param::new(name, data, None));
        }
    }
}

/// The default material, index 0 of the materials: `matte` Kd 0.5
/// (pbrt-v1–v3), `diffuse` reflectance 0.5 (pbrt-v4).
pub fn material(version: PbrtVersion) -> NamedDesc {
    if version == PbrtVersion::V4 {
        return named(
            "diffuse",
            ParamSet::new().with("reflectance", ParamData::Rgb(vec![[0.5, 0.5, 0.5]])),
        );
    }
    named(
        "matte",
        ParamSet::new().with("Kd", ParamData::Rgb(vec![[0.5, 0.5, 0.5]])),
    )
}

/// Adds the sample counts the file's version defaults to, where a `Sampler`
/// directive names a sampler but not its count (these differ by version):
/// `pixelsamples` 4 in pbrt-v1/v2 and 16 in pbrt-v3 for the
/// low-discrepancy and best-candidate samplers; `xsamples` = `ysamples` = 2
/// in pbrt-v1/v2 and 4 in pbrt-v3/v4 for `stratified`; every pbrt-v4
/// sampler defaults to 16.
pub fn complete_sampler(version: PbrtVersion, sampler: &mut NamedDesc) {
    let old = matches!(version, PbrtVersion::V1 | PbrtVersion::V2);
    let add: &[(&str, i64)] = match sampler.kind.as_str() {
        "zsobol" | "paddedsobol" | "pmj02bn" | "independent" if version == PbrtVersion::V4 => {
            &[("pixelsamples", 16)]
        }
        "bestcandidate" | "lowdiscrepancy" | "halton" | "sobol" | "zerotwosequence"
        | "02sequence" | "maxmindist" => {
            if old {
                &[("pixelsamples", 4)]
            } else {
                &[("pixelsamples", 16)]
            }
        }
        // A pixelsamples count (nyquist's alternative to the grid) is not overridden by
        // default xsamples/ysamples, which would contradict it.
        "stratified" if sampler.params.contains("pixelsamples") => &[],
        "stratified" => {
            if old {
                &[("xsamples", 2), ("ysamples", 2)]
            } else {
                &[("xsamples", 4), ("ysamples", 4)]
            }
        }
        _ => &[],
    };
    for &(name, v) in add {
        if !sampler.params.contains(name) {
            sampler
                .params
                .add(nyquist_scene::params::Param::new(name, int(v), None));
        }
    }
}
