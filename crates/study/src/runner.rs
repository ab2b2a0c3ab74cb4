//! Running a study: plan, render what the cache lacks (with a progress bar
//! on a terminal), then write the report; or, on a cluster, render one
//! shard's jobs only ([`run_shard`]) and build the report from the cache
//! alone once every shard is done ([`run_report_only`]).

use std::io::IsTerminal;
use std::path::{Path, PathBuf};

use crate::backend::{NyquistBackend, RenderBackend};
use crate::cache::Cache;
use crate::error::StudyError;
use crate::job::{Render, RenderJob};
use crate::plan::{KeyedJob, Plan, PlannedJob, keyed_jobs, plan};
use crate::report::{ReportContext, ReportSummary, write_report};
use crate::shard::{Shard, shard_jobs};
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
    /// Only these experiments ([`Study::only_experiments`]); empty: all.
    pub experiments: Vec<String>,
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
    run_loaded_study(&load(path, opts)?, opts, backend)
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
    let cache = Cache::open(&cache_dir(study, opts))?;
    let plan = plan(study);
    let renders = render_jobs(&plan, &cache, backend, opts.progress, opts.rerender)?;
    let ctx = ReportContext {
        backend: backend.id(),
        warnings: backend.warnings(),
        threads: opts.threads,
    };
    finish(study, opts, &plan, renders, &ctx)
}

/// Writes the report of a rendered plan and counts what was done.
fn finish(
    study: &Study,
    opts: &StudyOptions,
    plan: &Plan,
    renders: RenderSet,
    ctx: &ReportContext,
) -> Result<StudyOutcome, StudyError> {
    let output_dir = opts
        .output_dir
        .clone()
        .unwrap_or_else(|| default_output_dir(study));
    let report_dir = output_dir.join("report");
    let summary = write_report(study, plan, &renders, ctx, &report_dir)?;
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
    let jobs = keyed_jobs(plan, &backend.id());
    render_keyed(jobs, cache, backend, progress, rerender)
}

/// Renders (or loads from the cache) the given keyed jobs in order.
fn render_keyed(
    jobs: Vec<KeyedJob>,
    cache: &Cache,
    backend: &dyn RenderBackend,
    progress: Progress,
    rerender: bool,
) -> Result<RenderSet, StudyError> {
    let backend_id = backend.id();
    let total: u64 = jobs.iter().map(|k| k.cost).sum();
    let bar = make_bar(total, progress);
    let mut set = RenderSet::default();
    for keyed in jobs {
        bar.set_message(keyed.job.describe());
        let record = render_one(&keyed, cache, backend, &backend_id, rerender)?;
        if let Err(e) = &record.image {
            bar.println(format!("render failed: {}: {e}", keyed.job.describe()));
        }
        bar.inc(keyed.cost);
        set.records.push((keyed.job, record));
    }
    bar.finish_and_clear();
    Ok(set)
}

/// What rendering one shard did.
#[derive(Clone, Debug)]
pub struct ShardOutcome {
    /// The shard.
    pub shard: Shard,
    /// The cache folder it rendered into.
    pub cache_dir: PathBuf,
    /// The shard's jobs, as (1-based plan index, cache key) in render order.
    pub jobs: Vec<(usize, String)>,
    /// Renders done in this run.
    pub rendered: usize,
    /// Jobs already in the cache.
    pub cached: usize,
    /// Renders that failed: (job description, message).
    pub failures: Vec<(String, String)>,
}

impl ShardOutcome {
    /// A few lines for the terminal.
    pub fn summary_text(&self) -> String {
        let mut s = format!(
            "shard {}: {} job(s), {} rendered, {} already in the cache, {} failed\n",
            self.shard,
            self.jobs.len(),
            self.rendered,
            self.cached,
            self.failures.len()
        );
        for (job, message) in &self.failures {
            s.push_str(&format!("  failed: {job}: {message}\n"));
        }
        s.push_str(&format!("cache: {}\n", self.cache_dir.display()));
        s
    }
}

/// The cache folder of a run: `opts.cache_dir`, else `<output>/cache`.
pub fn cache_dir(study: &Study, opts: &StudyOptions) -> PathBuf {
    opts.cache_dir.clone().unwrap_or_else(|| {
        opts.output_dir
            .clone()
            .unwrap_or_else(|| default_output_dir(study))
            .join("cache")
    })
}

/// Loads the study in `path`, cut to `opts.experiments` and reduced with
/// `opts.quick`.
pub fn load(path: &Path, opts: &StudyOptions) -> Result<Study, StudyError> {
    let mut study = Study::load(path)?;
    if !opts.experiments.is_empty() {
        study = study.only_experiments(&opts.experiments)?;
    }
    Ok(if opts.quick { study.quick() } else { study })
}

