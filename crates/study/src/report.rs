//! The report: `report/index.html` with everything beside it.
//!
//! Layout of the report folder:
//! - `index.html`: one self-contained page (inline CSS and JavaScript, no
//!   network, works from the file system): introduction, a section per
//!   experiment (images, error maps, zoomed crops, sortable metric table),
//!   per-scene convergence plots, the timing table, the sample patterns and an
//!   image-comparison view (slider or flip between two renders, zoom with
//!   pixelated upscaling);
//! - `img/<key>.png`: every render and reference, tone mapped to sRGB;
//! - `img/<experiment>-err-<key>.png`: false-colour error maps
//!   ([`crate::colormap`]);
//! - `img/<experiment>-<crop>-<key|ref>.png` and `…-strip.png`: crops,
//!   upscaled by an integer factor with nearest-neighbour, and all of them
//!   side by side;
//! - `plots/<scene>-rmse.svg`, `plots/<scene>-relmse.svg`: convergence;
//!   `plots/pattern-<sampler>-d<a>-<b>.svg`: sample patterns;
//! - `timing.md`: the timing table in Markdown; `results.json`: all metrics.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use serde::Serialize;

use crate::backend::{PatternRequest, RenderBackend};
use crate::colormap::{colour_bar_rgb8, error_map_rgb8, quantile};
use crate::error::StudyError;
use crate::image_io::{tonemap, upscale_nearest, write_png};
use crate::job::{RenderJob, RenderedImage};
use crate::metrics::{
    ErrorMetrics, PixelRect, RELMSE_EPSILON, crop_rect, error_metrics, pixel_errors,
};
use crate::plan::{ExperimentRun, Plan};
use crate::plots::{Series, convergence_svg, escape, scatter_svg};
use crate::runner::RenderSet;
use crate::spec::{ExperimentSpec, SceneSpec, Study};

/// Metrics of one crop of one image.
#[derive(Clone, Debug, Serialize)]
pub struct CropMetrics {
    /// The crop's name.
    pub crop: String,
    /// RMSE in the crop.
    pub rmse: f64,
    /// Relative MSE in the crop.
    pub rel_mse: f64,
}

/// One row of an experiment's table.
#[derive(Clone, Debug, Serialize)]
pub struct MetricRow {
    /// Sampler label.
    pub sampler: String,
    /// Filter label (`None`: the scene's).
    pub filter: Option<String>,
    /// Samples per pixel.
    pub spp: u32,
    /// Light samples (`None`: the scene's).
    pub light_samples: Option<u32>,
    /// Seed.
    pub seed: u64,
    /// The render's cache key (and image file stem).
    pub key: String,
    /// Whole-image metrics (`None` if the render or its reference failed).
    pub rmse: Option<f64>,
    /// Whole-image relative MSE.
    pub rel_mse: Option<f64>,
    /// Per-crop metrics.
    pub crops: Vec<CropMetrics>,
    /// Render seconds.
    pub seconds: Option<f64>,
    /// Why there is no image or no metric.
    pub error: Option<String>,
}

/// The table of one experiment.
#[derive(Clone, Debug, Serialize)]
pub struct ExperimentTable {
    /// The experiment's id.
    pub id: String,
    /// Its rows, in study order.
    pub rows: Vec<MetricRow>,
}

/// One cell row of the timing table.
#[derive(Clone, Debug, Serialize)]
pub struct TimingRow {
    /// Sampler label.
    pub sampler: String,
    /// Seconds per spp column (`None`: failed).
    pub seconds: Vec<Option<f64>>,
}

/// The timing table.
#[derive(Clone, Debug, Serialize)]
pub struct TimingTable {
    /// The scene's id.
    pub scene: String,
    /// Resolution of the timed renders.
    pub resolution: Option<[u32; 2]>,
    /// Column headers.
    pub spp: Vec<u32>,
    /// Rows.
    pub rows: Vec<TimingRow>,
}

impl TimingTable {
    /// The table in Markdown: rows = samplers, columns = spp, cells = seconds.
    pub fn markdown(&self) -> String {
        let res = self
            .resolution
            .map(|[w, h]| format!("{w}x{h}"))
            .unwrap_or_else(|| self.scene.clone());
        let mut s = format!("| {res} |");
        for spp in &self.spp {
            let _ = write!(s, " {spp} spp |");
        }
        s.push_str("\n|---|");
        for _ in &self.spp {
            s.push_str("---:|");
        }
        s.push('\n');
        for r in &self.rows {
            let _ = write!(s, "| {} |", r.sampler);
            for c in &r.seconds {
                match c {
                    Some(t) => {
                        let _ = write!(s, " {t:.2} |");
                    }
                    None => s.push_str(" — |"),
                }
            }
            s.push('\n');
        }
        s
    }
}

/// What the report contains, as data (the CLI may print it).
#[derive(Clone, Debug, Serialize)]
pub struct ReportSummary {
    /// One table per experiment.
    pub experiments: Vec<ExperimentTable>,
    /// The timing table, if the study has one.
    pub timing: Option<TimingTable>,
    /// Files written, relative to the report folder.
    pub files: Vec<String>,
}

struct Writer {
    dir: PathBuf,
    files: Vec<String>,
}

impl Writer {
    fn png(&mut self, rel: &str, w: u32, h: u32, rgb8: &[u8]) -> Result<(), StudyError> {
        write_png(&self.dir.join(rel), w, h, rgb8)?;
        self.files.push(rel.to_string());
        Ok(())
    }

    fn text(&mut self, rel: &str, text: &str) -> Result<(), StudyError> {
        let p = self.dir.join(rel);
        std::fs::write(&p, text).map_err(|e| StudyError::io(&p, e))?;
        self.files.push(rel.to_string());
        Ok(())
    }
}

fn scene_of<'a>(study: &'a Study, job: &RenderJob) -> Option<&'a SceneSpec> {
    study
        .spec
        .scenes
        .iter()
        .find(|s| study.scene_path(s) == job.scene)
}

