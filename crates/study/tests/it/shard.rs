//! Sharding a study: every job in exactly one shard, the split fixed by the
//! study and N alone, within Graham's bound of the mean, references first;
//! shards rendered into one cache in any order give the same cache files
//! and the same results as one machine; a report from an incomplete cache
//! lists what is missing; a damaged or half-written entry is not trusted.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use crate::common::{Counting, studies_dir, tiny_scene};

use nyquist_study::cache::{Cache, CacheMeta};
use nyquist_study::listing::plan_listing;
use nyquist_study::plan::{JobRole, PlannedJob, plan};
use nyquist_study::report::results::without_clock;
use nyquist_study::shard::{assign, rays, shard_costs, shard_jobs};
use nyquist_study::{
    NyquistBackend, RenderBackend, Shard, Study, StudyError, StudyOptions, report_from_cache,
    run_loaded_shard, run_loaded_study,
};

fn seed_study(quick: bool) -> Study {
    let s = Study::load(&studies_dir().join("seed.toml")).unwrap();
    if quick { s.quick() } else { s }
}

/// The largest unit the split cannot divide: one job, or all timing jobs
/// together.
fn largest_unit(jobs: &[PlannedJob]) -> u64 {
    let timing: u64 = jobs
        .iter()
        .filter(|j| j.role == JobRole::Timing)
        .map(|j| j.cost)
        .sum();
    jobs.iter()
        .filter(|j| j.role != JobRole::Timing)
        .map(|j| j.cost)
        .max()
        .unwrap_or(0)
        .max(timing)
}

#[test]
fn seed_study_splits_into_disjoint_balanced_shards() {
    for quick in [true, false] {
        let jobs = plan(&seed_study(quick)).planned_jobs();
        let total: u64 = jobs.iter().map(|j| j.cost).sum();
        let largest = largest_unit(&jobs);
        for n in 1..=16u32 {
            let owner = assign(&jobs, n);
            assert_eq!(owner, assign(&jobs, n), "deterministic");
            let mut seen = vec![0u32; jobs.len()];
            for i in 1..=n {
                let mine = shard_jobs(&jobs, Shard { index: i, count: n });
                for &j in &mine {
                    seen[j] += 1;
                    assert_eq!(owner[j] + 1, i);
                }
                // references first, then the rest, each in plan order
                let first_other = mine
                    .iter()
                    .position(|&j| jobs[j].role != JobRole::Reference)
                    .unwrap_or(mine.len());
                assert!(
                    mine[first_other..]
                        .iter()
                        .all(|&j| jobs[j].role != JobRole::Reference)
                );
                assert!(mine[..first_other].windows(2).all(|w| w[0] < w[1]));
                assert!(mine[first_other..].windows(2).all(|w| w[0] < w[1]));
            }
            assert!(seen.iter().all(|&c| c == 1), "quick={quick} n={n}");
            let costs = shard_costs(&jobs, n);
            assert_eq!(costs.iter().sum::<u64>(), total);
            let max = *costs.iter().max().unwrap();
            // Graham's bound for greedy list scheduling
            assert!(
                max as f64 <= total as f64 / n as f64 + largest as f64,
                "quick={quick} n={n}: max {max}, mean {}, largest unit {largest}",
                total / n as u64
            );
            // every timing render on one shard (one machine's times)
            let timing_shards: std::collections::BTreeSet<u32> = jobs
                .iter()
                .zip(&owner)
                .filter(|(j, _)| j.role == JobRole::Timing)
                .map(|(_, &s)| s)
                .collect();
            assert_eq!(timing_shards.len(), 1);
        }
    }
}

#[test]
fn seed_study_balance_at_4_and_16_shards() {
    // The figures of the README's cluster section (estimated cost).
    let study = seed_study(false);
    let id = NyquistBackend::new().id();
    let four = plan_listing(&study, &id, Some(Shard { index: 1, count: 4 }), None);
    let sixteen = plan_listing(
        &study,
        &id,
        Some(Shard {
            index: 1,
            count: 16,
        }),
        None,
    );
    assert_eq!(four.total_jobs, 933);
    assert!(four.balance.max_over_mean < 1.001, "{:?}", four.balance);
    // Graham's bound, and the seed study's figures (README): with the
    // scenes' cost_scale the timing unit no longer outweighs a shard's share
    let jobs = plan(&study).planned_jobs();
    for l in [&four, &sixteen] {
        let mean = l.total_cost as f64 / l.balance.count as f64;
        assert!(l.balance.max_over_mean <= 1.0 + largest_unit(&jobs) as f64 / mean);
    }
    assert!(
        sixteen.balance.max_over_mean < 1.001,
        "{:?}",
        sixteen.balance
    );
    // the largest job: a Buddha reference, 256×512 at 64 spp × 16 light
    // samples, 2.9 × its rays
    assert_eq!(
        four.largest_cost,
        (256.0f64 * 512.0 * 64.0 * 17.0 * 2.9).round() as u64
    );
}

