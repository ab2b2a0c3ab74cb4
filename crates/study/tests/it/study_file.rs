//! The study file format: errors name the file and the key; the shipped seed
//! study loads and expands into the expected renders.

use crate::common;

use std::path::Path;

use nyquist_study::{Study, StudyError, plan::plan};

const BASE: &str = r#"
[study]
name = "t"
title = "T"
[[sampler]]
label = "jittered"
name = "stratified"
params = { jitter = true }
[[scene]]
id = "board"
path = "board.pbrt"
pbrt_version = 1
reference = { sampler = "jittered", spp = 64 }
[scene.crops.top]
window = [0.0, 1.0, 0.0, 0.5]
"#;

fn err(text: &str) -> String {
    match Study::from_toml(Path::new("studies/t.toml"), text) {
        Ok(_) => panic!("expected an error"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn unknown_key_names_file_and_key() {
    let msg = err(&format!(
        "{BASE}\n[[experiment]]\nid = \"e\"\ntitle = \"E\"\nscene = \"board\"\nsamplers = [\"jittered\"]\nspp = [1]\nsppp = [2]\n"
    ));
    assert!(msg.starts_with("studies/t.toml"), "{msg}");
    assert!(msg.contains("sppp"), "{msg}");
    assert!(msg.contains("unknown field"), "{msg}");
}

#[test]
fn unknown_key_in_nested_table() {
    let msg = err(&BASE.replace(
        "window = [0.0, 1.0, 0.0, 0.5]",
        "window = [0.0, 1.0, 0.0, 0.5]\nzoom = 4",
    ));
    assert!(
        msg.contains("studies/t.toml") && msg.contains("zoom"),
        "{msg}"
    );
}

#[test]
fn unknown_top_level_table() {
    let msg = err(&format!("{BASE}\n[report]\nx = 1\n"));
    assert!(msg.contains("report"), "{msg}");
}

#[test]
fn syntax_error_has_line() {
    let msg = err("[study\nname = 1");
    assert!(
        msg.contains("studies/t.toml") && msg.contains("line 1"),
        "{msg}"
    );
}

#[test]
fn undefined_references_are_named() {
    let e = |body: &str| {
        err(&format!(
            "{BASE}\n[[experiment]]\nid = \"e\"\ntitle = \"E\"\n{body}"
        ))
    };
    let msg = e("scene = \"nowhere\"\nsamplers = [\"jittered\"]\nspp = [1]");
    assert!(
        msg.contains("experiment \"e\"") && msg.contains("\"nowhere\""),
        "{msg}"
    );
    let msg = e("scene = \"board\"\nsamplers = [\"sobol\"]\nspp = [1]");
    assert!(
        msg.contains("\"sobol\" is not a [[sampler]] label") && msg.contains("jittered"),
        "{msg}"
    );
    let msg = e("scene = \"board\"\nsamplers = [\"jittered\"]\nspp = [1]\ncrops = [\"bottom\"]");
    assert!(msg.contains("\"bottom\" is not a crop"), "{msg}");
    let msg = e(
        "scene = \"board\"\nsamplers = [\"jittered\"]\nspp = [1, 16]\nlight_samples = [16]\npairing = \"zip\"",
    );
    assert!(msg.contains("equal length"), "{msg}");
    let msg = e("scene = \"board\"\nsamplers = [\"jittered\"]\nspp = [0]");
    assert!(msg.contains("spp"), "{msg}");
}

#[test]
fn bad_questions_are_named() {
    let exp = "\n[[experiment]]\nid = \"shadow\"\ntitle = \"E\"\nscene = \"board\"\nsamplers = [\"jittered\"]\nspp = [4, 16]\n";
    let q = |body: &str| err(&format!("{BASE}{exp}\n[[question]]\ntext = \"Q?\"\n{body}"));
    let msg = q("experiments = [\"shadw\"]\nbaseline = [\"jittered\"]");
    assert!(
        msg.contains("question 1: experiments: \"shadw\" is not an [[experiment]] id; did you mean \"shadow\"?"),
        "{msg}"
    );
    let msg = q("experiments = [\"shadow\"]\nbaseline = [\"zsobol\"]");
    assert!(
        msg.contains("question 1: baseline: \"zsobol\" is not a sampler of experiment \"shadow\""),
        "{msg}"
    );
    let msg = q("experiments = [\"shadow\"]\nspp = [64]\nbaseline = [\"jittered\"]");
    assert!(
        msg.contains("question 1: spp: experiment \"shadow\" has no 64 spp level"),
        "{msg}"
    );
    let msg = q("experiments = []\nbaseline = [\"jittered\"]");
    assert!(msg.contains("must not be empty"), "{msg}");
}

#[test]
fn bad_crop_window_is_rejected() {
    let msg = err(&BASE.replace("[0.0, 1.0, 0.0, 0.5]", "[0.5, 0.2, 0.0, 0.5]"));
    assert!(msg.contains("crops.top.window"), "{msg}");
}

#[test]
fn a_bad_film_crop_window_is_rejected() {
    let msg = err(&format!(
        "{BASE}\n[[experiment]]\nid = \"e\"\ntitle = \"E\"\nscene = \"board\"\nsamplers = [\"jittered\"]\nspp = [1]\ncrop_window = [0.2, 0.8, 0.9, 0.1]\n"
    ));
    assert!(
        msg.contains(
            "experiment \"e\": crop_window = [0.2, 0.8, 0.9, 0.1]: expected [x0, x1, y0, y1]"
        ),
        "{msg}"
    );
}

#[test]
fn a_bad_caption_template_names_the_key() {
    let msg = err(&format!(
        "{BASE}\n[[experiment]]\nid = \"e\"\ntitle = \"E {{{{ spp \"\nscene = \"board\"\nsamplers = [\"jittered\"]\nspp = [1]\n"
    ));
    assert!(
        msg.starts_with("studies/t.toml: experiment \"e\": title: not a valid template"),
        "{msg}"
    );
}

#[test]
fn missing_file_is_an_error() {
    let e = Study::load(Path::new("/nonexistent/study.toml")).unwrap_err();
    assert!(matches!(e, StudyError::ReadStudy { .. }));
    assert!(e.to_string().contains("/nonexistent/study.toml"));
}

#[test]
fn seed_study_loads_and_expands() {
    let path = common::studies_dir().join("seed.toml");
    let study = Study::load(&path).expect("seed.toml is valid");
    let s = &study.spec;
    assert_eq!(s.scenes.len(), 3);
    for scene in &s.scenes {
        assert!(
            study.scene_path(scene).is_file(),
            "scene file of {} exists",
            scene.id
        );
    }
    let p = plan(&study);
    let count = |id: &str| p.runs.iter().filter(|r| r.experiment == id).count();
    // [study] seeds = 8: every experiment renders seeds 0..7
    assert!(
        s.experiments
            .iter()
            .all(|e| e.seeds == (0..8).collect::<Vec<u64>>())
    );
    assert_eq!(count("checker-uniform-vs-jittered"), 2 * 8);
    assert_eq!(count("checker-supersampling"), 3 * 2 * 8);
    assert_eq!(count("checker-hammersley"), 4 * 2 * 8);
    assert_eq!(count("buddha-hammersley-rotation"), 3 * 8);
    assert_eq!(count("image-vs-light-samples"), 2 * 2 * 8);
    assert_eq!(count("filters"), 2 * 8);
    assert_eq!(count("checker-convergence"), 9 * 7 * 8);
    // 1 image × 16 light and 16 image × 1 light, paired
    let pairs: Vec<(u32, Option<u32>)> = p
        .runs
        .iter()
        .filter(|r| {
            r.experiment == "image-vs-light-samples" && r.sampler == "jittered" && r.seed == 0
        })
        .map(|r| (r.spp, r.light_samples))
        .collect();
    assert_eq!(pairs, vec![(1, Some(16)), (16, Some(1))]);
    // the timing table: 6 samplers × 1, 4, 16, 64 spp at 600x600
    assert_eq!(p.timing.len(), 6 * 4);
    assert!(
        p.timing
            .iter()
            .all(|t| t.job.resolution == Some([600, 600]))
    );
    // references are shared: the checkerboard experiments use the scene's filter,
    // so all of them share one reference; the two filters get one each.
    let refs = |scene: &str| {
        let mut v: Vec<_> = p
            .runs
            .iter()
            .filter(|r| r.job.scene.ends_with(scene))
            .map(|r| r.reference.clone())
            .collect();
        v.dedup();
        let mut u = Vec::new();
        for r in v {
            if !u.contains(&r) {
                u.push(r);
            }
        }
        u.len()
    };
    assert_eq!(refs("checkerboard.pbrt"), 1);
    assert_eq!(refs("buddha.pbrt"), 3); // scene filter, box, mitchell
    assert_eq!(refs("killeroo-simple.pbrt"), 1);
}

#[test]
fn quick_reduces_the_same_study() {
    let study = Study::load(&common::studies_dir().join("seed.toml")).unwrap();
    let q = study.quick();
    assert!(q.quick);
    let board = q.scene("checkerboard").unwrap();
    assert_eq!(board.resolution, Some([70, 70]));
    assert_eq!(board.reference.spp, 32);
    assert_eq!(q.scene("buddha").unwrap().reference.light_samples, Some(4));
    let t = q.spec.timing.as_ref().unwrap();
    assert_eq!(t.spp, vec![1, 4, 16]);
    assert_eq!(t.resolution, Some([210, 210]));
    assert!(q.spec.experiments.iter().all(|e| e.seeds.len() == 3));
    // the banner's list names every reduction with its values
    let r = q.reductions.join("\n");
    for part in [
        "Resolution × 0.35: checkerboard 200×200 → 70×70, buddha 256×512 → 90×179, killeroo 300×300 → 105×105.",
        "References capped at 32 spp: checkerboard 256 → 32, buddha 64 → 32, killeroo 64 → 32.",
        "References' light samples capped: buddha 16 → 4, killeroo 16 → 4.",
        "checker-convergence drops 32, 64",
        "Light samples capped at 16: filters 64 → 16.",
        "Seeds per configuration cut to 3 (from 8) in 11 experiment(s).",
        "Timing renders at 210×210 instead of 600×600.",
        "Timing table without the 64 spp column(s).",
    ] {
        assert!(r.contains(part), "{part}\n---\n{r}");
    }
    assert!(study.reductions.is_empty());
    assert_eq!(q.spec.experiments.len(), study.spec.experiments.len());
    let zip = q
        .spec
        .experiments
        .iter()
        .find(|e| e.id == "image-vs-light-samples")
        .unwrap();
    assert_eq!(
        (zip.spp.clone(), zip.light_samples.clone()),
        (vec![1, 16], vec![16, 1])
    );
    let filters = q
        .spec
        .experiments
        .iter()
        .find(|e| e.id == "filters")
        .unwrap();
    assert_eq!(filters.light_samples, vec![16]);
}

#[test]
fn quick_scales_a_scene_that_keeps_its_files_film() {
    // The tiny scene's file asks for 24×16 and the study gives no resolution.
    let dir = tempfile::tempdir().unwrap();
    common::tiny_scene(dir.path());
    let path = dir.path().join("t.toml");
    let text = BASE.replace(
        "path = \"board.pbrt\"\npbrt_version = 1",
        "path = \"scene/tiny.pbrt\"\npbrt_version = 3",
    ) + "[quick]\nresolution_scale = 0.5\n";
    std::fs::write(&path, text).unwrap();
    let study = Study::load(&path).unwrap();
    assert_eq!(study.scene("board").unwrap().resolution, None);
    let q = study.quick();
    assert_eq!(q.scene("board").unwrap().resolution, Some([12, 8]));
    let r = q.reductions.join("\n");
    assert!(r.contains("board 24×16 → 12×8"), "{r}");
}

#[test]
fn a_sample_count_in_sampler_params_is_refused() {
    // The spp of each experiment sets the count (the registry's rule); a count among the
    // sampler's parameters would be silently replaced, so it is an error.
    for key in ["pixelsamples = 4", "xsamples = 2", "ysamples = 2"] {
        let msg = err(&BASE.replace(
            "params = { jitter = true }",
            &format!("params = {{ {key} }}"),
        ));
        let name = key.split(' ').next().unwrap();
        assert!(
            msg.contains(&format!("sampler \"jittered\": params.{name}:")) && msg.contains("spp"),
            "{msg}"
        );
    }
}

/// Paths that start with `$NYQUIST_SHARED` resolve under the shared folder
/// (scene files and external references alike); other relative paths
/// against the study file's folder, absolute ones as they are.
#[test]
fn shared_prefix_resolves_under_the_shared_folder() {
    use nyquist_study::spec::{SHARED_PREFIX, resolve_in};
    let (base, shared) = (Path::new("studies"), Path::new("/data/shared"));
    for (path, want) in [
        (
            "$NYQUIST_SHARED/scenes/a/b.pbrt",
            "/data/shared/scenes/a/b.pbrt",
        ),
        ("../scenes/b.pbrt", "studies/../scenes/b.pbrt"),
        ("/abs/b.pbrt", "/abs/b.pbrt"),
        // Only a whole first component counts.
        ("$NYQUIST_SHAREDX/b.pbrt", "studies/$NYQUIST_SHAREDX/b.pbrt"),
    ] {
        assert_eq!(
            resolve_in(base, shared, Path::new(path)),
            Path::new(want),
            "{path}"
        );
    }
    let text = BASE.replace(
        "path = \"board.pbrt\"",
        &format!(
            "path = \"{SHARED_PREFIX}/scenes/board.pbrt\"\nexternal_reference = {{ path = \"{SHARED_PREFIX}/references/board.exr\", label = \"x\" }}"
        ),
    );
    let study = Study::from_toml(Path::new("studies/t.toml"), &text).unwrap();
    let scene = study.scene("board").unwrap();
    let shared = nyquist_scene::shared_folder();
    assert_eq!(study.scene_path(scene), shared.join("scenes/board.pbrt"));
    let ext = scene.external_reference.as_ref().unwrap();
    assert_eq!(
        study.resolve(&ext.path),
        shared.join("references/board.exr")
    );
}

/// The shipped studies name the shared scenes through the prefix, so that
/// `NYQUIST_SHARED` moves them with the tests' scenes.
#[test]
fn shipped_studies_find_their_scenes_in_the_shared_folder() {
    for name in ["seed.toml", "samplers.toml", "pbrt-v4.toml"] {
        let study = Study::load(&common::studies_dir().join(name)).unwrap();
        for scene in &study.spec.scenes {
            let p = study.scene_path(scene);
            assert!(
                p.starts_with(nyquist_scene::shared_folder()) || !scene.path.starts_with(".."),
                "{name}: {} resolves to {}",
                scene.path.display(),
                p.display()
            );
            assert!(p.is_file(), "{name}: {} not found", p.display());
        }
    }
}
