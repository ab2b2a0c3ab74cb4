//! A small study end to end with the renderer: seeds and intervals,
//! convergence plots only with four or more spp levels, captions filled
//! from the configuration, the quick banner, the check against another
//! renderer at a common resolution, findings, results.json and the page's
//! table of contents.

use crate::common::{self, tiny_scene};

use nyquist_study::{NyquistBackend, Study, StudyOptions, run_loaded_study};

fn study_text() -> String {
    r#"
[study]
name = "tiny"
title = "Tiny study"
seeds = 4
[quick]
resolution_scale = 0.5
max_spp = 8
reference_spp = 32
max_seeds = 3
[[sampler]]
label = "jittered"
name = "stratified"
params = { jitter = true }
[[sampler]]
label = "random"
name = "random"
[[sampler]]
label = "hammersley-offset"
name = "hammersley"
params = { decorrelate = "offset" }
[[sampler]]
label = "hammersley-cp"
name = "hammersley"
params = { decorrelate = "cranley-patterson" }
[[scene]]
id = "tiny"
path = "scene/tiny.pbrt"
pbrt_version = 3
resolution = [24, 16]
reference = { sampler = "jittered", spp = 64 }
external_reference = { path = "other.exr", label = "another renderer" }
[scene.crops.floor]
window = [0.0, 1.0, 0.5, 1.0]
caption = "The floor."
[[experiment]]
id = "curve"
title = "Convergence at {{ spp }} spp over {{ seeds }} seeds"
scene = "tiny"
samplers = ["jittered", "random"]
spp = [1, 2, 4, 8, 16]
caption = "Rendered at {{ resolution }} against {{ reference_spp }} spp."
[[experiment]]
id = "few"
title = "Two levels"
scene = "tiny"
samplers = ["jittered", "hammersley-cp"]
spp = [1, 4]
light_samples = [8]
[timing]
scene = "tiny"
samplers = ["hammersley-offset", "hammersley-cp"]
spp = [1, 4]
caption = "Times at {{ resolution }}."
[patterns]
samplers = ["hammersley-cp"]
spp = 16
pixels = [2, 2]
dimensions = [[0, 1], [7, 8]]
caption = "{{ spp }} per pixel over {{ pixels }} pixels."
"#
    .to_string()
}

#[test]
fn a_film_crop_window_renders_and_measures_only_that_region() {
    let dir = tempfile::tempdir().unwrap();
    tiny_scene(dir.path());
    let path = dir.path().join("tiny.toml");
    let text = study_text().replace(
        "samplers = [\"jittered\", \"hammersley-cp\"]\nspp = [1, 4]\nlight_samples = [8]",
        "samplers = [\"jittered\", \"hammersley-cp\"]\nspp = [1, 4]\nlight_samples = [8]\ncrop_window = [0.0, 1.0, 0.25, 1.0]",
    );
    std::fs::write(&path, &text).unwrap();
    let study = Study::load(&path)
        .unwrap()
        .only_experiments(&["few".to_string()])
        .unwrap();
    let p = nyquist_study::plan::plan(&study);
    assert!(
        p.runs
            .iter()
            .all(|r| r.job.crop_window == Some([0.0, 1.0, 0.25, 1.0])
                && r.reference.crop_window == r.job.crop_window)
    );
    // the estimated cost counts the window's share of the film: 24 × 12 of 24 × 16 pixels
    let run = &p.runs[0];
    assert_eq!(
        nyquist_study::shard::rays(&run.job),
        24 * 12 * run.job.spp as u64 * 9
    );
    let opts = common::quiet_options(dir.path().join("out"));
    let outcome = run_loaded_study(&study, &opts, &NyquistBackend::new()).unwrap();
    assert!(outcome.failures.is_empty(), "{:?}", outcome.failures);
    let report = dir.path().join("out/report");
    let html = std::fs::read_to_string(report.join("index.html")).unwrap();
    assert!(
        html.contains("only the film window x 0–1, y 0.25–1"),
        "settings say so"
    );
    // the images are the window (24 × 12) and the floor crop (y ≥ 0.5 of the film)
    // is measured inside it, as its lower two thirds
    for c in &outcome.summary.configs {
        for s in &c.seeds {
            assert!(s.error.is_none(), "{:?}", s.error);
            assert!(s.crops.iter().any(|m| m.crop == "floor" && m.rmse > 0.0));
        }
    }
    let key = &outcome.summary.configs[0].seeds[0].key;
    let img = nyquist_render::read_image(&dir.path().join(format!("out/cache/{key}.exr"))).unwrap();
    assert_eq!((img.width, img.height), (24, 12));
    let floor = nyquist_study::spec::CropSpec {
        window: [0.0, 1.0, 0.5, 1.0],
        caption: String::new(),
    };
    let inside =
        nyquist_study::report::experiment::crop_inside(&floor, [0.0, 1.0, 0.25, 1.0]).unwrap();
    assert_eq!(inside.window, [0.0, 1.0, 1.0 / 3.0, 1.0]);
    assert!(nyquist_study::report::experiment::crop_inside(&floor, [0.0, 1.0, 0.0, 0.5]).is_none());
}