fn image_of<'a>(
    renders: &'a RenderSet,
    job: &RenderJob,
) -> Result<(&'a str, &'a RenderedImage), String> {
    match renders.get(job) {
        None => Err("not rendered".into()),
        Some(r) => r
            .image
            .as_ref()
            .map(|i| (r.key.as_str(), i))
            .map_err(Clone::clone),
    }
}

/// Crop of 8-bit RGB.
fn crop_rgb8(w: u32, rgb8: &[u8], r: PixelRect) -> Vec<u8> {
    let mut out = Vec::with_capacity((r.width() * r.height() * 3) as usize);
    for y in r.y0..r.y1 {
        let i = ((y * w + r.x0) * 3) as usize;
        out.extend_from_slice(&rgb8[i..i + (r.width() * 3) as usize]);
    }
    out
}

/// Places images of equal height side by side with `gap` white pixels.
fn strip(images: &[(u32, u32, Vec<u8>)], gap: u32) -> (u32, u32, Vec<u8>) {
    let h = images.iter().map(|i| i.1).max().unwrap_or(1);
    let w = images.iter().map(|i| i.0).sum::<u32>() + gap * images.len().saturating_sub(1) as u32;
    let mut out = vec![255u8; (w * h * 3) as usize];
    let mut x0 = 0;
    for (iw, ih, px) in images {
        for y in 0..*ih {
            let src = (y * iw * 3) as usize;
            let dst = ((y * w + x0) * 3) as usize;
            out[dst..dst + (iw * 3) as usize].copy_from_slice(&px[src..src + (iw * 3) as usize]);
        }
        x0 += iw + gap;
    }
    (w.max(1), h, out)
}

/// The integer zoom that makes a crop about 360 pixels wide (1 to 16).
fn zoom_factor(rect: PixelRect) -> u32 {
    (360 / rect.width().max(1)).clamp(1, 16)
}

/// On-page width of an image: small images are shown enlarged by an
/// integer factor (pixelated) so that they are at least about 240 pixels wide.
fn display_width(width: u32) -> u32 {
    width * (240 / width.max(1)).max(1)
}

fn fmt_opt(v: Option<f64>, digits: usize) -> String {
    match v {
        Some(x) if x.abs() < 1e-3 && x != 0.0 => format!("{x:.3e}"),
        Some(x) => format!("{x:.digits$}"),
        None => "—".into(),
    }
}

fn paragraphs(text: &str) -> String {
    text.split("\n\n")
        .map(str::trim)
        .filter(|p| !p.is_empty())
        .map(|p| format!("<p>{}</p>\n", escape(p)))
        .collect()
}

/// Entry of the comparison view.
#[derive(Serialize)]
struct CompareImage {
    label: String,
    src: String,
}

struct ExperimentOutput {
    table: ExperimentTable,
    html: String,
}

fn first_seed_runs<'a>(e: &ExperimentSpec, runs: &[&'a ExperimentRun]) -> Vec<&'a ExperimentRun> {
    let first = e.seeds.first().copied().unwrap_or(0);
    runs.iter().copied().filter(|r| r.seed == first).collect()
}

