//! The lab commands as a user runs them: exact values out, files a person
//! can open (SVG with text, PNG that decodes), tables with the expected rows.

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

#[test]
fn points_writes_exact_hammersley_values() {
    // Offset Hammersley at pixel (0,0), 16 spp: sample i has dim 0 = i/16 and
    // dim k = radical inverse of i in the k-th prime (2, 3, 5, 7, ...).
    let (code, out, err) = nyquist(&[
        "points",
        "--sampler",
        "hammersley",
        "--set",
        "decorrelate=offset",
        "--spp",
        "16",
        "--dims",
        "3,4",
    ]);
    assert_eq!(code, 0, "{err}");
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines[0], "pixel_x,pixel_y,sample,d0,d1,d2,d3,d4");
    assert_eq!(lines.len(), 17);
    let row: Vec<f64> = lines[2].split(',').map(|v| v.parse().unwrap()).collect();
    // sample 1: 1/16, φ2(1) = 1/2, φ3(1) = 1/3, φ5(1) = 1/5, φ7(1) = 1/7
    let expected = [0.0, 0.0, 1.0, 1.0 / 16.0, 0.5, 1.0 / 3.0, 0.2, 1.0 / 7.0];
    for (g, e) in row.iter().zip(expected) {
        assert!((g - e).abs() < 1e-6, "row {row:?}");
    }
    let row3: Vec<f64> = lines[4].split(',').map(|v| v.parse().unwrap()).collect();
    // sample 3: φ2(3) = 3/4, φ3(3) = 1/9
    assert!(
        (row3[4] - 0.75).abs() < 1e-7 && (row3[5] - 1.0 / 9.0).abs() < 1e-7,
        "{row3:?}"
    );
}

#[test]
fn points_plot_and_json() {
    let d = tempfile::tempdir().unwrap();
    let svg = d.path().join("p.svg");
    let png = d.path().join("p.png");
    let json = d.path().join("p.json");
    for plot in [&svg, &png] {
        let (code, _, err) = nyquist(&[
            "points",
            "--sampler",
            "stratified",
            "--spp",
            "16",
            "--pixels",
            "4x4",
            "--grid",
            "strata:4x4",
            "--format",
            "json",
            "-o",
            json.to_str().unwrap(),
            "--plot",
            plot.to_str().unwrap(),
        ]);
        assert_eq!(code, 0, "{err}");
    }
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(
        text.starts_with("<svg") || text.starts_with("<?xml"),
        "not an SVG"
    );
    assert!(text.contains("<text"), "SVG without labels");
    let img = nyquist_render::read_image(&png).expect("PNG decodes");
    assert!(img.width > 100 && img.height > 100);
    let j = std::fs::read_to_string(&json).unwrap();
    assert!(
        j.trim_start().starts_with('{') && j.contains("stratified"),
        "{}",
        &j[..j.len().min(200)]
    );
}

#[test]
fn discrepancy_table_ranks_structured_sets_above_random() {
    let (code, out, err) = nyquist(&[
        "discrepancy",
        "--samplers",
        "random,lowdiscrepancy",
        "--spp",
        "256",
        "--format",
        "csv",
    ]);
    assert_eq!(code, 0, "{err}");
    let rows: Vec<Vec<String>> = out
        .lines()
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    let header = &rows[0];
    let col = header
        .iter()
        .position(|h| h.contains("l2") || h.contains("L2"))
        .expect("an L2-star column");
    let value = |name: &str| -> f64 {
        rows.iter()
            .find(|r| r[0] == name)
            .unwrap_or_else(|| panic!("no row {name}: {out}"))[col]
            .parse()
            .unwrap()
    };
    // A (0,m,2)-net has far lower L2-star discrepancy than random points (≈ sqrt(5/36/N) = 0.023).
    assert!(value("lowdiscrepancy") < 0.5 * value("random"), "{out}");
}