#[test]
fn experiment_subset_keeps_those_experiments_and_names_them() {
    let dir = tempfile::tempdir().unwrap();
    tiny_scene(dir.path());
    let path = dir.path().join("tiny.toml");
    std::fs::write(&path, study_text()).unwrap();
    let study = Study::load(&path).unwrap();
    let err = study
        .only_experiments(&["curv".to_string()])
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("--experiment curv: no such experiment; did you mean \"curve\"? (the study has: curve, few)"),
        "{err}"
    );
    let part = study.only_experiments(&["few".to_string()]).unwrap();
    assert_eq!(part.subset, vec!["few".to_string()]);
    assert_eq!(part.spec.experiments.len(), 1);
    assert!(part.spec.timing.is_none() && part.spec.patterns.is_none());
    // the scene "few" uses keeps its check against another renderer
    assert!(part.scene("tiny").unwrap().external_reference.is_some());
    let q = part.quick();
    assert_eq!(q.subset, part.subset);
    let opts = StudyOptions {
        quick: true,
        ..common::quiet_options(dir.path().join("out"))
    };
    let outcome = run_loaded_study(&q, &opts, &NyquistBackend::new()).unwrap();
    assert!(
        outcome
            .summary
            .configs
            .iter()
            .all(|c| c.experiment == "few")
    );
    let html = std::fs::read_to_string(dir.path().join("out/report/index.html")).unwrap();
    assert!(html.contains("Part of the study") && html.contains("experiment(s) few;"));
    assert!(!html.contains("id=\"exp-curve\"") && !html.contains("id=\"timing\""));
}

