//! `nyquist study`: run a study file (sampler × spp × filter grids against
//! cached references) and write its HTML report; or list its jobs
//! (`--plan`), render one shard of them (`--shard I/N`) or build the report
//! from the cache alone (`--report-only`), for a cluster.

use std::path::PathBuf;

use nyquist_study::listing::plan_listing;
use nyquist_study::{
    NyquistBackend, Progress, RenderBackend, Shard, StudyOptions, run_report_only, run_shard,
    run_study,
};

/// Output format of `--plan`.
#[derive(clap::ValueEnum, Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum PlanFormat {
    /// A plain-text table with a summary line.
    #[default]
    Table,
    /// JSON (schema nyquist-study-plan/1).
    Json,
}

/// Arguments of `nyquist study`.
#[derive(clap::Args, Debug)]
pub struct StudyArgs {
    /// The study file (TOML), e.g. studies/seed.toml.
    pub study: PathBuf,
    /// Run the file's reduced version (about a minute) for a first look.
    #[arg(long)]
    pub quick: bool,
    /// Output folder (default out/<study name>); the report is <output>/report/index.html.
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// Cache folder for finished renders (default <output>/cache).
    #[arg(long)]
    pub cache: Option<PathBuf>,
    /// Render threads (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Render everything again, ignoring the cache (e.g. after changing the renderer).
    #[arg(long)]
    pub rerender: bool,
    /// No progress bar.
    #[arg(short, long)]
    pub quiet: bool,
    /// List the study's render jobs (index, cache key, role, scene, sampler, spp, seed,
    /// estimated cost) and exit; with --shard, only that shard's jobs and the split's balance.
    #[arg(long, conflicts_with = "report_only")]
    pub plan: bool,
    /// Format of --plan.
    #[arg(long, value_enum, default_value_t = PlanFormat::Table, requires = "plan")]
    pub format: PlanFormat,
    /// Render only shard I of N (1 ≤ I ≤ N) into the cache and write no report; the split
    /// depends only on the study file and N (e.g. Slurm: $SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT).
    #[arg(long, value_name = "I/N", value_parser = parse_shard, conflicts_with = "report_only")]
    pub shard: Option<Shard>,
    /// Build the report from the cache alone; lists the missing jobs and fails if any is missing.
    #[arg(long, conflicts_with = "rerender")]
    pub report_only: bool,
    /// Only these experiments (ids, comma-separated or repeated), without the timing table and
    /// pattern plots; renders go to the same cache as the whole study's.
    #[arg(long, value_name = "ID", value_delimiter = ',')]
    pub experiment: Vec<String>,
}

fn parse_shard(s: &str) -> Result<Shard, String> {
    s.parse()
}

/// Runs `nyquist study`.
pub fn run(a: StudyArgs) -> Result<(), String> {
    if a.threads == Some(0) {
        return Err("--threads must be at least 1".into());
    }
    let opts = StudyOptions {
        quick: a.quick,
        output_dir: a.output,
        cache_dir: a.cache,
        progress: if a.quiet {
            Progress::Never
        } else {
            Progress::Auto
        },
        threads: a.threads,
        rerender: a.rerender,
        experiments: a.experiment,
    };
    if a.plan {
        let study = nyquist_study::runner::load(&a.study, &opts).map_err(|e| e.to_string())?;
        // Measured seconds come from the cache if it exists; --plan creates nothing.
        let dir = nyquist_study::runner::cache_dir(&study, &opts);
        let cache = dir
            .join("CACHEDIR.TAG")
            .is_file()
            .then(|| nyquist_study::cache::Cache::open(&dir).ok())
            .flatten();
        let listing = plan_listing(&study, &NyquistBackend::new().id(), a.shard, cache.as_ref());
        crate::print_stdout(&match a.format {
            PlanFormat::Table => listing.to_table(),
            PlanFormat::Json => listing.to_json() + "\n",
        });
        return Ok(());
    }
    if let Some(shard) = a.shard {
        let outcome = run_shard(&a.study, &opts, shard).map_err(|e| e.to_string())?;
        crate::print_stdout(&outcome.summary_text());
        if !outcome.failures.is_empty() {
            return Err(format!(
                "shard {shard}: {} render(s) failed (see above)",
                outcome.failures.len()
            ));
        }
        return Ok(());
    }
    let outcome = if a.report_only {
        run_report_only(&a.study, &opts)
    } else {
        run_study(&a.study, &opts)
    }
    .map_err(|e| e.to_string())?;
    crate::print_stdout(&outcome.summary_text());
    if !outcome.failures.is_empty() {
        return Err(format!(
            "{} render(s) failed (see above)",
            outcome.failures.len()
        ));
    }
    Ok(())
}
