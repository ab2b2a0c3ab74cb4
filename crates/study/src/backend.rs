//! Rendering: the [`RenderBackend`] trait the runner calls, and its one
//! implementation, [`NyquistBackend`]: nyquist-pbrt reads the scene,
//! nyquist-render builds and renders it with the job's sampler, spp,
//! filter, integrator, area-light sample count, resolution, crop window and
//! seed.
//!
//! The trait exists so that the runner's tests can wrap the real renderer
//! (count its calls to check the cache, make one sampler fail to check
//! that a failed render does not stop a study); there is no other backend.
//!
//! The area-light sample count has no render option, so it is written into
//! the description before the scene is built; everything else goes through
//! `nyquist_render::RenderOptions`. Parsed descriptions and built scenes are
//! kept for reuse (a study renders the same scene many times).

use std::cell::RefCell;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::rc::Rc;

use nyquist_scene::SceneDescription;
use nyquist_scene::params::{Param, ParamData};
use nyquist_scene::scene_desc::NamedDesc;

use crate::error::StudyError;
use crate::job::{Render, RenderJob, sampler_params_for_spp};
use crate::params::{ParamValue, Params, PluginConfig};

/// Something that turns a [`RenderJob`] into a [`Render`].
pub trait RenderBackend {
    /// A stable identifier of the backend and its version, part of every
    /// cache key: renders of a backend whose output changed never mix.
    fn id(&self) -> String;

    /// Renders one job. Must be deterministic given the job.
    fn render(&self, job: &RenderJob) -> Result<Render, StudyError>;

    /// Warnings collected while reading and building scenes so far (e.g. a
    /// material the renderer replaced), for the report. Default: none.
    fn warnings(&self) -> Vec<String> {
        Vec::new()
    }
}

/// The backend that renders with nyquist itself.
#[derive(Default)]
pub struct NyquistBackend {
    parsed: RefCell<HashMap<(PathBuf, u32), Rc<SceneDescription>>>,
    built: RefCell<Vec<(SceneKey, Rc<nyquist_render::Scene>)>>,
    warnings: RefCell<Vec<String>>,
    /// Worker threads per render (`None`: one per core).
    pub threads: Option<usize>,
}

/// What a built scene depends on: file, pbrt version, light-sample override.
type SceneKey = (PathBuf, u32, Option<u32>);

/// Built scenes kept at once (each holds its BVH).
const BUILT_SCENES_KEPT: usize = 3;

impl NyquistBackend {
    /// A backend with an empty cache of parsed scenes.
    pub fn new() -> Self {
        Self::default()
    }

    /// The scene description of `path` read as pbrt `version`, parsed once
    /// per backend and shared.
    pub fn description(
        &self,
        path: &Path,
        version: u32,
    ) -> Result<Rc<SceneDescription>, StudyError> {
        let key = (path.to_path_buf(), version);
        if let Some(d) = self.parsed.borrow().get(&key) {
            return Ok(d.clone());
        }
        let d = Rc::new(load_description(path, version)?);
        self.note_warnings(&d.warnings);
        self.parsed.borrow_mut().insert(key, d.clone());
        Ok(d)
    }

    fn note_warnings(&self, new: &[String]) {
        let mut w = self.warnings.borrow_mut();
        for n in new {
            if !w.contains(n) {
                w.push(n.clone());
            }
        }
    }

    /// The built scene of a job (its file, version and light-sample count).
    pub fn scene(&self, job: &RenderJob) -> Result<Rc<nyquist_render::Scene>, StudyError> {
        let key: SceneKey = (job.scene.clone(), job.pbrt_version, job.light_samples);
        if let Some((_, s)) = self.built.borrow().iter().find(|(k, _)| *k == key) {
            return Ok(s.clone());
        }
        let mut desc = (*self.description(&job.scene, job.pbrt_version)?).clone();
        if let Some(n) = job.light_samples {
            set_area_light_samples(&mut desc, n);
        }
        let scene = nyquist_render::Scene::build(&desc).map_err(|e| StudyError::Render {
            job: job.describe(),
            message: e.to_string(),
        })?;
        self.note_warnings(&scene.warnings);
        let scene = Rc::new(scene);
        let mut built = self.built.borrow_mut();
        if built.len() >= BUILT_SCENES_KEPT {
            built.remove(0);
        }
        built.push((key, scene.clone()));
        Ok(scene)
    }
}

/// The film resolution a scene file asks for (its `Film` directive, else
/// the pbrt version's default film).
pub fn film_resolution(path: &Path, version: u32) -> Result<[u32; 2], StudyError> {
    let desc = load_description(path, version)?;
    nyquist_render::FilmSettings::from_desc(&desc.film)
        .map(|f| f.resolution)
        .map_err(|e| StudyError::Render {
            job: path.display().to_string(),
            message: e.to_string(),
        })
}

