//! `nyquist render`: read a pbrt scene, apply the command line's overrides,
//! render, write the image atomically.

use std::io::IsTerminal;
use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use nyquist_pbrt::{ParseOptions, PbrtVersion, parse_file};
use nyquist_render::film::FilmLimit;
use nyquist_render::image_io::partial_output_path;
use nyquist_render::sampler_params::to_sampler_params;
use nyquist_render::{
    FilmLimits, RenderError, RenderOptions, Scene, filter_infos, integrator_infos, render,
    write_image_in,
};
use nyquist_scene::params::{Param, ParamData};
use nyquist_scene::scene_desc::{NamedDesc, SceneDescription};

use nyquist_sampling::suggest::did_you_mean;

use crate::output::check_output;
use crate::overrides::{SetArg, Target, TypedValue, parse_set, typed_value};
use crate::{Failure, RenderArgs};

/// A scene error as the user sees it: located errors as a diagnostic with
/// the scene line and a caret; a film limit named by the flag that raises it.
fn scene_failure(e: RenderError) -> Failure {
    let message = match &e {
        RenderError::Limit {
            message,
            limit: Some(limit),
            ..
        } => {
            let flag = match limit {
                FilmLimit::MaxAxis => "--max-pixels-per-axis N",
                FilmLimit::MaxPixels => "--max-pixels N",
            };
            format!("{message} (raise it with `{flag}`)")
        }
        _ => e.message(),
    };
    match e.location() {
        Some(loc) => Failure::Diagnostic(nyquist_pbrt::diagnostic(&message, loc)),
        None => Failure::Message(message),
    }
}

/// Runs `nyquist render`.
pub fn run(args: RenderArgs) -> Result<(), Failure> {
    let sets = args
        .set
        .iter()
        .map(|s| parse_set(s))
        .collect::<Result<Vec<_>, _>>()?;
    let parse_opts = ParseOptions {
        version: args.pbrt_version.map(|v| match v {
            1 => PbrtVersion::V1,
            2 => PbrtVersion::V2,
            3 => PbrtVersion::V3,
            _ => PbrtVersion::V4,
        }),
        ..ParseOptions::default()
    };
    // The reader's errors are complete diagnostics (`error: …`, location, caret).
    let parsed =
        parse_file(&args.scene, &parse_opts).map_err(|e| Failure::Diagnostic(e.to_string()))?;
    if !args.quiet {
        eprintln!("{}: {}", args.scene.display(), parsed.version_note());
    }
    let mut desc = parsed.scene;
    for w in &desc.warnings {
        // Each warning is already "file:line:col: warning: ...".
        eprintln!("{w}");
    }
    if let Some(n) = args.light_samples {
        set_light_samples(&mut desc, n)?;
    }

    let output = match &args.output {
        Some(p) => p.clone(),
        None => PathBuf::from(
            desc.film
                .params
                .string("filename", "pbrt.exr")
                .map_err(|e| e.to_string())?,
        ),
    };
    check_output(&output, &["exr", "png"])?;

    let mut opts = RenderOptions {
        sampler: args.sampler.as_deref().map(NamedDesc::new),
        spp: args.spp,
        filter: args.filter.as_deref().map(NamedDesc::new),
        integrator: args.integrator.as_deref().map(NamedDesc::new),
        seed: args.seed.unwrap_or(0),
        resolution: args.resolution,
        crop_window: args.crop,
        threads: args.threads,
        progress: !args.quiet && std::io::stderr().is_terminal(),
        limits: FilmLimits {
            max_axis: args.max_pixels_per_axis,
            max_pixels: args.max_pixels,
        },
        lanes: !args.no_lanes,
        avx2: !args.no_avx2,
        ..RenderOptions::default()
    };
    // Switching sampler keeps the scene's sample count unless --spp (or a --set of a
    // count parameter, which would lose to it) says otherwise, so that `--sampler a` and
    // `--sampler b` compare at the same spp.
    let sets_count = sets.iter().any(|s| {
        s.target.is_none_or(|t| t == Target::Sampler)
            && nyquist_sampling::registry::COUNT_PARAMS.contains(&s.key.as_str())
    });
    if args.sampler.is_some() && args.spp.is_none() && !sets_count {
        opts.spp = scene_sample_count(&desc.sampler);
    }
    if args.spp == Some(0) {
        return Err("--spp must be at least 1".into());
    }
    if args.threads == Some(0) {
        return Err("--threads must be at least 1".into());
    }
    apply_sets(&sets, &desc, &mut opts)?;
    if !args.quiet {
        let kind = &opts.sampler.as_ref().unwrap_or(&desc.sampler).kind;
        if let Some(note) = spp_note(kind, opts.spp) {
            eprintln!("note: {note}");
        }
    }

    let cancel = Arc::new(AtomicBool::new(false));
    {
        let cancel = cancel.clone();
        // A second Ctrl-C while the partial image is being written falls through to the default.
        let _ = ctrlc::set_handler(move || {
            if cancel.swap(true, Ordering::SeqCst) {
                std::process::exit(130);
            }
            eprintln!(
                "\ninterrupted: finishing the tiles in progress, then writing the partial image"
            );
        });
    }
    opts.cancel = Some(cancel);

    let scene = Scene::build(&desc).map_err(scene_failure)?;
    for w in &scene.warnings {
        // What the builder assumed (an unknown material read as matte, …), located.
        eprintln!("{w}");
    }
    let result = render(&scene, &opts).map_err(scene_failure)?;
    if result.partial {
        let partial = partial_output_path(&output);
        write_image_in(&result.image, &partial, Some(result.window()))
            .map_err(|e| e.to_string())?;
        return Err(format!(
            "render interrupted ({}); the image so far is in {}",
            result.stats.summary(),
            partial.display()
        )
        .into());
    }
    write_image_in(&result.image, &output, Some(result.window())).map_err(|e| e.to_string())?;
    if !args.quiet {
        eprintln!(
            "{}: {}x{} {} spp, sampler {}, filter {}, integrator {}",
            output.display(),
            result.image.width,
            result.image.height,
            result.spp,
            result.sampler,
            result.filter,
            result.integrator
        );
        eprintln!("{}", result.stats.summary());
    }
    Ok(())
}

