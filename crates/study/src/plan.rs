//! Job planning: expanding a [`Study`] into the renders it needs (every
//! experiment image with the reference it is measured against, the timing
//! renders, the checks against another renderer) and keying each distinct
//! job for the cache ([`keyed_jobs`]). Planning renders nothing and writes
//! nothing, so a plan can be listed, split or compared before any work.

use std::collections::HashMap;
use std::path::PathBuf;

use crate::cache::{cache_key, canonical_job_text};
use crate::hash::scene_digest;
use crate::job::RenderJob;
use crate::params::PluginConfig;
use crate::shard::estimated_cost;
use crate::spec::{ExperimentSpec, Pairing, SceneSpec, Study};

/// One image of an experiment.
#[derive(Clone, Debug)]
pub struct ExperimentRun {
    /// The experiment's id.
    pub experiment: String,
    /// The sampler configuration's label.
    pub sampler: String,
    /// The filter's label (`None`: the scene's own filter).
    pub filter: Option<String>,
    /// Samples per pixel.
    pub spp: u32,
    /// Light samples (`None`: the scene's).
    pub light_samples: Option<u32>,
    /// Seed.
    pub seed: u64,
    /// What to render.
    pub job: RenderJob,
    /// The reference it is compared with.
    pub reference: RenderJob,
}

impl ExperimentRun {
    /// A short label: sampler, spp, light samples and filter.
    pub fn label(&self) -> String {
        let mut s = format!("{} {} spp", self.sampler, self.spp);
        if let Some(n) = self.light_samples {
            s.push_str(&format!(" × {n} light"));
        }
        if let Some(f) = &self.filter {
            s.push_str(&format!(", {f}"));
        }
        s
    }
}

/// One cell of the timing table.
#[derive(Clone, Debug)]
pub struct TimingRun {
    /// The sampler's label (row).
    pub sampler: String,
    /// Samples per pixel (column).
    pub spp: u32,
    /// What to render.
    pub job: RenderJob,
}

/// A check of a scene against another renderer's image of it.
#[derive(Clone, Debug)]
pub struct ExternalCheck {
    /// The scene's id.
    pub scene: String,
    /// The other renderer's image.
    pub path: PathBuf,
    /// nyquist's render to compare: the scene's reference sampler and spp
    /// at the other image's resolution (`Err`: why the other image cannot
    /// be read, so there is nothing to compare).
    pub job: Result<RenderJob, String>,
}

/// Everything a study renders.
#[derive(Clone, Debug, Default)]
pub struct Plan {
    /// Experiment images, in study order.
    pub runs: Vec<ExperimentRun>,
    /// Timing-table renders, row by row.
    pub timing: Vec<TimingRun>,
    /// Checks against another renderer's image.
    pub external_checks: Vec<ExternalCheck>,
    /// Each scene file's `cost_scale` (scenes not listed: 1).
    pub cost_scales: Vec<(PathBuf, f64)>,
}

/// Why a plan contains a job.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum JobRole {
    /// A reference image experiment images are measured against.
    Reference,
    /// An experiment image.
    Experiment,
    /// A render of the timing table.
    Timing,
    /// A render compared with another renderer's image.
    Check,
}

/// A distinct job of a plan, why it is there (the first reason, in
/// [`Plan::planned_jobs`] order) and its estimated cost.
#[derive(Clone, Debug, PartialEq)]
pub struct PlannedJob {
    /// The job.
    pub job: RenderJob,
    /// Its role.
    pub role: JobRole,
    /// [`estimated_cost`] with its scene's `cost_scale`.
    pub cost: u64,
}

