//! The study file: its TOML format ([`StudySpec`]), loading with errors that
//! name the file and the key, validation, and the `--quick` reduction.
//!
//! Every table rejects keys it does not know (the error names the file, the
//! line and the key). Relative paths are resolved against the study file's
//! folder, except those that start with `$NYQUIST_SHARED/`, which are
//! resolved against the shared folder of scenes and references
//! ([`nyquist_scene::shared_folder`]: the `NYQUIST_SHARED` environment
//! variable, else `../shared` beside the clone nyquist was built in), as the
//! shipped studies' are. The shipped example is `studies/seed.toml`.
//!
//! ```toml
//! [study]                      # required
//! name = "seed"                # default output folder out/<name>
//! title = "…"                  # report title
//! description = """…"""        # introduction; blank lines separate paragraphs
//! seeds = 8                    # seeds 0..7 for every experiment that lists none (default 1)
//!
//! [quick]                      # what --quick changes (all optional)
//! resolution_scale = 0.35      # factor on every resolution (default 0.25)
//! max_spp = 16                 # spp lists cut here (default 16)
//! reference_spp = 32           # references capped here (default 64)
//! max_seeds = 3                # seeds kept per experiment (default 3)
//! max_light_samples = 16       # cap on light samples (default none)
//! reference_light_samples = 4  # cap on the references' light samples (default none)
//!
//! [[sampler]]                  # a sampler configuration, referred to by label
//! label = "hammersley-cp"
//! name = "hammersley"          # registry name of nyquist-sampling
//! params = { radicalinverse = "regular", decorrelate = "cranley-patterson" }
//! description = "…"            # shown as a tooltip in the timing table
//!                              # (the spp is not a parameter here: see `spp` below)
//!
//! [[filter]]                   # a reconstruction filter, referred to by label
//! label = "mitchell"
//! name = "mitchell"
//! params = { xwidth = 2.0, ywidth = 2.0, B = 0.333, C = 0.333 }
//!
//! [[scene]]
//! id = "buddha"
//! path = "$NYQUIST_SHARED/scenes/buddha/pbrt-v1/buddha.pbrt"
//! pbrt_version = 1             # 1, 2 or 3
//! resolution = [256, 512]      # optional override; --quick scales it
//! exposure = 0.0               # stops, for the PNGs only (default 0)
//! cost_scale = 2.9              # cost of a ray here relative to other scenes, for --shard (default 1)
//! reference = { sampler = "lowdiscrepancy", spp = 64, light_samples = 16, seed = 24301 }
//! external_reference = { path = "…/pbrt-v1/killeroo-simple-ld64.exr", label = "pbrt-v1" }  # optional
//! [scene.crops.shadow]         # named regions, fractions [x0, x1, y0, y1] (y down)
//! window = [0.15, 0.85, 0.6, 0.95]
//! caption = "…"
//!
//! [[experiment]]               # one report section
//! id = "filters"
//! title = "…"
//! scene = "buddha"
//! caption = """…"""
//! samplers = ["hammersley-cp"] # labels
//! spp = [1]
//! filters = ["box", "mitchell"]  # labels; empty or absent = the scene's filter
//! seeds = [0, 1, 2]           # default: 0 .. [study] seeds − 1
//! light_samples = [64]         # area-light nsamples; empty = the scene's
//! pairing = "product"          # or "zip": spp[i] goes with light_samples[i]
//! integrator = { name = "directlighting", params = { maxdepth = 5 } }  # optional
//! crops = ["shadow"]           # crops shown and measured; empty = all of the scene's
//! crop_window = [0.1, 0.9, 0.5, 1.0]  # render and measure only this film region (pbrt cropwindow)
//! notes = { "hammersley-cp" = "…" }  # per sampler label, under its images
//!
//! [[question]]                 # optional: a finding that answers it from the run
//! text = "Does a sampler beat pbrt-v3's best and zsobol?"
//! experiments = ["buddha"]     # experiment ids
//! spp = [4, 16]                # levels asked about; empty = every level
//! baseline = ["lowdiscrepancy", "zsobol"]  # sampler labels to beat, each of them
//!
//! [timing]                     # optional: rows = samplers, columns = spp
//! scene = "checkerboard"
//! resolution = [600, 600]
//! samplers = ["lowdiscrepancy", "hammersley-cp"]
//! spp = [1, 4, 16, 64]
//! filter = "box"               # optional label
//! seed = 0
//! caption = "…"
//!
//! [patterns]                   # optional: scatter plots of sample values
//! samplers = ["halton"]
//! spp = 16
//! pixels = [2, 2]              # block of pixels drawn together (default [1, 1])
//! dimensions = [[0, 1], [7, 8]]  # dimension pairs (default [[0, 1]])
//! seed = 0
//! caption = "…"
//! ```
//!
//! Titles and captions are minijinja templates filled from the configuration
//! that was rendered (after `--quick`), so that every number they state is
//! true: `{{ spp }}`, `{{ light_samples }}`, `{{ resolution }}`,
//! `{{ seeds }}`, `{{ reference_spp }}`, `{{ reference_light_samples }}`,
//! `{{ reference_sampler }}`, `{{ filters }}` (lists are written "1, 4 and
//! 16"); see `report::captions`. A template error is reported with the key.
//!
//! Every experiment image is measured against its scene's reference,
//! rendered with the reference's sampler, spp, light samples and seed and
//! the experiment's filter, integrator and resolution: experiments that share
//! those settings share one (cached) reference.