fn tiny_study(dir: &Path) -> Study {
    tiny_scene(dir);
    let text = r#"
[study]
name = "tiny"
title = "Tiny"
seeds = 2
[[sampler]]
label = "jittered"
name = "stratified"
params = { jitter = true }
[[sampler]]
label = "random"
name = "random"
[[scene]]
id = "board"
path = "scene/tiny.pbrt"
pbrt_version = 3
resolution = [16, 12]
reference = { sampler = "random", spp = 64 }
[[experiment]]
id = "e"
title = "E"
scene = "board"
samplers = ["jittered", "random"]
spp = [1, 4]
[timing]
scene = "board"
samplers = ["jittered", "random"]
spp = [1, 2]
"#;
    let path = dir.join("tiny.toml");
    std::fs::write(&path, text).unwrap();
    Study::load(&path).unwrap()
}

/// Every file of a cache folder: name → bytes.
fn files(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| {
            let e = e.unwrap();
            (
                e.file_name().to_string_lossy().into_owned(),
                std::fs::read(e.path()).unwrap(),
            )
        })
        .collect()
}

fn results(report: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(report.join("results.json")).unwrap()).unwrap()
}

/// The cache's metadata files without their `seconds`.
fn metas(dir: &Path) -> BTreeMap<String, serde_json::Value> {
    files(dir)
        .into_iter()
        .filter(|(n, _)| n.ends_with(".json"))
        .map(|(n, b)| {
            let mut v: serde_json::Value = serde_json::from_slice(&b).unwrap();
            v.as_object_mut().unwrap().remove("seconds");
            (n, v)
        })
        .collect()
}

fn opts(out: PathBuf) -> StudyOptions {
    crate::common::quiet_options(out)
}

#[test]
fn shards_in_any_order_equal_one_machine() {
    let dir = tempfile::tempdir().unwrap();
    let study = tiny_study(dir.path());
    let one = run_loaded_study(
        &study,
        &opts(dir.path().join("one")),
        &NyquistBackend::new(),
    )
    .unwrap();
    assert!(one.failures.is_empty());
    let one_files = files(&dir.path().join("one/cache"));
    let one_results = without_clock(&results(&one.report_dir));
    assert!(!one_results["configurations"].as_array().unwrap().is_empty());
    let jobs = plan(&study).planned_jobs().len();
    for n in [1u32, 2, 3, 5] {
        let out = dir.path().join(format!("n{n}"));
        let o = opts(out.clone());
        let backend = Counting::default();
        // last shard first: the order of the shards does not matter
        let mut covered = 0;
        for i in (1..=n).rev() {
            let s = run_loaded_shard(&study, &o, &backend, Shard { index: i, count: n }).unwrap();
            assert!(s.failures.is_empty());
            assert_eq!((s.rendered, s.cached), (s.jobs.len(), 0));
            covered += s.jobs.len();
            // a shard writes no report
            assert!(!out.join("report").exists());
        }
        assert_eq!(covered, jobs);
        assert_eq!(backend.calls.get(), jobs, "each job rendered once");
        // a shard run again renders nothing
        let again = Counting::default();
        let s = run_loaded_shard(&study, &o, &again, Shard { index: 1, count: n }).unwrap();
        assert_eq!(
            (again.calls.get(), s.rendered, s.cached),
            (0, 0, s.jobs.len())
        );
        // the same cache files: images byte for byte, metadata but for seconds
        let sharded = files(&out.join("cache"));
        assert_eq!(
            sharded.keys().collect::<Vec<_>>(),
            one_files.keys().collect::<Vec<_>>(),
            "n={n}"
        );
        for (name, bytes) in &sharded {
            if name.ends_with(".exr") {
                assert!(bytes == &one_files[name], "n={n}: {name} differs");
            }
        }
        assert_eq!(
            metas(&out.join("cache")),
            metas(&dir.path().join("one/cache"))
        );
        let report = report_from_cache(&study, &o, &NyquistBackend::new().id()).unwrap();
        assert_eq!((report.rendered, report.cached), (0, jobs));
        assert_eq!(
            without_clock(&results(&report.report_dir)),
            one_results,
            "n={n}"
        );
    }
}

