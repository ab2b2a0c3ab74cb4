//! The malformed-input corpus: every `tests/bad/*.pbrt` must fail with the
//! location and message fragment written in its first line,
//! `# expect: [FILE:]LINE:COL FRAGMENT` (FILE relative to `tests/bad`,
//! default the case itself). Generated cases (huge tokens, deep nesting,
//! size limits) follow.

use std::path::{Path, PathBuf};

use nyquist_pbrt::{ErrorKind, ParseOptions, PbrtError, parse_bytes, parse_file};

fn bad_dir() -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/bad"))
}

struct Expect {
    file: PathBuf,
    line: u32,
    col: u32,
    fragment: String,
}

fn expectation(case: &Path) -> Expect {
    let bytes = std::fs::read(case).unwrap();
    let first = bytes.split(|&b| b == b'\n').next().unwrap();
    let first = std::str::from_utf8(first).expect("header is UTF-8");
    let rest = first
        .strip_prefix("# expect: ")
        .unwrap_or_else(|| panic!("{} has no '# expect:' header", case.display()));
    let (loc, fragment) = rest.split_once(' ').unwrap();
    let parts: Vec<&str> = loc.split(':').collect();
    let (file, line, col) = match parts.as_slice() {
        [l, c] => (case.to_path_buf(), l, c),
        [f, l, c] => (bad_dir().join(f), l, c),
        _ => panic!("bad header in {}", case.display()),
    };
    Expect {
        file,
        line: line.parse().unwrap(),
        col: col.parse().unwrap(),
        fragment: fragment.to_string(),
    }
}

fn same_file(a: &Path, b: &Path) -> bool {
    match (std::fs::canonicalize(a), std::fs::canonicalize(b)) {
        (Ok(x), Ok(y)) => x == y,
        _ => a == b,
    }
}

fn check(case: &str, err: &PbrtError, want: &Expect) -> Result<(), String> {
    let loc = err
        .loc
        .as_ref()
        .ok_or_else(|| format!("{case}: error has no location:\n{err}"))?;
    if !same_file(&loc.file, &want.file) {
        return Err(format!(
            "{case}: error in {} , expected {}:\n{err}",
            loc.file.display(),
            want.file.display()
        ));
    }
    if (loc.line, loc.column) != (want.line, want.col) {
        return Err(format!(
            "{case}: error at {}:{}, expected {}:{}:\n{err}",
            loc.line, loc.column, want.line, want.col
        ));
    }
    if !err.message.contains(&want.fragment) {
        return Err(format!(
            "{case}: message lacks \"{}\":\n{err}",
            want.fragment
        ));
    }
    // The rendered diagnostic names file:line:column and shows a caret.
    let rendered = err.to_string();
    let head = format!("{}:{}:{}", loc.file.display(), loc.line, loc.column);
    if !rendered.contains(&head) || !rendered.contains('^') {
        return Err(format!(
            "{case}: rendered diagnostic is incomplete:\n{rendered}"
        ));
    }
    Ok(())
}

#[test]
fn every_bad_file_fails_at_its_stated_location() {
    // Cases for one pbrt version live in a folder named for it, which the
    // reader's version rule then applies.
    let mut cases: Vec<PathBuf> = ["", "pbrt-v3", "pbrt-v4"]
        .iter()
        .flat_map(|sub| std::fs::read_dir(bad_dir().join(sub)).unwrap())
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "pbrt"))
        .collect();
    cases.sort();
    assert!(cases.len() >= 85, "only {} cases", cases.len());
    let mut failures = Vec::new();
    for case in &cases {
        let name = case.file_name().unwrap().to_string_lossy().to_string();
        let want = expectation(case);
        match parse_file(case, &ParseOptions::default()) {
            Ok(_) => failures.push(format!("{name}: parsed without error")),
            Err(e) => {
                if let Err(f) = check(&name, &e, &want) {
                    failures.push(f);
                }
            }
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {} cases failed:\n\n{}",
        failures.len(),
        cases.len(),
        failures.join("\n\n")
    );
}

#[test]
fn errors_in_included_files_carry_the_include_chain() {
    let e = parse_file(
        bad_dir().join("include-error-inside.pbrt"),
        &ParseOptions::default(),
    )
    .unwrap_err();
    assert_eq!(e.include_chain.len(), 1);
    assert_eq!((e.include_chain[0].line, e.include_chain[0].column), (4, 1));
    assert!(e.to_string().contains("included from"));
    assert!(e.to_string().contains("include-error-inside.pbrt:4:1"));

    let e = parse_file(
        bad_dir().join("include-cycle.pbrt"),
        &ParseOptions::default(),
    )
    .unwrap_err();
    assert_eq!(e.kind, ErrorKind::Semantic);
    assert!(
        e.message.contains("include-cycle.pbrt -> "),
        "{}",
        e.message
    );
    assert!(e.message.contains("cycle-b.pbrt"), "{}", e.message);
}

