//! Runs a study with the synthetic backend (no renderer needed), to look at
//! the report's layout:
//!
//! `cargo run -p nyquist-study --example synthetic_study -- studies/seed.toml --quick -o /tmp/seed-synthetic`

use std::path::PathBuf;

use nyquist_study::{StudyOptions, SyntheticBackend, run_study_with};

fn main() {
    let mut args = std::env::args().skip(1);
    let mut opts = StudyOptions::default();
    let mut path = None;
    while let Some(a) = args.next() {
        match a.as_str() {
            "--quick" => opts.quick = true,
            "-o" => opts.output_dir = args.next().map(PathBuf::from),
            _ => path = Some(PathBuf::from(a)),
        }
    }
    let Some(path) = path else {
        eprintln!("usage: synthetic_study STUDY.toml [--quick] [-o DIR]");
        std::process::exit(2);
    };
    match run_study_with(&path, &opts, &SyntheticBackend::new()) {
        Ok(o) => {
            println!(
                "{} rendered, {} cached, {} failed; report: {}",
                o.rendered,
                o.cached,
                o.failures.len(),
                o.index_html.display()
            );
            if let Some(t) = &o.summary.timing {
                println!("{}", t.markdown());
            }
        }
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(1);
        }
    }
}