/// The samples per pixel the scene's sampler takes, by the sampling
/// registry's rule (its `pixelsamples`, or `xsamples` × `ysamples`, or its
/// default); `None` if the registry does not know it or its count is bad
/// (the sampler replacing it then keeps its own default).
fn scene_sample_count(sampler: &NamedDesc) -> Option<u32> {
    let info = nyquist_sampling::find_sampler(&sampler.kind).ok()?;
    let params = to_sampler_params(&sampler.params).ok()?;
    info.spp(&params).ok()
}

/// Says how an `--spp` (or kept) count becomes the sampler's parameters
/// when that is not simply N: the grid of a non-square N, or a rounding up.
fn spp_note(sampler: &str, spp: Option<u32>) -> Option<String> {
    let info = nyquist_sampling::find_sampler(sampler).ok()?;
    info.layout(spp?).ok()?.note()
}

/// Sets `nsamples` of every area light (the study's "light samples").
fn set_light_samples(desc: &mut SceneDescription, n: u32) -> Result<(), String> {
    if n == 0 {
        return Err("--light-samples must be at least 1".into());
    }
    let shapes = desc
        .shapes
        .iter_mut()
        .chain(desc.objects.iter_mut().flat_map(|o| o.shapes.iter_mut()));
    for shape in shapes {
        if let Some(light) = &mut shape.area_light {
            light.params.add(Param::from_command_line(
                "nsamples",
                ParamData::Int(vec![n as i64]),
                &format!("--light-samples {n}"),
            ));
        }
    }
    Ok(())
}

/// The declared parameters (name, type) of a component, by its name.
fn declared_params(target: Target, name: &str) -> Vec<(&'static str, &'static str)> {
    match target {
        Target::Sampler => nyquist_sampling::find_sampler(name)
            .map(|i| i.params.iter().map(|p| (p.name, p.ty)).collect())
            .unwrap_or_default(),
        Target::Filter | Target::Integrator => {
            let infos = if target == Target::Filter {
                filter_infos()
            } else {
                integrator_infos()
            };
            infos
                .iter()
                .find(|i| i.name == name)
                .map(|i| i.params.iter().map(|p| (p.name, p.ty)).collect())
                .unwrap_or_default()
        }
    }
}

