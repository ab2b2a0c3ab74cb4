//! The same scene and seed give a bit-identical EXR whatever the thread count,
//! and across runs; a different seed gives a different image.

use std::process::Command;

fn render(scene: &str, out: &std::path::Path, threads: u32, seed: u32) {
    let status = Command::new(env!("CARGO_BIN_EXE_nyquist"))
        .args(["render", "--quiet", "--resolution", "240x160", "--spp", "2"])
        .args([
            "--threads",
            &threads.to_string(),
            "--seed",
            &seed.to_string(),
        ])
        .arg("-o")
        .arg(out)
        .arg(scene)
        .status()
        .expect("run nyquist");
    assert!(
        status.success(),
        "render of {scene} with {threads} threads failed"
    );
}

fn check_scene(scene: &str) {
    let d = tempfile::tempdir().unwrap();
    let path = |name: &str| d.path().join(name);
    let scene = format!("{}/../../{scene}", env!("CARGO_MANIFEST_DIR"));
    for (i, threads) in [1u32, 2, 4, 2].iter().enumerate() {
        render(&scene, &path(&format!("t{i}.exr")), *threads, 5);
    }
    let first = std::fs::read(path("t0.exr")).unwrap();
    for i in 1..4 {
        let other = std::fs::read(path(&format!("t{i}.exr"))).unwrap();
        assert!(
            first == other,
            "{scene}: image {i} differs from the 1-thread image"
        );
    }
    render(&scene, &path("seed6.exr"), 2, 6);
    assert!(
        first != std::fs::read(path("seed6.exr")).unwrap(),
        "{scene}: the seed has no effect"
    );
}

#[test]
fn soft_shadow_scene_is_bit_identical_for_1_2_4_threads() {
    check_scene("scenes/soft-shadow-mesh.pbrt");
}

#[test]
fn glass_scene_is_bit_identical_for_1_2_4_threads() {
    check_scene("scenes/glass-mirror-spheres.pbrt");
}

/// glibc picks its `sin`/`cos`/`atan2`/`exp` code by CPU at run time (variants using FMA
/// and AVX2 where the CPU has them), so a cluster of mixed CPU generations could run
/// different libm code. `GLIBC_TUNABLES` makes this machine use the variants of a CPU
/// without FMA, AVX or AVX2: the images must not change. (Where glibc or those CPU
/// features are absent, both renders run the same code and the check holds trivially.)
#[test]
fn images_do_not_depend_on_glibcs_cpu_specific_libm() {
    let d = tempfile::tempdir().unwrap();
    let render_with = |scene: &str, out: &std::path::Path, tunables: Option<&str>| {
        let mut cmd = Command::new(env!("CARGO_BIN_EXE_nyquist"));
        cmd.args(["render", "--quiet", "--resolution", "96x64", "--spp", "4"])
            .arg("-o")
            .arg(out)
            .arg(format!("{}/../../{scene}", env!("CARGO_MANIFEST_DIR")));
        if let Some(t) = tunables {
            cmd.env("GLIBC_TUNABLES", t);
        }
        assert!(cmd.status().expect("run nyquist").success(), "{scene}");
        std::fs::read(out).unwrap()
    };
    // Spheres (atan2, acos), glass (Fresnel, refraction), the Mitchell filter, cosine
    // sampling (sin, cos) in all of them. (`perf` shows the switch: `__sincosf_fma` becomes
    // `__sincosf_sse2` under these tunables on this machine.)
    for scene in [
        "scenes/glass-mirror-spheres.pbrt",
        "scenes/simple-open.pbrt",
        "scenes/checkerboard-horizon.pbrt",
    ] {
        let native = render_with(scene, &d.path().join("native.exr"), None);
        let baseline = render_with(
            scene,
            &d.path().join("baseline.exr"),
            Some("glibc.cpu.hwcaps=-AVX2,-FMA,-AVX,-AVX_Fast_Unaligned_Load"),
        );
        assert!(
            native == baseline,
            "{scene}: glibc's libm variants for CPUs without FMA/AVX2 changed the image"
        );
    }
}

/// `--no-lanes` takes the scalar loop and `--no-avx2` the baseline code,
/// and both write the same bytes as the default (the lane path tracer, as
/// AVX2 code where the CPU has it), on the shipped scenes the lanes handle;
/// the summary says which ran.
#[test]
fn no_lanes_and_no_avx2_write_the_same_image() {
    let d = tempfile::tempdir().unwrap();
    for scene in ["scenes/simple-open.pbrt", "scenes/closed-box.pbrt"] {
        let run = |extra: &[&str], name: &str| {
            let out = d.path().join(name);
            let o = Command::new(env!("CARGO_BIN_EXE_nyquist"))
                .args(["render", "--resolution", "48x32", "--spp", "5"])
                .args(extra)
                .arg("-o")
                .arg(&out)
                .arg(format!("{}/../../{scene}", env!("CARGO_MANIFEST_DIR")))
                .output()
                .expect("run nyquist");
            let err = String::from_utf8_lossy(&o.stderr).into_owned();
            assert!(o.status.success(), "{scene}: {err}");
            (std::fs::read(out).unwrap(), err)
        };
        let (lanes, lanes_err) = run(&[], "lanes.exr");
        let (scalar, scalar_err) = run(&["--no-lanes"], "scalar.exr");
        let (baseline, baseline_err) = run(&["--no-avx2"], "baseline.exr");
        assert!(lanes_err.contains("thread(s) in 4 lanes"), "{lanes_err}");
        assert!(!scalar_err.contains("lanes"), "{scalar_err}");
        assert!(!baseline_err.contains("AVX2"), "{baseline_err}");
        assert!(baseline_err.contains("in 4 lanes,"), "{baseline_err}");
        assert!(lanes == scalar, "{scene}: --no-lanes changed the image");
        assert!(lanes == baseline, "{scene}: --no-avx2 changed the image");
    }
}
