//! The command line on bad and hostile input: every case must end with a
//! clear error (naming file:line where it applies), a non-zero exit status,
//! no panic, and no output file.

use std::path::{Path, PathBuf};
use std::process::Command;

/// A scene that renders in a blink; `{WORLD}` is replaced by each case.
const TEMPLATE: &str = r#"LookAt 0 1 -4  0 0 0  0 1 0
Camera "perspective" "float fov" [40]
Film "image" "integer xresolution" [16] "integer yresolution" [12]
Sampler "random" "integer pixelsamples" [1]
Integrator "directlighting"
WorldBegin
LightSource "point" "point from" [0 4 -2] "rgb I" [10 10 10]
{WORLD}
WorldEnd
"#;

struct Outcome {
    code: i32,
    stderr: String,
    output: PathBuf,
}

fn nyquist(dir: &Path, scene: &str, extra: &[&str]) -> Outcome {
    let scene_path = dir.join("scene.pbrt");
    std::fs::write(&scene_path, scene).unwrap();
    run_on(dir, &scene_path, extra)
}

fn run_on(dir: &Path, scene_path: &Path, extra: &[&str]) -> Outcome {
    let output = dir.join("out.exr");
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_nyquist"));
    cmd.arg("render")
        .arg(scene_path)
        .arg("-o")
        .arg(&output)
        .arg("--quiet");
    cmd.args(extra);
    let out = cmd.output().expect("run nyquist");
    Outcome {
        code: out.status.code().unwrap_or(-1),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
        output,
    }
}

fn world(w: &str) -> String {
    TEMPLATE.replace("{WORLD}", w)
}

/// Asserts a clean failure whose message contains every fragment, with
/// one `error:` prefix, and shown as a diagnostic (arrow and caret) if it is
/// located in a scene file.
fn assert_fails(o: &Outcome, fragments: &[&str]) {
    if let Ok(f) = std::env::var("NYQUIST_DUMP_ERRORS") {
        use std::io::Write as _;
        let mut f = std::fs::OpenOptions::new()
            .create(true)
            .append(true)
            .open(f)
            .unwrap();
        writeln!(f, "=== {fragments:?}\n{}", o.stderr).unwrap();
    }
    if let Err(e) = check_error_form(&o.stderr) {
        panic!("{e}");
    }
    assert_ne!(o.code, 0, "expected failure, stderr: {}", o.stderr);
    assert!(!o.stderr.contains("panicked"), "panic: {}", o.stderr);
    for f in fragments {
        assert!(o.stderr.contains(f), "expected {f:?} in: {}", o.stderr);
    }
    assert!(
        !o.output.exists(),
        "an output file was written despite the error"
    );
    let partial = o.output.with_file_name("out.partial.exr");
    assert!(
        !partial.exists(),
        "a partial output file was written despite the error"
    );
}

/// The `file.pbrt:LINE:COL` locations named in `text` (outside warnings).
fn scene_locations(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    for line in text.lines().filter(|l| !l.contains(": warning:")) {
        let mut rest = line;
        while let Some(i) = rest.find(".pbrt:") {
            let after = &rest[i + 6..];
            let digits = |s: &str| s.chars().take_while(char::is_ascii_digit).count();
            let l = digits(after);
            if l > 0 && after[l..].starts_with(':') && digits(&after[l + 1..]) > 0 {
                let c = digits(&after[l + 1..]);
                let start = rest[..i].rfind([' ', '\t']).map_or(0, |k| k + 1);
                out.push(rest[start..i + 6 + l + 1 + c].to_string());
            }
            rest = &rest[i + 6..];
        }
    }
    out
}