fn experiment_section(
    study: &Study,
    e: &ExperimentSpec,
    runs: &[&ExperimentRun],
    renders: &RenderSet,
    w: &mut Writer,
    compare: &mut BTreeMap<String, Vec<CompareImage>>,
) -> Result<ExperimentOutput, StudyError> {
    let Some(scene) = study.scene(&e.scene) else {
        return Err(StudyError::Invalid {
            path: study.path.clone(),
            message: format!(
                "experiment \"{}\": scene = \"{}\" is not a [[scene]] id",
                e.id, e.scene
            ),
        });
    };
    let crops: Vec<(&String, &crate::spec::CropSpec)> = if e.crops.is_empty() {
        scene.crops.iter().collect()
    } else {
        e.crops
            .iter()
            .filter_map(|c| scene.crops.get_key_value(c))
            .collect()
    };
    // metrics
    let mut rows = Vec::new();
    for r in runs {
        let mut row = MetricRow {
            sampler: r.sampler.clone(),
            filter: r.filter.clone(),
            spp: r.spp,
            light_samples: r.light_samples,
            seed: r.seed,
            key: renders
                .get(&r.job)
                .map(|x| x.key.clone())
                .unwrap_or_default(),
            rmse: None,
            rel_mse: None,
            crops: Vec::new(),
            seconds: None,
            error: None,
        };
        match (image_of(renders, &r.job), image_of(renders, &r.reference)) {
            (Ok((_, img)), Ok((_, reference))) => {
                row.seconds = Some(img.seconds);
                match error_metrics(img, reference, PixelRect::full(img.width, img.height)) {
                    Ok(m) => {
                        row.rmse = Some(m.rmse);
                        row.rel_mse = Some(m.rel_mse);
                        for (name, c) in &crops {
                            let rect = crop_rect(c.window, img.width, img.height);
                            let m: ErrorMetrics = error_metrics(img, reference, rect)?;
                            row.crops.push(CropMetrics {
                                crop: (*name).clone(),
                                rmse: m.rmse,
                                rel_mse: m.rel_mse,
                            });
                        }
                    }
                    Err(err) => row.error = Some(err.to_string()),
                }
            }
            (Ok((_, img)), Err(err)) => {
                row.seconds = Some(img.seconds);
                row.error = Some(format!("reference: {err}"));
            }
            (Err(err), _) => row.error = Some(err),
        }
        rows.push(row);
    }

    let shown = first_seed_runs(e, runs);
    let mut html = String::new();
    let _ = writeln!(html, "<section id=\"exp-{}\">", escape(&e.id));
    let _ = writeln!(html, "<h2>{}</h2>", escape(&e.title));
    html.push_str(&paragraphs(&e.caption));
    // images: the reference(s), then each run of the first seed
    let mut references: Vec<&RenderJob> = Vec::new();
    for r in &shown {
        if !references.contains(&&r.reference) {
            references.push(&r.reference);
        }
    }
    html.push_str("<div class=\"grid\">\n");
    for reference in &references {
        let label = format!(
            "reference: {} {} spp{}",
            scene.reference.sampler,
            reference.spp,
            reference
                .filter
                .as_ref()
                .map(|f| format!(", {}", f.name))
                .unwrap_or_default()
        );
        html.push_str(&figure(
            renders, reference, &label, "", None, compare, &scene.id,
        ));
    }
    for r in &shown {
        let row = rows.iter().find(|x| {
            x.sampler == r.sampler
                && x.spp == r.spp
                && x.filter == r.filter
                && x.light_samples == r.light_samples
                && x.seed == r.seed
        });
        let metrics = row.and_then(|x| x.rmse.zip(x.rel_mse));
        let note = e.notes.get(&r.sampler).map(String::as_str).unwrap_or("");
        html.push_str(&figure(
            renders,
            &r.job,
            &r.label(),
            note,
            metrics,
            compare,
            &scene.id,
        ));
    }
    html.push_str("</div>\n");

    // error maps, one scale for the experiment
    let mut errs: Vec<(&ExperimentRun, String, u32, u32, Vec<f32>)> = Vec::new();
    for r in &shown {
        if let (Ok((key, img)), Ok((_, reference))) =
            (image_of(renders, &r.job), image_of(renders, &r.reference))
            && let Ok(pe) = pixel_errors(img, reference)
        {
            errs.push((r, key.to_string(), img.width, img.height, pe));
        }
    }
    if !errs.is_empty() {
        let all: Vec<f32> = errs.iter().flat_map(|x| x.4.iter().copied()).collect();
        let scale = quantile(&all, 0.99).max(1e-6);
        let _ = writeln!(
            html,
            "<h3>Error maps</h3>\n<p class=\"note\">Per-pixel RMS error over R, G, B against the reference; colour scale <img class=\"bar\" src=\"img/colourbar.png\" alt=\"colour bar\"> from 0 (black) to {scale:.4} (pale yellow, the 99th percentile of this experiment's per-pixel errors) and above.</p>"
        );
        html.push_str("<div class=\"grid\">\n");
        for (r, key, iw, ih, pe) in &errs {
            let rel = format!("img/{}-err-{key}.png", e.id);
            w.png(&rel, *iw, *ih, &error_map_rgb8(pe, scale))?;
            let _ = writeln!(
                html,
                "<figure><img class=\"px\" src=\"{rel}\" alt=\"error map\" width=\"{}\"><figcaption>{}</figcaption></figure>",
                display_width(*iw),
                escape(&r.label())
            );
            compare
                .entry(scene.id.clone())
                .or_default()
                .push(CompareImage {
                    label: format!("{}: error map {}", e.id, r.label()),
                    src: rel,
                });
        }
        html.push_str("</div>\n");
    }

    // crops side by side
    for (name, c) in &crops {
        let mut tiles: Vec<(u32, u32, Vec<u8>)> = Vec::new();
        let mut labels: Vec<String> = Vec::new();
        let mut figures = String::new();
        let mut entries: Vec<(String, &RenderJob)> = references
            .iter()
            .map(|r| ("reference".to_string(), *r))
            .collect();
        entries.extend(shown.iter().map(|r| {
            // the crop's own error under the label
            let m = rows
                .iter()
                .find(|x| x.key == renders.get(&r.job).map(|k| k.key.as_str()).unwrap_or(""))
                .and_then(|x| x.crops.iter().find(|m| &m.crop == *name))
                .map(|m| {
                    format!(
                        " — RMSE {:.4}, relMSE {}",
                        m.rmse,
                        fmt_opt(Some(m.rel_mse), 4)
                    )
                })
                .unwrap_or_default();
            (format!("{}{m}", r.label()), &r.job)
        }));
        for (label, job) in entries {
            let Ok((key, img)) = image_of(renders, job) else {
                continue;
            };
            let rect = crop_rect(c.window, img.width, img.height);
            let f = zoom_factor(rect);
            let rgb = tonemap(&img.pixels, scene.exposure);
            let (cw, ch, big) = upscale_nearest(
                rect.width(),
                rect.height(),
                &crop_rgb8(img.width, &rgb, rect),
                f,
            );
            let rel = format!("img/{}-{name}-{key}.png", e.id);
            w.png(&rel, cw, ch, &big)?;
            let _ = writeln!(
                figures,
                "<figure><img class=\"px\" src=\"{rel}\" alt=\"crop\"><figcaption>{}</figcaption></figure>",
                escape(&label)
            );
            tiles.push((cw, ch, big));
            labels.push(label);
        }
        if tiles.is_empty() {
            continue;
        }
        let (sw, sh, s) = strip(&tiles, 4);
        let rel = format!("img/{}-{name}-strip.png", e.id);
        w.png(&rel, sw, sh, &s)?;
        let _ = writeln!(
            html,
            "<h3>Crop “{}”</h3>\n<p class=\"note\">{} Nearest-neighbour zoom; all crops side by side: <a href=\"{rel}\">{rel}</a>.</p>\n<div class=\"row\">\n{figures}</div>",
            escape(name),
            escape(&c.caption)
        );
    }

    // table
    html.push_str(&metric_table(
        &rows,
        &crops.iter().map(|c| c.0.clone()).collect::<Vec<_>>(),
    ));
    html.push_str("</section>\n");
    Ok(ExperimentOutput {
        table: ExperimentTable {
            id: e.id.clone(),
            rows,
        },
        html,
    })
}

