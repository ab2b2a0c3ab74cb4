//! The `nyquist` command line: render pbrt scenes, look at and measure sample
//! patterns, run sampling studies.

#![forbid(unsafe_code)]

mod cmd_bench;
mod cmd_compare;
mod cmd_lab;
mod cmd_list;
mod cmd_render;
mod cmd_study;
mod output;
mod overrides;
mod sampler_spec;

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{CommandFactory, Parser, Subcommand};

/// nyquist: a physically based renderer and laboratory for image sampling and reconstruction.
#[derive(Parser, Debug)]
#[command(name = "nyquist", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

/// The subcommands.
#[derive(Subcommand, Debug)]
enum Command {
    /// Render a pbrt scene file to EXR or PNG.
    Render(RenderArgs),
    /// Write (and plot) the samples of a sampler: exact values of every dimension.
    Points(cmd_lab::PointsArgs),
    /// Discrepancies, minimum distance, net check and correlation of samplers' points.
    Discrepancy(cmd_lab::DiscrepancyArgs),
    /// Power spectrum (periodogram) of samplers' points: 2D heat map and radial average.
    Spectrum(cmd_lab::SpectrumArgs),
    /// Integration-error convergence (RMSE vs N, fitted log-log slopes) on test integrands.
    Convergence(cmd_lab::ConvergenceArgs),
    /// Run a study file (e.g. studies/seed.toml) and write its HTML report.
    Study(cmd_study::StudyArgs),
    /// Convert an image between EXR and PNG (linear ↔ sRGB), with an exposure scale.
    Convert(ConvertArgs),
    /// Compare an image with a reference: RMSE, relative MSE, mirrored check, error map.
    Compare(cmd_compare::CompareArgs),
    /// Benchmark scenes: read, setup, BVH and render times, rays/s by kind, peak memory,
    /// thread scaling; `--compare PROGRAM` times a pbrt binary on the same files.
    Bench(cmd_bench::BenchArgs),
    /// List samplers, filters, integrators, shapes, materials, textures, lights, cameras and
    /// film; `list CATEGORY` with parameters and defaults, `list CATEGORY NAME` for one.
    List(cmd_list::ListArgs),
    /// Print a shell completion script: `nyquist completions bash > ~/.local/share/bash-completion/completions/nyquist`.
    Completions(CompletionsArgs),
    /// Print the manual page (roff): `nyquist man | man -l -`; `nyquist man render` for one command.
    Man(ManArgs),
}

/// Arguments of `nyquist completions`.
#[derive(clap::Args, Debug)]
struct CompletionsArgs {
    /// The shell.
    shell: clap_complete::Shell,
}

/// Arguments of `nyquist man`.
#[derive(clap::Args, Debug)]
struct ManArgs {
    /// A subcommand (e.g. `render`): its own page, `nyquist-render(1)`.
    command: Option<String>,
}

/// Writes the completion script for `a.shell` to standard output.
fn completions(a: CompletionsArgs) -> Result<(), String> {
    let mut out = Vec::new();
    clap_complete::generate(a.shell, &mut Cli::command(), "nyquist", &mut out);
    print_stdout(&String::from_utf8_lossy(&out));
    Ok(())
}

/// Writes the manual page of nyquist (or of one subcommand) to standard output.
fn man(a: ManArgs) -> Result<(), String> {
    let cli = Cli::command();
    let page = match &a.command {
        None => cli,
        Some(name) => {
            let names: Vec<String> = cli
                .get_subcommands()
                .map(|c| c.get_name().to_string())
                .collect();
            let sub = cli.find_subcommand(name).cloned().ok_or_else(|| {
                format!(
                    "no command \"{name}\"{} (commands: {})",
                    nyquist_sampling::suggest::did_you_mean(name, names.iter().map(|s| s.as_str())),
                    names.join(", ")
                )
            })?;
            // clap names are &'static; the process prints one page and ends.
            let full: &'static str = Box::leak(format!("nyquist-{name}").into_boxed_str());
            sub.name(full)
                .bin_name(full)
                .version(env!("CARGO_PKG_VERSION"))
        }
    };
    let mut out = Vec::new();
    clap_mangen::Man::new(page)
        .render(&mut out)
        .map_err(|e| e.to_string())?;
    print_stdout(&String::from_utf8_lossy(&out));
    Ok(())
}

/// Arguments of `nyquist render`.
#[derive(clap::Args, Debug)]
struct RenderArgs {
    /// The scene file (pbrt-v1, v2, v3 or v4 syntax).
    scene: PathBuf,
    /// Output image (.exr linear float, .png sRGB); default: the scene's Film filename.
    #[arg(short, long)]
    output: Option<PathBuf>,
    /// Sampler to use instead of the scene's (see `nyquist list`).
    #[arg(long)]
    sampler: Option<String>,
    /// Samples per pixel.
    #[arg(long)]
    spp: Option<u32>,
    /// Reconstruction filter instead of the scene's.
    #[arg(long)]
    filter: Option<String>,
    /// Integrator instead of the scene's.
    #[arg(long)]
    integrator: Option<String>,
    /// Seed for every randomisation (default 0).
    #[arg(long)]
    seed: Option<u64>,
    /// Worker threads (default: all cores). The image does not depend on it.
    #[arg(long)]
    threads: Option<usize>,
    /// Film resolution WxH instead of the scene's.
    #[arg(long, value_parser = parse_resolution)]
    resolution: Option<[u32; 2]>,
    /// Crop window x0,x1,y0,y1 in [0,1] (pbrt's cropwindow).
    #[arg(long, value_parser = parse_crop)]
    crop: Option<[f32; 4]>,
    /// Area-light sample count for every area light, instead of each light's nsamples.
    #[arg(long)]
    light_samples: Option<u32>,
    /// Sampler, filter or integrator parameter: [sampler.|filter.|integrator.]key=value (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
    /// pbrt version of the scene's syntax (1, 2, 3 or 4); default: detected (see README).
    #[arg(long, value_parser = clap::value_parser!(u8).range(1..=4))]
    pbrt_version: Option<u8>,
    /// Largest film resolution accepted along either axis (refused before allocating).
    #[arg(long, default_value_t = 16384)]
    max_pixels_per_axis: u32,
    /// Largest film pixel count accepted (refused before allocating).
    #[arg(long, default_value_t = 1 << 28)]
    max_pixels: u64,
    /// Trace one sample at a time even where the lane path tracer applies
    /// (the same image; for timing the two against each other).
    #[arg(long)]
    no_lanes: bool,
    /// Keep the baseline x86-64 code even where the CPU has AVX2 (the same
    /// image; for timing the two against each other).
    #[arg(long)]
    no_avx2: bool,
    /// No progress bar and no summary.
    #[arg(short, long)]
    quiet: bool,
}