/// The form every error takes: one `error:` (never `error: error:`), and an
/// error located in a scene file shown with the `--> file:line:col` arrow and
/// the line with a caret under the column.
fn check_error_form(stderr: &str) -> Result<(), String> {
    if stderr.contains("error: error:") {
        return Err(format!("doubled prefix:\n{stderr}"));
    }
    let errors = stderr.lines().filter(|l| l.starts_with("error:")).count();
    if errors != 1 {
        return Err(format!("{errors} lines start with \"error:\":\n{stderr}"));
    }
    let locs = scene_locations(stderr);
    if locs.is_empty() {
        return Ok(());
    }
    // The message may name other places too (the AttributeBegin a TransformEnd does not
    // match); the arrow names where the error is.
    let arrow = stderr.lines().any(|l| {
        l.strip_prefix("  --> ").is_some_and(|at| {
            locs.iter()
                .any(|loc| loc.ends_with(at) || at.ends_with(loc.as_str()))
        })
    });
    if !arrow {
        return Err(format!("no \"  --> file:line:col\" line:\n{stderr}"));
    }
    let caret = stderr.lines().any(|l| {
        l.split_once(" | ")
            .is_some_and(|(n, c)| n.trim().is_empty() && c.trim_start() == "^")
    });
    if !caret {
        return Err(format!("no caret line:\n{stderr}"));
    }
    Ok(())
}

fn tmp() -> tempfile::TempDir {
    tempfile::tempdir().unwrap()
}