use std::collections::{BTreeMap, HashSet};
use std::path::{Path, PathBuf};

use serde::Deserialize;

use crate::error::StudyError;
use crate::params::{Params, PluginConfig};

mod quick;
mod subset;
mod validate;

/// A whole study file.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StudySpec {
    /// `[study]`: name and texts.
    pub study: StudyHeader,
    /// `[quick]`: how `--quick` shrinks the study.
    #[serde(default)]
    pub quick: QuickSpec,
    /// `[[sampler]]`: the sampler configurations, by label.
    #[serde(rename = "sampler", default)]
    pub samplers: Vec<SamplerSpec>,
    /// `[[filter]]`: the reconstruction filters, by label.
    #[serde(rename = "filter", default)]
    pub filters: Vec<FilterSpec>,
    /// `[[scene]]`: the scenes.
    #[serde(rename = "scene", default)]
    pub scenes: Vec<SceneSpec>,
    /// `[[experiment]]`: the comparisons, one report section each.
    #[serde(rename = "experiment", default)]
    pub experiments: Vec<ExperimentSpec>,
    /// `[[question]]`: questions the findings answer from the run.
    #[serde(rename = "question", default)]
    pub questions: Vec<QuestionSpec>,
    /// `[timing]`: the timing table (optional).
    pub timing: Option<TimingSpec>,
    /// `[patterns]`: sample-pattern plots (optional).
    pub patterns: Option<PatternSpec>,
}

/// `[[question]]`: is some sampler of the experiments significantly better
/// than every sampler of a baseline? Answered by
/// [`crate::findings`] from the relMSE without the worst 0.1 % of pixels
/// (the ranking's metric), per experiment and spp level.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct QuestionSpec {
    /// The question as the report states it.
    pub text: String,
    /// The experiments it is asked of.
    pub experiments: Vec<String>,
    /// The spp levels it is asked at (empty: every level of the experiments).
    #[serde(default)]
    pub spp: Vec<u32>,
    /// Sampler labels a winner must be significantly below, each of them.
    pub baseline: Vec<String>,
}

/// `[study]`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StudyHeader {
    /// Short name, used for the default output folder (`out/<name>`).
    pub name: String,
    /// Title of the report.
    pub title: String,
    /// Introduction of the report (plain text; blank lines separate paragraphs).
    #[serde(default)]
    pub description: String,
    /// Seeds per configuration for experiments that list none: 0 .. seeds − 1.
    #[serde(default = "default_seed_count")]
    pub seeds: u32,
}

fn default_seed_count() -> u32 {
    1
}

