//! One experiment's section: the images of the first seed beside the
//! reference, error maps, zoomed crops, the metric table over seeds and,
//! with enough spp levels, convergence and error-against-time plots.

use crate::colormap::{error_map_rgb8, quantile};
use crate::error::StudyError;
use crate::job::RenderJob;
use crate::metrics::{crop_rect, pixel_errors};
use crate::plan::ExperimentRun;
use crate::report::captions::{experiment_context, fill, paragraphs, prose_list, size};
use crate::report::format::{opt_interval, percent, sig};
use crate::report::images::{Output, Rgb8, display_width, strip, tonemap, zoom_factor};
use crate::report::measure::{ConfigResult, measure};
use crate::report::model::{
    Cell, CompareImage, CompareMap, CropSection, ExperimentSection, Figure, PlotRef, Table,
};
use crate::report::plots::{
    MIN_LEVELS, Quantity, convergence_svg, error_spectrum_svg, has_curves, time_svg,
};
use crate::runner::RenderSet;
use crate::spec::{CropSpec, ExperimentSpec, SceneSpec, Study};
use crate::stats::ranks;

/// Adds an image to the comparison view of `scene` (once).
pub fn compare_add(compare: &mut CompareMap, scene: &str, label: String, src: &str) {
    let list = compare.entry(scene.to_string()).or_default();
    if !list.iter().any(|c| c.src == src) {
        list.push(CompareImage {
            label,
            src: src.to_string(),
        });
    }
}

/// The figure of a render: its PNG (written by the report beforehand as
/// `img/<key>.png`), label, lines and comparison buttons.
fn figure(
    renders: &RenderSet,
    job: &RenderJob,
    label: &str,
    lines: Vec<String>,
    scene: &str,
    compare: &mut CompareMap,
) -> Figure {
    match (renders.get(job), renders.image(job)) {
        (Some(rec), Ok(img)) => {
            let src = format!("img/{}.png", rec.key);
            compare_add(compare, scene, label.to_string(), &src);
            let mut lines = lines;
            lines.push(format!("{:.3} s", img.seconds));
            Figure {
                label: label.to_string(),
                src,
                width: display_width(img.image.width as u32),
                lines,
                scene: scene.to_string(),
                failed: None,
            }
        }
        (_, Err(e)) => Figure {
            label: label.to_string(),
            failed: Some(e),
            ..Figure::default()
        },
        (None, Ok(_)) => Figure {
            label: label.to_string(),
            failed: Some("not rendered".into()),
            ..Figure::default()
        },
    }
}

/// The reference's label.
fn reference_label(scene: &SceneSpec, reference: &RenderJob) -> String {
    let mut s = format!(
        "reference: {} {} spp",
        scene.reference.sampler, reference.spp
    );
    if let Some(n) = reference.light_samples {
        s.push_str(&format!(" × {n} light"));
    }
    if let Some(f) = &reference.filter {
        s.push_str(&format!(", {}", f.name));
    }
    s
}

/// The part of `crop` inside the film window `w` (both `[x0, x1, y0, y1]`
/// fractions of the film) in fractions of that window; `None` if they do
/// not meet.
pub fn crop_inside(crop: &CropSpec, w: [f64; 4]) -> Option<CropSpec> {
    let c = crop.window;
    let (x0, x1) = (c[0].max(w[0]), c[1].min(w[1]));
    let (y0, y1) = (c[2].max(w[2]), c[3].min(w[3]));
    if x0 >= x1 || y0 >= y1 {
        return None;
    }
    let fx = |v: f64| (v - w[0]) / (w[1] - w[0]);
    let fy = |v: f64| (v - w[2]) / (w[3] - w[2]);
    Some(CropSpec {
        window: [fx(x0), fx(x1), fy(y0), fy(y1)],
        caption: crop.caption.clone(),
    })
}