/// Reads a scene file as the given pbrt version (1, 2 or 3).
pub fn load_description(path: &Path, version: u32) -> Result<SceneDescription, StudyError> {
    let opts = nyquist_pbrt::ParseOptions {
        version: match version {
            1 => Some(nyquist_pbrt::PbrtVersion::V1),
            2 => Some(nyquist_pbrt::PbrtVersion::V2),
            3 => Some(nyquist_pbrt::PbrtVersion::V3),
            _ => None,
        },
        ..Default::default()
    };
    nyquist_pbrt::parse_file(path, &opts)
        .map(|p| p.scene)
        .map_err(|e| StudyError::Render {
            job: path.display().to_string(),
            message: e.to_string(),
        })
}

fn param_data(v: &ParamValue) -> ParamData {
    match v {
        ParamValue::Bool(b) => ParamData::Bool(vec![*b]),
        ParamValue::Int(i) => ParamData::Int(vec![*i]),
        ParamValue::Float(x) => ParamData::Float(vec![*x]),
        ParamValue::Str(s) => ParamData::Str(vec![s.clone()]),
    }
}

fn named(name: &str, params: &Params) -> NamedDesc {
    let mut d = NamedDesc::new(name);
    for (k, v) in params {
        d.params.add(Param::new(k.clone(), param_data(v), None));
    }
    d
}

fn plugin(p: &PluginConfig) -> NamedDesc {
    named(&p.name, &p.params)
}

/// Writes a job's settings into a scene description: the sampler (with the
/// spp as its own parameters, see [`sampler_params_for_spp`]), the filter
/// and integrator if given, `nsamples` of every area light (world shapes and
/// object shapes) if given, the film's `xresolution`/`yresolution` and
/// `cropwindow` if given.
pub fn apply_overrides(desc: &mut SceneDescription, job: &RenderJob) -> Result<(), StudyError> {
    let params = sampler_params_for_spp(&job.sampler.name, &job.sampler.params, job.spp).map_err(
        |message| StudyError::Render {
            job: job.describe(),
            message,
        },
    )?;
    desc.sampler = named(&job.sampler.name, &params);
    if let Some(f) = &job.filter {
        desc.filter = plugin(f);
    }
    if let Some(i) = &job.integrator {
        desc.integrator = plugin(i);
    }
    if let Some(n) = job.light_samples {
        set_area_light_samples(desc, n);
    }
    if let Some([w, h]) = job.resolution {
        desc.film.params.add(Param::new(
            "xresolution",
            ParamData::Int(vec![w as i64]),
            None,
        ));
        desc.film.params.add(Param::new(
            "yresolution",
            ParamData::Int(vec![h as i64]),
            None,
        ));
    }
    if let Some(c) = job.crop_window {
        desc.film
            .params
            .add(Param::new("cropwindow", ParamData::Float(c.to_vec()), None));
    }
    Ok(())
}

/// Sets `nsamples` of every area light (world and object shapes) to `n`.
pub fn set_area_light_samples(desc: &mut SceneDescription, n: u32) {
    let set = |a: &mut NamedDesc| {
        a.params
            .add(Param::new("nsamples", ParamData::Int(vec![n as i64]), None))
    };
    for s in &mut desc.shapes {
        if let Some(a) = &mut s.area_light {
            set(a);
        }
    }
    for o in &mut desc.objects {
        for s in &mut o.shapes {
            if let Some(a) = &mut s.area_light {
                set(a);
            }
        }
    }
}

/// The render options of a job (everything but the area-light samples,
/// which [`NyquistBackend::scene`] writes into the description). The job's
/// spp goes to the renderer as `--spp` does, which gives it to the sampler
/// by the registry's rule.
pub fn render_options(job: &RenderJob, threads: Option<usize>) -> nyquist_render::RenderOptions {
    nyquist_render::RenderOptions {
        sampler: Some(plugin(&job.sampler)),
        spp: Some(job.spp),
        filter: job.filter.as_ref().map(plugin),
        integrator: job.integrator.as_ref().map(plugin),
        seed: job.seed,
        resolution: job.resolution,
        crop_window: job.crop_window.map(|c| c.map(|v| v as f32)),
        threads,
        ..Default::default()
    }
}

impl RenderBackend for NyquistBackend {
    fn id(&self) -> String {
        format!("nyquist/{}", env!("CARGO_PKG_VERSION"))
    }

    fn render(&self, job: &RenderJob) -> Result<Render, StudyError> {
        let scene = self.scene(job)?;
        let result =
            nyquist_render::render(&scene, &render_options(job, self.threads)).map_err(|e| {
                StudyError::Render {
                    job: job.describe(),
                    message: e.to_string(),
                }
            })?;
        if result.partial {
            return Err(StudyError::Render {
                job: job.describe(),
                message: "the render was interrupted".into(),
            });
        }
        Ok(Render {
            image: result.image,
            seconds: result.stats.time.as_secs_f64(),
            samples: result.stats.samples,
            array_dimensions: result
                .array_dimensions
                .iter()
                .map(|r| [r.start, r.end])
                .collect(),
        })
    }

    fn warnings(&self) -> Vec<String> {
        self.warnings.borrow().clone()
    }
}
