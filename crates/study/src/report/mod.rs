//! The report: `report/index.html` with everything beside it.
//!
//! The page is built in three steps: the runs are measured
//! ([`measure`]), the results become a plain serde model ([`model`]:
//! experiments, images, metrics, plots, findings, the table of contents)
//! and the model is rendered by a minijinja template
//! (`templates/report.html`) with the style sheet and script of
//! `assets/` — real files, embedded at build time and inlined, so that the
//! page works offline from the file system.
//!
//! Layout of the report folder:
//! - `index.html`: findings, a section per experiment (images, error maps,
//!   zoomed crops, the metric table over seeds, convergence and
//!   error-against-time plots), the timing table, sample patterns, the
//!   check against another renderer, an image-comparison view;
//! - `img/<key>.png`: every render and reference, tone mapped to sRGB;
//! - `img/<experiment>-err-<key>.png`: false-colour error maps
//!   ([`crate::colormap`]);
//! - `img/<experiment>-<crop>-<key>.png` and `…-strip.png`: crops,
//!   upscaled by an integer factor with nearest-neighbour, and all of them
//!   side by side;
//! - `plots/<experiment>-{rmse,relmse,time}.svg`: convergence (RMSE and
//!   relMSE without the worst 0.1 % of pixels) and RMSE-against-time plots; `plots/pattern-<sampler>-d<a>-<b>.svg`;
//! - `timing.md`: the timing table in Markdown; `results.json`: every
//!   configuration, seed, metric and time ([`results`]).

pub mod captions;
pub mod experiment;
pub mod format;
pub mod images;
pub mod measure;
pub mod model;
pub mod plots;
pub mod results;
pub mod sections;

use std::path::Path;

use crate::colormap::colour_bar_rgb8;
use crate::error::StudyError;
use crate::findings::findings;
use crate::metrics::{RELMSE_EPSILON, WORST_FRACTION};
use crate::plan::{ExperimentRun, Plan};
use crate::report::captions::paragraphs;
use crate::report::images::{Output, Rgb8, tonemap};
use crate::report::measure::ConfigResult;
use crate::report::model::{CompareMap, Machine, ReportModel, TocEntry};
use crate::runner::RenderSet;
use crate::spec::Study;

/// The page template.
const TEMPLATE: &str = include_str!("../../templates/report.html");
/// The style sheet, inlined into the page.
pub const CSS: &str = include_str!("../../assets/report.css");
/// The page's script (sortable tables, comparison view), inlined.
pub const JS: &str = include_str!("../../assets/report.js");

/// What the report contains, as data (the command line prints part of it).
#[derive(Clone, Debug)]
pub struct ReportSummary {
    /// Every configuration measured, by experiment.
    pub configs: Vec<ConfigResult>,
    /// The timing table in Markdown (empty without one).
    pub timing_markdown: String,
    /// The findings.
    pub findings: Vec<crate::findings::Finding>,
    /// Files written, relative to the report folder.
    pub files: Vec<String>,
}

/// What the report is made from besides the study and its renders.
#[derive(Clone, Debug, Default)]
pub struct ReportContext {
    /// The backend's id.
    pub backend: String,
    /// The backend's warnings.
    pub warnings: Vec<String>,
    /// Render threads (`None`: one per core).
    pub threads: Option<usize>,
}

fn machine(threads: Option<usize>) -> Machine {
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|t| {
            t.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split(':').nth(1))
                .map(|s| s.trim().to_string())
        })
        .unwrap_or_else(|| std::env::consts::ARCH.to_string());
    let hw = std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1);
    Machine {
        cpu,
        hardware_threads: hw,
        render_threads: match threads {
            Some(n) => format!("{n} render thread(s)"),
            None => format!("{hw} render threads (one per hardware thread)"),
        },
    }
}