#[test]
fn report_from_an_incomplete_cache_lists_the_missing_jobs() {
    let dir = tempfile::tempdir().unwrap();
    let study = tiny_study(dir.path());
    let o = opts(dir.path().join("out"));
    let backend = NyquistBackend::new();
    let s1 = run_loaded_shard(&study, &o, &backend, Shard { index: 1, count: 3 }).unwrap();
    let s3 = run_loaded_shard(&study, &o, &backend, Shard { index: 3, count: 3 }).unwrap();
    let listing = plan_listing(
        &study,
        &backend.id(),
        Some(Shard { index: 2, count: 3 }),
        None,
    );
    let err = report_from_cache(&study, &o, &backend.id()).unwrap_err();
    let StudyError::Incomplete { total, missing, .. } = &err else {
        panic!("{err}")
    };
    assert_eq!(*total, listing.total_jobs);
    assert_eq!(*total, s1.jobs.len() + s3.jobs.len() + listing.jobs.len());
    // exactly shard 2's jobs, by index and key, in plan order
    let mut expected: Vec<&nyquist_study::listing::ListedJob> = listing.jobs.iter().collect();
    expected.sort_by_key(|j| j.index);
    assert_eq!(missing.len(), expected.len());
    for (m, j) in missing.iter().zip(expected) {
        let key = j.key.as_deref().unwrap();
        assert!(
            m.starts_with(&format!("job {} ({key}): tiny: ", j.index)),
            "{m}"
        );
    }
    let text = err.to_string();
    assert!(
        text.contains(&format!(
            "{} of the study's {total} render(s) are not in the cache",
            missing.len()
        )),
        "{text}"
    );
    assert!(!dir.path().join("out/report").exists(), "no half report");
}

#[test]
fn a_half_written_or_damaged_entry_is_not_trusted() {
    let dir = tempfile::tempdir().unwrap();
    let study = tiny_study(dir.path());
    let o = opts(dir.path().join("out"));
    let backend = NyquistBackend::new();
    run_loaded_shard(&study, &o, &backend, Shard { index: 1, count: 1 }).unwrap();
    let cache_dir = dir.path().join("out/cache");
    let cache = Cache::open(&cache_dir).unwrap();
    let listing = plan_listing(&study, &backend.id(), None, None);
    let keys: Vec<String> = listing
        .jobs
        .iter()
        .map(|j| j.key.clone().unwrap())
        .collect();
    let canonical = |k: &str| -> String {
        let m: CacheMeta =
            serde_json::from_str(&std::fs::read_to_string(cache.meta_path(k)).unwrap()).unwrap();
        m.canonical
    };
    let good = std::fs::read(cache.image_path(&keys[0])).unwrap();
    // 1. a killed writer's image without metadata (the marker written last)
    let c1 = canonical(&keys[1]);
    std::fs::remove_file(cache.meta_path(&keys[1])).unwrap();
    assert!(cache.load(&keys[1], &c1).is_none());
    // 2. a torn image under whole metadata: the digest does not match
    let c2 = canonical(&keys[2]);
    let img = std::fs::read(cache.image_path(&keys[2])).unwrap();
    std::fs::write(cache.image_path(&keys[2]), &img[..img.len() / 2]).unwrap();
    assert!(cache.load(&keys[2], &c2).is_none());
    // 3. same length, one byte changed
    let c3 = canonical(&keys[3]);
    let mut img = std::fs::read(cache.image_path(&keys[3])).unwrap();
    let last = img.len() - 1;
    img[last] ^= 1;
    std::fs::write(cache.image_path(&keys[3]), &img).unwrap();
    assert!(cache.load(&keys[3], &c3).is_none());
    // 4. metadata without a digest (another version's) is not trusted
    let c4 = canonical(&keys[4]);
    let mut meta: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(cache.meta_path(&keys[4])).unwrap()).unwrap();
    meta.as_object_mut().unwrap().remove("image_fnv1a");
    std::fs::write(cache.meta_path(&keys[4]), meta.to_string()).unwrap();
    assert!(cache.load(&keys[4], &c4).is_none());
    // 5. a stray temporary file of a killed writer is ignored
    std::fs::write(
        cache_dir.join(format!(".{}.exr.vm.1.0.tmp", keys[0])),
        b"partial",
    )
    .unwrap();
    assert!(cache.load(&keys[0], &canonical(&keys[0])).is_some());
    // the report sees exactly the four damaged entries as missing
    let err = report_from_cache(&study, &o, &backend.id()).unwrap_err();
    let StudyError::Incomplete { missing, .. } = &err else {
        panic!("{err}")
    };
    assert_eq!(missing.len(), 4, "{err}");
    // the rerun renders those four again and the cache is whole
    let counting = Counting::default();
    let s = run_loaded_shard(&study, &o, &counting, Shard { index: 1, count: 1 }).unwrap();
    assert_eq!((counting.calls.get(), s.rendered), (4, 4));
    report_from_cache(&study, &o, &backend.id()).unwrap();
    assert_eq!(std::fs::read(cache.image_path(&keys[0])).unwrap(), good);
    for k in &keys[1..5] {
        assert!(cache.load(k, &canonical(k)).is_some());
    }
}

