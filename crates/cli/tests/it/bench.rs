//! `nyquist bench`: the table's structure and its consistency with the
//! renderer's own counts (samples = pixels × spp, camera rays = samples,
//! shadow and secondary rays equal to a direct render's `RayCounts`, rates ×
//! time = counts), `--compare` with stand-in peers, and bad arguments. No
//! assertion depends on how fast anything ran.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::Command;

use nyquist_pbrt::{ParseOptions, parse_file};
use nyquist_render::{RenderOptions, Scene, render};

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn nyquist(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_nyquist"))
        .current_dir(repo())
        .args(args)
        .output()
        .expect("run nyquist");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// The cells of each Markdown table row (header and separator excluded).
fn table_rows(stdout: &str) -> (Vec<String>, Vec<Vec<String>>) {
    let lines: Vec<&str> = stdout.lines().filter(|l| l.starts_with('|')).collect();
    let cells = |l: &str| -> Vec<String> {
        l.trim_matches('|')
            .split('|')
            .map(|c| c.trim().to_string())
            .collect()
    };
    assert!(lines.len() >= 2, "no table in:\n{stdout}");
    assert!(lines[1].starts_with("|---"), "no separator row:\n{stdout}");
    (
        cells(lines[0]),
        lines[2..].iter().map(|l| cells(l)).collect(),
    )
}

fn csv_rows(text: &str) -> Vec<HashMap<String, String>> {
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().expect("csv header").split(',').collect();
    lines
        .map(|l| {
            let v: Vec<&str> = l.split(',').collect();
            assert_eq!(v.len(), header.len(), "csv row {l:?}");
            header
                .iter()
                .zip(v)
                .map(|(h, v)| (h.to_string(), v.to_string()))
                .collect()
        })
        .collect()
}

fn num(row: &HashMap<String, String>, key: &str) -> f64 {
    row[key]
        .parse()
        .unwrap_or_else(|_| panic!("{key} = {:?}", row[key]))
}

/// The geometry's bytes as the library counts them: the BVH's and each
/// mesh's (every mesh of these scenes is its own shape).
fn geometry_bytes(built: &Scene) -> usize {
    let meshes: usize = built
        .shapes
        .iter()
        .map(|s| match s {
            nyquist_scene::shapes::BuiltShape::Mesh(m) => m.memory_bytes(),
            _ => 0,
        })
        .sum();
    built.bvh.memory_bytes() + meshes
}

#[test]
fn bench_table_agrees_with_the_renderers_counts() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("bench.csv");
    let scenes = [
        "scenes/soft-shadow-mesh.pbrt",
        "scenes/checkerboard-horizon.pbrt",
    ];
    let (code, stdout, stderr) = nyquist(&[
        "bench",
        scenes[0],
        scenes[1],
        "--size",
        "40",
        "--spp",
        "2",
        "--runs",
        "2",
        "--threads",
        "2",
        "--csv",
        csv.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stderr}");
    let (header, rows) = table_rows(&stdout);
    assert_eq!(header.len(), 16, "{header:?}");
    for h in [
        "scene",
        "B/prim",
        "read ms",
        "BVH ms",
        "scaling",
        "camera Mrays/s",
        "shadow Mrays/s",
        "secondary Mrays/s",
        "peak MB",
    ] {
        assert!(
            header.iter().any(|c| c == h),
            "no column {h:?} in {header:?}"
        );
    }
    assert!(header.iter().any(|c| c == "render s (2 thr)"), "{header:?}");
    assert_eq!(rows.len(), 2, "{stdout}");
    for (row, scene) in rows.iter().zip(scenes) {
        assert_eq!(row.len(), header.len(), "{row:?}");
        assert_eq!(row[0], scene.trim_start_matches("scenes/"));
        // Both scenes are 320x240: the longest side becomes 40.
        assert_eq!(row[1], "40x30");
        assert_eq!(row[2], "2");
    }

    let csv_text = std::fs::read_to_string(&csv).unwrap();
    let csv = csv_rows(&csv_text);
    assert_eq!(csv.len(), 2);
    for (row, scene) in csv.iter().zip(scenes) {
        let (w, h, spp) = (num(row, "width"), num(row, "height"), num(row, "spp"));
        // Box filters of radius 0.5: the sample pixels are the image pixels.
        assert_eq!(num(row, "samples"), w * h * spp, "{scene}");
        assert_eq!(num(row, "camera_rays"), num(row, "samples"), "{scene}");
        assert_eq!(num(row, "threads"), 2.0);
        let t = num(row, "render_s");
        assert!(t > 0.0 && num(row, "render_1thread_s") > 0.0);
        for kind in ["samples", "camera_rays", "shadow_rays", "secondary_rays"] {
            let rate = num(row, &format!("{kind}_per_s"));
            let count = num(row, kind);
            assert!(
                (rate * t - count).abs() <= 1e-3 * count.max(1.0) + 0.5,
                "{scene}: {kind} {count} vs {rate}/s × {t} s"
            );
        }
        assert!(num(row, "peak_kib") > 0.0);

        // The same render through the library counts the same rays.
        let path = repo().join(scene);
        let parsed = parse_file(&path, &ParseOptions::default()).unwrap();
        let built = Scene::build(&parsed.scene).unwrap();
        let result = render(
            &built,
            &RenderOptions {
                resolution: Some([w as u32, h as u32]),
                spp: Some(spp as u32),
                threads: Some(1),
                ..RenderOptions::default()
            },
        )
        .unwrap();
        assert_eq!(num(row, "samples") as u64, result.stats.samples, "{scene}");
        assert_eq!(
            num(row, "camera_rays") as u64,
            result.stats.rays.camera,
            "{scene}"
        );
        assert_eq!(
            num(row, "shadow_rays") as u64,
            result.stats.rays.shadow,
            "{scene}"
        );
        assert_eq!(
            num(row, "secondary_rays") as u64,
            result.stats.rays.secondary,
            "{scene}"
        );
        assert_eq!(
            num(row, "geometry_bytes") as usize,
            geometry_bytes(&built),
            "{scene}"
        );
        assert_eq!(
            num(row, "primitives") as usize,
            built.bvh.primitive_count(),
            "{scene}"
        );
    }
    // The soft-shadow scene's disk light takes 16 samples per hit on the floor or the knot.
    assert!(num(&csv[0], "shadow_rays") > num(&csv[0], "camera_rays") * 8.0);
}

/// A scene whose one mesh is an octahedron Loop-subdivided `levels` times
/// (8 · 4^levels triangles), lit by a point light.
fn octahedron_scene(levels: u32) -> String {
    format!(
        r#"LookAt 0 0 5  0 0 0  0 1 0
Camera "perspective" "float fov" [40]
Film "image" "integer xresolution" [32] "integer yresolution" [32]
WorldBegin
LightSource "point" "point from" [2 2 5] "color I" [20 20 20]
Shape "loopsubdiv" "integer nlevels" [{levels}]
  "point P" [1 0 0  -1 0 0  0 1 0  0 -1 0  0 0 1  0 0 -1]
  "integer indices" [0 2 4  2 1 4  1 3 4  3 0 4  2 0 5  1 2 5  3 1 5  0 3 5]
WorldEnd
"#
    )
}

#[test]
fn bench_subdivide_adds_rows_with_the_finer_meshes() {
    let dir = tempfile::tempdir().unwrap();
    // 8 · 4^6 = 32768 triangles: over the 10,000 that --subdivide needs.
    let scene = dir.path().join("octahedron.pbrt");
    std::fs::write(&scene, octahedron_scene(6)).unwrap();
    let csv = dir.path().join("bench.csv");
    let (code, stdout, stderr) = nyquist(&[
        "bench",
        scene.to_str().unwrap(),
        "scenes/checkerboard-horizon.pbrt",
        "--size",
        "16",
        "--spp",
        "1",
        "--runs",
        "1",
        "--no-scaling",
        "--subdivide",
        "1",
        "--csv",
        csv.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stderr}");
    assert!(
        stderr
            .contains("checkerboard-horizon.pbrt: no mesh of 10000 triangles or more to subdivide"),
        "{stderr}"
    );
    let (_, rows) = table_rows(&stdout);
    let names: Vec<&str> = rows.iter().map(|r| r[0].as_str()).collect();
    assert_eq!(names.len(), 3, "{stdout}");
    assert!(names[0].ends_with("octahedron.pbrt"), "{names:?}");
    assert_eq!(names[1], format!("{} (Loop ×1)", names[0]));
    assert_eq!(names[2], "checkerboard-horizon.pbrt");

    // The subdivided row measures what the file with one more level renders.
    let csv = csv_rows(&std::fs::read_to_string(&csv).unwrap());
    let finer = &csv[1];
    assert_eq!(num(finer, "primitives"), 8.0 * 4f64.powi(7));
    let seven = dir.path().join("seven.pbrt");
    std::fs::write(&seven, octahedron_scene(7)).unwrap();
    let parsed = parse_file(&seven, &ParseOptions::default()).unwrap();
    let built = Scene::build(&parsed.scene).unwrap();
    assert_eq!(
        num(finer, "geometry_bytes") as usize,
        geometry_bytes(&built)
    );
    let result = render(
        &built,
        &RenderOptions {
            resolution: Some([16, 16]),
            spp: Some(1),
            threads: Some(1),
            ..RenderOptions::default()
        },
    )
    .unwrap();
    assert_eq!(num(finer, "shadow_rays") as u64, result.stats.rays.shadow);
    assert!(num(&csv[0], "primitives") == 8.0 * 4f64.powi(6));
}

fn write_script(dir: &Path, name: &str, body: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, format!("#!/bin/sh\n{body}\n")).unwrap();
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(&p, std::fs::Permissions::from_mode(0o755)).unwrap();
    }
    p
}