#[test]
fn good_scene_renders_and_writes_the_file() {
    let d = tmp();
    let o = nyquist(d.path(), &world(r#"Shape "sphere""#), &[]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    assert!(o.output.exists());
}

#[test]
fn missing_scene_file() {
    let d = tmp();
    let o = run_on(d.path(), &d.path().join("nope.pbrt"), &[]);
    assert_fails(&o, &["nope.pbrt"]);
}

#[test]
fn unknown_directive_is_located() {
    let d = tmp();
    let o = nyquist(d.path(), &world("Sphere 1"), &[]);
    assert_fails(&o, &["scene.pbrt:8:1"]);
}

#[test]
fn unknown_shape_parameter_is_located() {
    let d = tmp();
    let o = nyquist(d.path(), &world(r#"Shape "sphere" "float radiu" [1]"#), &[]);
    assert_fails(&o, &["scene.pbrt:8:", "radiu"]);
}

#[test]
fn wrong_parameter_type_is_located() {
    let d = tmp();
    let o = nyquist(
        d.path(),
        &world(r#"Shape "sphere" "integer radius" [1]"#),
        &[],
    );
    assert_fails(&o, &["scene.pbrt:8:", "radius"]);
}

#[test]
fn unknown_shape_kind() {
    let d = tmp();
    let o = nyquist(d.path(), &world(r#"Shape "teapot""#), &[]);
    assert_fails(&o, &["scene.pbrt:8:", "teapot"]);
}

#[test]
fn missing_ply_mesh() {
    let d = tmp();
    let o = nyquist(
        d.path(),
        &world(r#"Shape "plymesh" "string filename" "missing.ply""#),
        &[],
    );
    assert_fails(&o, &["scene.pbrt:8:17", "missing.ply"]);
}

#[test]
fn truncated_binary_ply() {
    let d = tmp();
    let mut ply = b"ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n".to_vec();
    ply.extend_from_slice(&[0u8; 20]); // 3 vertices need 36 bytes
    std::fs::write(d.path().join("cut.ply"), ply).unwrap();
    let o = nyquist(
        d.path(),
        &world(r#"Shape "plymesh" "string filename" "cut.ply""#),
        &[],
    );
    assert_fails(&o, &["scene.pbrt:8:17", "cut.ply"]);
}

#[test]
fn corrupt_ply_header() {
    let d = tmp();
    std::fs::write(
        d.path().join("bad.ply"),
        b"ply\nformat ascii 1.0\nelement vertex lots\nend_header\n",
    )
    .unwrap();
    let o = nyquist(
        d.path(),
        &world(r#"Shape "plymesh" "string filename" "bad.ply""#),
        &[],
    );
    assert_fails(&o, &["scene.pbrt:8:17", "bad.ply"]);
}

#[test]
fn ply_face_index_out_of_range() {
    let d = tmp();
    std::fs::write(
        d.path().join("idx.ply"),
        b"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n",
    )
    .unwrap();
    let o = nyquist(
        d.path(),
        &world(r#"Shape "plymesh" "string filename" "idx.ply""#),
        &[],
    );
    assert_fails(&o, &["scene.pbrt:8:17", "idx.ply"]);
}

#[test]
fn ply_with_absurd_vertex_count_is_refused_before_allocating() {
    let d = tmp();
    std::fs::write(
        d.path().join("huge.ply"),
        b"ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\nproperty float y\nproperty float z\nend_header\n",
    )
    .unwrap();
    let o = nyquist(
        d.path(),
        &world(r#"Shape "plymesh" "string filename" "huge.ply""#),
        &[],
    );
    assert_fails(&o, &["scene.pbrt:8:17", "huge.ply"]);
}

#[test]
fn trianglemesh_index_out_of_range() {
    let d = tmp();
    let o = nyquist(
        d.path(),
        &world(r#"Shape "trianglemesh" "integer indices" [0 1 5] "point P" [0 0 0 1 0 0 0 1 0]"#),
        &[],
    );
    assert_fails(&o, &["scene.pbrt:8:"]);
}

#[test]
fn absurd_loop_subdivision_level() {
    let d = tmp();
    let o = nyquist(
        d.path(),
        &world(
            r#"Shape "loopsubdiv" "integer levels" [40] "integer indices" [0 1 2] "point P" [0 0 0 1 0 0 0 1 0]"#,
        ),
        &[],
    );
    assert_fails(&o, &["scene.pbrt:8:", "limit"]);
}

#[test]
fn missing_texture_image() {
    let d = tmp();
    let o = nyquist(
        d.path(),
        &world(
            r#"Texture "t" "spectrum" "imagemap" "string filename" "nothere.exr"
Material "matte" "texture Kd" "t"
Shape "sphere""#,
        ),
        &[],
    );
    assert_fails(&o, &["scene.pbrt:8:1", "nothere.exr"]);
}

#[test]
fn corrupt_exr_texture() {
    let d = tmp();
    std::fs::write(d.path().join("bad.exr"), b"v/1\x01not really an exr file").unwrap();
    let o = nyquist(
        d.path(),
        &world(
            r#"Texture "t" "spectrum" "imagemap" "string filename" "bad.exr"
Material "matte" "texture Kd" "t"
Shape "sphere""#,
        ),
        &[],
    );
    assert_fails(&o, &["scene.pbrt:8:1", "bad.exr"]);
}

#[test]
fn corrupt_png_texture() {
    let d = tmp();
    std::fs::write(
        d.path().join("bad.png"),
        b"\x89PNG\r\n\x1a\n\0\0\0\x0dIHDRtruncated",
    )
    .unwrap();
    let o = nyquist(
        d.path(),
        &world(
            r#"Texture "t" "spectrum" "imagemap" "string filename" "bad.png"
Material "matte" "texture Kd" "t"
Shape "sphere""#,
        ),
        &[],
    );
    assert_fails(&o, &["scene.pbrt:8:1", "bad.png"]);
}

#[test]
fn zero_resolution_in_the_scene() {
    let d = tmp();
    let scene = world(r#"Shape "sphere""#).replace("[16]", "[0]");
    let o = nyquist(d.path(), &scene, &[]);
    assert_fails(&o, &["scene.pbrt:3:", "xresolution"]);
}

#[test]
fn negative_resolution_in_the_scene() {
    let d = tmp();
    let scene = world(r#"Shape "sphere""#).replace("[12]", "[-5]");
    let o = nyquist(d.path(), &scene, &[]);
    assert_fails(&o, &["scene.pbrt:3:", "yresolution"]);
}

#[test]
fn huge_film_is_refused_before_allocating() {
    let d = tmp();
    let scene = world(r#"Shape "sphere""#)
        .replace("[16]", "[100000]")
        .replace("[12]", "[100000]");
    let o = nyquist(d.path(), &scene, &[]);
    assert_fails(
        &o,
        &["scene.pbrt:3:", "limit of 16384", "--max-pixels-per-axis"],
    );
}

#[test]
fn huge_resolution_override_is_refused() {
    let d = tmp();
    let o = nyquist(
        d.path(),
        &world(r#"Shape "sphere""#),
        &["--resolution", "100000x100000"],
    );
    assert_fails(&o, &["limit"]);
}

#[test]
fn zero_pixel_samples_in_the_scene() {
    let d = tmp();
    let scene = world(r#"Shape "sphere""#).replace(
        r#""integer pixelsamples" [1]"#,
        r#""integer pixelsamples" [0]"#,
    );
    let o = nyquist(d.path(), &scene, &[]);
    assert_fails(&o, &["scene.pbrt:4:", "pixelsamples"]);
}

#[test]
fn negative_pixel_samples_in_the_scene() {
    let d = tmp();
    let scene = world(r#"Shape "sphere""#).replace(
        r#""integer pixelsamples" [1]"#,
        r#""integer pixelsamples" [-3]"#,
    );
    let o = nyquist(d.path(), &scene, &[]);
    assert_fails(&o, &["scene.pbrt:4:", "pixelsamples"]);
}

#[test]
fn zero_spp_on_the_command_line() {
    let d = tmp();
    let o = nyquist(d.path(), &world(r#"Shape "sphere""#), &["--spp", "0"]);
    assert_fails(&o, &["spp"]);
}

#[test]
fn unknown_sampler_on_the_command_line() {
    let d = tmp();
    let o = nyquist(
        d.path(),
        &world(r#"Shape "sphere""#),
        &["--sampler", "bogus"],
    );
    assert_fails(&o, &["bogus"]);
}

#[test]
fn unknown_sampler_in_the_scene_is_located() {
    let d = tmp();
    let scene = world(r#"Shape "sphere""#).replace(r#"Sampler "random""#, r#"Sampler "bogus""#);
    let o = nyquist(d.path(), &scene, &[]);
    assert_fails(&o, &["scene.pbrt:4:", "bogus"]);
}

#[test]
fn unknown_filter_on_the_command_line() {
    let d = tmp();
    let o = nyquist(d.path(), &world(r#"Shape "sphere""#), &["--filter", "blur"]);
    assert_fails(&o, &["blur"]);
}

#[test]
fn unknown_integrator_on_the_command_line() {
    let d = tmp();
    let o = nyquist(
        d.path(),
        &world(r#"Shape "sphere""#),
        &["--integrator", "photonmap"],
    );
    assert_fails(&o, &["photonmap"]);
}

#[test]
fn unknown_set_parameter() {
    let d = tmp();
    let o = nyquist(
        d.path(),
        &world(r#"Shape "sphere""#),
        &["--set", "wobble=3"],
    );
    assert_fails(&o, &["wobble"]);
}

#[test]
fn badly_typed_set_value() {
    let d = tmp();
    let o = nyquist(
        d.path(),
        &world(r#"Shape "sphere""#),
        &["--sampler", "stratified", "--set", "jitter=maybe"],
    );
    assert_fails(&o, &["jitter", "true or false"]);
}

/// A value the command line set and the component refuses names the option
/// that set it, not the scene file's directive (whose own value was fine).
#[test]
fn out_of_range_set_values_name_the_option() {
    let d = tmp();
    for (args, fragments) in [
        (
            &["--set", "integrator.maxdepth=-3"][..],
            &[
                "--set integrator.maxdepth=-3:",
                "\"maxdepth\" must be in 0..=10000",
            ][..],
        ),
        (
            &["--set", "maxdepth=-3"],
            &["--set maxdepth=-3:", "maxdepth"],
        ),
        (
            &["--set", "integrator.lightsamplestrategy=nearest"],
            &[
                "--set integrator.lightsamplestrategy=nearest:",
                "\"nearest\"",
            ],
        ),
        (
            &["--set", "sampler.pixelsamples=0"],
            &["--set sampler.pixelsamples=0:", "at least 1"],
        ),
        // With another sampler the --set count is not replaced by the scene's.
        (
            &["--sampler", "halton", "--set", "pixelsamples=0"],
            &["--set pixelsamples=0:", "halton", "at least 1"],
        ),
        (
            &["--light-samples", "100000"],
            &["--light-samples 100000:", "1..=65536"],
        ),
    ] {
        let o = nyquist(
            d.path(),
            &world(
                r#"AttributeBegin
AreaLightSource "diffuse" "rgb L" [1 1 1]
Shape "sphere"
AttributeEnd"#,
            )
            .replace(r#"Integrator "directlighting""#, r#"Integrator "path""#),
            args,
        );
        assert_fails(&o, fragments);
        assert!(!o.stderr.contains("scene.pbrt"), "{args:?}: {}", o.stderr);
    }
}

#[test]
fn bad_sampler_string_value() {
    let d = tmp();
    let o = nyquist(
        d.path(),
        &world(r#"Shape "sphere""#),
        &["--sampler", "hammersley", "--set", "decorrelate=sideways"],
    );
    assert_fails(&o, &["sideways"]);
}

#[test]
fn output_folder_missing() {
    let d = tmp();
    let scene_path = d.path().join("scene.pbrt");
    std::fs::write(&scene_path, world(r#"Shape "sphere""#)).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_nyquist"))
        .args(["render", "--quiet", "-o"])
        .arg(d.path().join("no/such/dir/out.exr"))
        .arg(&scene_path)
        .output()
        .unwrap();
    assert_ne!(out.status.code(), Some(0));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("does not exist"), "{err}");
    assert!(!d.path().join("no").exists());
}

#[test]
fn output_format_unknown() {
    let d = tmp();
    let scene_path = d.path().join("scene.pbrt");
    std::fs::write(&scene_path, world(r#"Shape "sphere""#)).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_nyquist"))
        .args(["render", "--quiet", "-o"])
        .arg(d.path().join("out.jpg"))
        .arg(&scene_path)
        .output()
        .unwrap();
    assert_ne!(out.status.code(), Some(0));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains(".exr or .png"), "{err}");
    assert!(!d.path().join("out.jpg").exists());
}

#[test]
fn non_utf8_bytes_in_the_scene() {
    let d = tmp();
    // Bytes that are not UTF-8 inside a string (in a comment they are harmless and skipped).
    let mut bytes = world(r#"Shape "sphere""#).into_bytes();
    bytes.splice(0..0, b"Camera \"persp\xff\xfective\"\n".iter().copied());
    let scene_path = d.path().join("scene.pbrt");
    std::fs::write(&scene_path, bytes).unwrap();
    let o = run_on(d.path(), &scene_path, &[]);
    assert_fails(&o, &["scene.pbrt:1:"]);
}

#[test]
fn nan_in_a_number() {
    let d = tmp();
    let o = nyquist(
        d.path(),
        &world(r#"Shape "sphere" "float radius" [nan]"#),
        &[],
    );
    assert_fails(&o, &["scene.pbrt:8:"]);
}

#[test]
fn infinite_number() {
    let d = tmp();
    let o = nyquist(
        d.path(),
        &world(r#"Shape "sphere" "float radius" [1e999]"#),
        &[],
    );
    assert_fails(&o, &["scene.pbrt:8:"]);
}

#[test]
fn unterminated_string() {
    let d = tmp();
    let o = nyquist(d.path(), &world(r#"Shape "sphere"#), &[]);
    assert_fails(&o, &["scene.pbrt:8:"]);
}

#[test]
fn missing_include() {
    let d = tmp();
    let o = nyquist(d.path(), &world(r#"Include "geometry/none.pbrt""#), &[]);
    assert_fails(&o, &["scene.pbrt:8:", "none.pbrt"]);
}

#[test]
fn cyclic_include() {
    let d = tmp();
    std::fs::write(d.path().join("a.pbrt"), "Include \"b.pbrt\"\n").unwrap();
    std::fs::write(d.path().join("b.pbrt"), "Include \"a.pbrt\"\n").unwrap();
    let o = nyquist(d.path(), &world(r#"Include "a.pbrt""#), &[]);
    assert_fails(&o, &["b.pbrt:1:9", "a.pbrt", "included from"]);
}

#[test]
fn shape_before_world_begin() {
    let d = tmp();
    let scene = format!("Shape \"sphere\"\n{}", world(""));
    let o = nyquist(d.path(), &scene, &[]);
    assert_fails(&o, &["scene.pbrt:1:1"]);
}

#[test]
fn unbalanced_attribute_end() {
    let d = tmp();
    let o = nyquist(d.path(), &world("AttributeEnd"), &[]);
    assert_fails(&o, &["scene.pbrt:8:1"]);
}

#[test]
fn huge_single_token() {
    let d = tmp();
    let token = "x".repeat(10 << 20);
    let o = nyquist(d.path(), &world(&format!("Shape \"{token}\"")), &[]);
    assert_fails(&o, &["scene.pbrt:8:"]);
}

#[test]
fn light_samples_zero() {
    let d = tmp();
    let o = nyquist(
        d.path(),
        &world(r#"Shape "sphere""#),
        &["--light-samples", "0"],
    );
    assert_fails(&o, &["light-samples"]);
}

#[test]
fn object_instance_of_unknown_object() {
    let d = tmp();
    let o = nyquist(d.path(), &world(r#"ObjectInstance "ghost""#), &[]);
    assert_fails(&o, &["scene.pbrt:8:", "ghost"]);
}

#[test]
fn named_material_unknown() {
    let d = tmp();
    let o = nyquist(
        d.path(),
        &world("NamedMaterial \"nothing\"\nShape \"sphere\""),
        &[],
    );
    assert_fails(&o, &["scene.pbrt:8:", "nothing"]);
}

#[test]
fn empty_scene_file() {
    let d = tmp();
    let o = nyquist(d.path(), "", &[]);
    assert_fails(&o, &["scene.pbrt:1:1"]);
}

#[test]
fn pixel_count_limit_is_named_and_can_be_raised() {
    let d = tmp();
    let scene = world(r#"Shape "sphere""#);
    let o = nyquist(d.path(), &scene, &["--max-pixels", "100"]);
    assert_fails(&o, &["limit of 100 pixels", "--max-pixels"]);
    let o = nyquist(d.path(), &scene, &["--max-pixels", "192"]);
    assert_eq!(
        o.code, 0,
        "16x12 = 192 pixels is within a limit of 192: {}",
        o.stderr
    );
}

#[test]
fn switching_sampler_keeps_the_scene_sample_count() {
    let d = tmp();
    let scene_path = d.path().join("scene.pbrt");
    let scene = world(r#"Shape "sphere""#).replace(
        r#""integer pixelsamples" [1]"#,
        r#""integer pixelsamples" [8]"#,
    );
    std::fs::write(&scene_path, scene).unwrap();
    for (extra, spp) in [(&[][..], "8 spp"), (&["--spp", "2"][..], "2 spp")] {
        let out = Command::new(env!("CARGO_BIN_EXE_nyquist"))
            .args(["render", "--sampler", "halton", "-o"])
            .arg(d.path().join("out.exr"))
            .arg(&scene_path)
            .args(extra)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(out.status.success(), "{err}");
        assert!(err.contains(&format!("{spp}, sampler halton")), "{err}");
    }
}

/// A pbrt-v4 scene that renders in a blink; `{WORLD}` is replaced by each case.
const TEMPLATE_V4: &str = r#"LookAt 0 1 -4  0 0 0  0 1 0
Camera "perspective" "float fov" [40]
Film "rgb" "integer xresolution" [16] "integer yresolution" [12]
Sampler "zsobol" "integer pixelsamples" [1]
WorldBegin
LightSource "point" "point3 from" [0 4 -2] "blackbody I" [ 3000 ] "float scale" [10]
{WORLD}
"#;

#[test]
fn pbrt_v4_scene_renders() {
    let d = tmp();
    let scene = TEMPLATE_V4.replace(
        "{WORLD}",
        r#"Material "coateddiffuse" "rgb reflectance" [0.5 0.2 0.2] "float roughness" [0.1]
           Shape "sphere""#,
    );
    let o = nyquist(d.path(), &scene, &[]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    assert!(o.output.exists());
}

#[test]
fn pbrt_v4_unknown_named_spectrum_is_located() {
    let d = tmp();
    let scene = TEMPLATE_V4.replace(
        "{WORLD}",
        r#"Material "conductor" "spectrum eta" "metal-Au-etta" "spectrum k" "metal-Au-k"
           Shape "sphere""#,
    );
    let o = nyquist(d.path(), &scene, &[]);
    assert_fails(
        &o,
        &[
            "scene.pbrt:7:",
            "unknown named spectrum",
            "did you mean \"metal-Au-eta\"",
        ],
    );
}

#[test]
fn pbrt_v4_conductor_with_both_reflectance_and_eta() {
    let d = tmp();
    let scene = TEMPLATE_V4.replace(
        "{WORLD}",
        r#"Material "conductor" "rgb reflectance" [0.9 0.8 0.5] "spectrum eta" "metal-Cu-eta"
           Shape "sphere""#,
    );
    let o = nyquist(d.path(), &scene, &[]);
    assert_fails(&o, &["scene.pbrt:7:", "either \"reflectance\""]);
}

#[test]
fn pbrt_version_out_of_range_on_the_command_line() {
    let d = tmp();
    let o = nyquist(
        d.path(),
        &world(r#"Shape "sphere""#),
        &["--pbrt-version", "5"],
    );
    assert_fails(&o, &["--pbrt-version"]);
}

/// Every case of the reader's corpus (`crates/pbrt/tests/bad`), rendered
/// through the command line: one `error:`, the `--> file:line:col` its
/// header states, and the line with a caret.
#[test]
fn every_reader_corpus_case_is_a_diagnostic_with_a_caret() {
    let bad = Path::new(env!("CARGO_MANIFEST_DIR")).join("../pbrt/tests/bad");
    let mut cases: Vec<PathBuf> = std::fs::read_dir(&bad)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "pbrt"))
        .collect();
    cases.sort();
    assert!(cases.len() >= 70, "{} cases", cases.len());
    let d = tmp();
    let mut failures = Vec::new();
    for case in &cases {
        let name = case.file_name().unwrap().to_string_lossy().into_owned();
        // "# expect: [FILE:]LINE:COL FRAGMENT"
        let text = std::fs::read(case).unwrap();
        let header =
            String::from_utf8_lossy(text.split(|&b| b == b'\n').next().unwrap()).into_owned();
        let loc = header
            .strip_prefix("# expect: ")
            .unwrap()
            .split(' ')
            .next()
            .unwrap()
            .to_string();
        let (file, line_col) = match loc.matches(':').count() {
            1 => (name.clone(), loc.clone()),
            _ => {
                let (f, lc) = loc.split_once(':').unwrap();
                (
                    Path::new(f)
                        .file_name()
                        .unwrap()
                        .to_string_lossy()
                        .into_owned(),
                    lc.to_string(),
                )
            }
        };
        let o = run_on(d.path(), case, &[]);
        let want = format!("{file}:{line_col}");
        let arrow = o
            .stderr
            .lines()
            .any(|l| l.starts_with("  --> ") && l.ends_with(&want));
        if o.code == 0 || !arrow {
            failures.push(format!(
                "{name}: expected an error at {want}:\n{}",
                o.stderr
            ));
        } else if let Err(e) = check_error_form(&o.stderr) {
            failures.push(format!("{name}: {e}"));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}