fn figure(
    renders: &RenderSet,
    job: &RenderJob,
    label: &str,
    note: &str,
    metrics: Option<(f64, f64)>,
    compare: &mut BTreeMap<String, Vec<CompareImage>>,
    scene: &str,
) -> String {
    match image_of(renders, job) {
        Ok((key, img)) => {
            let src = format!("img/{key}.png");
            let list = compare.entry(scene.to_string()).or_default();
            if !list.iter().any(|c| c.src == src) {
                list.push(CompareImage {
                    label: label.to_string(),
                    src: src.clone(),
                });
            }
            let m = metrics
                .map(|(a, b)| format!("<br>RMSE {a:.4}, relMSE {}", fmt_opt(Some(b), 4)))
                .unwrap_or_default();
            let note = if note.is_empty() {
                String::new()
            } else {
                format!("<br><span class=\"note\">{}</span>", escape(note))
            };
            format!(
                "<figure><img class=\"px\" src=\"{src}\" alt=\"{}\" width=\"{}\"><figcaption><b>{}</b>{m}<br>{:.3} s {note}<br><button onclick=\"cmpPick('{}','{src}',0)\">A</button><button onclick=\"cmpPick('{}','{src}',1)\">B</button></figcaption></figure>\n",
                escape(label),
                display_width(img.width),
                escape(label),
                img.seconds,
                escape(scene),
                escape(scene)
            )
        }
        Err(e) => format!(
            "<figure class=\"failed\"><figcaption><b>{}</b><br>not available: {}</figcaption></figure>\n",
            escape(label),
            escape(&e)
        ),
    }
}

fn metric_table(rows: &[MetricRow], crops: &[String]) -> String {
    let mut s = String::from(
        "<table class=\"sortable\"><thead><tr><th>sampler</th><th>filter</th><th>spp</th><th>light samples</th><th>seed</th><th>RMSE</th><th>relMSE</th>",
    );
    for c in crops {
        let _ = write!(s, "<th>RMSE {0}</th><th>relMSE {0}</th>", escape(c));
    }
    s.push_str("<th>seconds</th><th>note</th></tr></thead><tbody>\n");
    for r in rows {
        let num = |v: Option<f64>, d: usize| {
            format!(
                "<td data-v=\"{}\">{}</td>",
                v.map(|x| x.to_string()).unwrap_or_default(),
                fmt_opt(v, d)
            )
        };
        let _ = write!(
            s,
            "<tr><td>{}</td><td>{}</td><td data-v=\"{}\">{}</td><td data-v=\"{}\">{}</td><td data-v=\"{}\">{}</td>{}{}",
            escape(&r.sampler),
            escape(r.filter.as_deref().unwrap_or("scene")),
            r.spp,
            r.spp,
            r.light_samples.unwrap_or(0),
            r.light_samples
                .map(|n| n.to_string())
                .unwrap_or_else(|| "scene".into()),
            r.seed,
            r.seed,
            num(r.rmse, 5),
            num(r.rel_mse, 5)
        );
        for c in crops {
            let m = r.crops.iter().find(|m| &m.crop == c);
            s.push_str(&num(m.map(|m| m.rmse), 5));
            s.push_str(&num(m.map(|m| m.rel_mse), 5));
        }
        s.push_str(&num(r.seconds, 3));
        let _ = writeln!(
            s,
            "<td>{}</td></tr>",
            escape(r.error.as_deref().unwrap_or(""))
        );
    }
    s.push_str("</tbody></table>\n");
    s
}

/// Series label → spp → render key → (RMSE, relMSE); keyed by render so an
/// image shared by two experiments counts once.
type SeriesMap = BTreeMap<String, BTreeMap<u32, BTreeMap<String, (f64, f64)>>>;

/// Per-scene convergence plots; returns the HTML.
fn convergence_section(
    study: &Study,
    tables: &[ExperimentTable],
    w: &mut Writer,
) -> Result<String, StudyError> {
    let mut html = String::from(
        "<section id=\"convergence\"><h2>Convergence</h2>\n<p>Error against samples per pixel on log-log axes, one line per sampler configuration (and filter or light-sample count where they vary), averaged over seeds and over every experiment of the scene that rendered the same image; the legend gives the least-squares slope of log error against log spp (−0.5 is the Monte Carlo rate for RMSE, −1 for MSE-like measures).</p>\n",
    );
    for scene in &study.spec.scenes {
        // series key -> spp -> (key -> (rmse, relmse)) so shared renders count once
        let mut series: SeriesMap = BTreeMap::new();
        for (e, t) in study.spec.experiments.iter().zip(tables) {
            if e.scene != scene.id {
                continue;
            }
            for r in &t.rows {
                let (Some(a), Some(b)) = (r.rmse, r.rel_mse) else {
                    continue;
                };
                let mut label = r.sampler.clone();
                if let Some(f) = &r.filter {
                    label.push_str(&format!(", {f}"));
                }
                if let Some(n) = r.light_samples {
                    label.push_str(&format!(", {n} light"));
                }
                series
                    .entry(label)
                    .or_default()
                    .entry(r.spp)
                    .or_default()
                    .insert(r.key.clone(), (a, b));
            }
        }
        if series.is_empty() {
            continue;
        }
        let make = |pick: fn(&(f64, f64)) -> f64| -> Vec<Series> {
            series
                .iter()
                .map(|(label, by_spp)| Series {
                    label: label.clone(),
                    points: by_spp
                        .iter()
                        .map(|(&spp, m)| {
                            (
                                spp as f64,
                                m.values().map(pick).sum::<f64>() / m.len() as f64,
                            )
                        })
                        .collect(),
                })
                .collect()
        };
        let rmse = convergence_svg(
            &format!("{}: RMSE", scene.id),
            "samples per pixel",
            "RMSE",
            &make(|m| m.0),
        );
        let rel = convergence_svg(
            &format!("{}: relative MSE", scene.id),
            "samples per pixel",
            "relative MSE",
            &make(|m| m.1),
        );
        let a = format!("plots/{}-rmse.svg", scene.id);
        let b = format!("plots/{}-relmse.svg", scene.id);
        w.text(&a, &rmse)?;
        w.text(&b, &rel)?;
        let _ = writeln!(
            html,
            "<h3>{}</h3><div class=\"row\"><img src=\"{a}\" alt=\"RMSE convergence\"><img src=\"{b}\" alt=\"relMSE convergence\"></div>",
            escape(&scene.id)
        );
    }
    html.push_str("</section>\n");
    Ok(html)
}