/// `[quick]`: the reductions `--quick` applies to the same study.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct QuickSpec {
    /// Factor on every resolution given in the study (default 0.25).
    #[serde(default = "default_quick_scale")]
    pub resolution_scale: f64,
    /// Largest spp kept in experiments and the timing table (default 16);
    /// an spp list with nothing at or below it keeps its smallest entry.
    #[serde(default = "default_quick_max_spp")]
    pub max_spp: u32,
    /// Cap on the references' spp (default 64).
    #[serde(default = "default_quick_reference_spp")]
    pub reference_spp: u32,
    /// How many seeds of each experiment are kept (default 3).
    #[serde(default = "default_quick_seeds")]
    pub max_seeds: usize,
    /// Cap on light samples (default: none).
    #[serde(default)]
    pub max_light_samples: Option<u32>,
    /// Cap on the references' light samples (default: none).
    #[serde(default)]
    pub reference_light_samples: Option<u32>,
}

fn default_quick_scale() -> f64 {
    0.25
}
fn default_quick_max_spp() -> u32 {
    16
}
fn default_quick_reference_spp() -> u32 {
    64
}
fn default_quick_seeds() -> usize {
    3
}

impl Default for QuickSpec {
    fn default() -> Self {
        QuickSpec {
            resolution_scale: default_quick_scale(),
            max_spp: default_quick_max_spp(),
            reference_spp: default_quick_reference_spp(),
            max_seeds: default_quick_seeds(),
            max_light_samples: None,
            reference_light_samples: None,
        }
    }
}

/// `[[sampler]]`: one sampler configuration.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SamplerSpec {
    /// The label experiments refer to (`jittered`, `hammersley-cp`, …).
    pub label: String,
    /// The sampler's registry name (`stratified`, `hammersley`, …).
    pub name: String,
    /// Its parameters by pbrt name, without the sample count.
    #[serde(default, with = "crate::params::serde_map")]
    pub params: Params,
    /// What it is, for the report.
    #[serde(default)]
    pub description: String,
}

impl SamplerSpec {
    /// The plugin configuration for a render job.
    pub fn plugin(&self) -> PluginConfig {
        PluginConfig {
            name: self.name.clone(),
            params: self.params.clone(),
        }
    }
}

/// `[[filter]]`: one reconstruction filter.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FilterSpec {
    /// The label experiments refer to.
    pub label: String,
    /// The filter's pbrt name (`box`, `mitchell`, `gaussian`, …).
    pub name: String,
    /// Its parameters by pbrt name.
    #[serde(default, with = "crate::params::serde_map")]
    pub params: Params,
}

/// `[[scene]]`: a scene file and what belongs to it.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SceneSpec {
    /// The id experiments refer to.
    pub id: String,
    /// The scene file, relative to the study file (or to the shared
    /// folder: [`Study::resolve`]).
    pub path: PathBuf,
    /// Its pbrt version (1, 2 or 3).
    pub pbrt_version: u32,
    /// Film resolution override (width, height); `--quick` scales it.
    #[serde(default)]
    pub resolution: Option<[u32; 2]>,
    /// Exposure in stops for the report's PNGs (default 0).
    #[serde(default)]
    pub exposure: f32,
    /// What one ray costs in this scene relative to the study's other
    /// scenes (default 1), for splitting a study over machines: a job's
    /// estimated cost is pixels × spp × (1 + light samples) × `cost_scale`
    /// ([`crate::shard::estimated_cost`]). `--plan --cache` shows the measured
    /// seconds to set it from.
    #[serde(default = "one")]
    pub cost_scale: f64,
    /// Named regions to zoom and measure.
    #[serde(default)]
    pub crops: BTreeMap<String, CropSpec>,
    /// How the reference image is rendered.
    pub reference: ReferenceSpec,
    /// Another renderer's image of the same scene (an EXR, relative to the
    /// study file, e.g. pbrt-v1's own render), compared in the report with
    /// this scene's reference at the scene's own settings.
    #[serde(default)]
    pub external_reference: Option<ExternalReference>,
}

/// `external_reference = { path = "...", label = "pbrt-v1, lowdiscrepancy 64 spp" }`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ExternalReference {
    /// The EXR file, relative to the study file (or to the shared folder:
    /// [`Study::resolve`]).
    pub path: PathBuf,
    /// What it is.
    pub label: String,
}