#[test]
#[cfg(unix)]
fn bench_compare_prints_ratios_and_peer_failures() {
    let dir = tempfile::tempdir().unwrap();
    // A stand-in peer that records its arguments; the bench passes pbrt's options.
    let log = dir.path().join("args.txt");
    let peer = write_script(
        dir.path(),
        "fake-pbrt",
        &format!("echo \"$@\" >> {}", log.display()),
    );
    let scene = "scenes/checkerboard-horizon.pbrt";
    let (code, stdout, stderr) = nyquist(&[
        "bench",
        scene,
        "--runs",
        "3",
        "--threads",
        "1",
        "--compare",
        peer.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stderr}");
    let (header, rows) = table_rows(&stdout);
    assert_eq!(header.len(), 4, "{header:?}");
    assert_eq!(header[2], "fake-pbrt s (median)");
    assert_eq!(rows.len(), 1);
    let spread: Vec<f64> = rows[0][3]
        .split(" / ")
        .map(|v| v.parse().unwrap_or_else(|_| panic!("{:?}", rows[0][3])))
        .collect();
    assert_eq!(spread.len(), 3, "{:?}", rows[0][3]);
    assert!(spread[0] <= spread[1] && spread[1] <= spread[2] && spread[0] > 0.0);
    let calls = std::fs::read_to_string(&log).unwrap();
    assert_eq!(calls.lines().count(), 3, "{calls}");
    for call in calls.lines() {
        assert!(call.starts_with("--quiet --outfile "), "{call}");
        assert!(call.contains("--nthreads 1 "), "{call}");
        assert!(call.ends_with(scene), "{call}");
    }

    let failing = write_script(dir.path(), "broken-pbrt", "echo 'cannot parse' >&2; exit 3");
    let (code, stdout, stderr) = nyquist(&[
        "bench",
        scene,
        "--runs",
        "1",
        "--compare",
        failing.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stderr}");
    let (_, rows) = table_rows(&stdout);
    assert!(rows[0][3].starts_with("peer failed:"), "{:?}", rows[0]);
    assert!(rows[0][3].contains("cannot parse"), "{:?}", rows[0]);
}

#[test]
fn bench_rejects_bad_arguments() {
    let (code, _, stderr) = nyquist(&["bench", "scenes/soft-shadow-mesh.pbrt", "--runs", "0"]);
    assert_ne!(code, 0);
    assert!(stderr.contains("--runs must be at least 1"), "{stderr}");
    let (code, _, stderr) = nyquist(&["bench", "no/such/scene.pbrt"]);
    assert_ne!(code, 0);
    assert!(
        stderr.contains("no/such/scene.pbrt: no such file or folder"),
        "{stderr}"
    );
    let (code, _, stderr) = nyquist(&["bench", "scenes/soft-shadow-mesh.pbrt", "--spp", "0"]);
    assert_ne!(code, 0);
    assert!(stderr.contains("--spp must be at least 1"), "{stderr}");
    for level in ["0", "5"] {
        let (code, _, stderr) = nyquist(&[
            "bench",
            "scenes/soft-shadow-mesh.pbrt",
            "--subdivide",
            &format!("1,{level}"),
        ]);
        assert_ne!(code, 0);
        assert!(
            stderr.contains(&format!("--subdivide {level}: levels must be 1 to 4")),
            "{stderr}"
        );
    }
}