fn timing_table(study: &Study, plan: &Plan, renders: &RenderSet) -> Option<TimingTable> {
    let t = study.spec.timing.as_ref()?;
    let resolution = plan.timing.first().and_then(|r| r.job.resolution);
    let rows = t
        .samplers
        .iter()
        .map(|label| TimingRow {
            sampler: label.clone(),
            seconds: t
                .spp
                .iter()
                .map(|&spp| {
                    plan.timing
                        .iter()
                        .find(|r| &r.sampler == label && r.spp == spp)
                        .and_then(|r| image_of(renders, &r.job).ok())
                        .map(|(_, img)| img.seconds)
                })
                .collect(),
        })
        .collect();
    Some(TimingTable {
        scene: t.scene.clone(),
        resolution,
        spp: t.spp.clone(),
        rows,
    })
}

fn timing_html(study: &Study, t: &TimingTable) -> String {
    let caption = study
        .spec
        .timing
        .as_ref()
        .map(|t| t.caption.as_str())
        .unwrap_or("");
    let threads = std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1);
    let mut s = format!(
        "<section id=\"timing\"><h2>Render times</h2>\n{}<p class=\"note\">Seconds of wall-clock render time (scene loading excluded where the backend can separate it) on the machine that rendered them ({threads} hardware threads here); cached renders keep the time of the run that made them.</p>\n<table class=\"sortable\"><thead><tr><th>{}</th>",
        paragraphs(caption),
        escape(
            &t.resolution
                .map(|[w, h]| format!("{w}x{h}"))
                .unwrap_or_else(|| t.scene.clone())
        )
    );
    for spp in &t.spp {
        let _ = write!(s, "<th>{spp} spp</th>");
    }
    s.push_str("</tr></thead><tbody>\n");
    for r in &t.rows {
        let description = study
            .sampler(&r.sampler)
            .map(|x| x.description.as_str())
            .unwrap_or("");
        let _ = write!(
            s,
            "<tr><td title=\"{}\">{}</td>",
            escape(description),
            escape(&r.sampler)
        );
        for c in &r.seconds {
            let _ = write!(
                s,
                "<td data-v=\"{}\">{}</td>",
                c.map(|x| x.to_string()).unwrap_or_default(),
                fmt_opt(*c, 2)
            );
        }
        s.push_str("</tr>\n");
    }
    s.push_str(
        "</tbody></table>\n<p>Markdown: <a href=\"timing.md\">timing.md</a></p></section>\n",
    );
    s
}

fn mean_rgb(px: &[[f32; 3]]) -> [f64; 3] {
    let n = px.len().max(1) as f64;
    let mut m = [0.0; 3];
    for p in px {
        for c in 0..3 {
            m[c] += p[c] as f64 / n;
        }
    }
    m
}

/// Compares each scene's reference with an external render of the scene
/// (e.g. pbrt-v1's): means per channel, and when the sizes agree RMSE and
/// relative MSE directly and against the left-right mirror of the external
/// image (a much smaller mirrored error means the handedness is wrong).
fn external_section(
    study: &Study,
    plan: &Plan,
    renders: &RenderSet,
    w: &mut Writer,
) -> Result<String, StudyError> {
    if plan.external_checks.is_empty() {
        return Ok(String::new());
    }
    let mut html = String::from(
        "<section id=\"external\"><h2>Check against another renderer</h2>\n<p>Each scene's reference at the scene file's own settings next to another renderer's image of the same scene: mean radiance per channel, and where the sizes agree the error between the two directly and against the left-right mirror image of the other render (if the mirrored error is much smaller, one of the two is mirrored). Both carry sampling noise, so only clear differences matter.</p>\n<table class=\"sortable\"><thead><tr><th>scene</th><th>other image</th><th>mean RGB (nyquist)</th><th>mean RGB (other)</th><th>ratio of means (R, G, B)</th><th>RMSE</th><th>relMSE</th><th>RMSE vs mirrored</th></tr></thead><tbody>\n",
    );
    let mut figures = String::new();
    for (scene_id, job) in &plan.external_checks {
        let Some(scene) = study.scene(scene_id) else {
            continue;
        };
        let Some(ext) = &scene.external_reference else {
            continue;
        };
        let ext_path = study.base_dir().join(&ext.path);
        let other = match crate::image_io::read_exr(&ext_path) {
            Ok((ew, eh, px)) => RenderedImage {
                width: ew,
                height: eh,
                pixels: px,
                seconds: 0.0,
                samples: 0,
            },
            Err(e) => {
                let _ = writeln!(
                    html,
                    "<tr><td>{}</td><td colspan=\"7\" class=\"failed\">{}</td></tr>",
                    escape(scene_id),
                    escape(&e.to_string())
                );
                continue;
            }
        };
        let mine = image_of(renders, job);
        let rel = format!("img/external-{scene_id}.png");
        w.png(
            &rel,
            other.width,
            other.height,
            &tonemap(&other.pixels, scene.exposure),
        )?;
        let _ = writeln!(
            figures,
            "<figure><img class=\"px\" src=\"{rel}\" alt=\"external\"><figcaption><b>{}</b>: {}</figcaption></figure>",
            escape(scene_id),
            escape(&ext.label)
        );
        let mo = mean_rgb(&other.pixels);
        let fmt3 = |m: [f64; 3]| format!("{:.4}, {:.4}, {:.4}", m[0], m[1], m[2]);
        match mine {
            Ok((key, img)) => {
                let src = format!("img/{key}.png");
                if !w.files.contains(&src) {
                    w.png(
                        &src,
                        img.width,
                        img.height,
                        &tonemap(&img.pixels, scene.exposure),
                    )?;
                }
                let _ = writeln!(
                    figures,
                    "<figure><img class=\"px\" src=\"{src}\" alt=\"nyquist\" width=\"{}\"><figcaption><b>{}</b>: nyquist, {} {} spp</figcaption></figure>",
                    other.width,
                    escape(scene_id),
                    escape(&scene.reference.sampler),
                    job.spp
                );
                let mm = mean_rgb(&img.pixels);
                let ratio = [0, 1, 2].map(|c| if mo[c] > 0.0 { mm[c] / mo[c] } else { f64::NAN });
                let (rmse, relmse, mirrored) =
                    if (img.width, img.height) == (other.width, other.height) {
                        let full = PixelRect::full(img.width, img.height);
                        let m = error_metrics(img, &other, full)?;
                        let mut flipped = other.clone();
                        for y in 0..other.height {
                            for x in 0..other.width {
                                flipped.pixels[(y * other.width + x) as usize] =
                                    other.pixel(other.width - 1 - x, y);
                            }
                        }
                        let f = error_metrics(img, &flipped, full)?;
                        (Some(m.rmse), Some(m.rel_mse), Some(f.rmse))
                    } else {
                        (None, None, None)
                    };
                let _ = writeln!(
                    html,
                    "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
                    escape(scene_id),
                    escape(&ext.label),
                    fmt3(mm),
                    fmt3(mo),
                    fmt3(ratio),
                    fmt_opt(rmse, 4),
                    fmt_opt(relmse, 4),
                    fmt_opt(mirrored, 4)
                );
            }
            Err(e) => {
                let _ = writeln!(
                    html,
                    "<tr><td>{}</td><td>{}</td><td>not rendered: {}</td><td>{}</td><td>—</td><td>—</td><td>—</td><td>—</td></tr>",
                    escape(scene_id),
                    escape(&ext.label),
                    escape(&e),
                    fmt3(mo)
                );
            }
        }
    }
    html.push_str("</tbody></table>\n<div class=\"grid\">\n");
    html.push_str(&figures);
    html.push_str("</div></section>\n");
    Ok(html)
}