#[test]
fn a_missing_main_file_is_an_io_error() {
    let e = parse_file(
        bad_dir().join("no-such-scene.pbrt"),
        &ParseOptions::default(),
    )
    .unwrap_err();
    assert_eq!(e.kind, ErrorKind::Io);
    assert!(e.loc.is_none());
    assert!(e.to_string().contains("cannot read the scene file"), "{e}");
    assert!(e.to_string().contains("no-such-scene.pbrt"), "{e}");
}

/// A 10 MB single token, generated here rather than committed.
#[test]
fn a_ten_megabyte_token_hits_the_token_limit() {
    let big = "a".repeat(10 << 20);
    for (text, col) in [
        (format!("WorldBegin\nShape \"{big}\"\n"), 7),
        (
            format!(
                "WorldBegin\nShape \"sphere\" \"float radius\" [1{}]\n",
                "0".repeat(10 << 20)
            ),
            32,
        ),
        (format!("WorldBegin\n{big}\n"), 1),
    ] {
        let e = parse_bytes(text.as_bytes(), "huge.pbrt", &ParseOptions::default()).unwrap_err();
        assert_eq!(e.kind, ErrorKind::Limit, "{e}");
        assert_eq!(e.line_col(), Some((2, col)), "{e}");
        assert!(e.message.contains("limit of 1048576 bytes"), "{e}");
        assert!(e.message.contains("max_token_bytes"), "{e}");
        // The snippet of a 10 MB line is cut to a window.
        assert!(e.to_string().len() < 2000);
    }
    // Raising the limit reads the same text.
    let text = format!(
        "WorldBegin\nShape \"sphere\" \"string name\" \"{}\"\nWorldEnd\n",
        "b".repeat(2 << 20)
    );
    let opts = ParseOptions {
        max_token_bytes: 4 << 20,
        ..Default::default()
    };
    let parsed = parse_bytes(text.as_bytes(), "big.pbrt", &opts).unwrap();
    let shapes = &parsed.scene.shapes;
    assert_eq!(shapes.len(), 1);
    assert_eq!(shapes[0].desc.kind, "sphere");
    let name = shapes[0].desc.params.string("name", "").unwrap();
    assert_eq!(name.len(), 2 << 20);
    assert!(name.bytes().all(|b| b == b'b'));
}

#[test]
fn deep_nesting_is_refused_at_the_limit() {
    let depth = 10_001;
    let mut text = String::from("WorldBegin\n");
    text.push_str(&"AttributeBegin\n".repeat(depth));
    text.push_str(&"AttributeEnd\n".repeat(depth));
    text.push_str("WorldEnd\n");
    let e = parse_bytes(text.as_bytes(), "deep.pbrt", &ParseOptions::default()).unwrap_err();
    assert_eq!(e.kind, ErrorKind::Limit);
    assert_eq!(e.line_col(), Some((10_002, 1)), "{e}");
    assert!(e.message.contains("nested more than 10000 deep"), "{e}");
    // 10000 levels are fine, and cheap (attributes are shared, not copied).
    let ok = text
        .replacen("AttributeBegin\n", "", 1)
        .replacen("AttributeEnd\n", "", 1);
    let parsed = parse_bytes(ok.as_bytes(), "deep.pbrt", &ParseOptions::default()).unwrap();
    assert!(parsed.warnings.is_empty(), "{:?}", parsed.warnings);
}

#[test]
fn include_depth_and_file_size_limits() {
    let dir = std::env::temp_dir().join(format!("nyquist-pbrt-limits-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // A chain of 70 distinct includes exceeds the depth limit of 64.
    for i in 0..70 {
        std::fs::write(
            dir.join(format!("f{i}.pbrt")),
            format!("Include \"f{}.pbrt\"\n", i + 1),
        )
        .unwrap();
    }
    std::fs::write(dir.join("f70.pbrt"), "Translate 1 0 0\n").unwrap();
    let main = dir.join("main.pbrt");
    std::fs::write(&main, "WorldBegin\nInclude \"f0.pbrt\"\nWorldEnd\n").unwrap();
    let e = parse_file(&main, &ParseOptions::default()).unwrap_err();
    assert_eq!(e.kind, ErrorKind::Limit, "{e}");
    assert!(e.message.contains("max_include_depth"), "{e}");
    assert_eq!(e.include_chain.len(), 64);
    let opts = ParseOptions {
        max_include_depth: 100,
        ..Default::default()
    };
    assert_eq!(parse_file(&main, &opts).unwrap().files.len(), 72);
    // File size.
    let small = ParseOptions {
        max_file_bytes: 10,
        ..Default::default()
    };
    let e = parse_file(&main, &small).unwrap_err();
    assert_eq!(e.kind, ErrorKind::Limit);
    assert!(e.message.contains("limit of 10 bytes"), "{e}");
    std::fs::remove_dir_all(&dir).ok();
}