impl Plan {
    /// Every distinct job with its role: references first, then experiment
    /// images, timing renders and renders for the checks against another
    /// renderer (equal jobs appear once, under their first role).
    pub fn planned_jobs(&self) -> Vec<PlannedJob> {
        let mut out: Vec<PlannedJob> = Vec::new();
        let mut push = |j: &RenderJob, role: JobRole| {
            if !out.iter().any(|p| &p.job == j) {
                out.push(PlannedJob {
                    job: j.clone(),
                    role,
                    cost: 0,
                });
            }
        };
        self.runs
            .iter()
            .for_each(|r| push(&r.reference, JobRole::Reference));
        self.runs
            .iter()
            .for_each(|r| push(&r.job, JobRole::Experiment));
        self.timing
            .iter()
            .for_each(|t| push(&t.job, JobRole::Timing));
        self.external_checks
            .iter()
            .filter_map(|c| c.job.as_ref().ok())
            .for_each(|j| push(j, JobRole::Check));
        for p in &mut out {
            p.cost = estimated_cost(&p.job, self.cost_scale(&p.job.scene));
        }
        out
    }

    /// The `cost_scale` of a scene file (1 if the study does not name it).
    pub fn cost_scale(&self, scene: &std::path::Path) -> f64 {
        self.cost_scales
            .iter()
            .find(|(p, _)| p == scene)
            .map_or(1.0, |(_, s)| *s)
    }

    /// Every distinct job, in [`Plan::planned_jobs`] order.
    pub fn unique_jobs(&self) -> Vec<RenderJob> {
        self.planned_jobs().into_iter().map(|p| p.job).collect()
    }
}

/// The cache identity of a job.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct JobKey {
    /// The cache key (16 hex digits).
    pub key: String,
    /// The canonical text the key hashes.
    pub canonical: String,
    /// The digest of the scene's folder that entered the key.
    pub scene_digest: String,
}

/// A distinct job of a plan with its cache key.
#[derive(Clone, Debug)]
pub struct KeyedJob {
    /// The job.
    pub job: RenderJob,
    /// Why the plan has it.
    pub role: JobRole,
    /// Its estimated cost ([`PlannedJob::cost`]).
    pub cost: u64,
    /// Its cache identity (`Err`: the scene cannot be digested, e.g. the
    /// file is missing).
    pub key: Result<JobKey, String>,
}

/// Every distinct job of `plan` ([`Plan::planned_jobs`] order) with its
/// cache key for `backend_id`; each scene folder is digested once.
pub fn keyed_jobs(plan: &Plan, backend_id: &str) -> Vec<KeyedJob> {
    let mut digests: HashMap<PathBuf, Result<String, String>> = HashMap::new();
    plan.planned_jobs()
        .into_iter()
        .map(|PlannedJob { job, role, cost }| {
            let digest = digests
                .entry(job.scene.clone())
                .or_insert_with(|| scene_digest(&job.scene).map_err(|e| e.to_string()))
                .clone();
            let key = digest.map(|d| JobKey {
                key: cache_key(&job, &d, backend_id),
                canonical: canonical_job_text(&job, &d, backend_id),
                scene_digest: d,
            });
            KeyedJob {
                job,
                role,
                cost,
                key,
            }
        })
        .collect()
}

fn filter_plugin(study: &Study, label: &Option<String>) -> Option<PluginConfig> {
    label.as_ref().and_then(|l| {
        study.filter(l).map(|f| PluginConfig {
            name: f.name.clone(),
            params: f.params.clone(),
        })
    })
}

/// The reference job of a scene for the given non-sampling settings.
pub fn reference_job(
    study: &Study,
    scene: &SceneSpec,
    filter: Option<PluginConfig>,
    integrator: Option<PluginConfig>,
    crop_window: Option<[f64; 4]>,
) -> RenderJob {
    let r = &scene.reference;
    let sampler = study
        .sampler(&r.sampler)
        .map(|s| s.plugin())
        .unwrap_or_else(|| PluginConfig::new(&r.sampler));
    RenderJob {
        scene: study.scene_path(scene),
        pbrt_version: scene.pbrt_version,
        sampler,
        spp: r.spp,
        filter,
        integrator,
        light_samples: r.light_samples,
        resolution: scene.resolution,
        crop_window,
        seed: r.seed,
    }
}

