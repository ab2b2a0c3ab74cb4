//! The report as plain data: what the template (`templates/report.html`)
//! shows. Every number in it is formatted here or computed by
//! [`crate::report::measure`] and [`crate::findings`]; the template only
//! lays it out.

use std::collections::BTreeMap;

use serde::Serialize;

use crate::findings::Finding;

/// The whole page.
#[derive(Clone, Debug, Serialize)]
pub struct ReportModel {
    /// Page title.
    pub title: String,
    /// The study file.
    pub study_file: String,
    /// The backend id.
    pub backend: String,
    /// True for a `--quick` run.
    pub quick: bool,
    /// What `--quick` changed, one sentence each.
    pub reductions: Vec<String>,
    /// The experiments of an `--experiment` run (empty: the whole study).
    pub subset: Vec<String>,
    /// Where and how the renders ran.
    pub machine: Machine,
    /// Introduction paragraphs.
    pub intro: Vec<String>,
    /// ε of the relative MSE.
    pub epsilon: f64,
    /// The worst fraction of pixels whose share is shown, in per cent (0.1).
    pub worst_percent: f64,
    /// The findings, computed from this run.
    pub findings: Vec<Finding>,
    /// One section per experiment.
    pub experiments: Vec<ExperimentSection>,
    /// The timing table.
    pub timing: Option<TimingSection>,
    /// Sample-pattern plots.
    pub patterns: Option<PatternSection>,
    /// Checks against another renderer.
    pub external: Option<ExternalSection>,
    /// Images of the comparison view, by scene, as JSON for the script.
    pub compare_json: String,
    /// Renders that failed.
    pub failures: Vec<String>,
    /// What the scene reader and renderer warned about.
    pub warnings: Vec<String>,
    /// The table of contents: (anchor, title).
    pub toc: Vec<TocEntry>,
}

/// One entry of the table of contents.
#[derive(Clone, Debug, Serialize)]
pub struct TocEntry {
    /// Anchor id.
    pub id: String,
    /// Title.
    pub title: String,
}

/// Machine and threads of the renders.
#[derive(Clone, Debug, Serialize)]
pub struct Machine {
    /// CPU model (from /proc/cpuinfo where there is one).
    pub cpu: String,
    /// Hardware threads.
    pub hardware_threads: usize,
    /// Render threads (per render).
    pub render_threads: String,
}

/// One image with its caption.
#[derive(Clone, Debug, Default, Serialize)]
pub struct Figure {
    /// Bold label.
    pub label: String,
    /// Image file, relative to the report (empty if it failed).
    pub src: String,
    /// On-page width in pixels (0: natural).
    pub width: u32,
    /// Lines under the label.
    pub lines: Vec<String>,
    /// The scene, for the comparison buttons (empty: no buttons).
    pub scene: String,
    /// Why there is no image.
    pub failed: Option<String>,
}

/// A crop of every image side by side.
#[derive(Clone, Debug, Serialize)]
pub struct CropSection {
    /// The crop's name.
    pub name: String,
    /// Its caption.
    pub caption: String,
    /// The strip of all crops.
    pub strip: String,
    /// Each crop.
    pub figures: Vec<Figure>,
}

/// A table: headers and rows of cells.
#[derive(Clone, Debug, Default, Serialize)]
pub struct Table {
    /// Column headers with an explanation (tooltip).
    pub headers: Vec<(String, String)>,
    /// Rows.
    pub rows: Vec<Vec<Cell>>,
}

/// One table cell.
#[derive(Clone, Debug, Default, Serialize)]
pub struct Cell {
    /// Shown text.
    pub text: String,
    /// Sort key (numeric cells).
    pub sort: Option<f64>,
    /// Tooltip.
    pub title: String,
    /// Emphasised (best of its group, significantly).
    pub best: bool,
}

impl Cell {
    /// A text cell.
    pub fn text(t: impl Into<String>) -> Cell {
        Cell {
            text: t.into(),
            ..Cell::default()
        }
    }

    /// A number cell sorted by `v`.
    pub fn num(t: impl Into<String>, v: Option<f64>) -> Cell {
        Cell {
            text: t.into(),
            sort: v,
            ..Cell::default()
        }
    }
}

/// A plot file with its description.
#[derive(Clone, Debug, Serialize)]
pub struct PlotRef {
    /// SVG file, relative to the report.
    pub src: String,
    /// Alternative text.
    pub alt: String,
}

/// One experiment.
#[derive(Clone, Debug, Serialize)]
pub struct ExperimentSection {
    /// Anchor id (`exp-<id>`).
    pub anchor: String,
    /// Title (filled template).
    pub title: String,
    /// Caption paragraphs (filled template).
    pub caption: Vec<String>,
    /// What was rendered, from the configuration: scene, resolution, spp,
    /// light samples, reference, seeds.
    pub settings: String,
    /// The reference(s) and the first seed's image of each configuration.
    pub figures: Vec<Figure>,
    /// Error maps of the same images.
    pub error_maps: Vec<Figure>,
    /// The error maps' scale (the 99th percentile of their per-pixel errors).
    pub error_scale: String,
    /// Crops.
    pub crops: Vec<CropSection>,
    /// Metrics per configuration.
    pub table: Table,
    /// Convergence and error-against-time plots (experiments with at least
    /// four spp levels per line).
    pub plots: Vec<PlotRef>,
    /// Why there are no plots.
    pub plots_note: String,
    /// Error spectra, one plot per spp level (experiments comparing at
    /// least two configurations at a level).
    pub spectra: Vec<PlotRef>,
}

/// The timing table.
#[derive(Clone, Debug, Serialize)]
pub struct TimingSection {
    /// Caption paragraphs.
    pub caption: Vec<String>,
    /// What was rendered.
    pub settings: String,
    /// Rows = samplers, columns = spp.
    pub table: Table,
}

/// Sample-pattern plots.
#[derive(Clone, Debug, Serialize)]
pub struct PatternSection {
    /// Caption paragraphs.
    pub caption: Vec<String>,
    /// What is drawn.
    pub settings: String,
    /// The plots (or failures as figures without image).
    pub figures: Vec<Figure>,
}

/// Checks against another renderer.
#[derive(Clone, Debug, Serialize)]
pub struct ExternalSection {
    /// Means and errors per scene.
    pub table: Table,
    /// Both images of each scene.
    pub figures: Vec<Figure>,
}

/// Entry of the comparison view.
#[derive(Clone, Debug, Serialize)]
pub struct CompareImage {
    /// Label.
    pub label: String,
    /// Image file.
    pub src: String,
}

/// Images of the comparison view, by scene.
pub type CompareMap = BTreeMap<String, Vec<CompareImage>>;
