//! Robustness without a fuzzer: thousands of seeded random mutations of the
//! shared scenes' text must parse or fail with a located error, never panic.

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::PathBuf;

use nyquist_pbrt::{ParseOptions, parse_bytes};
use nyquist_scene::shared_folder as shared;

/// xorshift64* (Vigna), a small deterministic generator for the test.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

const SNIPPETS: &[&[u8]] = &[
    b"[",
    b"]",
    b"\"",
    b"\\",
    b"#",
    b"\n",
    b" ",
    b"AttributeBegin\n",
    b"AttributeEnd\n",
    b"TransformEnd ",
    b"WorldBegin\n",
    b"WorldEnd\n",
    b"ObjectBegin \"a\"\n",
    b"ObjectEnd\n",
    b"ObjectInstance \"a\"\n",
    b"NamedMaterial \"m\"\n",
    b"MakeNamedMaterial \"m\" \"string type\" \"matte\"\n",
    b"Include \"x.pbrt\"\n",
    b"CoordSysTransform \"camera\"\n",
    b"ActiveTransform EndTime\n",
    b"Scale 0 1 1\n",
    b"Transform [1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1]\n",
    b"nan",
    b"-inf",
    b"1e999",
    b"-.",
    b"1.2.3",
    b"\xff",
    b"\xc3",
    b"\x00",
    b"\"float radius\" ",
    b"\"bool x\" \"true\" ",
    b"\"texture Kd\" \"t\" ",
    b"\"point P\" [1 2] ",
    b"Texture \"t\" \"color\" \"checkerboard\"\n",
];

fn mutate(rng: &mut Rng, base: &[u8]) -> Vec<u8> {
    let mut v = base.to_vec();
    for _ in 0..1 + rng.below(4) {
        let n = v.len();
        match rng.below(6) {
            0 if n > 0 => {
                let i = rng.below(n);
                v[i] = rng.next() as u8;
            }
            1 if n > 0 => {
                let i = rng.below(n);
                let len = rng.below(64).min(n - i);
                v.drain(i..i + len);
            }
            2 if n > 0 => {
                let i = rng.below(n);
                let len = rng.below(200).min(n - i);
                let chunk = v[i..i + len].to_vec();
                let at = rng.below(v.len() + 1);
                v.splice(at..at, chunk);
            }
            3 => {
                let s = SNIPPETS[rng.below(SNIPPETS.len())];
                let at = rng.below(n + 1);
                v.splice(at..at, s.iter().copied());
            }
            4 if n > 0 => {
                v.truncate(rng.below(n));
            }
            _ => {
                // Swap two lines' worth of bytes.
                if n > 2 {
                    let a = rng.below(n);
                    let b = rng.below(n);
                    v.swap(a, b);
                }
            }
        }
    }
    v
}

fn bases() -> Vec<(String, Vec<u8>)> {
    let scenes = shared().join("scenes");
    let mut out = Vec::new();
    for rel in [
        "checkerboard/pbrt-v1/checkerboard.pbrt",
        "checkerboard/pbrt-v1/simple.pbrt",
        "spheres/pbrt-v1/spheres-over-plane.pbrt",
        "spheres/pbrt-v2/spheres-differentials-texfilt.pbrt",
        "spheres/pbrt-v3/spheres-differentials-texfilt.pbrt",
        "buddha/pbrt-v1/buddha.pbrt",
        "buddha/pbrt-v1/arealight-sampling.pbrt",
        "buddha/pbrt-v3/buddha.pbrt",
        "killeroo/pbrt-v1/killeroo-simple.pbrt",
        "killeroo/pbrt-v3/killeroo-simple.pbrt",
        "pbrt-v4/cornell-box/nyq-test.pbrt",
        "pbrt-v4/killeroos/nyq-test.pbrt",
        "pbrt-v4/veach-mis/nyq-test.pbrt",
    ] {
        let text = std::fs::read(scenes.join(rel)).expect("shared scene");
        out.push((rel.to_string(), text));
    }
    // A slice of a big geometry file, wrapped in a world block.
    let geo = std::fs::read(scenes.join("killeroo/pbrt-v1/geometry/killeroo.pbrt")).unwrap();
    let mut g = b"WorldBegin\n".to_vec();
    g.extend_from_slice(&geo[..geo.len().min(20_000)]);
    g.extend_from_slice(b" ]\nWorldEnd\n");
    out.push(("killeroo geometry slice".into(), g));
    out
}

#[test]
fn random_mutations_never_panic_and_errors_are_located() {
    let bases = bases();
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    let opts = ParseOptions::default();
    let dirs = ["pbrt-v1", "pbrt-v2", "pbrt-v3", "pbrt-v4", "plain"];
    let (mut ok, mut err) = (0u32, 0u32);
    for iter in 0..10_000 {
        let (name, base) = &bases[iter % bases.len()];
        let text = mutate(&mut rng, base);
        // A folder that does not exist: Includes fail fast with an error.
        let path = PathBuf::from(format!(
            "/nonexistent-nyquist-fuzz/{}/case{iter}.pbrt",
            dirs[iter % dirs.len()]
        ));
        let result = catch_unwind(AssertUnwindSafe(|| parse_bytes(&text, &path, &opts)));
        let Ok(result) = result else {
            panic!(
                "panic on mutation {iter} of {name}; input:\n{}",
                String::from_utf8_lossy(&text)
            );
        };
        match result {
            Ok(_) => ok += 1,
            Err(e) => {
                err += 1;
                let loc = e
                    .loc
                    .as_ref()
                    .unwrap_or_else(|| panic!("unlocated error on mutation {iter}: {e}"));
                let lines = text.iter().filter(|&&b| b == b'\n').count() as u32 + 1;
                assert!(loc.line >= 1 && loc.line <= lines, "mutation {iter}: {e}");
                assert!(loc.column >= 1, "mutation {iter}: {e}");
                assert!(e.to_string().contains(&loc.to_string()));
            }
        }
    }
    // The corpus exercises both outcomes.
    assert!(ok > 250 && err > 2500, "ok {ok}, err {err}");
}