/// The declared type of parameter `key` of a component.
fn param_type(target: Target, name: &str, key: &str) -> Option<&'static str> {
    declared_params(target, name)
        .into_iter()
        .find(|p| p.0 == key)
        .map(|p| p.1)
}

/// Applies `--set` overrides: each goes to the chosen (or the scene's)
/// sampler, filter or integrator, typed by that component's declaration.
fn apply_sets(
    sets: &[SetArg],
    desc: &SceneDescription,
    opts: &mut RenderOptions,
) -> Result<(), String> {
    for set in sets {
        let kind_of = |t: Target, opts: &RenderOptions| -> String {
            match t {
                Target::Sampler => opts.sampler.as_ref().unwrap_or(&desc.sampler).kind.clone(),
                Target::Filter => opts.filter.as_ref().unwrap_or(&desc.filter).kind.clone(),
                Target::Integrator => opts
                    .integrator
                    .as_ref()
                    .unwrap_or(&desc.integrator)
                    .kind
                    .clone(),
            }
        };
        let targets: Vec<Target> = match set.target {
            Some(t) => vec![t],
            None => [Target::Sampler, Target::Filter, Target::Integrator]
                .into_iter()
                .filter(|&t| param_type(t, &kind_of(t, opts), &set.key).is_some())
                .collect(),
        };
        let target = match targets.as_slice() {
            [t] => *t,
            [] => {
                let all: Vec<&str> = [Target::Sampler, Target::Filter, Target::Integrator]
                    .into_iter()
                    .flat_map(|t| declared_params(t, &kind_of(t, opts)))
                    .map(|p| p.0)
                    .collect();
                return Err(format!(
                    "--set {}={}: neither the sampler \"{}\", the filter \"{}\" nor the integrator \"{}\" takes a parameter \"{}\"{} (see `nyquist list`)",
                    set.key,
                    set.value,
                    kind_of(Target::Sampler, opts),
                    kind_of(Target::Filter, opts),
                    kind_of(Target::Integrator, opts),
                    set.key,
                    did_you_mean(&set.key, all)
                ));
            }
            _ => {
                return Err(format!(
                    "--set {}={}: several components take \"{}\"; write sampler.{}, filter.{} or integrator.{}",
                    set.key, set.value, set.key, set.key, set.key, set.key
                ));
            }
        };
        let kind = kind_of(target, opts);
        let ty = param_type(target, &kind, &set.key).ok_or_else(|| {
            format!(
                "--set {}={}: the {target} \"{kind}\" has no parameter \"{}\"{} (see `nyquist list`)",
                set.key,
                set.value,
                set.key,
                did_you_mean(&set.key, declared_params(target, &kind).into_iter().map(|p| p.0))
            )
        })?;
        let base_ty = ty.trim_end_matches("[]");
        let data = match typed_value(&set.key, base_ty, &set.value)? {
            TypedValue::Int(v) => ParamData::Int(vec![v]),
            TypedValue::Float(v) => ParamData::Float(vec![v]),
            TypedValue::Bool(v) => ParamData::Bool(vec![v]),
            TypedValue::Str(v) => ParamData::Str(vec![v]),
        };
        let slot = match target {
            Target::Sampler => &mut opts.sampler,
            Target::Filter => &mut opts.filter,
            Target::Integrator => &mut opts.integrator,
        };
        let current = slot.get_or_insert_with(|| match target {
            Target::Sampler => desc.sampler.clone(),
            Target::Filter => desc.filter.clone(),
            Target::Integrator => desc.integrator.clone(),
        });
        current.params.add(Param::from_command_line(
            set.key.clone(),
            data,
            &match set.target {
                Some(t) => format!("--set {t}.{}={}", set.key, set.value),
                None => format!("--set {}={}", set.key, set.value),
            },
        ));
    }
    Ok(())
}
