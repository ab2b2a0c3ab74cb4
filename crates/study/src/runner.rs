//! Running a study: plan, render what the cache lacks (with a progress bar
//! on a terminal), then write the report.

use std::collections::HashMap;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};

use crate::backend::RenderBackend;
use crate::cache::{Cache, CacheMeta, cache_key, canonical_job_text};
use crate::error::StudyError;
use crate::hash::scene_digest;
use crate::job::{RenderJob, RenderedImage};
use crate::plan::{Plan, plan};
use crate::report::{ReportSummary, write_report};
use crate::spec::Study;

/// Whether to draw a progress bar.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Progress {
    /// Only when standard error is a terminal.
    #[default]
    Auto,
    /// Never.
    Never,
}

/// How to run a study.
#[derive(Clone, Debug, Default)]
pub struct StudyOptions {
    /// Run the reduced study of the file's `[quick]` table.
    pub quick: bool,
    /// Output folder; default `out/<study name>` (`out/<name>-quick` with
    /// `quick`), relative to the current directory. The report goes to
    /// `<output>/report/index.html`.
    pub output_dir: Option<PathBuf>,
    /// Cache folder; default `<output>/cache`.
    pub cache_dir: Option<PathBuf>,
    /// Progress bar policy.
    pub progress: Progress,
    /// Render threads for the real backend (`None`: one per core).
    pub threads: Option<usize>,
    /// Ignore cached renders: render every job again and overwrite its cache
    /// entry (e.g. after a change to the renderer, which the cache key cannot
    /// see).
    pub rerender: bool,
}

/// A finished render, from the cache or fresh.
#[derive(Clone, Debug)]
pub struct RenderRecord {
    /// The cache key.
    pub key: String,
    /// The image (`Err`: why it could not be rendered).
    pub image: Result<RenderedImage, String>,
    /// True if it came from the cache.
    pub cached: bool,
}

/// All renders of a study by job.
#[derive(Clone, Debug, Default)]
pub struct RenderSet {
    records: Vec<(RenderJob, RenderRecord)>,
}

impl RenderSet {
    /// The record of `job`.
    pub fn get(&self, job: &RenderJob) -> Option<&RenderRecord> {
        self.records.iter().find(|(j, _)| j == job).map(|(_, r)| r)
    }

    /// All (job, record) pairs in render order.
    pub fn iter(&self) -> impl Iterator<Item = &(RenderJob, RenderRecord)> {
        self.records.iter()
    }
}

/// What a study run did.
#[derive(Clone, Debug)]
pub struct StudyOutcome {
    /// The output folder.
    pub output_dir: PathBuf,
    /// The report's folder.
    pub report_dir: PathBuf,
    /// `report/index.html`.
    pub index_html: PathBuf,
    /// Renders done in this run.
    pub rendered: usize,
    /// Renders taken from the cache.
    pub cached: usize,
    /// Renders that failed: (job description, message).
    pub failures: Vec<(String, String)>,
    /// The tables of the report.
    pub summary: ReportSummary,
}

impl StudyOutcome {
    /// A few lines for the terminal: counts, failures, the report's path and
    /// the timing table in Markdown.
    pub fn summary_text(&self) -> String {
        let mut s = format!(
            "{} render(s) done, {} from the cache, {} failed\n",
            self.rendered,
            self.cached,
            self.failures.len()
        );
        for (job, message) in &self.failures {
            s.push_str(&format!("  failed: {job}: {message}\n"));
        }
        if let Some(t) = &self.summary.timing {
            s.push_str("\nrender seconds:\n");
            s.push_str(&t.markdown());
        }
        s.push_str(&format!("\nreport: {}\n", self.index_html.display()));
        s
    }
}

/// Runs the study in `path` with the real renderer (feature `nyquist`).
#[cfg(feature = "nyquist")]
pub fn run_study(path: &Path, opts: &StudyOptions) -> Result<StudyOutcome, StudyError> {
    let mut backend = crate::backend_nyquist::NyquistBackend::new();
    backend.threads = opts.threads;
    run_study_with(path, opts, &backend)
}

/// Runs the study in `path` with any backend.
pub fn run_study_with(
    path: &Path,
    opts: &StudyOptions,
    backend: &dyn RenderBackend,
) -> Result<StudyOutcome, StudyError> {
    let study = Study::load(path)?;
    let study = if opts.quick { study.quick() } else { study };
    run_loaded_study(&study, opts, backend)
}

/// The default output folder of a study.
pub fn default_output_dir(study: &Study) -> PathBuf {
    let name = if study.quick {
        format!("{}-quick", study.spec.study.name)
    } else {
        study.spec.study.name.clone()
    };
    PathBuf::from("out").join(name)
}