fn patterns_section(
    study: &Study,
    backend: &dyn RenderBackend,
    w: &mut Writer,
) -> Result<String, StudyError> {
    let Some(p) = &study.spec.patterns else {
        return Ok(String::new());
    };
    let mut html = format!(
        "<section id=\"patterns\"><h2>Sample patterns</h2>\n{}<p class=\"note\">{} samples per pixel in a block of {}×{} pixels (grey lines: pixel boundaries), seed {}.</p>\n<div class=\"row\">\n",
        paragraphs(&p.caption),
        p.spp,
        p.pixels[0],
        p.pixels[1],
        p.seed
    );
    for label in &p.samplers {
        let Some(sampler) = study.sampler(label) else {
            continue;
        };
        for dims in &p.dimensions {
            let req = PatternRequest {
                sampler: sampler.plugin(),
                spp: p.spp,
                pixels: p.pixels,
                dimensions: *dims,
                seed: p.seed,
            };
            let title = format!("{label}, dimensions {} and {}", dims[0], dims[1]);
            let svg = backend.pattern_svg(&req, label).unwrap_or_else(|| {
                backend
                    .sample_points(&req)
                    .map(|points| scatter_svg(&title, &points, p.pixels[0], p.pixels[1]))
            });
            match svg {
                Ok(svg) => {
                    let rel = format!("plots/pattern-{label}-d{}-{}.svg", dims[0], dims[1]);
                    w.text(&rel, &svg)?;
                    let _ = writeln!(
                        html,
                        "<img class=\"pattern\" src=\"{rel}\" alt=\"{}\">",
                        escape(&title)
                    );
                }
                Err(e) => {
                    let _ = writeln!(
                        html,
                        "<p class=\"failed\">{}: not available: {}</p>",
                        escape(&title),
                        escape(&e)
                    );
                }
            }
        }
    }
    html.push_str("</div></section>\n");
    Ok(html)
}

/// Writes the report of a rendered study into `dir` (created if needed).
pub fn write_report(
    study: &Study,
    plan: &Plan,
    renders: &RenderSet,
    backend: &dyn RenderBackend,
    dir: &Path,
) -> Result<ReportSummary, StudyError> {
    for sub in ["", "img", "plots"] {
        let d = dir.join(sub);
        std::fs::create_dir_all(&d).map_err(|e| StudyError::io(&d, e))?;
    }
    // Generated content: tagged so backups (and scene digests) skip it.
    let tag = dir.join("CACHEDIR.TAG");
    std::fs::write(
        &tag,
        "Signature: 8a477f597d28d172789f06886806bc55\n# nyquist study report (generated)\n",
    )
    .map_err(|e| StudyError::io(&tag, e))?;
    let mut w = Writer {
        dir: dir.to_path_buf(),
        files: Vec::new(),
    };
    // every experiment image and reference as PNG
    let mut written = std::collections::HashSet::new();
    for r in &plan.runs {
        for job in [&r.reference, &r.job] {
            if let Ok((key, img)) = image_of(renders, job)
                && written.insert(key.to_string())
            {
                let exposure = scene_of(study, job).map(|s| s.exposure).unwrap_or(0.0);
                w.png(
                    &format!("img/{key}.png"),
                    img.width,
                    img.height,
                    &tonemap(&img.pixels, exposure),
                )?;
            }
        }
    }
    w.png("img/colourbar.png", 128, 10, &colour_bar_rgb8(128, 10))?;

    let mut compare: BTreeMap<String, Vec<CompareImage>> = BTreeMap::new();
    let mut sections = String::new();
    let mut tables = Vec::new();
    for e in &study.spec.experiments {
        let runs: Vec<&ExperimentRun> = plan.runs.iter().filter(|r| r.experiment == e.id).collect();
        let out = experiment_section(study, e, &runs, renders, &mut w, &mut compare)?;
        sections.push_str(&out.html);
        tables.push(out.table);
    }
    let convergence = convergence_section(study, &tables, &mut w)?;
    let timing = timing_table(study, plan, renders);
    let timing_section = match &timing {
        Some(t) => {
            w.text("timing.md", &t.markdown())?;
            timing_html(study, t)
        }
        None => String::new(),
    };
    let patterns = patterns_section(study, backend, &mut w)?;
    let external = external_section(study, plan, renders, &mut w)?;
    let results = serde_json::json!({
        "study": study.spec.study.name,
        "quick": study.quick,
        "backend": backend.id(),
        "relmse_epsilon": RELMSE_EPSILON,
        "experiments": tables,
        "timing": timing,
    });
    w.text(
        "results.json",
        &serde_json::to_string_pretty(&results).expect("serialisable"),
    )?;

    let failures: Vec<String> = renders
        .iter()
        .filter_map(|(j, r)| {
            r.image
                .as_ref()
                .err()
                .map(|e| format!("{}: {e}", j.describe()))
        })
        .collect();
    let patterns = format!("{patterns}{external}");
    let html = page(
        study,
        backend,
        &sections,
        &convergence,
        &timing_section,
        &patterns,
        &compare,
        &failures,
    );
    w.text("index.html", &html)?;
    Ok(ReportSummary {
        experiments: tables,
        timing,
        files: w.files,
    })
}

