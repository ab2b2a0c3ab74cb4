//! The render cache: an unchanged job is not rendered again, a changed
//! parameter is, results survive a restart, and keys are stable. Renders
//! are real (a tiny scene); a counting wrapper of the renderer tells how
//! many were made.

use std::path::PathBuf;

use crate::common::{self, Counting, tiny_scene};

use nyquist_study::cache::{Cache, cache_key, canonical_job_text};
use nyquist_study::plan::plan;
use nyquist_study::runner::{Progress, render_all};
use nyquist_study::{
    NyquistBackend, ParamValue, PluginConfig, RenderBackend, RenderJob, Study, StudyOptions,
    run_loaded_study,
};

fn job() -> RenderJob {
    RenderJob {
        scene: PathBuf::from("/somewhere/board.pbrt"),
        pbrt_version: 1,
        sampler: PluginConfig::new("stratified").with("jitter", ParamValue::Bool(true)),
        spp: 4,
        filter: Some(PluginConfig::new("box")),
        integrator: None,
        light_samples: None,
        resolution: Some([16, 16]),
        crop_window: None,
        seed: 0,
    }
}

#[test]
fn key_is_stable_and_sensitive() {
    let j = job();
    let k = cache_key(&j, "0123456789abcdef", "synthetic/1");
    assert_eq!(k.len(), 16);
    // the same job in another checkout (other folder) has the same key
    let mut moved = j.clone();
    moved.scene = PathBuf::from("/elsewhere/else/board.pbrt");
    assert_eq!(cache_key(&moved, "0123456789abcdef", "synthetic/1"), k);
    // parameter order in the map does not matter (canonical, sorted)
    let mut a = j.clone();
    a.sampler = PluginConfig::new("stratified")
        .with("b", ParamValue::Int(1))
        .with("a", ParamValue::Int(2));
    let mut b = j.clone();
    b.sampler = PluginConfig::new("stratified")
        .with("a", ParamValue::Int(2))
        .with("b", ParamValue::Int(1));
    assert_eq!(
        canonical_job_text(&a, "d", "x"),
        canonical_job_text(&b, "d", "x")
    );
    // every field, the scene content and the backend change the key
    let mut changed = Vec::new();
    let mut c = j.clone();
    c.spp = 8;
    changed.push(cache_key(&c, "0123456789abcdef", "synthetic/1"));
    let mut c = j.clone();
    c.seed = 1;
    changed.push(cache_key(&c, "0123456789abcdef", "synthetic/1"));
    let mut c = j.clone();
    c.sampler
        .params
        .insert("jitter".into(), ParamValue::Bool(false));
    changed.push(cache_key(&c, "0123456789abcdef", "synthetic/1"));
    let mut c = j.clone();
    c.light_samples = Some(16);
    changed.push(cache_key(&c, "0123456789abcdef", "synthetic/1"));
    let mut c = j.clone();
    c.filter = None;
    changed.push(cache_key(&c, "0123456789abcdef", "synthetic/1"));
    changed.push(cache_key(&j, "0123456789abcdee", "synthetic/1"));
    changed.push(cache_key(&j, "0123456789abcdef", "nyquist/1"));
    for k2 in &changed {
        assert_ne!(k2, &k);
    }
    // Pin the key so that an accidental change of the canonical form (which
    // would orphan every cached render) is noticed.
    assert_eq!(
        canonical_job_text(&j, "0123456789abcdef", "synthetic/1"),
        r#"{"schema":"nyquist-study-cache/1","backend":"synthetic/1","scene_file":"board.pbrt","scene_digest":"0123456789abcdef","job":{"scene":"board.pbrt","pbrt_version":1,"sampler":{"name":"stratified","params":{"jitter":true}},"spp":4,"filter":{"name":"box","params":{}},"integrator":null,"light_samples":null,"resolution":[16,16],"crop_window":null,"seed":0}}"#
    );
}

