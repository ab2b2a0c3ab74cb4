//! `nyquist study` on a cluster: `--plan` (table and JSON), `--shard I/N`
//! (bad values rejected with a message), `--report-only` (missing jobs
//! listed, non-zero exit), a shard killed with SIGKILL in the middle of its
//! renders whose rerun completes with the one-machine result, and the
//! Kubernetes manifest in deploy/k8s.

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

use nyquist_study::report::results::without_clock;

/// The study tests' small scene (a checkered floor, a sphere, a disk light).
const TINY_SCENE: &str = include_str!("../../../study/tests/data/tiny.pbrt");
/// Writes a small study (and its scene) into `dir`: 1 reference, 2 samplers
/// × `spp` × `seeds` seeds at `res`.
fn study(dir: &Path, res: [u32; 2], spp: &str, seeds: u32, reference_spp: u32) -> PathBuf {
    std::fs::create_dir_all(dir.join("scene")).unwrap();
    std::fs::write(dir.join("scene/tiny.pbrt"), TINY_SCENE).unwrap();
    let text = format!(
        r#"
[study]
name = "tiny"
title = "Tiny"
seeds = {seeds}
[[sampler]]
label = "jittered"
name = "stratified"
params = {{ jitter = true }}
[[sampler]]
label = "random"
name = "random"
[[scene]]
id = "board"
path = "scene/tiny.pbrt"
pbrt_version = 3
resolution = [{}, {}]
reference = {{ sampler = "random", spp = {reference_spp} }}
[[experiment]]
id = "e"
title = "E"
scene = "board"
samplers = ["jittered", "random"]
spp = {spp}
"#,
        res[0], res[1]
    );
    let p = dir.join("tiny.toml");
    std::fs::write(&p, text).unwrap();
    p
}

