//! The sections after the experiments: the timing table, the sample
//! patterns and the check against another renderer.

use std::fmt::Write as _;

use nyquist_lab::plot::ScatterPlot;
use nyquist_lab::points::{
    CollectSpec, PixelBlock, RequestPattern, collect_points, create_with_spp,
};

use crate::error::StudyError;
use crate::metrics::{PixelRect, image_metrics, mean_rgb, mirrored};
use crate::params::PluginConfig;
use crate::plan::Plan;
use crate::report::captions::{
    fill, paragraphs, patterns_context, prose_list, size, timing_context,
};
use crate::report::format::sig;
use crate::report::images::{Output, display_width, tonemap};
use crate::report::model::{Cell, ExternalSection, Figure, PatternSection, Table, TimingSection};
use crate::runner::RenderSet;
use crate::spec::Study;

/// Render seconds of the timing renders: `(sampler, seconds per spp column)`.
pub fn timing_rows(
    study: &Study,
    plan: &Plan,
    renders: &RenderSet,
) -> Vec<(String, Vec<Option<f64>>)> {
    let Some(t) = &study.spec.timing else {
        return Vec::new();
    };
    t.samplers
        .iter()
        .map(|label| {
            let cells = t
                .spp
                .iter()
                .map(|&spp| {
                    plan.timing
                        .iter()
                        .find(|r| &r.sampler == label && r.spp == spp)
                        .and_then(|r| renders.image(&r.job).ok())
                        .map(|img| img.seconds)
                })
                .collect();
            (label.clone(), cells)
        })
        .collect()
}