/// A named region of a scene's image.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CropSpec {
    /// `[x0, x1, y0, y1]` in fractions of the image width and height (pbrt's
    /// crop-window convention, y down), so it survives resolution changes.
    pub window: [f64; 4],
    /// What to look at, for the report.
    #[serde(default)]
    pub caption: String,
}

/// How a scene's reference is rendered. Everything not listed here (filter,
/// integrator, resolution) is taken from the experiment it serves, so one
/// reference is shared by every experiment of the scene with the same
/// non-sampling settings.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReferenceSpec {
    /// Label of a `[[sampler]]`.
    pub sampler: String,
    /// Samples per pixel.
    pub spp: u32,
    /// Light samples (area-light `nsamples`); default: the scene's.
    #[serde(default)]
    pub light_samples: Option<u32>,
    /// Seed (default 0x5eed).
    #[serde(default = "default_reference_seed")]
    pub seed: u64,
}

fn default_reference_seed() -> u64 {
    0x5eed
}

/// How spp and light-sample lists combine.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Pairing {
    /// Every spp with every light-sample count.
    #[default]
    Product,
    /// `spp[i]` with `light_samples[i]` (lists of equal length).
    Zip,
}

/// `[[experiment]]`: one comparison, one section of the report.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ExperimentSpec {
    /// Id (file names, anchors).
    pub id: String,
    /// Section title.
    pub title: String,
    /// The scene's id.
    pub scene: String,
    /// What the comparison shows (plain text).
    #[serde(default)]
    pub caption: String,
    /// Sampler labels.
    pub samplers: Vec<String>,
    /// Samples per pixel.
    pub spp: Vec<u32>,
    /// Filter labels; empty = the scene's own filter.
    #[serde(default)]
    pub filters: Vec<String>,
    /// Seeds; default 0 .. `[study] seeds` − 1 (filled in by [`Study::from_toml`]).
    #[serde(default)]
    pub seeds: Vec<u64>,
    /// Light-sample counts (area-light `nsamples`); empty = the scene's.
    #[serde(default)]
    pub light_samples: Vec<u32>,
    /// How `spp` and `light_samples` combine.
    #[serde(default)]
    pub pairing: Pairing,
    /// Surface-integrator override.
    #[serde(default)]
    pub integrator: Option<PluginConfig>,
    /// Crop names of the scene to show; empty = all.
    #[serde(default)]
    pub crops: Vec<String>,
    /// Render and measure only this region of the film, `[x0, x1, y0, y1]`
    /// in fractions (pbrt's `cropwindow`), the reference too; the scene's
    /// crops are taken inside it. `None`: the whole film.
    #[serde(default)]
    pub crop_window: Option<[f64; 4]>,
    /// Notes per sampler label, shown under its images.
    #[serde(default)]
    pub notes: BTreeMap<String, String>,
}

/// `[timing]`: rows = samplers, columns = spp, cells = render seconds.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TimingSpec {
    /// The scene's id.
    pub scene: String,
    /// Resolution (width, height); default: the scene's.
    #[serde(default)]
    pub resolution: Option<[u32; 2]>,
    /// Sampler labels (rows).
    pub samplers: Vec<String>,
    /// Samples per pixel (columns).
    pub spp: Vec<u32>,
    /// Filter label; default: the scene's own.
    #[serde(default)]
    pub filter: Option<String>,
    /// Seed (default 0).
    #[serde(default)]
    pub seed: u64,
    /// Caption.
    #[serde(default)]
    pub caption: String,
}

/// `[patterns]`: scatter plots of the samplers' points.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PatternSpec {
    /// Sampler labels.
    pub samplers: Vec<String>,
    /// Samples per pixel.
    pub spp: u32,
    /// A block of `[nx, ny]` pixels whose samples are drawn together (default `[1, 1]`).
    #[serde(default = "default_pattern_pixels")]
    pub pixels: [u32; 2],
    /// Dimension pairs to plot (default `[[0, 1]]`, the film position).
    #[serde(default = "default_pattern_dims")]
    pub dimensions: Vec<[u32; 2]>,
    /// Seed (default 0).
    #[serde(default)]
    pub seed: u64,
    /// Caption.
    #[serde(default)]
    pub caption: String,
}

