//! Runs a study with the real renderer until `nyquist study` is wired:
//!
//! `cargo run --release -p nyquist-study --example study -- studies/seed.toml --quick`
//!
//! Options: `--quick`, `-o DIR` (output folder), `--synthetic` (the
//! synthetic backend instead of the renderer).

use std::path::PathBuf;

use nyquist_study::{
    NyquistBackend, RenderBackend, StudyOptions, SyntheticBackend, run_study_with,
};

fn main() {
    let mut args = std::env::args().skip(1);
    let mut opts = StudyOptions::default();
    let mut path = None;
    let mut synthetic = false;
    while let Some(a) = args.next() {
        match a.as_str() {
            "--quick" => opts.quick = true,
            "--synthetic" => synthetic = true,
            "-o" => opts.output_dir = args.next().map(PathBuf::from),
            _ => path = Some(PathBuf::from(a)),
        }
    }
    let Some(path) = path else {
        eprintln!("usage: study STUDY.toml [--quick] [--synthetic] [-o DIR]");
        std::process::exit(2);
    };
    let real;
    let synth;
    let backend: &dyn RenderBackend = if synthetic {
        synth = SyntheticBackend::new();
        &synth
    } else {
        real = NyquistBackend::new();
        &real
    };
    let start = std::time::Instant::now();
    match run_study_with(&path, &opts, backend) {
        Ok(o) => {
            print!("{}", o.summary_text());
            println!("({:.1} s)", start.elapsed().as_secs_f64());
        }
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(1);
        }
    }
}