#[test]
fn store_then_load_round_trips() {
    let dir = tempfile::tempdir().unwrap();
    let cache = Cache::open(&dir.path().join("c")).unwrap();
    let mut j = job();
    j.scene = tiny_scene(dir.path());
    let image = NyquistBackend::new().render(&j).unwrap();
    let canonical = canonical_job_text(&j, "d", "synthetic/1");
    let key = cache_key(&j, "d", "synthetic/1");
    assert!(cache.load(&key, &canonical).is_none());
    cache
        .store(&key, &canonical, &j, "d", "synthetic/1", &image)
        .unwrap();
    let (back, meta) = cache.load(&key, &canonical).expect("cached");
    let rgb = |i: &nyquist_study::Render| {
        i.image
            .pixels
            .iter()
            .map(|p| [p[0], p[1], p[2]])
            .collect::<Vec<_>>()
    };
    assert_eq!(rgb(&back), rgb(&image));
    assert_eq!(back.array_dimensions, image.array_dimensions);
    assert!(
        !image.array_dimensions.is_empty(),
        "direct lighting requests arrays"
    );
    assert_eq!(back.seconds, image.seconds);
    assert_eq!(meta.job, j);
    assert!(cache.image_path(&key).is_file() && cache.meta_path(&key).is_file());
    // a different canonical text under the same key (a collision) is not accepted
    assert!(cache.load(&key, "something else").is_none());
    // no temporary file is left behind by the atomic writes
    let names: Vec<String> = std::fs::read_dir(dir.path().join("c"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names.len(), 3, "{names:?}"); // CACHEDIR.TAG, key.exr, key.json
}

fn tiny_study(dir: &std::path::Path, sampler_params: &str) -> Study {
    tiny_scene(dir);
    let text = format!(
        r#"
[study]
name = "tiny"
title = "Tiny"
[[sampler]]
label = "jittered"
name = "stratified"
params = {sampler_params}
[[sampler]]
label = "random"
name = "random"
[[scene]]
id = "board"
path = "scene/tiny.pbrt"
pbrt_version = 3
resolution = [16, 12]
reference = {{ sampler = "random", spp = 64 }}
[scene.crops.left]
window = [0.0, 0.5, 0.0, 1.0]
[[experiment]]
id = "e"
title = "E"
scene = "board"
samplers = ["jittered", "random"]
spp = [1, 4]
"#
    );
    let path = dir.join("tiny.toml");
    std::fs::write(&path, &text).unwrap();
    Study::load(&path).unwrap()
}

#[test]
fn unchanged_jobs_are_not_rendered_again_and_changed_ones_are() {
    let dir = tempfile::tempdir().unwrap();
    let cache = Cache::open(&dir.path().join("cache")).unwrap();
    let backend = Counting::default();
    let study = tiny_study(dir.path(), "{ jitter = true }");
    // 1 reference + 2 samplers × 2 spp
    render_all(&plan(&study), &cache, &backend, Progress::Never).unwrap();
    assert_eq!(backend.calls.get(), 5);
    // the same study again: everything from the cache
    let set = render_all(&plan(&study), &cache, &backend, Progress::Never).unwrap();
    assert_eq!(backend.calls.get(), 5);
    assert!(set.iter().all(|(_, r)| r.cached && r.image.is_ok()));
    // one sampler parameter changed: only that sampler's two images re-render
    let study2 = tiny_study(dir.path(), "{ jitter = false }");
    render_all(&plan(&study2), &cache, &backend, Progress::Never).unwrap();
    assert_eq!(backend.calls.get(), 7);
    // the scene file changed: everything re-renders
    let scene = dir.path().join("scene/tiny.pbrt");
    let text = std::fs::read_to_string(&scene).unwrap();
    std::fs::write(&scene, format!("# edited\n{text}")).unwrap();
    render_all(&plan(&study2), &cache, &backend, Progress::Never).unwrap();
    assert_eq!(backend.calls.get(), 12);
}

#[test]
fn a_study_resumes_after_an_interruption() {
    let dir = tempfile::tempdir().unwrap();
    let study = tiny_study(dir.path(), "{ jitter = true }");
    let opts = common::quiet_options(dir.path().join("out"));
    // a first run that stopped after the reference and one image: simulate by
    // rendering a sub-plan into the same cache
    let cache = Cache::open(&dir.path().join("out/cache")).unwrap();
    let mut partial = plan(&study);
    partial.runs.truncate(1);
    let first = Counting::default();
    render_all(&partial, &cache, &first, Progress::Never).unwrap();
    assert_eq!(first.calls.get(), 2);
    let second = Counting::default();
    let outcome = run_loaded_study(&study, &opts, &second).unwrap();
    assert_eq!(second.calls.get(), 3);
    assert_eq!((outcome.rendered, outcome.cached), (3, 2));
    assert!(outcome.failures.is_empty());
    // --rerender-style: everything again, cache overwritten
    let third = Counting::default();
    let forced = StudyOptions {
        rerender: true,
        ..opts.clone()
    };
    let outcome = run_loaded_study(&study, &forced, &third).unwrap();
    assert_eq!(
        (third.calls.get(), outcome.rendered, outcome.cached),
        (5, 5, 0)
    );
    let fourth = Counting::default();
    run_loaded_study(&study, &opts, &fourth).unwrap();
    assert_eq!(fourth.calls.get(), 0);
}

#[test]
fn opening_a_cache_deletes_only_temporaries_older_than_a_day() {
    let dir = tempfile::tempdir().unwrap();
    let old = dir.path().join(".0123456789abcdef.exr.host.4242.7.tmp");
    let fresh = dir.path().join(".fedcba9876543210.exr.host.4243.1.tmp");
    let hidden = dir.path().join(".keep");
    for p in [&old, &fresh, &hidden] {
        std::fs::write(p, b"partial").unwrap();
    }
    let two_days = std::time::Duration::from_secs(2 * 24 * 3600);
    let then = std::time::SystemTime::now() - two_days;
    for p in [&old, &hidden] {
        std::fs::File::options()
            .write(true)
            .open(p)
            .unwrap()
            .set_modified(then)
            .unwrap();
    }
    Cache::open(dir.path()).unwrap();
    assert!(!old.exists(), "a writer killed two days ago left it");
    assert!(fresh.exists(), "it may belong to a live writer");
    assert!(hidden.exists(), "not a temporary file");
}