#[allow(clippy::too_many_arguments)]
fn page(
    study: &Study,
    backend: &dyn RenderBackend,
    sections: &str,
    convergence: &str,
    timing: &str,
    patterns: &str,
    compare: &BTreeMap<String, Vec<CompareImage>>,
    failures: &[String],
) -> String {
    let h = &study.spec.study;
    let mut toc = String::new();
    for e in &study.spec.experiments {
        let _ = write!(
            toc,
            "<li><a href=\"#exp-{}\">{}</a></li>",
            escape(&e.id),
            escape(&e.title)
        );
    }
    toc.push_str("<li><a href=\"#convergence\">Convergence</a></li>");
    if !timing.is_empty() {
        toc.push_str("<li><a href=\"#timing\">Render times</a></li>");
    }
    if patterns.contains("id=\"patterns\"") {
        toc.push_str("<li><a href=\"#patterns\">Sample patterns</a></li>");
    }
    if patterns.contains("id=\"external\"") {
        toc.push_str("<li><a href=\"#external\">Check against another renderer</a></li>");
    }
    toc.push_str("<li><a href=\"#compare\">Compare two images</a></li>");
    let warnings = backend.warnings();
    let warn_html = if warnings.is_empty() {
        String::new()
    } else {
        let items: String = warnings
            .iter()
            .map(|f| format!("<li>{}</li>", escape(f)))
            .collect();
        format!(
            "<section class=\"note\"><h2>Renderer warnings</h2><p>What the scene reader and the renderer reported while preparing the scenes rendered in this run:</p><ul>{items}</ul></section>"
        )
    };
    let fail_html = if failures.is_empty() {
        warn_html
    } else {
        let items: String = failures
            .iter()
            .map(|f| format!("<li>{}</li>", escape(f)))
            .collect();
        format!(
            "<section class=\"failed\"><h2>Renders that failed</h2><ul>{items}</ul></section>{warn_html}"
        )
    };
    // `</` must not appear inside the script element.
    let data = serde_json::to_string(compare)
        .expect("serialisable")
        .replace("</", "<\\/");
    format!(
        r#"<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>{title}</title>
<meta name="viewport" content="width=device-width, initial-scale=1">
<style>{CSS}</style></head>
<body>
<h1>{title}{quick}</h1>
<p class="note">Study file <code>{file}</code>; backend <code>{backend}</code>.</p>
{intro}
<section id="metrics-def"><h2>How errors are measured</h2>
<p>Every image is compared with its scene's reference (the same scene, filter and integrator, rendered with many samples per pixel), over the whole image and over each named crop, in linear RGB:</p>
<ul><li><b>RMSE</b> = √( (1/3N) Σ<sub>pixels</sub> Σ<sub>R,G,B</sub> (I − R)² ).</li>
<li><b>relative MSE</b> = (1/N) Σ<sub>pixels</sub> (1/3) Σ<sub>R,G,B</sub> (I − R)² / (R² + ε), with ε = {eps}.</li></ul>
<p>Tables sort by clicking a column header. Click “A” or “B” under an image to put it into the comparison view at the end of the page.</p></section>
<nav><ul>{toc}</ul></nav>
{fail_html}
{sections}
{convergence}
{timing}
{patterns}
<section id="compare"><h2>Compare two images</h2>
<div class="controls">scene <select id="cmp-scene"></select>
A <select id="cmp-a"></select> B <select id="cmp-b"></select>
<label><input type="radio" name="cmp-mode" value="slider" checked> slider</label>
<label><input type="radio" name="cmp-mode" value="flip"> flip</label>
<button id="cmp-flip" title="or press F">flip A/B</button>
zoom <select id="cmp-zoom"><option>1</option><option selected>2</option><option>4</option><option>8</option><option>16</option></select>
<input type="range" id="cmp-pos" min="0" max="100" value="50"></div>
<p class="note" id="cmp-caption"></p>
<div id="cmp-view"><div id="cmp-stack"><img id="cmp-img-a" class="px" alt="A"><div id="cmp-clip"><img id="cmp-img-b" class="px" alt="B"></div></div></div>
</section>
<script>const IMAGES = {data};
{JS}</script>
</body></html>
"#,
        title = escape(&h.title),
        quick = if study.quick { " (quick version)" } else { "" },
        file = escape(&study.path.display().to_string()),
        backend = escape(&backend.id()),
        intro = paragraphs(&h.description),
        eps = RELMSE_EPSILON,
    )
}

