//! The real backend: nyquist-pbrt reads the scene, nyquist-render builds
//! and renders it with the job's sampler, spp, filter, integrator,
//! area-light sample count, resolution, crop window and seed. Sample
//! patterns come from nyquist-sampling's registry.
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

use crate::backend::{PatternRequest, RenderBackend};
use crate::error::StudyError;
use crate::job::{
    ParamValue, Params, PluginConfig, RenderJob, RenderedImage, sampler_params_for_spp,
};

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

fn sampler_params(p: &Params) -> nyquist_sampling::SamplerParams {
    let mut out = nyquist_sampling::SamplerParams::new();
    for (k, v) in p {
        let v = match v {
            ParamValue::Bool(b) => nyquist_sampling::ParamValue::Bool(*b),
            ParamValue::Int(i) => nyquist_sampling::ParamValue::Int(*i),
            ParamValue::Float(x) => nyquist_sampling::ParamValue::Float(*x),
            ParamValue::Str(s) => nyquist_sampling::ParamValue::Str(s.clone()),
        };
        out.set(k, v);
    }
    out
}

/// Sample-pattern points from nyquist-sampling (see
/// [`RenderBackend::sample_points`]): dimensions 0 and 1 are the film
/// position of the camera sample; other dimensions are read with `get_1d`
/// in order (no arrays are requested, so dimension d is the d-th value).
pub fn sampler_points(r: &PatternRequest) -> Result<Vec<[f32; 2]>, String> {
    let params = sampler_params(&sampler_params_for_spp(
        &r.sampler.name,
        &r.sampler.params,
        r.spp,
    )?);
    let ctx = nyquist_sampling::SamplerContext {
        resolution: r.pixels,
        seed: r.seed,
    };
    let mut s = nyquist_sampling::create_sampler(&r.sampler.name, &params, ctx)
        .map_err(|e| e.to_string())?;
    let spp = s.samples_per_pixel();
    let [a, b] = r.dimensions;
    let mut out = Vec::with_capacity((r.pixels[0] * r.pixels[1] * spp) as usize);
    for py in 0..r.pixels[1] {
        for px in 0..r.pixels[0] {
            s.start_pixel([px as i32, py as i32]);
            for i in 0..spp {
                s.start_sample(i);
                let v = if [a, b] == [0, 1] {
                    s.camera_sample().film
                } else {
                    let mut vals = [0.0f32; 2];
                    for (k, &d) in [a, b].iter().enumerate() {
                        if s.current_dimension() > d {
                            s.start_sample(i);
                        }
                        while s.current_dimension() < d {
                            s.get_1d();
                        }
                        vals[k] = s.get_1d();
                    }
                    vals
                };
                out.push([px as f32 + v[0], py as f32 + v[1]]);
            }
        }
    }
    Ok(out)
}

/// A sample-pattern plot by nyquist-lab: its point collection (camera
/// sample, then `get_2d` pairs, the lab's default request pattern) over the
/// pixel block and its scatter plot of the two dimensions (film dimensions
/// in raster coordinates with pixel boundaries; other dimensions of all
/// pixels in the unit square).
pub fn lab_pattern_svg(r: &PatternRequest, label: &str) -> Result<String, String> {
    use nyquist_lab::plot::ScatterPlot;
    use nyquist_lab::points::{
        CollectSpec, PixelBlock, RequestPattern, collect_points, create_with_spp,
    };
    let block = PixelBlock::block(r.pixels[0], r.pixels[1]);
    let params = sampler_params(&r.sampler.params);
    let mut s = create_with_spp(&r.sampler.name, &params, r.spp, block.context(r.seed))
        .map_err(|e| e.to_string())?;
    let spec = CollectSpec {
        pixels: block,
        dims: r.dimensions[0].max(r.dimensions[1]) + 1,
        pattern: RequestPattern::pairs(),
    };
    let table = collect_points(s.as_mut(), &spec).map_err(|e| e.to_string())?;
    let mut plot = ScatterPlot::from_table(&table, r.dimensions[0], r.dimensions[1])
        .map_err(|e| e.to_string())?;
    if label != r.sampler.name {
        plot.title = format!("{label} = {}", plot.title);
    }
    plot.render().map(|c| c.to_svg()).map_err(|e| e.to_string())
}

impl RenderBackend for NyquistBackend {
    fn id(&self) -> String {
        format!("nyquist/{}", env!("CARGO_PKG_VERSION"))
    }

    fn render(&self, job: &RenderJob) -> Result<RenderedImage, StudyError> {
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
        let img = &result.image;
        Ok(RenderedImage {
            width: img.width as u32,
            height: img.height as u32,
            pixels: img.pixels.iter().map(|p| [p[0], p[1], p[2]]).collect(),
            seconds: result.stats.time.as_secs_f64(),
            samples: result.stats.samples,
        })
    }

    fn sample_points(&self, request: &PatternRequest) -> Result<Vec<[f32; 2]>, String> {
        sampler_points(request)
    }

    fn pattern_svg(&self, request: &PatternRequest, label: &str) -> Option<Result<String, String>> {
        Some(lab_pattern_svg(request, label))
    }

    fn warnings(&self) -> Vec<String> {
        self.warnings.borrow().clone()
    }
}
