//! One rule for samples per pixel, through the command line: `render --spp`,
//! `render --sampler` keeping the scene's count, `points --spp` and a
//! study's sample counts all give a sampler its count the same way (the
//! sampling registry's `set_spp`: grid samplers get the most square grid).

use std::path::Path;
use std::process::Command;

fn nyquist(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_nyquist"))
        .args(args)
        .output()
        .expect("run nyquist");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// A 16×12 scene with the given `Sampler` line and integrator directive (which
/// also decides the pbrt version read: `Integrator` ⇒ v3, `SurfaceIntegrator` ⇒ v2).
fn scene(dir: &Path, sampler: &str, integrator: &str) -> String {
    let text = format!(
        "LookAt 0 1 -4  0 0 0  0 1 0\nCamera \"perspective\" \"float fov\" [40]\n\
         Film \"image\" \"integer xresolution\" [16] \"integer yresolution\" [12]\n\
         {sampler}\n{integrator} \"directlighting\"\nWorldBegin\n\
         LightSource \"point\" \"point from\" [0 4 -2] \"rgb I\" [10 10 10]\n\
         Shape \"sphere\"\nWorldEnd\n"
    );
    let path = dir.join("scene.pbrt");
    std::fs::write(&path, text).unwrap();
    path.to_string_lossy().into_owned()
}

/// Renders; returns (exit code, stderr, the spp of the summary line, the samples taken).
fn render(dir: &Path, scene: &str, extra: &[&str]) -> (i32, String, Option<u32>, Option<u64>) {
    let out = dir.join("out.exr");
    let mut args = vec!["render", scene, "-o", out.to_str().unwrap()];
    args.extend_from_slice(extra);
    let (code, _, err) = nyquist(&args);
    // "out.exr: 16x12 4 spp, sampler …" and "0.00 s on 2 thread(s), 768 samples, …"
    let spp = err
        .lines()
        .find(|l| l.contains(" spp, sampler "))
        .and_then(|l| l.split(" spp,").next()?.rsplit(' ').next()?.parse().ok());
    let samples = err
        .lines()
        .find(|l| l.contains(" samples, "))
        .and_then(|l| {
            l.split(" samples,")
                .next()?
                .rsplit(' ')
                .next()?
                .parse()
                .ok()
        });
    (code, err, spp, samples)
}

#[test]
fn spp_overrides_a_scenes_stratified_grid() {
    // The bug: `--spp 4` on xsamples 4 × ysamples 4 was "pixelsamples 4 disagrees with 4 × 4".
    let d = tempfile::tempdir().unwrap();
    let s = scene(
        d.path(),
        "Sampler \"stratified\" \"integer xsamples\" 4 \"integer ysamples\" 4",
        "Integrator",
    );
    let (code, err, spp, four) = render(d.path(), &s, &["--spp", "4"]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(spp, Some(4), "{err}");
    assert!(
        !err.contains("note:"),
        "a square count needs no note: {err}"
    );
    // A non-square count: the grid chosen is printed (pbrt-v4's factoring), the count is exact.
    let (code, err, spp, eight) = render(d.path(), &s, &["--spp", "8"]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(spp, Some(8), "{err}");
    assert!(
        err.contains("note: sampler \"stratified\": 8 samples per pixel as a 4 × 2 grid (xsamples × ysamples; 8 is not a square)"),
        "{err}"
    );
    assert_eq!(eight.unwrap(), 2 * four.unwrap());
    // Without --spp the scene's own 4 × 4.
    let (code, err, spp, _) = render(d.path(), &s, &[]);
    assert_eq!((code, spp), (0, Some(16)), "{err}");
    // --quiet keeps the note to itself.
    let (code, err, _, _) = render(d.path(), &s, &["--spp", "8", "--quiet"]);
    assert_eq!((code, err.as_str()), (0, ""));
}

#[test]
fn spp_works_on_pbrt_v1_and_v2_bare_stratified_samplers() {
    let d = tempfile::tempdir().unwrap();
    // pbrt-v2 (SurfaceIntegrator): a bare stratified sampler is 2 × 2 by that version's defaults.
    let v2 = scene(d.path(), "Sampler \"stratified\"", "SurfaceIntegrator");
    let (code, err, spp, _) = render(d.path(), &v2, &[]);
    assert_eq!((code, spp), (0, Some(4)), "{err}");
    assert!(err.contains("read as pbrt-v2"), "{err}");
    for n in ["4", "9", "6"] {
        let (code, err, spp, _) = render(d.path(), &v2, &["--spp", n]);
        assert_eq!(code, 0, "{err}");
        assert_eq!(spp, Some(n.parse().unwrap()), "{err}");
    }
    // pbrt-v1, named explicitly.
    let (code, err, spp, _) = render(d.path(), &v2, &["--pbrt-version", "1", "--spp", "4"]);
    assert_eq!((code, spp), (0, Some(4)), "{err}");
    assert!(err.contains("read as pbrt-v1"), "{err}");
    // pixelsamples alone is nyquist's alternative to the grid: factored, not contradicted
    // by the version's default xsamples/ysamples.
    let v3 = scene(
        d.path(),
        "Sampler \"stratified\" \"integer pixelsamples\" 6",
        "Integrator",
    );
    let (code, err, spp, _) = render(d.path(), &v3, &[]);
    assert_eq!((code, spp), (0, Some(6)), "{err}");
}

#[test]
fn switching_sampler_keeps_the_count_the_scenes_sampler_takes() {
    let d = tempfile::tempdir().unwrap();
    // Only xsamples: the other side is the registry's default 4 (the command line once assumed 2).
    for sampler in [
        "Sampler \"random\" \"integer xsamples\" 2",
        "Sampler \"jittered\" \"integer xsamples\" 2",
    ] {
        let s = scene(d.path(), sampler, "Integrator");
        let (code, err, own, _) = render(d.path(), &s, &[]);
        assert_eq!((code, own), (0, Some(8)), "{sampler}: {err}");
        let (code, err, spp, _) = render(d.path(), &s, &["--sampler", "halton"]);
        assert_eq!((code, spp), (0, own), "{sampler}: {err}");
    }
    // A scene's grid handed to another grid sampler is the same count; to a
    // power-of-two sampler, that sampler's rounding is said.
    let s = scene(
        d.path(),
        "Sampler \"stratified\" \"integer xsamples\" 3 \"integer ysamples\" 2",
        "Integrator",
    );
    let (code, err, spp, _) = render(d.path(), &s, &["--sampler", "uniform"]);
    assert_eq!((code, spp), (0, Some(6)), "{err}");
    assert!(err.contains("6 samples per pixel as a 3 × 2 grid"), "{err}");
    let (code, err, spp, _) = render(d.path(), &s, &["--sampler", "zsobol"]);
    assert_eq!((code, spp), (0, Some(8)), "{err}");
    assert!(
        err.contains("6 samples per pixel rounded up to 8 (a power of two)"),
        "{err}"
    );
}

#[test]
fn points_gives_the_count_render_gives() {
    // `points --spp 8` on a grid sampler: 8 samples (it used to give the nearest square, 9).
    for sampler in ["stratified", "uniform", "random"] {
        let (code, out, err) = nyquist(&["points", "--sampler", sampler, "--spp", "8"]);
        assert_eq!(code, 0, "{err}");
        assert_eq!(out.lines().count(), 1 + 8, "{sampler}: {out}");
    }
    let (_, _, err) = nyquist(&["points", "--sampler", "stratified", "--spp", "8"]);
    assert!(err.contains("8 samples per pixel as a 4 × 2 grid"), "{err}");
    // The 4 × 2 grid: one sample in each cell of 4 columns and 2 rows of pixel (0, 0).
    let (_, out, _) = nyquist(&[
        "points",
        "--sampler",
        "stratified",
        "--spp",
        "8",
        "--seed",
        "3",
    ]);
    let mut cells: Vec<(u32, u32)> = out
        .lines()
        .skip(1)
        .map(|l| {
            let v: Vec<f64> = l.split(',').skip(3).map(|x| x.parse().unwrap()).collect();
            ((v[0] * 4.0) as u32, (v[1] * 2.0) as u32)
        })
        .collect();
    cells.sort();
    let all: Vec<(u32, u32)> = (0..4).flat_map(|x| (0..2).map(move |y| (x, y))).collect();
    assert_eq!(cells, all);
    // Without --spp the --set count is the count; --spp replaces it.
    let (code, out, err) = nyquist(&[
        "points",
        "--sampler",
        "stratified",
        "--set",
        "xsamples=3",
        "--set",
        "ysamples=5",
    ]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(out.lines().count(), 1 + 15);
    let (_, out, _) = nyquist(&[
        "points",
        "--sampler",
        "stratified",
        "--set",
        "xsamples=3",
        "--spp",
        "4",
    ]);
    assert_eq!(out.lines().count(), 1 + 4);
    let (_, out, _) = nyquist(&["points", "--sampler", "random"]);
    assert_eq!(out.lines().count(), 1 + 16, "the default count");
}

#[test]
fn a_study_gives_its_samplers_the_count_render_gives() {
    let d = tempfile::tempdir().unwrap();
    let s = scene(
        d.path(),
        "Sampler \"random\" \"integer pixelsamples\" 1",
        "Integrator",
    );
    let study = d.path().join("counts.toml");
    // Relative paths, run from the study's folder (`nyquist study counts.toml`).
    std::fs::write(
        &study,
        r#"[study]
name = "counts"
title = "Counts"
[[sampler]]
label = "jittered"
name = "stratified"
[[scene]]
id = "s"
path = "scene.pbrt"
pbrt_version = 3
reference = { sampler = "jittered", spp = 4 }
[[experiment]]
id = "e"
title = "E"
scene = "s"
samplers = ["jittered"]
spp = [2, 8]
"#,
    )
    .unwrap();
    let out = d.path().join("out");
    let run = Command::new(env!("CARGO_BIN_EXE_nyquist"))
        .args(["study", "counts.toml", "--output", "out"])
        .current_dir(d.path())
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&run.stderr);
    assert!(run.status.success(), "{err}");
    assert!(study.exists());
    // Each cached render records the camera samples it took.
    let mut samples: Vec<(u32, u64)> = std::fs::read_dir(out.join("cache"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "json"))
        .map(|p| {
            let j: serde_json::Value = serde_json::from_slice(&std::fs::read(p).unwrap()).unwrap();
            (
                j["job"]["spp"].as_u64().unwrap() as u32,
                j["samples"].as_u64().unwrap(),
            )
        })
        .collect();
    samples.sort();
    assert_eq!(samples.iter().map(|s| s.0).collect::<Vec<_>>(), [2, 4, 8]);
    // The same counts as `nyquist render --sampler stratified --spp N` on the scene.
    for (spp, taken) in samples {
        let (code, err, got, render_samples) = render(
            d.path(),
            &s,
            &["--sampler", "stratified", "--spp", &spp.to_string()],
        );
        assert_eq!((code, got), (0, Some(spp)), "{err}");
        assert_eq!(render_samples, Some(taken), "spp {spp}: {err}");
    }
}