const CSS: &str = r#"
body { font-family: system-ui, sans-serif; max-width: 1300px; margin: 0 auto; padding: 1em 2em; color: #222; background: #fafafa; }
h1 { font-size: 1.6em; } h2 { border-bottom: 1px solid #ccc; margin-top: 2em; } h3 { margin-bottom: 0.3em; }
.grid, .row { display: flex; flex-wrap: wrap; gap: 12px; align-items: flex-start; }
figure { margin: 0; background: white; padding: 6px; border: 1px solid #ddd; max-width: 100%; }
figure img { display: block; max-width: 100%; height: auto; }
figcaption { font-size: 0.85em; margin-top: 4px; max-width: 320px; }
img.px, #cmp-view img { image-rendering: pixelated; image-rendering: crisp-edges; }
img.pattern { width: 300px; height: auto; }
img.bar { vertical-align: middle; height: 10px; width: 128px; }
.note { color: #555; font-size: 0.9em; }
.failed { color: #a00; }
table { border-collapse: collapse; margin: 1em 0; font-size: 0.85em; background: white; }
th, td { border: 1px solid #ccc; padding: 3px 7px; text-align: right; }
td:first-child, th:first-child { text-align: left; }
th { background: #eee; cursor: pointer; user-select: none; }
th.asc::after { content: " ▲"; } th.desc::after { content: " ▼"; }
nav ul { columns: 2; }
#cmp-view { overflow: auto; max-height: 85vh; border: 1px solid #ccc; background: #333; margin-top: 8px; }
#cmp-stack { position: relative; display: inline-block; line-height: 0; }
#cmp-clip { position: absolute; top: 0; left: 0; height: 100%; overflow: hidden; border-right: 1px solid #ff0; }
#cmp-clip img { max-width: none; }
.controls { display: flex; flex-wrap: wrap; gap: 8px; align-items: center; }
button { font-size: 0.8em; }
"#;

const JS: &str = r#"
(function () {
  // sortable tables: click a header to sort by it, again to reverse
  document.querySelectorAll('table.sortable').forEach(function (table) {
    table.querySelectorAll('th').forEach(function (th, col) {
      th.addEventListener('click', function () {
        var asc = !th.classList.contains('asc');
        table.querySelectorAll('th').forEach(function (h) { h.classList.remove('asc', 'desc'); });
        th.classList.add(asc ? 'asc' : 'desc');
        var body = table.tBodies[0];
        var rows = Array.prototype.slice.call(body.rows);
        rows.sort(function (a, b) {
          var x = a.cells[col], y = b.cells[col];
          var u = x.hasAttribute('data-v') ? x.getAttribute('data-v') : x.textContent;
          var v = y.hasAttribute('data-v') ? y.getAttribute('data-v') : y.textContent;
          var nu = parseFloat(u), nv = parseFloat(v);
          var r;
          if (!isNaN(nu) && !isNaN(nv)) r = nu - nv;
          else if (!isNaN(nu)) r = -1; else if (!isNaN(nv)) r = 1;
          else r = u.localeCompare(v);
          return asc ? r : -r;
        });
        rows.forEach(function (r) { body.appendChild(r); });
      });
    });
  });
  // comparison view
  var sceneSel = document.getElementById('cmp-scene');
  var selA = document.getElementById('cmp-a'), selB = document.getElementById('cmp-b');
  var imgA = document.getElementById('cmp-img-a'), imgB = document.getElementById('cmp-img-b');
  var clip = document.getElementById('cmp-clip'), pos = document.getElementById('cmp-pos');
  var zoom = document.getElementById('cmp-zoom'), caption = document.getElementById('cmp-caption');
  var showB = true;
  function mode() { return document.querySelector('input[name=cmp-mode]:checked').value; }
  function fill(sel, list, idx) {
    sel.innerHTML = '';
    list.forEach(function (im, i) {
      var o = document.createElement('option'); o.value = im.src; o.textContent = im.label; sel.appendChild(o);
    });
    if (list.length) sel.selectedIndex = Math.min(idx, list.length - 1);
  }
  function layout() {
    var z = parseFloat(zoom.value);
    var w = (imgA.naturalWidth || 0) * z, h = (imgA.naturalHeight || 0) * z;
    [imgA, imgB].forEach(function (im) { im.style.width = w + 'px'; im.style.height = h + 'px'; });
    var f = mode() === 'slider' ? pos.value / 100 : (showB ? 1 : 0);
    clip.style.width = (w * f) + 'px';
    pos.disabled = mode() !== 'slider';
    var a = selA.options[selA.selectedIndex], b = selB.options[selB.selectedIndex];
    caption.textContent = mode() === 'slider'
      ? 'left of the line: B = ' + (b ? b.textContent : '') + '; right: A = ' + (a ? a.textContent : '')
      : 'showing ' + (showB ? 'B = ' + (b ? b.textContent : '') : 'A = ' + (a ? a.textContent : ''));
  }
  function load() { imgA.src = selA.value; imgB.src = selB.value; layout(); }
  function setScene(s) {
    var list = IMAGES[s] || [];
    fill(selA, list, 0); fill(selB, list, 1); load();
  }
  Object.keys(IMAGES).forEach(function (s) {
    var o = document.createElement('option'); o.value = s; o.textContent = s; sceneSel.appendChild(o);
  });
  sceneSel.addEventListener('change', function () { setScene(sceneSel.value); });
  [selA, selB].forEach(function (s) { s.addEventListener('change', load); });
  [imgA, imgB].forEach(function (im) { im.addEventListener('load', layout); });
  pos.addEventListener('input', layout); zoom.addEventListener('change', layout);
  document.querySelectorAll('input[name=cmp-mode]').forEach(function (r) { r.addEventListener('change', layout); });
  function flip() { showB = !showB; if (mode() !== 'flip') { document.querySelector('input[value=flip]').checked = true; } layout(); }
  document.getElementById('cmp-flip').addEventListener('click', flip);
  document.addEventListener('keydown', function (ev) {
    if ((ev.key === 'f' || ev.key === 'F') && ev.target.tagName !== 'INPUT' && ev.target.tagName !== 'SELECT') flip();
  });
  window.cmpPick = function (scene, src, which) {
    if (sceneSel.value !== scene) { sceneSel.value = scene; setScene(scene); }
    var sel = which ? selB : selA;
    for (var i = 0; i < sel.options.length; i++) if (sel.options[i].value === src) sel.selectedIndex = i;
    load();
    document.getElementById('compare').scrollIntoView();
  };
  if (sceneSel.options.length) setScene(sceneSel.value);
})();
"#;
