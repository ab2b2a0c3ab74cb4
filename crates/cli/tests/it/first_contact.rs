//! What a new user meets first, through the command line: `nyquist list`,
//! "did you mean" for misspelt names, messages that name flags (not library
//! fields), outputs checked before work, the README's figures, shell
//! completions and the manual page.

use std::path::Path;
use std::process::Command;

fn nyquist_env(args: &[&str], env: &[(&str, &str)]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_nyquist"))
        .args(args)
        .envs(env.iter().copied())
        .output()
        .expect("run nyquist");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn nyquist(args: &[&str]) -> (i32, String, String) {
    nyquist_env(args, &[])
}

/// A 16×12 scene; `{WORLD}` replaced by `world`.
fn scene(dir: &Path, world: &str) -> String {
    let text = format!(
        "LookAt 0 1 -4  0 0 0  0 1 0\nCamera \"perspective\" \"float fov\" [40]\n\
         Film \"image\" \"integer xresolution\" [16] \"integer yresolution\" [12]\n\
         Sampler \"random\" \"integer pixelsamples\" [1]\nIntegrator \"directlighting\"\n\
         WorldBegin\nLightSource \"point\" \"point from\" [0 4 -2] \"rgb I\" [10 10 10]\n\
         {world}\nWorldEnd\n"
    );
    let path = dir.join("scene.pbrt");
    std::fs::write(&path, text).unwrap();
    path.to_string_lossy().into_owned()
}

fn render(dir: &Path, world: &str, extra: &[&str]) -> (i32, String) {
    let s = scene(dir, world);
    let out = dir.join("out.exr");
    let mut args = vec!["render", &s, "-o", out.to_str().unwrap(), "--quiet"];
    args.extend_from_slice(extra);
    let (code, _, err) = nyquist(&args);
    (code, err)
}

#[test]
fn list_overview_is_short_and_wrapped_to_the_width() {
    let (code, out, err) = nyquist_env(&["list"], &[("COLUMNS", "60")]);
    assert_eq!(code, 0, "{err}");
    for line in out.lines() {
        assert!(
            line.chars().count() <= 60,
            "{} columns: {line}",
            line.chars().count()
        );
    }
    // Names and one line of doc each (at most two at 60 columns), no parameters:
    // far shorter than the old 289-line dump of ~60 components with their parameters.
    let components: usize = [
        "samplers",
        "filters",
        "integrators",
        "shapes",
        "materials",
        "textures",
        "lights",
        "cameras",
        "film",
        "media",
    ]
    .iter()
    .map(|c| {
        nyquist_env(&["list", c], &[("COLUMNS", "60")])
            .1
            .lines()
            .filter(|l| l.starts_with("  ") && !l.starts_with("    "))
            .count()
    })
    .sum();
    assert!(components > 40, "{components} components");
    assert!(
        out.lines().count() <= 3 * components,
        "{} lines for {components} components",
        out.lines().count()
    );
    assert!(!out.contains("\"integer pixelsamples\""), "{out}");
    for heading in [
        "Samplers",
        "Filters",
        "Integrators",
        "Shapes",
        "Materials",
        "Textures",
        "Lights",
        "Cameras",
        "Film",
    ] {
        assert!(
            out.lines().any(|l| l.starts_with(heading)),
            "{heading}: {out}"
        );
    }
    let words: Vec<&str> = out.split_whitespace().collect();
    assert!(
        words
            .join(" ")
            .contains("`nyquist list sampler hammersley`"),
        "{out}"
    );
    // Default width 80 when standard output is not a terminal and COLUMNS is unset.
    let (_, out, _) = nyquist_env(&["list", "samplers"], &[("COLUMNS", "")]);
    assert!(out.lines().all(|l| l.chars().count() <= 80));
    assert!(
        out.lines().any(|l| l.chars().count() > 70),
        "wrapped too short"
    );
}

#[test]
fn list_a_category_and_one_component() {
    let (code, out, err) = nyquist(&["list", "samplers"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.starts_with("Samplers"), "{out}");
    assert!(!out.contains("Filters"), "{out}");
    assert!(out.contains("\"integer pixelsamples\" [16]"), "{out}");
    // Singular, and one name (or an alias): only that component.
    let (code, one, err) = nyquist(&["list", "sampler", "hammersley"]);
    assert_eq!(code, 0, "{err}");
    assert!(one.contains("  hammersley (also: hammersleyld):"), "{one}");
    assert!(
        one.contains("\"string decorrelate\" [cranley-patterson]"),
        "{one}"
    );
    assert!(!one.contains("halton"), "{one}");
    let (_, alias, _) = nyquist(&["list", "sampler", "hammersleyld"]);
    assert_eq!(alias, one);
    let (code, out, _) = nyquist(&["list", "filter", "mitchell"]);
    assert_eq!(code, 0);
    assert!(out.contains("\"float B\""), "{out}");
    // Misspellings get a suggestion.
    let (code, _, err) = nyquist(&["list", "shaps"]);
    assert_ne!(code, 0);
    assert!(
        err.contains("unknown category \"shaps\"; did you mean \"shapes\"?"),
        "{err}"
    );
    let (code, _, err) = nyquist(&["list", "light", "spotlight"]);
    assert_ne!(code, 0);
    assert!(
        err.contains("unknown light \"spotlight\"; did you mean \"spot\"?"),
        "{err}"
    );
}

/// The `"type name" [default]` lines of `nyquist list CATEGORY NAME` marked `[required]`.
fn required(category: &str, name: &str) -> Vec<String> {
    let (code, out, err) = nyquist_env(&["list", category, name], &[("COLUMNS", "200")]);
    assert_eq!(code, 0, "{err}");
    out.lines()
        .filter(|l| l.contains("[required]"))
        .map(|l| {
            l.trim()
                .split('"')
                .nth(1)
                .unwrap()
                .rsplit(' ')
                .next()
                .unwrap()
                .to_string()
        })
        .collect()
}

#[test]
fn only_required_parameters_are_listed_as_required() {
    // Optional parameters without a default are "[none]", not "[required]".
    for (cat, name, param) in [
        ("material", "matte", "bumpmap"),
        ("light", "infinite", "mapname"),
        ("camera", "perspective", "halffov"),
        ("shape", "trianglemesh", "st"),
        ("shape", "nurbs", "Pw"),
    ] {
        let (_, out, _) = nyquist_env(&["list", cat, name], &[("COLUMNS", "200")]);
        let line = out
            .lines()
            .find(|l| l.contains(&format!(" {param}\"")))
            .unwrap();
        assert!(line.contains("[none]"), "{cat} {name}: {line}");
    }
    // Every parameter listed as required is: the scene fails without it and renders with it.
    let d = tempfile::tempdir().unwrap();
    std::fs::write(
        d.path().join("t.ply"),
        "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n\
         element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
    )
    .unwrap();
    std::fs::write(
        d.path().join("t.obj"),
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
    )
    .unwrap();
    let quad = "[-1 -1 0  1 -1 0  -1 1 0  1 1 0]";
    // (category, component, its required parameters as (name, scene text)).
    type Case<'a> = (&'a str, &'a str, Vec<(&'a str, String)>);
    let cases: [Case; 5] = [
        (
            "shape",
            "trianglemesh",
            vec![("P", "\"point P\" [0 0 0 1 0 0 0 1 0]".into())],
        ),
        (
            "shape",
            "plymesh",
            vec![("filename", "\"string filename\" \"t.ply\"".into())],
        ),
        (
            "shape",
            "objmesh",
            vec![("filename", "\"string filename\" \"t.obj\"".into())],
        ),
        (
            "shape",
            "loopsubdiv",
            vec![
                ("indices", "\"integer indices\" [0 1 2]".into()),
                ("P", "\"point P\" [0 0 0 1 0 0 0 1 0]".into()),
            ],
        ),
        (
            "shape",
            "nurbs",
            vec![
                ("nu", "\"integer nu\" 2".into()),
                ("nv", "\"integer nv\" 2".into()),
                ("uorder", "\"integer uorder\" 2".into()),
                ("vorder", "\"integer vorder\" 2".into()),
                ("uknots", "\"float uknots\" [0 0 1 1]".into()),
                ("vknots", "\"float vknots\" [0 0 1 1]".into()),
                ("P", format!("\"point P\" {quad}")),
            ],
        ),
    ];
    for (cat, name, params) in cases {
        let mut listed = required(cat, name);
        let mut given: Vec<String> = params.iter().map(|p| p.0.to_string()).collect();
        listed.sort();
        given.sort();
        // nurbs lists P as required: its doc says "(or Pw)", the rational alternative.
        assert_eq!(listed, given, "{cat} {name}");
        let all: Vec<&str> = params.iter().map(|p| p.1.as_str()).collect();
        let (code, err) = render(
            d.path(),
            &format!("Shape \"{name}\" {}", all.join(" ")),
            &[],
        );
        assert_eq!(code, 0, "{name} with all its required parameters: {err}");
        for (k, (p, _)) in params.iter().enumerate() {
            let rest: Vec<&str> = all
                .iter()
                .enumerate()
                .filter(|(j, _)| *j != k)
                .map(|(_, v)| *v)
                .collect();
            let (code, err) = render(
                d.path(),
                &format!("Shape \"{name}\" {}", rest.join(" ")),
                &[],
            );
            assert_ne!(code, 0, "{name} without {p} rendered");
            assert!(err.contains("scene.pbrt:8:"), "{name} without {p}: {err}");
        }
    }
    // The image texture's file is required; the material's bump map is not.
    let (code, err) = render(
        d.path(),
        "Texture \"t\" \"spectrum\" \"imagemap\"\nShape \"sphere\"",
        &[],
    );
    assert_ne!(code, 0);
    assert!(err.contains("filename"), "{err}");
    assert_eq!(required("texture", "imagemap"), ["filename"]);
}