#[test]
fn quick_tiny_study_reports_intervals_plots_banner_and_findings() {
    let dir = tempfile::tempdir().unwrap();
    let scene = tiny_scene(dir.path());
    // "another renderer": nyquist itself at 12×8, so the check must render at that size
    let job = nyquist_study::RenderJob {
        scene: scene.clone(),
        pbrt_version: 3,
        sampler: nyquist_study::PluginConfig::new("random"),
        spp: 16,
        filter: None,
        integrator: None,
        light_samples: None,
        resolution: Some([12, 8]),
        crop_window: None,
        seed: 99,
    };
    use nyquist_study::RenderBackend;
    let img = NyquistBackend::new().render(&job).unwrap();
    nyquist_render::write_image(&img.image, &dir.path().join("other.exr")).unwrap();
    let path = dir.path().join("tiny.toml");
    std::fs::write(&path, study_text()).unwrap();
    let study = Study::load(&path).unwrap().quick();
    assert!(
        study
            .reductions
            .iter()
            .any(|r| r.contains("tiny 24×16 → 12×8")),
        "{:?}",
        study.reductions
    );
    assert!(
        study
            .reductions
            .iter()
            .any(|r| r.contains("curve drops 16")),
        "{:?}",
        study.reductions
    );
    assert!(
        study
            .reductions
            .iter()
            .any(|r| r.contains("cut to 3 (from 4)")),
        "{:?}",
        study.reductions
    );
    let opts = StudyOptions {
        quick: true,
        ..common::quiet_options(dir.path().join("out"))
    };
    let outcome = run_loaded_study(&study, &opts, &NyquistBackend::new()).unwrap();
    assert!(outcome.failures.is_empty(), "{:?}", outcome.failures);
    let report = dir.path().join("out/report");
    let html = std::fs::read_to_string(report.join("index.html")).unwrap();

    // seeds and intervals: 3 seeds per configuration, 2 × 4 levels in "curve"
    let curve: Vec<_> = outcome
        .summary
        .configs
        .iter()
        .filter(|c| c.experiment == "curve")
        .collect();
    assert_eq!(curve.len(), 8);
    for c in &curve {
        assert_eq!(c.seeds.len(), 3);
        let i = c.summary.rmse.unwrap();
        assert_eq!(i.n, 3);
        let vals: Vec<f64> = c.seeds.iter().map(|s| s.rmse.unwrap()).collect();
        assert!((i.mean - vals.iter().sum::<f64>() / 3.0).abs() < 1e-12);
        assert!(i.half.unwrap() > 0.0, "independent seeds differ");
        assert!(
            c.seeds
                .iter()
                .all(|s| s.flip.is_some_and(|f| f > 0.0 && f < 1.0))
        );
    }
    // plots only where every line has four or more levels
    assert!(report.join("plots/curve-rmse.svg").is_file());
    assert!(report.join("plots/curve-relmse.svg").is_file());
    assert!(report.join("plots/curve-time.svg").is_file());
    assert!(!report.join("plots/few-rmse.svg").exists());
    assert!(html.contains("Fewer than 4 spp levels per line (1 and 4)"));
    let svg = std::fs::read_to_string(report.join("plots/curve-rmse.svg")).unwrap();
    assert!(
        svg.contains("jittered (slope") && svg.contains(" ± "),
        "fit with standard error in the legend"
    );
    assert!(
        svg.contains(">slope -0.5</text>") && svg.contains(">slope -1</text>"),
        "reference slopes"
    );
    // error spectra: one plot per spp level of each two-sampler experiment, one line
    // per sampler; every seed has its spectrum up to 0.5 cycles per pixel
    for spp in [1, 2, 4, 8] {
        let svg = std::fs::read_to_string(report.join(format!("plots/curve-spectrum-{spp}.svg")))
            .unwrap();
        assert!(svg.contains(">jittered</text>") && svg.contains(">random</text>"));
    }
    assert!(report.join("plots/few-spectrum-4.svg").is_file());
    assert!(html.contains("<h3>Error spectra</h3>") && html.contains("low-freq. power"));
    for c in &curve {
        for s in &c.seeds {
            assert!(!s.error_spectrum.is_empty());
            assert!(
                s.error_spectrum
                    .iter()
                    .all(|&(f, p)| f > 0.0 && f <= 0.5 && p.is_finite() && p >= 0.0)
            );
            assert!(
                s.low_frequency_power
                    .is_some_and(|p| p > 0.0 && p.is_finite())
            );
        }
        assert_eq!(c.summary.low_frequency_power.unwrap().n, 3);
    }
    // captions and titles from the rendered configuration
    assert!(html.contains("Convergence at 1, 2, 4 and 8 spp over 3 seeds"));
    assert!(html.contains("Rendered at 12×8 against 32 spp."));
    assert!(html.contains("Times at 12×8."));
    assert!(html.contains("16 per pixel over 2×2 pixels."));
    // quick banner lists the reductions
    assert!(html.contains("Quick version: what was reduced"));
    let escape = |t: &str| {
        t.replace('&', "&amp;")
            .replace('\'', "&#x27;")
            .replace('"', "&quot;")
            .replace('/', "&#x2f;")
    };
    for r in &study.reductions {
        assert!(html.contains(&escape(r)), "{r}");
    }
    // the external check ran at the other image's size and measured it
    assert!(html.contains("id=\"external\"") && html.contains("<td>12×8</td>"));
    // table of contents from the model: every section anchor has an entry
    for id in [
        "findings",
        "metrics-def",
        "exp-curve",
        "exp-few",
        "timing",
        "patterns",
        "external",
        "compare",
    ] {
        assert!(
            html.contains(&format!("<a href=\"#{id}\">")),
            "toc entry {id}"
        );
        assert!(html.contains(&format!("id=\"{id}\"")), "section {id}");
    }
    // findings: the net checks and the rankings are there, computed
    let f = &outcome.summary.findings;
    assert!(
        f.iter()
            .any(|x| x.text.contains("true-net variant") && x.ok == Some(true))
    );
    assert!(f.iter().any(
        |x| x.text.contains("study's Larcher–Pillichshammer variant")
            && x.ok == Some(false)
            && x.text.contains("for m = 1–2 only, not for m = 3–12")
    ));
    assert!(
        f.iter().any(|x| x.text.starts_with("tiny, 4 spp")),
        "{:?}",
        f.iter().map(|x| &x.text).collect::<Vec<_>>()
    );
    assert!(
        f.iter()
            .any(|x| x.text.contains("samples take dimensions 5–")),
        "{:?}",
        f.iter().map(|x| &x.text).collect::<Vec<_>>()
    );
    // results.json: every configuration and seed with its metrics
    let results: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(report.join("results.json")).unwrap())
            .unwrap();
    assert_eq!(results["schema"], "nyquist-study-results/2");
    assert_eq!(results["relmse_epsilon"], 0.01);
    let configs = results["configurations"].as_array().unwrap();
    assert_eq!(configs.len(), outcome.summary.configs.len());
    let s0 = &configs[0]["seeds"][0];
    for k in [
        "seed",
        "key",
        "rmse",
        "rel_mse",
        "rel_mse_trimmed",
        "mae",
        "flip",
        "rel_mse_worst_share",
        "seconds",
        "efficiency",
    ] {
        assert!(!s0[k].is_null(), "seed field {k}");
    }
    assert!(configs[0]["summary"]["rmse"]["half"].as_f64().unwrap() > 0.0);
    assert_eq!(results["timing"]["rows"].as_array().unwrap().len(), 2);
    // the page works offline: no external resources
    assert!(!html.contains("src=\"http") && !html.contains("href=\"http"));
    // a second run renders nothing
    let again = run_loaded_study(&study, &opts, &NyquistBackend::new()).unwrap();
    assert_eq!(again.rendered, 0);
}