/// Writes the report of a rendered study into `dir` (created if needed).
pub fn write_report(
    study: &Study,
    plan: &Plan,
    renders: &RenderSet,
    ctx: &ReportContext,
    dir: &Path,
) -> Result<ReportSummary, StudyError> {
    for sub in ["", "img", "plots"] {
        let d = dir.join(sub);
        std::fs::create_dir_all(&d).map_err(|e| StudyError::io(&d, e))?;
    }
    let mut out = Output::new(dir);
    // Generated content: tagged so backups (and scene digests) skip it.
    out.text(
        "CACHEDIR.TAG",
        "Signature: 8a477f597d28d172789f06886806bc55\n# nyquist study report (generated)\n",
    )?;
    // every experiment image and reference as PNG
    for r in &plan.runs {
        for job in [&r.reference, &r.job] {
            if let (Some(rec), Ok(img)) = (renders.get(job), renders.image(job)) {
                let rel = format!("img/{}.png", rec.key);
                if !out.has(&rel) {
                    let exposure = study
                        .spec
                        .scenes
                        .iter()
                        .find(|s| study.scene_path(s) == job.scene)
                        .map_or(0.0, |s| s.exposure);
                    out.png(&rel, &tonemap(&img.image, exposure))?;
                }
            }
        }
    }
    out.png(
        "img/colourbar.png",
        &Rgb8 {
            width: 128,
            height: 10,
            bytes: colour_bar_rgb8(128, 10),
        },
    )?;

    let machine = machine(ctx.threads);
    let mut compare = CompareMap::new();
    let mut sections = Vec::new();
    let mut configs = Vec::new();
    for e in &study.spec.experiments {
        let runs: Vec<&ExperimentRun> = plan.runs.iter().filter(|r| r.experiment == e.id).collect();
        let (s, c) = experiment::section(study, e, &runs, renders, &mut out, &mut compare)?;
        sections.push(s);
        configs.extend(c);
    }
    let timing_markdown = sections::timing_markdown(study, plan, renders);
    let timing = sections::timing_section(study, plan, renders, &machine.render_threads)?;
    if timing.is_some() {
        out.text("timing.md", &timing_markdown)?;
    }
    let patterns = sections::patterns_section(study, &mut out)?;
    let external = sections::external_section(study, plan, renders, &mut out)?;
    let found = findings(
        study,
        plan,
        renders,
        &configs,
        &sections::timing_rows(study, plan, renders),
    );

    let failures: Vec<String> = renders
        .iter()
        .filter_map(|(j, r)| {
            r.image
                .as_ref()
                .err()
                .map(|e| format!("{}: {e}", j.describe()))
        })
        .collect();
    let mut toc = vec![
        TocEntry {
            id: "findings".into(),
            title: "Findings".into(),
        },
        TocEntry {
            id: "metrics-def".into(),
            title: "How errors are measured".into(),
        },
    ];
    toc.extend(sections.iter().map(|s| TocEntry {
        id: s.anchor.clone(),
        title: s.title.clone(),
    }));
    for (present, id, title) in [
        (timing.is_some(), "timing", "Render times"),
        (patterns.is_some(), "patterns", "Sample patterns"),
        (
            external.is_some(),
            "external",
            "Check against another renderer",
        ),
        (true, "compare", "Compare two images"),
    ] {
        if present {
            toc.push(TocEntry {
                id: id.into(),
                title: title.into(),
            });
        }
    }
    let results = results::Results::new(
        study,
        &ctx.backend,
        &machine,
        &configs,
        &sections::timing_rows(study, plan, renders),
        &found,
    );
    out.text(
        "results.json",
        &serde_json::to_string_pretty(&results).expect("results serialise"),
    )?;

    let model = ReportModel {
        title: study.spec.study.title.clone(),
        study_file: study.path.display().to_string(),
        backend: ctx.backend.clone(),
        quick: study.quick,
        reductions: study.reductions.clone(),
        subset: study.subset.clone(),
        machine,
        intro: paragraphs(&study.spec.study.description),
        epsilon: RELMSE_EPSILON,
        worst_percent: WORST_FRACTION * 100.0,
        findings: found.clone(),
        experiments: sections,
        timing,
        patterns,
        external,
        // `</` must not appear inside the script element.
        compare_json: serde_json::to_string(&compare)
            .expect("serialisable")
            .replace("</", "<\\/"),
        failures,
        warnings: ctx.warnings.clone(),
        toc,
    };
    out.text("index.html", &render_page(&model)?)?;
    Ok(ReportSummary {
        configs,
        timing_markdown,
        findings: found,
        files: out.files,
    })
}

/// The page of a model.
pub fn render_page(model: &ReportModel) -> Result<String, StudyError> {
    let mut env = minijinja::Environment::new();
    env.set_undefined_behavior(minijinja::UndefinedBehavior::Strict);
    let err = |e: minijinja::Error| StudyError::Invalid {
        path: "templates/report.html".into(),
        message: format!("{e:#}"),
    };
    env.add_template("report.html", TEMPLATE).map_err(err)?;
    env.get_template("report.html")
        .and_then(|t| {
            t.render(
                minijinja::context! { m => minijinja::value::Serde(model), css => CSS, js => JS },
            )
        })
        .map_err(err)
}