/// Runs an already loaded (and possibly reduced) study.
pub fn run_loaded_study(
    study: &Study,
    opts: &StudyOptions,
    backend: &dyn RenderBackend,
) -> Result<StudyOutcome, StudyError> {
    let output_dir = opts
        .output_dir
        .clone()
        .unwrap_or_else(|| default_output_dir(study));
    let cache_dir = opts
        .cache_dir
        .clone()
        .unwrap_or_else(|| output_dir.join("cache"));
    let cache = Cache::open(&cache_dir)?;
    let plan = plan(study);
    let renders = render_jobs(&plan, &cache, backend, opts.progress, opts.rerender)?;
    let report_dir = output_dir.join("report");
    let summary = write_report(study, &plan, &renders, backend, &report_dir)?;
    let mut failures = Vec::new();
    let (mut rendered, mut cached) = (0, 0);
    for (job, r) in renders.iter() {
        match &r.image {
            Ok(_) if r.cached => cached += 1,
            Ok(_) => rendered += 1,
            Err(e) => failures.push((job.describe(), e.clone())),
        }
    }
    Ok(StudyOutcome {
        index_html: report_dir.join("index.html"),
        output_dir,
        report_dir,
        rendered,
        cached,
        failures,
        summary,
    })
}

/// Renders (or loads from the cache) every job of the plan. A failed render
/// is recorded and the study goes on; only cache I/O errors stop it.
pub fn render_all(
    plan: &Plan,
    cache: &Cache,
    backend: &dyn RenderBackend,
    progress: Progress,
) -> Result<RenderSet, StudyError> {
    render_jobs(plan, cache, backend, progress, false)
}

/// [`render_all`], optionally ignoring (and overwriting) cached renders.
pub fn render_jobs(
    plan: &Plan,
    cache: &Cache,
    backend: &dyn RenderBackend,
    progress: Progress,
    rerender: bool,
) -> Result<RenderSet, StudyError> {
    let jobs = plan.unique_jobs();
    let total: u64 = jobs.iter().map(job_cost).sum();
    let bar = make_bar(total, progress);
    let backend_id = backend.id();
    let mut digests: HashMap<PathBuf, Result<String, String>> = HashMap::new();
    let mut set = RenderSet::default();
    for job in jobs {
        bar.set_message(job.describe());
        let digest = digests
            .entry(job.scene.clone())
            .or_insert_with(|| scene_digest(&job.scene).map_err(|e| e.to_string()))
            .clone();
        let record = match digest {
            Err(e) => RenderRecord {
                key: String::new(),
                image: Err(e),
                cached: false,
            },
            Ok(digest) => render_one(&job, &digest, cache, backend, &backend_id, rerender)?,
        };
        if let Err(e) = &record.image {
            bar.println(format!("render failed: {}: {e}", job.describe()));
        }
        bar.inc(job_cost(&job));
        set.records.push((job, record));
    }
    bar.finish_and_clear();
    Ok(set)
}

fn render_one(
    job: &RenderJob,
    digest: &str,
    cache: &Cache,
    backend: &dyn RenderBackend,
    backend_id: &str,
    rerender: bool,
) -> Result<RenderRecord, StudyError> {
    let key = cache_key(job, digest, backend_id);
    let canonical = canonical_job_text(job, digest, backend_id);
    if rerender {
        // fall through to a fresh render
    } else if let Some((image, _meta)) = cache.load(&key, &canonical) {
        return Ok(RenderRecord {
            key,
            image: Ok(image),
            cached: true,
        });
    }
    match backend.render(job) {
        Ok(image) => {
            let _meta: CacheMeta =
                cache.store(&key, &canonical, job, digest, backend_id, &image)?;
            Ok(RenderRecord {
                key,
                image: Ok(image),
                cached: false,
            })
        }
        Err(e) => Ok(RenderRecord {
            key,
            image: Err(e.to_string()),
            cached: false,
        }),
    }
}

/// A job's expected cost for the progress bar: pixels × spp × (1 + light
/// samples), with 256 × 256 pixels and 1 light sample where the job does not
/// say.
fn job_cost(job: &RenderJob) -> u64 {
    let [w, h] = job.resolution.unwrap_or([256, 256]);
    w as u64 * h as u64 * job.spp as u64 * (1 + job.light_samples.unwrap_or(1) as u64)
}

fn make_bar(len: u64, progress: Progress) -> indicatif::ProgressBar {
    if progress == Progress::Never || !std::io::stderr().is_terminal() {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::new(len);
    if let Ok(style) = indicatif::ProgressStyle::with_template(
        "{spinner} {elapsed_precise} [{bar:30}] {percent:>3}% of the study's samples (eta {eta}) {wide_msg}",
    ) {
        bar.set_style(style.progress_chars("=> "));
    }
    bar.enable_steady_tick(std::time::Duration::from_millis(200));
    bar
}