#[test]
fn two_writers_of_one_key_leave_one_valid_entry() {
    // Two shards that both render a job (e.g. a task rerun while the first
    // still runs) write the same image bytes; the last rename wins and the
    // entry is valid whichever it is.
    let dir = tempfile::tempdir().unwrap();
    let study = tiny_study(dir.path());
    let backend = NyquistBackend::new();
    let listing = plan_listing(&study, &backend.id(), None, None);
    let job = plan(&study).planned_jobs()[0].job.clone();
    let key = listing.jobs[0].key.clone().unwrap();
    let cache = Cache::open(&dir.path().join("c")).unwrap();
    let a = backend.render(&job).unwrap();
    let b = NyquistBackend::new().render(&job).unwrap();
    assert_eq!(a.image, b.image);
    let canonical = nyquist_study::cache::canonical_job_text(
        &job,
        &nyquist_study::hash::scene_digest(&job.scene).unwrap(),
        &backend.id(),
    );
    let digest = nyquist_study::hash::scene_digest(&job.scene).unwrap();
    std::thread::scope(|s| {
        for r in [&a, &b] {
            let (cache, key, canonical, job, digest, id) =
                (&cache, &key, &canonical, &job, &digest, backend.id());
            s.spawn(move || {
                for _ in 0..20 {
                    cache.store(key, canonical, job, digest, &id, r).unwrap();
                }
            });
        }
    });
    let (back, _) = cache.load(&key, &canonical).expect("a valid entry");
    assert_eq!(back.image, a.image);
    let names: Vec<String> = files(&dir.path().join("c")).into_keys().collect();
    assert_eq!(names.len(), 3, "no temporary file left: {names:?}");
}

#[test]
fn cost_scale_weighs_a_scene_and_must_be_positive() {
    let dir = tempfile::tempdir().unwrap();
    let study = tiny_study(dir.path());
    let base = plan(&study).planned_jobs();
    assert!(base.iter().all(|j| j.cost == rays(&j.job)), "default 1");
    let text = std::fs::read_to_string(dir.path().join("tiny.toml")).unwrap();
    let with = |v: &str| {
        text.replace(
            "pbrt_version = 3\n",
            &format!("pbrt_version = 3\ncost_scale = {v}\n"),
        )
    };
    let p = dir.path().join("scaled.toml");
    std::fs::write(&p, with("2.5")).unwrap();
    let scaled = Study::load(&p).unwrap();
    let jobs = plan(&scaled).planned_jobs();
    assert_eq!(jobs.len(), base.len());
    for (a, b) in base.iter().zip(&jobs) {
        assert_eq!(a.job, b.job);
        assert_eq!(b.cost, (a.cost as f64 * 2.5).round() as u64);
    }
    // the images and their keys do not depend on it
    let id = NyquistBackend::new().id();
    let keys = |s: &Study| -> Vec<Option<String>> {
        plan_listing(s, &id, None, None)
            .jobs
            .into_iter()
            .map(|j| j.key)
            .collect()
    };
    assert_eq!(keys(&study), keys(&scaled));
    for (bad, shown) in [("0", "0"), ("-1.5", "-1.5"), ("nan", "NaN"), ("inf", "inf")] {
        std::fs::write(&p, with(bad)).unwrap();
        let e = Study::load(&p).unwrap_err().to_string();
        assert!(
            e.ends_with(&format!(
                "scene \"board\": cost_scale = {shown}: expected a positive number"
            )),
            "{e}"
        );
        assert!(e.starts_with(&p.display().to_string()), "{e}");
    }
}
