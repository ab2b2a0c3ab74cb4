//! Running a study: plan, render what the cache lacks (with a progress bar
//! on a terminal), then write the report.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};

use crate::backend::{NyquistBackend, RenderBackend};
use crate::cache::Cache;
use crate::error::StudyError;
use crate::job::{Render, RenderJob};
use crate::plan::{KeyedJob, Plan, keyed_jobs, plan};
use crate::report::{ReportContext, ReportSummary, write_report};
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
    /// The render (`Err`: why it could not be rendered).
    pub image: Result<Render, String>,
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

    /// The render of `job`, or why there is none.
    pub fn image(&self, job: &RenderJob) -> Result<&Render, String> {
        match self.get(job) {
            None => Err("not rendered".into()),
            Some(r) => r.image.as_ref().map_err(Clone::clone),
        }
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
    /// What the report contains.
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
        if !self.summary.timing_markdown.is_empty() {
            s.push_str("\nrender seconds:\n");
            s.push_str(&self.summary.timing_markdown);
        }
        s.push_str(&format!("\nreport: {}\n", self.index_html.display()));
        s
    }
}

/// Runs the study in `path` with the renderer.
pub fn run_study(path: &Path, opts: &StudyOptions) -> Result<StudyOutcome, StudyError> {
    let mut backend = NyquistBackend::new();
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
    let ctx = ReportContext {
        backend: backend.id(),
        warnings: backend.warnings(),
        threads: opts.threads,
    };
    let summary = write_report(study, &plan, &renders, &ctx, &report_dir)?;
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
    let backend_id = backend.id();
    let jobs = keyed_jobs(plan, &backend_id);
    let total: u64 = jobs.iter().map(|k| job_cost(&k.job)).sum();
    let bar = make_bar(total, progress);
    let mut set = RenderSet::default();
    for keyed in jobs {
        bar.set_message(keyed.job.describe());
        let record = render_one(&keyed, cache, backend, &backend_id, rerender)?;
        if let Err(e) = &record.image {
            bar.println(format!("render failed: {}: {e}", keyed.job.describe()));
        }
        bar.inc(job_cost(&keyed.job));
        set.records.push((keyed.job, record));
    }
    bar.finish_and_clear();
    Ok(set)
}

/// Loads one keyed job from the cache or renders and stores it.
fn render_one(
    keyed: &KeyedJob,
    cache: &Cache,
    backend: &dyn RenderBackend,
    backend_id: &str,
    rerender: bool,
) -> Result<RenderRecord, StudyError> {
    let k = match &keyed.key {
        Ok(k) => k,
        Err(e) => {
            return Ok(RenderRecord {
                key: String::new(),
                image: Err(e.clone()),
                cached: false,
            });
        }
    };
    let key = k.key.clone();
    if !rerender && let Some((image, _meta)) = cache.load(&key, &k.canonical) {
        return Ok(RenderRecord {
            key,
            image: Ok(image),
            cached: true,
        });
    }
    let job = &keyed.job;
    match backend.render(job) {
        Ok(image) => {
            cache.store(&key, &k.canonical, job, &k.scene_digest, backend_id, &image)?;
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