/// Arguments of `nyquist convert`.
#[derive(clap::Args, Debug)]
struct ConvertArgs {
    /// Input image (.exr linear, .png sRGB).
    input: PathBuf,
    /// Output image (.exr or .png).
    output: PathBuf,
    /// Multiply linear values by 2^stops before writing.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    exposure: f32,
}

fn convert(a: ConvertArgs) -> Result<(), String> {
    use nyquist_render::image_io::srgb_to_linear;
    output::check_output(&a.output, &["exr", "png"])?;
    let mut img = nyquist_render::read_image(&a.input).map_err(|e| e.to_string())?;
    let is_png = |p: &std::path::Path| p.extension().is_some_and(|e| e.eq_ignore_ascii_case("png"));
    let scale = a.exposure.exp2();
    for p in &mut img.pixels {
        for c in p.iter_mut().take(3) {
            let linear = if is_png(&a.input) {
                srgb_to_linear(*c)
            } else {
                *c
            };
            *c = linear * scale;
        }
    }
    nyquist_render::write_image(&img, &a.output).map_err(|e| e.to_string())
}

fn parse_resolution(s: &str) -> Result<[u32; 2], String> {
    let (w, h) = s
        .split_once(['x', 'X'])
        .ok_or("expected WxH, e.g. 640x480")?;
    let w: u32 = w.trim().parse().map_err(|_| format!("bad width {w:?}"))?;
    let h: u32 = h.trim().parse().map_err(|_| format!("bad height {h:?}"))?;
    if w == 0 || h == 0 {
        return Err("width and height must be at least 1".into());
    }
    Ok([w, h])
}

pub(crate) fn parse_crop(s: &str) -> Result<[f32; 4], String> {
    let v: Vec<f32> = s
        .split(',')
        .map(|p| {
            p.trim()
                .parse::<f32>()
                .map_err(|_| format!("bad number {p:?}"))
        })
        .collect::<Result<_, _>>()?;
    if v.len() != 4 {
        return Err("expected x0,x1,y0,y1".into());
    }
    if v.iter().any(|c| !(0.0..=1.0).contains(c)) || v[0] >= v[1] || v[2] >= v[3] {
        return Err("crop window must satisfy 0 <= x0 < x1 <= 1 and 0 <= y0 < y1 <= 1".into());
    }
    Ok([v[0], v[1], v[2], v[3]])
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Render(args) => render(args),
        Command::List(args) => cmd_list::run(args).map_err(Failure::from),
        Command::Completions(args) => completions(args).map_err(Failure::from),
        Command::Man(args) => man(args).map_err(Failure::from),
        Command::Bench(args) => cmd_bench::run(args).map_err(Failure::from),
        Command::Compare(args) => cmd_compare::run(args).map_err(Failure::from),
        Command::Convert(args) => convert(args).map_err(Failure::from),
        Command::Study(args) => cmd_study::run(args).map_err(Failure::from),
        Command::Points(args) => cmd_lab::points(args).map_err(Failure::from),
        Command::Discrepancy(args) => cmd_lab::discrepancy(args).map_err(Failure::from),
        Command::Spectrum(args) => cmd_lab::spectrum(args).map_err(Failure::from),
        Command::Convergence(args) => cmd_lab::convergence(args).map_err(Failure::from),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure::Message(message)) => {
            eprintln!("error: {message}");
            ExitCode::FAILURE
        }
        Err(Failure::Diagnostic(text)) => {
            eprintln!("{text}");
            ExitCode::FAILURE
        }
    }
}

/// Why a subcommand failed.
#[derive(Debug)]
pub enum Failure {
    /// A message, printed after `error: `.
    Message(String),
    /// A complete diagnostic of a scene-file error (`error: …`, the
    /// `--> file:line:column` arrow, the line and a caret), printed as it is.
    Diagnostic(String),
}

impl From<String> for Failure {
    fn from(message: String) -> Self {
        Failure::Message(message)
    }
}

impl From<&str> for Failure {
    fn from(message: &str) -> Self {
        Failure::Message(message.to_string())
    }
}

fn render(args: RenderArgs) -> Result<(), Failure> {
    cmd_render::run(args)
}

/// Prints to stdout, ending quietly if the reader went away (e.g. `| head`).
fn print_stdout(text: &str) {
    use std::io::Write as _;
    let mut out = std::io::stdout().lock();
    let _ = out.write_all(text.as_bytes()).and_then(|()| out.flush());
}