/// Builds the section of experiment `e` and writes its pictures and plots.
pub fn section(
    study: &Study,
    e: &ExperimentSpec,
    runs: &[&ExperimentRun],
    renders: &RenderSet,
    out: &mut Output,
    compare: &mut CompareMap,
) -> Result<(ExperimentSection, Vec<ConfigResult>), StudyError> {
    let scene = study.scene(&e.scene).ok_or_else(|| {
        study.invalid(format!("experiment \"{}\": no scene \"{}\"", e.id, e.scene))
    })?;
    let chosen: Vec<(&String, &CropSpec)> = if e.crops.is_empty() {
        scene.crops.iter().collect()
    } else {
        e.crops
            .iter()
            .filter_map(|c| scene.crops.get_key_value(c))
            .collect()
    };
    // With a film crop window the images are that window: crops are taken inside it.
    let inside: Vec<(&String, CropSpec)> = chosen
        .iter()
        .filter_map(|(n, c)| match e.crop_window {
            Some(w) => crop_inside(c, w).map(|c| (*n, c)),
            None => Some((*n, (*c).clone())),
        })
        .collect();
    let crops: Vec<(&String, &CropSpec)> = inside.iter().map(|(n, c)| (*n, c)).collect();
    let configs = measure(&e.id, scene, &crops, runs, renders);
    let ctx = experiment_context(study, e);
    let title = fill(
        study,
        &format!("experiment \"{}\": title", e.id),
        &e.title,
        &ctx,
    )?;
    let caption = paragraphs(&fill(
        study,
        &format!("experiment \"{}\": caption", e.id),
        &e.caption,
        &ctx,
    )?);

    // The first seed's image of each configuration, after the reference(s).
    let first = e.seeds.first().copied().unwrap_or(0);
    let shown: Vec<&ExperimentRun> = runs.iter().copied().filter(|r| r.seed == first).collect();
    let mut references: Vec<&RenderJob> = Vec::new();
    for r in &shown {
        if !references.contains(&&r.reference) {
            references.push(&r.reference);
        }
    }
    let mut figures = Vec::new();
    for reference in &references {
        figures.push(figure(
            renders,
            reference,
            &reference_label(scene, reference),
            Vec::new(),
            &scene.id,
            compare,
        ));
    }
    for r in &shown {
        let cfg = configs.iter().find(|c| {
            c.sampler == r.sampler
                && c.spp == r.spp
                && c.filter == r.filter
                && c.light_samples == r.light_samples
        });
        let mut lines = Vec::new();
        if let Some(s) = cfg.and_then(|c| c.seeds.iter().find(|s| s.seed == r.seed)) {
            if let (Some(a), Some(b)) = (s.rmse, s.rel_mse) {
                lines.push(format!(
                    "seed {}: RMSE {}, relMSE {}",
                    r.seed,
                    sig(a, 4),
                    sig(b, 4)
                ));
            }
        }
        if let Some(n) = e.notes.get(&r.sampler) {
            lines.push(n.clone());
        }
        figures.push(figure(
            renders,
            &r.job,
            &r.label(),
            lines,
            &scene.id,
            compare,
        ));
    }

    // Error maps, one scale for the experiment.
    let mut errs: Vec<(&ExperimentRun, String, u32, u32, Vec<f32>)> = Vec::new();
    for r in &shown {
        if let (Some(rec), Ok(img), Ok(reference)) = (
            renders.get(&r.job),
            renders.image(&r.job),
            renders.image(&r.reference),
        ) && let Ok(pe) = pixel_errors(&img.image, &reference.image)
        {
            errs.push((
                r,
                rec.key.clone(),
                img.image.width as u32,
                img.image.height as u32,
                pe,
            ));
        }
    }
    let mut error_maps = Vec::new();
    let mut error_scale = String::new();
    if !errs.is_empty() {
        let all: Vec<f32> = errs.iter().flat_map(|x| x.4.iter().copied()).collect();
        let scale = quantile(&all, 0.99).max(1e-6);
        error_scale = format!("{scale:.4}");
        for (r, key, iw, ih, pe) in &errs {
            let rel = format!("img/{}-err-{key}.png", e.id);
            out.png(
                &rel,
                &Rgb8 {
                    width: *iw,
                    height: *ih,
                    bytes: error_map_rgb8(pe, scale),
                },
            )?;
            compare_add(
                compare,
                &scene.id,
                format!("{}: error map {}", e.id, r.label()),
                &rel,
            );
            error_maps.push(Figure {
                label: r.label(),
                src: rel,
                width: display_width(*iw),
                ..Figure::default()
            });
        }
    }

    // Crops side by side.
    let mut crop_sections = Vec::new();
    for (name, c) in &crops {
        let mut tiles = Vec::new();
        let mut figs = Vec::new();
        let mut entries: Vec<(String, &RenderJob)> = references
            .iter()
            .map(|r| ("reference".to_string(), *r))
            .collect();
        for r in &shown {
            let m = configs
                .iter()
                .flat_map(|c| c.seeds.iter())
                .find(|s| Some(s.key.as_str()) == renders.get(&r.job).map(|k| k.key.as_str()))
                .and_then(|s| s.crops.iter().find(|m| &m.crop == *name))
                .map(|m| format!(" — RMSE {:.4}, relMSE {}", m.rmse, sig(m.rel_mse, 4)))
                .unwrap_or_default();
            entries.push((format!("{}{m}", r.label()), &r.job));
        }
        for (label, job) in entries {
            let (Some(rec), Ok(img)) = (renders.get(job), renders.image(job)) else {
                continue;
            };
            let rect = crop_rect(c.window, img.image.width as u32, img.image.height as u32);
            let big = tonemap(&img.image, scene.exposure)
                .crop(rect)
                .upscale(zoom_factor(rect));
            let rel = format!("img/{}-{name}-{}.png", e.id, rec.key);
            out.png(&rel, &big)?;
            figs.push(Figure {
                label,
                src: rel,
                ..Figure::default()
            });
            tiles.push(big);
        }
        if tiles.is_empty() {
            continue;
        }
        let rel = format!("img/{}-{name}-strip.png", e.id);
        out.png(&rel, &strip(&tiles, 4))?;
        crop_sections.push(CropSection {
            name: (*name).clone(),
            caption: c.caption.clone(),
            strip: rel,
            figures: figs,
        });
    }

    // Plots.
    let mut plots = Vec::new();
    let mut plots_note = String::new();
    if has_curves(&configs) {
        for (q, tag) in [
            (Quantity::Rmse, "rmse"),
            (Quantity::RelMseTrimmed, "relmse"),
        ] {
            if let Some(svg) =
                convergence_svg(&format!("{}: {} against spp", e.id, q.label()), &configs, q)
            {
                let rel = format!("plots/{}-{tag}.svg", e.id);
                out.text(&rel, &svg)?;
                plots.push(PlotRef {
                    src: rel,
                    alt: format!("{} against spp", q.label()),
                });
            }
        }
        if let Some(svg) = time_svg(
            &format!("{}: RMSE against render time", e.id),
            &configs,
            Quantity::Rmse,
        ) {
            let rel = format!("plots/{}-time.svg", e.id);
            out.text(&rel, &svg)?;
            plots.push(PlotRef {
                src: rel,
                alt: "RMSE against render time".into(),
            });
        }
    } else {
        plots_note = format!(
            "Fewer than {MIN_LEVELS} spp levels per line ({}): the table above, no convergence plot.",
            prose_list(&e.spp)
        );
    }

    // Error spectra, one plot per spp level.
    let mut spectra = Vec::new();
    let mut levels: Vec<u32> = configs.iter().map(|c| c.spp).collect();
    levels.sort_unstable();
    levels.dedup();
    for spp in levels {
        let at: Vec<&ConfigResult> = configs.iter().filter(|c| c.spp == spp).collect();
        if let Some(svg) =
            error_spectrum_svg(&format!("{}: error spectrum at {spp} spp", e.id), &at)
        {
            let rel = format!("plots/{}-spectrum-{spp}.svg", e.id);
            out.text(&rel, &svg)?;
            spectra.push(PlotRef {
                src: rel,
                alt: format!("error spectrum at {spp} spp"),
            });
        }
    }

    let window = e
        .crop_window
        .map(|w| {
            format!(
                ", only the film window x {}–{}, y {}–{} (pbrt cropwindow; the reference too)",
                w[0], w[1], w[2], w[3]
            )
        })
        .unwrap_or_default();
    let settings = format!(
        "Scene {} at {} pixels{window}; {} spp; light samples: {}; reference {} {} spp{}; {} seed(s) per configuration ({}).",
        scene.id,
        scene
            .resolution
            .map(size)
            .unwrap_or_else(|| "the scene's resolution".into()),
        prose_list(&e.spp),
        if e.light_samples.is_empty() {
            "the scene's".to_string()
        } else {
            prose_list(&e.light_samples)
        },
        scene.reference.sampler,
        scene.reference.spp,
        scene
            .reference
            .light_samples
            .map(|n| format!(" × {n} light"))
            .unwrap_or_default(),
        e.seeds.len(),
        prose_list(&e.seeds),
    );
    let section = ExperimentSection {
        anchor: format!("exp-{}", e.id),
        title,
        caption,
        settings,
        figures,
        error_maps,
        error_scale,
        crops: crop_sections,
        table: table(
            &configs,
            &crops.iter().map(|c| c.0.clone()).collect::<Vec<_>>(),
        ),
        plots,
        plots_note,
        spectra,
    };
    Ok((section, configs))
}