fn nyquist(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_nyquist"))
        .args(args)
        .output()
        .unwrap()
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

#[test]
fn bad_shards_are_rejected_with_a_message() {
    let d = tempfile::tempdir().unwrap();
    let f = study(d.path(), [8, 8], "[1]", 1, 4);
    for (shard, why) in [
        (
            "0/4",
            "bad shard \"0/4\": the shard index counts from 1 and must be between 1 and 4",
        ),
        (
            "5/4",
            "bad shard \"5/4\": the shard index counts from 1 and must be between 1 and 4",
        ),
        (
            "x/y",
            "bad shard \"x/y\": the shard index \"x\" is not a whole number (expected I/N, e.g. 2/8)",
        ),
        (
            "2",
            "bad shard \"2\": expected I/N, e.g. 2/8 (shard 2 of 8)",
        ),
        (
            "1/0",
            "bad shard \"1/0\": the shard count must be at least 1",
        ),
    ] {
        let o = nyquist(&[
            "study",
            s(&f),
            "--shard",
            shard,
            "-o",
            s(&d.path().join("o")),
        ]);
        assert!(!o.status.success());
        let err = stderr(&o);
        assert!(
            err.contains(&format!(
                "invalid value '{shard}' for '--shard <I/N>': {why}"
            )),
            "{shard}: {err}"
        );
    }
    assert!(!d.path().join("o").exists(), "nothing written");
    // --shard and --report-only exclude each other
    let o = nyquist(&["study", s(&f), "--shard", "1/2", "--report-only"]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("cannot be used with"), "{}", stderr(&o));
}

#[test]
fn plan_lists_every_job_and_each_shard_its_share() {
    let d = tempfile::tempdir().unwrap();
    let f = study(d.path(), [8, 8], "[1, 4]", 2, 16);
    let o = nyquist(&["study", s(&f), "--plan", "--format", "json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let all: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(all["schema"], "nyquist-study-plan/1");
    let jobs = all["jobs"].as_array().unwrap();
    // 1 reference + 2 samplers × 2 spp × 2 seeds
    assert_eq!(jobs.len(), 9);
    assert_eq!(all["total_jobs"], 9);
    assert_eq!(jobs[0]["role"], "reference");
    assert_eq!(jobs[0]["spp"], 16);
    // cost = pixels × spp × (1 + light samples, 1 when the scene's)
    assert_eq!(jobs[0]["cost"], 8 * 8 * 16 * 2);
    assert_eq!(jobs[1]["cost"], 8 * 8 * 2);
    let total: u64 = jobs.iter().map(|j| j["cost"].as_u64().unwrap()).sum();
    assert_eq!(all["total_cost"].as_u64().unwrap(), total);
    assert_eq!(all["largest_cost"], 8 * 8 * 16 * 2);
    // shards: a partition of the jobs, each listing its own
    let mut seen = Vec::new();
    for i in 1..=3 {
        let o = nyquist(&[
            "study",
            s(&f),
            "--plan",
            "--format",
            "json",
            "--shard",
            &format!("{i}/3"),
        ]);
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        assert_eq!(v["balance"]["count"], 3);
        let mine = v["jobs"].as_array().unwrap();
        let cost: u64 = mine.iter().map(|j| j["cost"].as_u64().unwrap()).sum();
        assert_eq!(v["balance"]["costs"][i - 1].as_u64().unwrap(), cost);
        for j in mine {
            assert_eq!(j["shard"], i);
            seen.push(j["key"].as_str().unwrap().to_string());
        }
    }
    let mut keys: Vec<String> = jobs
        .iter()
        .map(|j| j["key"].as_str().unwrap().to_string())
        .collect();
    seen.sort();
    keys.sort();
    assert_eq!(seen, keys);
    // the table: a header, one line per job, a summary
    let o = nyquist(&["study", s(&f), "--plan"]);
    let text = stdout(&o);
    let lines: Vec<&str> = text.lines().collect();
    assert!(lines[0].starts_with("index  key"), "{text}");
    assert_eq!(lines.len(), 1 + 9 + 1, "{text}");
    assert!(
        lines[10].starts_with(&format!("9 job(s), total cost {total}")),
        "{text}"
    );
    assert!(!d.path().join("out").exists(), "--plan writes nothing");
}

#[test]
fn report_only_lists_the_missing_jobs_and_fails() {
    let d = tempfile::tempdir().unwrap();
    let f = study(d.path(), [8, 8], "[1, 4]", 2, 16);
    let cache = d.path().join("cache");
    let out = d.path().join("out");
    let o = nyquist(&[
        "study",
        s(&f),
        "--quiet",
        "--shard",
        "2/2",
        "--cache",
        s(&cache),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).starts_with("shard 2/2: "), "{}", stdout(&o));
    let plan = nyquist(&[
        "study",
        s(&f),
        "--plan",
        "--format",
        "json",
        "--shard",
        "1/2",
    ]);
    let plan: serde_json::Value = serde_json::from_slice(&plan.stdout).unwrap();
    let missing = plan["jobs"].as_array().unwrap();
    let o = nyquist(&[
        "study",
        s(&f),
        "--report-only",
        "--cache",
        s(&cache),
        "-o",
        s(&out),
    ]);
    assert!(!o.status.success());
    let err = stderr(&o);
    assert!(
        err.contains(&format!(
            "{} of the study's 9 render(s) are not in the cache",
            missing.len()
        )),
        "{err}"
    );
    for j in missing {
        let line = format!(
            "job {} ({}): tiny: ",
            j["index"],
            j["key"].as_str().unwrap()
        );
        assert!(err.contains(&line), "{line} not in {err}");
    }
    assert_eq!(err.matches("\n  job ").count(), missing.len(), "{err}");
    assert!(
        !out.join("report").exists(),
        "no report from an incomplete cache"
    );
    // after the other shard the report builds, rendering nothing
    let o = nyquist(&[
        "study",
        s(&f),
        "--quiet",
        "--shard",
        "1/2",
        "--cache",
        s(&cache),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    // --plan with the cache: every job's measured seconds, summed per shard
    let o = nyquist(&[
        "study",
        s(&f),
        "--plan",
        "--format",
        "json",
        "--shard",
        "1/2",
        "--cache",
        s(&cache),
    ]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(
        v["jobs"]
            .as_array()
            .unwrap()
            .iter()
            .all(|j| j["seconds"].as_f64().unwrap() > 0.0)
    );
    let b = &v["balance"];
    assert_eq!(
        b["measured_jobs"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_u64().unwrap())
            .sum::<u64>(),
        9
    );
    let mine: f64 = v["jobs"]
        .as_array()
        .unwrap()
        .iter()
        .map(|j| j["seconds"].as_f64().unwrap())
        .sum();
    assert!((b["measured_seconds"][0].as_f64().unwrap() - mine).abs() < 1e-9);
    assert!(b["measured_max_over_mean"].as_f64().unwrap() >= 1.0);
    let o = nyquist(&[
        "study",
        s(&f),
        "--quiet",
        "--report-only",
        "--cache",
        s(&cache),
        "-o",
        s(&out),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stdout(&o).starts_with("0 render(s) done, 9 from the cache, 0 failed"),
        "{}",
        stdout(&o)
    );
    assert!(out.join("report/results.json").is_file());
}

fn results(out: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(out.join("report/results.json")).unwrap())
        .unwrap()
}

fn exr_files(cache: &Path) -> Vec<(String, Vec<u8>)> {
    let mut v: Vec<(String, Vec<u8>)> = std::fs::read_dir(cache)
        .unwrap()
        .map(|e| e.unwrap())
        .filter(|e| {
            let n = e.file_name().to_string_lossy().into_owned();
            n.ends_with(".exr") && !n.starts_with('.')
        })
        .map(|e| {
            (
                e.file_name().to_string_lossy().into_owned(),
                std::fs::read(e.path()).unwrap(),
            )
        })
        .collect();
    v.sort();
    v
}

#[cfg(unix)]
#[test]
fn a_shard_killed_mid_render_reruns_to_the_one_machine_result() {
    let d = tempfile::tempdir().unwrap();
    // 1 reference + 2 samplers × 3 spp × 4 seeds = 25 jobs of some 0.1 s each
    let f = study(d.path(), [96, 64], "[16, 32, 64]", 4, 256);
    let cache = d.path().join("cache");
    let mut child = Command::new(env!("CARGO_BIN_EXE_nyquist"))
        .args([
            "study",
            s(&f),
            "--quiet",
            "--threads",
            "1",
            "--shard",
            "1/1",
            "--cache",
            s(&cache),
        ])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    // Wait until the first entry is complete (its metadata, written last),
    // then SIGKILL while the shard renders the next ones.
    let done = |c: &Path| {
        std::fs::read_dir(c).map_or(0, |r| {
            r.filter(|e| {
                let n = e
                    .as_ref()
                    .unwrap()
                    .file_name()
                    .to_string_lossy()
                    .into_owned();
                n.ends_with(".json") && !n.starts_with('.')
            })
            .count()
        })
    };
    loop {
        assert!(
            child.try_wait().unwrap().is_none(),
            "the shard ended before it could be killed"
        );
        if done(&cache) >= 1 {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(2));
    }
    child.kill().unwrap(); // SIGKILL
    let status = child.wait().unwrap();
    assert!(!status.success());
    let before = done(&cache);
    assert!(before < 25, "killed after the end");
    // a report now fails and lists what is missing
    let o = nyquist(&[
        "study",
        s(&f),
        "--report-only",
        "--cache",
        s(&cache),
        "-o",
        s(&d.path().join("k")),
    ]);
    assert!(!o.status.success());
    assert!(
        stderr(&o).contains("are not in the cache"),
        "{}",
        stderr(&o)
    );
    // the rerun completes, rendering only what the killed run did not finish
    let o = nyquist(&[
        "study",
        s(&f),
        "--quiet",
        "--shard",
        "1/1",
        "--cache",
        s(&cache),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    let cached = before;
    assert!(
        text.starts_with(&format!(
            "shard 1/1: 25 job(s), {} rendered, {cached} already in the cache, 0 failed",
            25 - cached
        )),
        "{text}"
    );
    let o = nyquist(&[
        "study",
        s(&f),
        "--quiet",
        "--report-only",
        "--cache",
        s(&cache),
        "-o",
        s(&d.path().join("k")),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    // the same as one uninterrupted run on one machine
    let one = d.path().join("one");
    let o = nyquist(&["study", s(&f), "--quiet", "--threads", "1", "-o", s(&one)]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(
        without_clock(&results(&d.path().join("k"))),
        without_clock(&results(&one))
    );
    let a = exr_files(&cache);
    let b = exr_files(&one.join("cache"));
    assert_eq!(a.len(), 25);
    assert_eq!(
        a.iter().map(|x| &x.0).collect::<Vec<_>>(),
        b.iter().map(|x| &x.0).collect::<Vec<_>>()
    );
    assert!(a == b, "cached images differ from the one-machine run's");
}

/// The repository's deploy folder.
fn deploy() -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../deploy"))
}

#[test]
fn kubernetes_manifest_shards_over_one_volume_and_reports_from_it() {
    use serde_yaml_ng::Value;
    let text = std::fs::read_to_string(deploy().join("k8s/study-job.yaml")).unwrap();
    let docs: Vec<Value> = serde_yaml_ng::Deserializer::from_str(&text)
        .map(|d| serde::Deserialize::deserialize(d).unwrap())
        .collect();
    assert_eq!(docs.len(), 2);
    let by_step = |step: &str| {
        docs.iter()
            .find(|d| d["metadata"]["labels"]["step"].as_str() == Some(step))
            .unwrap_or_else(|| panic!("no document labelled step={step}"))
    };
    let shards = by_step("shards");
    let report = by_step("report");
    for d in [shards, report] {
        assert_eq!(d["apiVersion"].as_str(), Some("batch/v1"));
        assert_eq!(d["kind"].as_str(), Some("Job"));
    }
    let spec = &shards["spec"];
    assert_eq!(spec["completionMode"].as_str(), Some("Indexed"));
    let n = spec["completions"].as_u64().unwrap();
    assert!(n >= 2);
    assert_eq!(spec["parallelism"].as_u64(), Some(n), "every shard at once");
    let pod = &spec["template"]["spec"];
    assert_eq!(pod["restartPolicy"].as_str(), Some("Never"));
    let c = &pod["containers"][0];
    let env_n = c["env"]
        .as_sequence()
        .unwrap()
        .iter()
        .find(|e| e["name"].as_str() == Some("NYQUIST_SHARDS"))
        .expect("NYQUIST_SHARDS");
    assert_eq!(env_n["value"].as_str(), Some(n.to_string().as_str()));
    let command: Vec<&str> = c["command"]
        .as_sequence()
        .unwrap()
        .iter()
        .chain(c["args"].as_sequence().unwrap())
        .map(|v| v.as_str().unwrap())
        .collect();
    let line = command.join(" ");
    assert!(line.contains("nyquist study "), "{line}");
    // the 0-based completion index becomes the 1-based shard
    assert!(
        line.contains(r#"--shard "$((JOB_COMPLETION_INDEX + 1))/$NYQUIST_SHARDS""#),
        "{line}"
    );
    assert!(!line.contains("--report-only"));
    let rspec = &report["spec"];
    assert_eq!(rspec["completions"].as_u64(), Some(1));
    let rc = &rspec["template"]["spec"]["containers"][0];
    let rargs: Vec<&str> = rc["command"]
        .as_sequence()
        .unwrap()
        .iter()
        .chain(rc["args"].as_sequence().unwrap())
        .map(|v| v.as_str().unwrap())
        .collect();
    assert_eq!(&rargs[..2], ["nyquist", "study"]);
    assert!(rargs.contains(&"--report-only"), "{rargs:?}");
    assert!(!rargs.iter().any(|a| a.starts_with("--shard")));
    // the same shared folder, where the study files' $NYQUIST_SHARED paths point
    let shared_of = |c: &Value| {
        c["env"]
            .as_sequence()
            .and_then(|env| {
                env.iter()
                    .find(|e| e["name"].as_str() == Some("NYQUIST_SHARED"))
            })
            .and_then(|e| e["value"].as_str())
            .map(str::to_owned)
    };
    assert_eq!(shared_of(c).as_deref(), Some("/shared"));
    assert_eq!(shared_of(rc), shared_of(c));
    // the same study file in both
    assert!(
        line.contains(&format!("nyquist study {} ", rargs[2])),
        "{line} / {rargs:?}"
    );
    // the same cache folder on the same claim, mounted at the same place
    let cache_arg = |words: &[&str]| {
        let i = words.iter().position(|w| *w == "--cache").expect("--cache");
        words[i + 1].to_string()
    };
    let words: Vec<&str> = line.split_whitespace().collect();
    assert_eq!(cache_arg(&words), cache_arg(&rargs));
    let mount = |job: &Value| {
        let p = &job["spec"]["template"]["spec"];
        let m = &p["containers"][0]["volumeMounts"][0];
        let name = m["name"].as_str().unwrap();
        let vol = p["volumes"]
            .as_sequence()
            .unwrap()
            .iter()
            .find(|v| v["name"].as_str() == Some(name))
            .expect("the mounted volume is declared");
        (
            m["mountPath"].as_str().unwrap().to_string(),
            vol["persistentVolumeClaim"]["claimName"]
                .as_str()
                .unwrap()
                .to_string(),
        )
    };
    let (path, claim) = mount(shards);
    assert_eq!(mount(report), (path.clone(), claim));
    assert!(
        cache_arg(&words).starts_with(&format!("{path}/")),
        "cache on the volume"
    );
}
