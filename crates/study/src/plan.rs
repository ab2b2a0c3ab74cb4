//! Expanding a [`Study`] into the renders it needs: every experiment image
//! with the reference it is measured against, and the timing renders.

use crate::job::{PluginConfig, RenderJob};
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

/// Everything a study renders.
#[derive(Clone, Debug, Default)]
pub struct Plan {
    /// Experiment images, in study order.
    pub runs: Vec<ExperimentRun>,
    /// Timing-table renders, row by row.
    pub timing: Vec<TimingRun>,
    /// (scene id, reference at the scene's own settings) for scenes with an
    /// external reference to compare against.
    pub external_checks: Vec<(String, RenderJob)>,
}

impl Plan {
    /// Every distinct job, references first, then experiment images, then
    /// timing renders (equal jobs appear once).
    pub fn unique_jobs(&self) -> Vec<RenderJob> {
        let mut out: Vec<RenderJob> = Vec::new();
        let mut push = |j: &RenderJob| {
            if !out.contains(j) {
                out.push(j.clone());
            }
        };
        self.runs.iter().for_each(|r| push(&r.reference));
        self.runs.iter().for_each(|r| push(&r.job));
        self.timing.iter().for_each(|t| push(&t.job));
        self.external_checks.iter().for_each(|(_, j)| push(j));
        out
    }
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
        crop_window: None,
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
            let reference = reference_job(study, scene, fp.clone(), e.integrator.clone());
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
                        crop_window: None,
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
    let mut p = Plan::default();
    for e in &study.spec.experiments {
        p.runs.extend(experiment_runs(study, e));
    }
    for scene in &study.spec.scenes {
        if scene.external_reference.is_some() {
            p.external_checks
                .push((scene.id.clone(), reference_job(study, scene, None, None)));
        }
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