/// The metric table: one row per configuration, means ± 95 % intervals over
/// seeds, and the rank by trimmed relMSE among the configurations with the
/// same spp, light samples and filter.
pub fn table(configs: &[ConfigResult], crops: &[String]) -> Table {
    let mut t = Table::default();
    let h = |a: &str, b: &str| (a.to_string(), b.to_string());
    t.headers = vec![
        h("sampler", ""),
        h("filter", "reconstruction filter (scene: the scene file's)"),
        h("spp", "samples per pixel"),
        h("light", "light samples per image sample"),
        h("seeds", "independent renders averaged"),
        h(
            "RMSE",
            "root-mean-square error, mean ± 95 % t-interval over seeds",
        ),
        h("relMSE", "relative MSE, ε = 0.01"),
        h(
            "relMSE w/o worst 0.1 %",
            "relative MSE without the worst 0.1 % of pixels",
        ),
        h(
            "worst 0.1 % share",
            "share of the relative MSE held by its worst 0.1 % of pixels (mean over seeds)",
        ),
        h("MAE", "mean absolute error"),
        h("FLIP", "mean LDR-FLIP of the tone-mapped images"),
        h(
            "low-freq. power",
            "the error's power below 1/8 cycle per pixel relative to white noise of the same mean square (1: white noise; below 1: blue-noise error)",
        ),
    ];
    for c in crops {
        t.headers
            .push(h(&format!("RMSE {c}"), "RMSE inside the crop"));
        t.headers
            .push(h(&format!("relMSE {c}"), "relative MSE inside the crop"));
    }
    t.headers
        .push(h("seconds", "render seconds (this machine, indicative)"));
    t.headers.push(h("efficiency", "1 / (RMSE² × seconds)"));
    t.headers.push(h("rank", "by relMSE w/o worst 0.1 % among rows of equal spp, light samples and filter; = marks a tie (overlapping 95 % intervals)"));
    t.headers.push(h("note", ""));
    // ranks within groups
    let group = |c: &ConfigResult| (c.spp, c.light_samples, c.filter.clone());
    let mut rank_of = vec![None; configs.len()];
    for (i, c) in configs.iter().enumerate() {
        if rank_of[i].is_some() {
            continue;
        }
        let members: Vec<usize> = (0..configs.len())
            .filter(|&j| group(&configs[j]) == group(c))
            .collect();
        let vals: Vec<_> = members
            .iter()
            .map(|&j| configs[j].summary.rel_mse_trimmed)
            .collect();
        if members.len() > 1 && vals.iter().all(Option::is_some) {
            let iv: Vec<_> = vals.into_iter().flatten().collect();
            let r = ranks(&iv);
            for (k, &j) in members.iter().enumerate() {
                let tied = r.iter().filter(|&&x| x == r[k]).count() > 1;
                rank_of[j] = Some((r[k], tied));
            }
        }
    }
    for (i, c) in configs.iter().enumerate() {
        let s = &c.summary;
        let num =
            |iv: &Option<crate::stats::Interval>| Cell::num(opt_interval(iv), iv.map(|x| x.mean));
        let mut row = vec![
            Cell::text(&c.sampler),
            Cell::text(c.filter.clone().unwrap_or_else(|| "scene".into())),
            Cell::num(c.spp.to_string(), Some(c.spp as f64)),
            Cell::num(
                c.light_samples
                    .map(|n| n.to_string())
                    .unwrap_or_else(|| "scene".into()),
                c.light_samples.map(f64::from),
            ),
            Cell::num(c.seeds.len().to_string(), Some(c.seeds.len() as f64)),
            num(&s.rmse),
            num(&s.rel_mse),
            num(&s.rel_mse_trimmed),
            Cell::num(
                s.rel_mse_worst_share
                    .map(|v| percent(v.mean))
                    .unwrap_or_else(|| "—".into()),
                s.rel_mse_worst_share.map(|v| v.mean),
            ),
            num(&s.mae),
            num(&s.flip),
            num(&s.low_frequency_power),
        ];
        for name in crops {
            let m = s.crops.iter().find(|x| &x.0 == name);
            row.push(num(&m.and_then(|m| m.1)));
            row.push(num(&m.and_then(|m| m.2)));
        }
        row.push(num(&s.seconds));
        row.push(num(&s.efficiency));
        let mut rank = match rank_of[i] {
            Some((r, tied)) => Cell::num(
                format!("{r}{}", if tied { "=" } else { "" }),
                Some(r as f64),
            ),
            None => Cell::text(""),
        };
        rank.best = rank_of[i] == Some((1, false));
        row.push(rank);
        let errors: Vec<String> = c
            .seeds
            .iter()
            .filter_map(|s| s.error.clone().map(|e| format!("seed {}: {e}", s.seed)))
            .collect();
        row.push(Cell::text(errors.join("; ")));
        t.rows.push(row);
    }
    t
}
