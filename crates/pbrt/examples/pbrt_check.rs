//! Parses scene files and prints a summary, the warnings and the time taken:
//! `cargo run --release -p nyquist-pbrt --example pbrt_check -- FILE.pbrt...`

use std::time::Instant;

fn main() {
    let mut failed = false;
    for path in std::env::args().skip(1) {
        let t = Instant::now();
        match nyquist_pbrt::parse_file(&path, &Default::default()) {
            Ok(p) => {
                let s = &p.scene;
                println!(
                    "{path}: {} in {:.1} ms; {} shapes, {} materials, {} textures, {} lights, \
                     {} files; sampler {}, filter {}, integrator {}",
                    p.version_note(),
                    t.elapsed().as_secs_f64() * 1e3,
                    s.shapes.len(),
                    s.materials.len(),
                    s.textures.len(),
                    s.lights.len(),
                    p.files.len(),
                    s.sampler.kind,
                    s.filter.kind,
                    s.integrator.kind
                );
                for w in &p.warnings {
                    println!("  {w}");
                }
            }
            Err(e) => {
                failed = true;
                println!("{e}");
            }
        }
    }
    if failed {
        std::process::exit(1);
    }
}