#[test]
fn misspelt_names_get_a_suggestion() {
    let d = tempfile::tempdir().unwrap();
    let sphere = "Shape \"sphere\"";
    let cases: [(&str, &[&str], &str); 9] = [
        (
            sphere,
            &["--sampler", "hamersley"],
            "unknown sampler \"hamersley\"; did you mean \"hammersley\"?",
        ),
        (
            sphere,
            &["--filter", "gausian"],
            "unknown filter \"gausian\"; did you mean \"gaussian\"?",
        ),
        (
            sphere,
            &["--integrator", "directlight"],
            "unknown integrator \"directlight\"; did you mean \"directlighting\"?",
        ),
        (
            "Shape \"sphear\"",
            &[],
            "unknown shape \"sphear\"; did you mean \"sphere\"?",
        ),
        (
            "LightSource \"spott\"\nShape \"sphere\"",
            &[],
            "unknown light \"spott\"; did you mean \"spot\"?",
        ),
        (
            "Shape \"sphere\" \"float raduis\" 1",
            &[],
            "unknown parameter \"float raduis\" for Shape \"sphere\"; did you mean \"radius\"?",
        ),
        (
            "Shape \"sphere\" \"flot radius\" 1",
            &[],
            "unknown parameter type \"flot\" in \"flot radius\"; did you mean \"float\"?",
        ),
        (
            sphere,
            &["--set", "maxdepht=3"],
            "takes a parameter \"maxdepht\"; did you mean \"maxdepth\"?",
        ),
        (
            sphere,
            &["--set", "sampler.pixelsample=3"],
            "has no parameter \"pixelsample\"; did you mean \"pixelsamples\"?",
        ),
    ];
    for (world, extra, message) in cases {
        let (code, err) = render(d.path(), world, extra);
        assert_ne!(code, 0, "{world} {extra:?}");
        assert!(err.contains(message), "{world} {extra:?}: {err}");
    }
    // Unknown materials and textures are warnings (pbrt-v1 scenes use some nyquist lacks).
    let s = scene(
        d.path(),
        "Texture \"t\" \"float\" \"imagemapp\"\nMaterial \"plastik\"\nShape \"sphere\"",
    );
    let (code, _, err) = nyquist(&["render", &s, "-o", d.path().join("o.exr").to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("unknown material \"plastik\"; did you mean \"plastic\"?: using matte"),
        "{err}"
    );
    assert!(
        err.contains("unknown texture \"imagemapp\"; did you mean \"imagemap\"?"),
        "{err}"
    );
    // A name nothing is near gets the list only.
    let (_, err) = render(d.path(), "Shape \"teapot\"", &[]);
    assert!(
        err.contains("unknown shape \"teapot\" (known: sphere,"),
        "{err}"
    );
    // Lab commands too.
    let (code, _, err) = nyquist(&["points", "--sampler", "pmj2"]);
    assert_ne!(code, 0);
    assert!(err.contains("did you mean \"pmj02\"?"), "{err}");
}

#[test]
fn the_film_limit_names_the_flag_only() {
    let d = tempfile::tempdir().unwrap();
    for (extra, flag) in [
        (
            &["--resolution", "100000x100"][..],
            "(raise it with `--max-pixels-per-axis N`)",
        ),
        (
            &["--max-pixels", "100"][..],
            "(raise it with `--max-pixels N`)",
        ),
    ] {
        let (code, err) = render(d.path(), "Shape \"sphere\"", extra);
        assert_ne!(code, 0);
        assert!(err.contains(flag), "{err}");
        assert!(
            !err.contains("RenderOptions") && !err.contains("::"),
            "a library name: {err}"
        );
    }
}

/// A small EXR image written by `nyquist render`.
fn image(dir: &Path, name: &str) -> String {
    let s = scene(dir, "Shape \"sphere\"");
    let out = dir.join(name);
    let (code, _, err) = nyquist(&["render", &s, "-o", out.to_str().unwrap(), "--quiet"]);
    assert_eq!(code, 0, "{err}");
    out.to_string_lossy().into_owned()
}

#[test]
fn compare_and_convert_check_their_outputs_first() {
    let d = tempfile::tempdir().unwrap();
    let a = image(d.path(), "a.exr");
    let missing = d.path().join("no/such/err.png");
    let (code, out, err) = nyquist(&["compare", &a, &a, "--error-map", missing.to_str().unwrap()]);
    assert_ne!(code, 0);
    assert!(err.contains("does not exist"), "{err}");
    assert_eq!(
        out, "",
        "the metrics were computed before the output was checked"
    );
    let (code, out, err) = nyquist(&[
        "compare",
        &a,
        &a,
        "--error-map",
        d.path().join("e.jpg").to_str().unwrap(),
    ]);
    assert_ne!(code, 0);
    assert!(err.contains(".png"), "{err}");
    assert_eq!(out, "");
    // With a good path: metrics, then the map.
    let map = d.path().join("err.png");
    let (code, out, err) = nyquist(&["compare", &a, &a, "--error-map", map.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("RMSE 0.000000"), "{out}");
    assert!(nyquist_render::read_image(&map).is_ok());
    // convert: EXR to PNG and back; a bad output is refused before reading.
    let png = d.path().join("a.png");
    let (code, _, err) = nyquist(&["convert", &a, png.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(nyquist_render::read_image(&png).unwrap().width, 16);
    let (code, _, err) = nyquist(&["convert", "nothere.exr", missing.to_str().unwrap()]);
    assert_ne!(code, 0);
    assert!(
        err.contains("does not exist") && !err.contains("nothere"),
        "{err}"
    );
}

#[test]
fn lab_commands_check_their_outputs_first() {
    let d = tempfile::tempdir().unwrap();
    let missing = d.path().join("no/plot.svg");
    let m = missing.to_str().unwrap();
    let runs: [&[&str]; 4] = [
        &["points", "--sampler", "random", "--plot", m],
        &["discrepancy", "--samplers", "random", "--plot", m],
        &["spectrum", "--samplers", "random", "--radial", m],
        &["convergence", "--samplers", "random", "--plot", m],
    ];
    for args in runs {
        let (code, out, err) = nyquist(args);
        assert_ne!(code, 0, "{args:?}");
        assert!(err.contains("does not exist"), "{args:?}: {err}");
        assert_eq!(out, "", "{args:?}: work was done first");
    }
    let (code, _, err) = nyquist(&[
        "spectrum",
        "--samplers",
        "random",
        "--plot",
        d.path().join("s.jpg").to_str().unwrap(),
    ]);
    assert_ne!(code, 0);
    assert!(err.contains(".svg or .png"), "{err}");
}

/// The files in `dir`, sorted.
fn files(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

#[test]
fn readme_spectrum_and_convergence_examples_write_one_figure_each() {
    let d = tempfile::tempdir().unwrap();
    let p = |n: &str| d.path().join(n).to_string_lossy().into_owned();
    // The README's spectrum example (fewer points and randomisations, same shape).
    let (code, _, err) = nyquist(&[
        "spectrum",
        "--samplers",
        "random,pmj02",
        "--spp",
        "256",
        "--randomisations",
        "2",
        "--kmax",
        "16",
        "--plot",
        &p("spectrum.svg"),
        "--radial",
        &p("radial.svg"),
    ]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(files(d.path()), ["radial.svg", "spectrum.svg"]);
    let svg = std::fs::read_to_string(p("spectrum.svg")).unwrap();
    // One heat-map panel per sampler, each with its colour bar's "power" label.
    assert!(svg.contains(">random, dims 0,1 (mean of 2 sets"), "{svg}");
    assert!(svg.contains(">pmj02, dims 0,1 (mean of 2 sets"), "{svg}");
    assert_eq!(svg.matches(">power</text>").count(), 2);
    // The README's convergence example: conv.svg, one panel per integrand.
    let (code, _, err) = nyquist(&[
        "convergence",
        "--samplers",
        "random,stratified,lowdiscrepancy,pmj02",
        "--max",
        "64",
        "--randomisations",
        "8",
        "--plot",
        &p("conv.svg"),
    ]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(files(d.path()), ["conv.svg", "radial.svg", "spectrum.svg"]);
    let svg = std::fs::read_to_string(p("conv.svg")).unwrap();
    for i in ["disk", "triangle", "gaussian", "bilinear", "halfplanes"] {
        assert_eq!(
            svg.matches(&format!(">Integration error, {i} (exact"))
                .count(),
            1,
            "{i}"
        );
    }
    // Four samplers in each of five panels.
    assert_eq!(svg.matches("<polyline").count(), 20);
    // PNG too.
    let (code, _, err) = nyquist(&[
        "convergence",
        "--samplers",
        "random",
        "--max",
        "32",
        "--randomisations",
        "4",
        "--integrands",
        "disk,bilinear",
        "--plot",
        &p("conv.png"),
    ]);
    assert_eq!(code, 0, "{err}");
    let png = nyquist_render::read_image(std::path::Path::new(&p("conv.png"))).unwrap();
    assert!(png.width > png.height, "two panels side by side");
}

#[test]
fn shell_completions_and_the_manual_page() {
    for (shell, marker) in [
        ("bash", "complete -F _nyquist"),
        ("zsh", "#compdef nyquist"),
        ("fish", "complete -c nyquist"),
    ] {
        let (code, out, err) = nyquist(&["completions", shell]);
        assert_eq!(code, 0, "{shell}: {err}");
        assert!(out.contains(marker), "{shell}: {out}");
        for sub in [
            "render",
            "points",
            "convergence",
            "list",
            "compare",
            "convert",
        ] {
            assert!(out.contains(sub), "{shell} completes {sub}");
        }
    }
    let (code, _, _) = nyquist(&["completions", "tcsh"]);
    assert_ne!(code, 0);
    let (code, man, err) = nyquist(&["man"]);
    assert_eq!(code, 0, "{err}");
    assert!(man.contains(".TH nyquist 1"), "{man}");
    assert!(
        man.contains("nyquist\\-render(1)") || man.contains("render"),
        "{man}"
    );
    let (code, man, err) = nyquist(&["man", "render"]);
    assert_eq!(code, 0, "{err}");
    assert!(man.contains(".TH nyquist-render 1"), "{man}");
    assert!(man.contains("\\-\\-max\\-pixels\\-per\\-axis"), "{man}");
    let (code, _, err) = nyquist(&["man", "rendr"]);
    assert_ne!(code, 0);
    assert!(err.contains("did you mean \"render\"?"), "{err}");
}