#[test]
fn convergence_slope_of_random_sampling() {
    let (code, out, err) = nyquist(&[
        "convergence",
        "--samplers",
        "random",
        "--integrands",
        "bilinear",
        "--randomisations",
        "64",
        "--format",
        "csv",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("bilinear"), "{out}");
    let (code, md, err) = nyquist(&[
        "convergence",
        "--samplers",
        "random",
        "--integrands",
        "bilinear",
        "--randomisations",
        "64",
    ]);
    assert_eq!(code, 0, "{err}");
    let slope_line = md
        .lines()
        .find(|l| l.starts_with("| slope"))
        .expect("slope row");
    let slope: f64 = slope_line
        .split('|')
        .nth(2)
        .unwrap()
        .trim()
        .parse()
        .unwrap();
    assert!((slope + 0.5).abs() < 0.08, "random sampling slope {slope}");
}

#[test]
fn lab_commands_reject_bad_input() {
    let cases: [(&[&str], &str); 5] = [
        (&["points", "--sampler", "nosuch"], "unknown sampler"),
        (
            &["points", "--sampler", "random", "--set", "wobble=1"],
            "wobble",
        ),
        (&["points", "--sampler", "random", "--dims", "3"], "dims"),
        (
            &["points", "--sampler", "random", "--grid", "hexagons"],
            "grid",
        ),
        (
            &[
                "convergence",
                "--samplers",
                "random",
                "--integrands",
                "teapot",
            ],
            "teapot",
        ),
    ];
    for (args, fragment) in cases {
        let (code, _, err) = nyquist(args);
        assert_ne!(code, 0, "{args:?} should fail");
        assert!(err.contains(fragment), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
    }
}

#[test]
fn sampler_specs_with_parameters_work_in_every_comparison() {
    let d = tempfile::tempdir().unwrap();
    let plot = d.path().join("l2.svg");
    let runs: [&[&str]; 3] = [
        &[
            "convergence",
            "--samplers",
            "hammersley:decorrelate=offset,random",
            "--max",
            "256",
            "--integrands",
            "disk",
        ],
        &[
            "spectrum",
            "--samplers",
            "stratified:jitter=false,random",
            "--spp",
            "64",
            "--kmax",
            "8",
            "--randomisations",
            "2",
        ],
        &[
            "discrepancy",
            "--samplers",
            "hammersley:decorrelate=offset,random",
            "--spp",
            "64",
            "--plot",
            plot.to_str().unwrap(),
        ],
    ];
    for args in runs {
        let (code, out, err) = nyquist(args);
        assert_eq!(code, 0, "{args:?}: {err}");
        let both = format!("{out}{err}");
        assert!(
            both.contains("decorrelate") || both.contains("jitter"),
            "{args:?}: labels lost: {both}"
        );
    }
    assert!(plot.exists());
}

#[test]
fn spectrum_of_an_error_image() {
    // A flat grey reference and an image with independent noise in every
    // pixel (a hash per pixel): the error spectrum is white (normalised power
    // ≈ 1) with no neighbour correlation; a smaller image is refused by name.
    let d = tempfile::tempdir().unwrap();
    let (refp, noisy, small) = (
        d.path().join("ref.png"),
        d.path().join("noisy.png"),
        d.path().join("small.png"),
    );
    let (w, h) = (96u32, 64u32);
    let save = |path: &std::path::Path, w: u32, h: u32, rgb: &[u8]| {
        let png = nyquist_render::image_io::encode_png_rgb8(w, h, rgb).unwrap();
        std::fs::write(path, png).unwrap();
    };
    save(&refp, w, h, &vec![128; (3 * w * h) as usize]);
    let mut noise = Vec::with_capacity((3 * w * h) as usize);
    for y in 0..h {
        for x in 0..w {
            let mut z = (x as u64) << 32 | y as u64;
            z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
            let v = 96 + ((z ^ (z >> 31)) % 65) as u8; // 96 … 160
            noise.extend([v, v, v]);
        }
    }
    save(&noisy, w, h, &noise);
    save(&small, 8, 8, &[0; 3 * 64]);
    let plot = d.path().join("err.svg");
    let (code, out, err) = nyquist(&[
        "spectrum",
        "--error",
        noisy.to_str().unwrap(),
        "--reference",
        refp.to_str().unwrap(),
        "--bins",
        "8",
        "--radial",
        plot.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let lines: Vec<&str> = out.lines().collect();
    assert!(lines[0].contains("neighbour correlation"), "{out}");
    assert_eq!(lines[1], "frequency,power,normalized,frequencies");
    assert_eq!(lines.len(), 2 + 8);
    // Normalised power of every annulus near 1 (white noise; the annuli hold
    // 30 … 900 frequencies).
    for l in &lines[2..] {
        let v: f64 = l.split(',').nth(2).unwrap().parse().unwrap();
        assert!((v - 1.0).abs() < 0.5, "{l}");
    }
    assert!(
        std::fs::read_to_string(&plot)
            .unwrap()
            .contains("cycles per pixel")
    );
    let (code, _, err) = nyquist(&[
        "spectrum",
        "--error",
        small.to_str().unwrap(),
        "--reference",
        refp.to_str().unwrap(),
    ]);
    assert_ne!(code, 0);
    assert!(err.contains("small.png") && err.contains("96×64"), "{err}");
    let (code, _, _) = nyquist(&["spectrum", "--error", noisy.to_str().unwrap()]);
    assert_ne!(code, 0, "--error without --reference");
}