/// Renders shard `shard` of the study in `path` into the cache with the
/// renderer, skipping jobs already there; writes no report.
pub fn run_shard(
    path: &Path,
    opts: &StudyOptions,
    shard: Shard,
) -> Result<ShardOutcome, StudyError> {
    let mut backend = NyquistBackend::new();
    backend.threads = opts.threads;
    run_loaded_shard(&load(path, opts)?, opts, &backend, shard)
}

/// [`run_shard`] for a loaded study and any backend.
pub fn run_loaded_shard(
    study: &Study,
    opts: &StudyOptions,
    backend: &dyn RenderBackend,
    shard: Shard,
) -> Result<ShardOutcome, StudyError> {
    let cache_dir = cache_dir(study, opts);
    let cache = Cache::open(&cache_dir)?;
    let keyed = keyed_jobs(&plan(study), &backend.id());
    let planned: Vec<PlannedJob> = keyed
        .iter()
        .map(|k| PlannedJob {
            job: k.job.clone(),
            role: k.role,
            cost: k.cost,
        })
        .collect();
    let mine = shard_jobs(&planned, shard);
    let jobs: Vec<(usize, String)> = mine
        .iter()
        .map(|&i| {
            let key = keyed[i]
                .key
                .as_ref()
                .map(|k| k.key.clone())
                .unwrap_or_default();
            (i + 1, key)
        })
        .collect();
    let selected: Vec<KeyedJob> = mine.iter().map(|&i| keyed[i].clone()).collect();
    let set = render_keyed(selected, &cache, backend, opts.progress, opts.rerender)?;
    let (mut rendered, mut cached, mut failures) = (0, 0, Vec::new());
    for (job, r) in set.iter() {
        match &r.image {
            Ok(_) if r.cached => cached += 1,
            Ok(_) => rendered += 1,
            Err(e) => failures.push((job.describe(), e.clone())),
        }
    }
    Ok(ShardOutcome {
        shard,
        cache_dir,
        jobs,
        rendered,
        cached,
        failures,
    })
}

/// Builds the report of the study in `path` from the cache alone (renders
/// nothing). Fails with [`StudyError::Incomplete`], listing every job the
/// cache lacks, unless all are there.
pub fn run_report_only(path: &Path, opts: &StudyOptions) -> Result<StudyOutcome, StudyError> {
    let mut backend = NyquistBackend::new();
    backend.threads = opts.threads;
    report_from_cache(&load(path, opts)?, opts, &backend.id())
}

/// [`run_report_only`] for a loaded study and a backend id.
pub fn report_from_cache(
    study: &Study,
    opts: &StudyOptions,
    backend_id: &str,
) -> Result<StudyOutcome, StudyError> {
    let cache_dir = cache_dir(study, opts);
    let cache = Cache::open(&cache_dir)?;
    let plan = plan(study);
    let keyed = keyed_jobs(&plan, backend_id);
    let total = keyed.len();
    let mut set = RenderSet::default();
    let mut missing = Vec::new();
    for (i, k) in keyed.into_iter().enumerate() {
        let found = match &k.key {
            Ok(jk) => cache
                .load(&jk.key, &jk.canonical)
                .map(|(image, _)| (jk.key.clone(), image))
                .ok_or_else(|| jk.key.clone()),
            Err(e) => Err(format!("no key: {e}")),
        };
        match found {
            Ok((key, image)) => set.records.push((
                k.job,
                RenderRecord {
                    key,
                    image: Ok(image),
                    cached: true,
                },
            )),
            Err(what) => missing.push(format!("job {} ({what}): {}", i + 1, k.job.describe())),
        }
    }
    if !missing.is_empty() {
        return Err(StudyError::Incomplete {
            cache: cache_dir,
            total,
            missing,
        });
    }
    let ctx = ReportContext {
        backend: backend_id.to_string(),
        warnings: Vec::new(),
        threads: opts.threads,
    };
    finish(study, opts, &plan, set, &ctx)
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

fn make_bar(len: u64, progress: Progress) -> indicatif::ProgressBar {
    if progress == Progress::Never || !std::io::stderr().is_terminal() {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::new(len);
    if let Ok(style) = indicatif::ProgressStyle::with_template(
        "{spinner} {elapsed_precise} [{bar:30}] {percent:>3}% of the estimated work (eta {eta}) {wide_msg}",
    ) {
        bar.set_style(style.progress_chars("=> "));
    }
    bar.enable_steady_tick(std::time::Duration::from_millis(200));
    bar
}