fn experiment_runs(study: &Study, e: &ExperimentSpec) -> Vec<ExperimentRun> {
    let Some(scene) = study.scene(&e.scene) else {
        return Vec::new();
    };
    let filters: Vec<Option<String>> = if e.filters.is_empty() {
        vec![None]
    } else {
        e.filters.iter().cloned().map(Some).collect()
    };
    let spp_light: Vec<(u32, Option<u32>)> = match e.pairing {
        Pairing::Zip => e
            .spp
            .iter()
            .zip(&e.light_samples)
            .map(|(&s, &l)| (s, Some(l)))
            .collect(),
        Pairing::Product => {
            let lights: Vec<Option<u32>> = if e.light_samples.is_empty() {
                vec![None]
            } else {
                e.light_samples.iter().copied().map(Some).collect()
            };
            e.spp
                .iter()
                .flat_map(|&s| lights.iter().map(move |&l| (s, l)))
                .collect()
        }
    };
    let mut runs = Vec::new();
    for label in &e.samplers {
        let Some(sampler) = study.sampler(label) else {
            continue;
        };
        for filter in &filters {
            let fp = filter_plugin(study, filter);
            let reference = reference_job(
                study,
                scene,
                fp.clone(),
                e.integrator.clone(),
                e.crop_window,
            );
            for &(spp, light) in &spp_light {
                for &seed in &e.seeds {
                    let job = RenderJob {
                        scene: study.scene_path(scene),
                        pbrt_version: scene.pbrt_version,
                        sampler: sampler.plugin(),
                        spp,
                        filter: fp.clone(),
                        integrator: e.integrator.clone(),
                        light_samples: light,
                        resolution: scene.resolution,
                        crop_window: e.crop_window,
                        seed,
                    };
                    runs.push(ExperimentRun {
                        experiment: e.id.clone(),
                        sampler: label.clone(),
                        filter: filter.clone(),
                        spp,
                        light_samples: light,
                        seed,
                        job,
                        reference: reference.clone(),
                    });
                }
            }
        }
    }
    runs
}

/// Expands a (validated) study into its renders.
pub fn plan(study: &Study) -> Plan {
    let mut p = Plan {
        cost_scales: study
            .spec
            .scenes
            .iter()
            .map(|s| (study.scene_path(s), s.cost_scale))
            .collect(),
        ..Plan::default()
    };
    for e in &study.spec.experiments {
        p.runs.extend(experiment_runs(study, e));
    }
    for scene in &study.spec.scenes {
        let Some(ext) = &scene.external_reference else {
            continue;
        };
        let path = study.resolve(&ext.path);
        // Compared at a common resolution: the other image's.
        let job = nyquist_render::image_io::read_exr(&path)
            .map(|img| {
                let mut j = reference_job(study, scene, None, None, None);
                j.resolution = Some([img.width as u32, img.height as u32]);
                j
            })
            .map_err(|e| e.to_string());
        p.external_checks.push(ExternalCheck {
            scene: scene.id.clone(),
            path,
            job,
        });
    }
    if let Some(t) = &study.spec.timing
        && let Some(scene) = study.scene(&t.scene)
    {
        let filter = filter_plugin(study, &t.filter);
        for label in &t.samplers {
            let Some(sampler) = study.sampler(label) else {
                continue;
            };
            for &spp in &t.spp {
                p.timing.push(TimingRun {
                    sampler: label.clone(),
                    spp,
                    job: RenderJob {
                        scene: study.scene_path(scene),
                        pbrt_version: scene.pbrt_version,
                        sampler: sampler.plugin(),
                        spp,
                        filter: filter.clone(),
                        integrator: None,
                        light_samples: None,
                        resolution: t.resolution.or(scene.resolution),
                        crop_window: None,
                        seed: t.seed,
                    },
                });
            }
        }
    }
    p
}