fn default_pattern_pixels() -> [u32; 2] {
    [1, 1]
}
fn default_pattern_dims() -> Vec<[u32; 2]> {
    vec![[0, 1]]
}

/// A loaded, validated study: the spec and where its file is.
#[derive(Clone, Debug)]
pub struct Study {
    /// The study file.
    pub path: PathBuf,
    /// Its content.
    pub spec: StudySpec,
    /// True if [`Study::quick`] produced it.
    pub quick: bool,
    /// What [`Study::quick`] changed, one sentence each (empty for a full study).
    pub reductions: Vec<String>,
    /// The experiments [`Study::only_experiments`] kept (empty: the whole study).
    pub subset: Vec<String>,
}

impl Study {
    /// Reads and validates a study file.
    pub fn load(path: &Path) -> Result<Study, StudyError> {
        let text = std::fs::read_to_string(path).map_err(|source| StudyError::ReadStudy {
            path: path.to_path_buf(),
            source,
        })?;
        Study::from_toml(path, &text)
    }

    /// Parses and validates study text; `path` names the file in errors and
    /// is the base of relative scene paths.
    pub fn from_toml(path: &Path, text: &str) -> Result<Study, StudyError> {
        let mut spec: StudySpec = toml::from_str(text).map_err(|e| StudyError::Parse {
            path: path.to_path_buf(),
            message: e.to_string().trim_end().to_string(),
        })?;
        let default_seeds: Vec<u64> = (0..spec.study.seeds.max(1) as u64).collect();
        for e in &mut spec.experiments {
            if e.seeds.is_empty() {
                e.seeds = default_seeds.clone();
            }
        }
        let study = Study {
            path: path.to_path_buf(),
            spec,
            quick: false,
            reductions: Vec::new(),
            subset: Vec::new(),
        };
        study.validate()?;
        Ok(study)
    }

    /// The folder relative paths are resolved against.
    pub fn base_dir(&self) -> PathBuf {
        match self.path.parent() {
            Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
            _ => PathBuf::from("."),
        }
    }

    /// The scene with id `id`.
    pub fn scene(&self, id: &str) -> Option<&SceneSpec> {
        self.spec.scenes.iter().find(|s| s.id == id)
    }

    /// The sampler with label `label`.
    pub fn sampler(&self, label: &str) -> Option<&SamplerSpec> {
        self.spec.samplers.iter().find(|s| s.label == label)
    }

    /// The filter with label `label`.
    pub fn filter(&self, label: &str) -> Option<&FilterSpec> {
        self.spec.filters.iter().find(|s| s.label == label)
    }

    /// The scene file of `scene` ([`Study::resolve`]d).
    pub fn scene_path(&self, scene: &SceneSpec) -> PathBuf {
        self.resolve(&scene.path)
    }

    /// A path of the study file: under the shared folder if it starts with
    /// [`SHARED_PREFIX`], else against the study's folder (an absolute path
    /// stays as it is).
    pub fn resolve(&self, path: &Path) -> PathBuf {
        resolve_in(&self.base_dir(), &nyquist_scene::shared_folder(), path)
    }
}

/// The first component of a study path that stands for the shared folder.
pub const SHARED_PREFIX: &str = "$NYQUIST_SHARED";

/// [`Study::resolve`] with the study's folder `base` and the shared folder
/// `shared` given.
pub fn resolve_in(base: &Path, shared: &Path, path: &Path) -> PathBuf {
    match path.strip_prefix(SHARED_PREFIX) {
        Ok(rest) => shared.join(rest),
        Err(_) => base.join(path),
    }
}

fn unique<'a>(
    study: &Study,
    what: &str,
    ids: impl Iterator<Item = &'a String>,
) -> Result<(), StudyError> {
    let mut seen = HashSet::new();
    for id in ids {
        if !seen.insert(id.as_str()) {
            return Err(study.invalid(format!("[[{what}]] \"{id}\" is defined twice")));
        }
    }
    Ok(())
}

fn one() -> f64 {
    1.0
}