/// The timing table in Markdown: rows = samplers, columns = spp, cells = seconds.
pub fn timing_markdown(study: &Study, plan: &Plan, renders: &RenderSet) -> String {
    let Some(t) = &study.spec.timing else {
        return String::new();
    };
    let res = plan
        .timing
        .first()
        .and_then(|r| r.job.resolution)
        .map(|[w, h]| format!("{w}x{h}"))
        .unwrap_or_else(|| t.scene.clone());
    let mut s = format!("| {res} |");
    for spp in &t.spp {
        let _ = write!(s, " {spp} spp |");
    }
    s.push_str("\n|---|");
    for _ in &t.spp {
        s.push_str("---:|");
    }
    s.push('\n');
    for (sampler, cells) in timing_rows(study, plan, renders) {
        let _ = write!(s, "| {sampler} |");
        for c in cells {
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

/// The timing section.
pub fn timing_section(
    study: &Study,
    plan: &Plan,
    renders: &RenderSet,
    threads: &str,
) -> Result<Option<TimingSection>, StudyError> {
    let Some(t) = &study.spec.timing else {
        return Ok(None);
    };
    let caption = paragraphs(&fill(
        study,
        "timing: caption",
        &t.caption,
        &timing_context(study, t),
    )?);
    let mut table = Table::default();
    let res = plan.timing.first().and_then(|r| r.job.resolution);
    table.headers.push((
        res.map(size).unwrap_or_else(|| t.scene.clone()),
        String::new(),
    ));
    for spp in &t.spp {
        table
            .headers
            .push((format!("{spp} spp"), "render seconds".into()));
    }
    for (sampler, cells) in timing_rows(study, plan, renders) {
        let mut row = vec![Cell {
            text: sampler.clone(),
            title: study
                .sampler(&sampler)
                .map(|s| s.description.clone())
                .unwrap_or_default(),
            ..Cell::default()
        }];
        for c in cells {
            row.push(Cell::num(
                c.map(|v| format!("{v:.2}")).unwrap_or_else(|| "—".into()),
                c,
            ));
        }
        table.rows.push(row);
    }
    let settings = format!(
        "Scene {} at {} pixels, {} spp, one seed ({}), {threads}; wall-clock render seconds, scene loading excluded; cached renders keep the time of the run that made them. Indicative only: other work on the machine changes them.",
        t.scene,
        res.map(size)
            .unwrap_or_else(|| "the scene's resolution".into()),
        prose_list(&t.spp),
        t.seed
    );
    Ok(Some(TimingSection {
        caption,
        settings,
        table,
    }))
}

/// A sample-pattern plot by nyquist-lab: the sampler's points over the pixel
/// block (camera sample, then `get_2d` pairs) projected on two dimensions.
pub fn pattern_svg(
    sampler: &PluginConfig,
    label: &str,
    spp: u32,
    pixels: [u32; 2],
    dims: [u32; 2],
    seed: u64,
) -> Result<String, String> {
    let block = PixelBlock::block(pixels[0], pixels[1]);
    let params = sampler.sampler_params();
    let mut s = create_with_spp(&sampler.name, &params, spp, block.context(seed))
        .map_err(|e| e.to_string())?;
    let spec = CollectSpec {
        pixels: block,
        dims: dims[0].max(dims[1]) + 1,
        pattern: RequestPattern::pairs(),
    };
    let table = collect_points(s.as_mut(), &spec).map_err(|e| e.to_string())?;
    let mut plot = ScatterPlot::from_table(&table, dims[0], dims[1]).map_err(|e| e.to_string())?;
    if label != sampler.name {
        plot.title = format!("{label} = {}", plot.title);
    }
    plot.render().map(|c| c.to_svg()).map_err(|e| e.to_string())
}

/// The sample-pattern section.
pub fn patterns_section(
    study: &Study,
    out: &mut Output,
) -> Result<Option<PatternSection>, StudyError> {
    let Some(p) = &study.spec.patterns else {
        return Ok(None);
    };
    let caption = paragraphs(&fill(
        study,
        "patterns: caption",
        &p.caption,
        &patterns_context(p),
    )?);
    let mut figures = Vec::new();
    for label in &p.samplers {
        let Some(sampler) = study.sampler(label) else {
            continue;
        };
        for dims in &p.dimensions {
            let title = format!("{label}, dimensions {} and {}", dims[0], dims[1]);
            match pattern_svg(&sampler.plugin(), label, p.spp, p.pixels, *dims, p.seed) {
                Ok(svg) => {
                    let rel = format!("plots/pattern-{label}-d{}-{}.svg", dims[0], dims[1]);
                    out.text(&rel, &svg)?;
                    figures.push(Figure {
                        label: title,
                        src: rel,
                        ..Figure::default()
                    });
                }
                Err(e) => figures.push(Figure {
                    label: title,
                    failed: Some(e),
                    ..Figure::default()
                }),
            }
        }
    }
    let settings = format!(
        "{} samples per pixel in a block of {} pixels (grey lines: pixel boundaries), seed {}.",
        p.spp,
        size(p.pixels),
        p.seed
    );
    Ok(Some(PatternSection {
        caption,
        settings,
        figures,
    }))
}

/// The check of each scene's reference against another renderer's image of
/// it, at the other image's resolution: means per channel, their ratio, and
/// the error directly and against the left–right mirror of the other image
/// (a much smaller mirrored error means one of the two is mirrored).
pub fn external_section(
    study: &Study,
    plan: &Plan,
    renders: &RenderSet,
    out: &mut Output,
) -> Result<Option<ExternalSection>, StudyError> {
    if plan.external_checks.is_empty() {
        return Ok(None);
    }
    let mut table = Table::default();
    for (h, t) in [
        ("scene", ""),
        ("other image", ""),
        ("size", "both images are compared at this resolution"),
        ("mean RGB (nyquist)", ""),
        ("mean RGB (other)", ""),
        ("ratio of means", "nyquist / other, per channel"),
        ("RMSE", ""),
        ("relMSE", "ε = 0.01"),
        (
            "RMSE vs mirrored",
            "against the other image mirrored left–right",
        ),
    ] {
        table.headers.push((h.to_string(), t.to_string()));
    }
    let mut figures = Vec::new();
    let fmt3 = |m: [f64; 3]| format!("{:.4}, {:.4}, {:.4}", m[0], m[1], m[2]);
    for check in &plan.external_checks {
        let Some(scene) = study.scene(&check.scene) else {
            continue;
        };
        let Some(ext) = &scene.external_reference else {
            continue;
        };
        let row_err = |msg: String| {
            vec![
                Cell::text(&check.scene),
                Cell::text(&ext.label),
                Cell::text(msg),
            ]
        };
        let job = match &check.job {
            Ok(j) => j,
            Err(e) => {
                table.rows.push(row_err(e.clone()));
                continue;
            }
        };
        let other = match nyquist_render::image_io::read_exr(&check.path) {
            Ok(o) => o,
            Err(e) => {
                table.rows.push(row_err(e.to_string()));
                continue;
            }
        };
        let rel = format!("img/external-{}.png", check.scene);
        out.png(&rel, &tonemap(&other, scene.exposure))?;
        figures.push(Figure {
            label: format!("{}: {}", check.scene, ext.label),
            src: rel,
            width: display_width(other.width as u32),
            ..Figure::default()
        });
        let mine = match (renders.get(job), renders.image(job)) {
            (Some(rec), Ok(img)) => (rec.key.clone(), img),
            (_, Err(e)) => {
                table.rows.push(row_err(format!("not rendered: {e}")));
                continue;
            }
            (None, Ok(_)) => continue,
        };
        let src = format!("img/{}.png", mine.0);
        if !out.has(&src) {
            out.png(&src, &tonemap(&mine.1.image, scene.exposure))?;
        }
        figures.push(Figure {
            label: format!(
                "{}: nyquist, {} {} spp",
                check.scene, scene.reference.sampler, job.spp
            ),
            src,
            width: display_width(mine.1.image.width as u32),
            ..Figure::default()
        });
        let img = &mine.1.image;
        let (mm, mo) = (mean_rgb(img), mean_rgb(&other));
        let ratio = [0, 1, 2].map(|c| if mo[c] > 0.0 { mm[c] / mo[c] } else { f64::NAN });
        let full = PixelRect::of(img);
        let direct = image_metrics(img, &other, full)?;
        let flipped = image_metrics(img, &mirrored(&other), full)?;
        table.rows.push(vec![
            Cell::text(&check.scene),
            Cell::text(&ext.label),
            Cell::text(size([img.width as u32, img.height as u32])),
            Cell::text(fmt3(mm)),
            Cell::text(fmt3(mo)),
            Cell::text(fmt3(ratio)),
            Cell::num(sig(direct.rmse, 4), Some(direct.rmse)),
            Cell::num(sig(direct.rel_mse, 4), Some(direct.rel_mse)),
            Cell::num(sig(flipped.rmse, 4), Some(flipped.rmse)),
        ]);
    }
    Ok(Some(ExternalSection { table, figures }))
}
