//! `nyquist study`: run a study file (sampler × spp × filter grids against
//! cached references) and write its HTML report.

use std::path::PathBuf;

use nyquist_study::{Progress, StudyOptions, run_study};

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
    };
    let outcome = run_study(&a.study, &opts).map_err(|e| e.to_string())?;
    crate::print_stdout(&outcome.summary_text());
    if !outcome.failures.is_empty() {
        return Err(format!(
            "{} render(s) failed (see above)",
            outcome.failures.len()
        ));
    }
    Ok(())
}
