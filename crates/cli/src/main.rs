//! The `nyquist` command line: render pbrt scenes, look at and measure sample
//! patterns, run sampling studies.

#![forbid(unsafe_code)]

mod cmd_bench;
mod cmd_compare;
mod cmd_lab;
mod cmd_render;
mod cmd_study;
mod overrides;
mod sampler_spec;

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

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
    /// List every sampler, filter, integrator, shape, material, light and camera with its parameters.
    List,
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
        Command::List => list(),
        Command::Bench(args) => cmd_bench::run(args),
        Command::Compare(args) => cmd_compare::run(args),
        Command::Convert(args) => convert(args),
        Command::Study(args) => cmd_study::run(args),
        Command::Points(args) => cmd_lab::points(args),
        Command::Discrepancy(args) => cmd_lab::discrepancy(args),
        Command::Spectrum(args) => cmd_lab::spectrum(args),
        Command::Convergence(args) => cmd_lab::convergence(args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("error: {message}");
            ExitCode::FAILURE
        }
    }
}

fn render(args: RenderArgs) -> Result<(), String> {
    cmd_render::run(args)
}

fn list() -> Result<(), String> {
    use std::fmt::Write as _;
    let mut out = String::new();
    use nyquist_render::{
        film::film_infos, filter_infos, integrator_infos, light_infos, material_infos,
        texture_infos,
    };
    use nyquist_scene::{camera::camera_infos, shapes::shape_infos};
    writeln!(out, "Samplers (Sampler \"name\" ...; --sampler NAME):").expect("writing to a String");
    for info in nyquist_sampling::sampler_infos() {
        let aliases = if info.aliases.is_empty() {
            String::new()
        } else {
            format!(" (also: {})", info.aliases.join(", "))
        };
        writeln!(out, "  {}{aliases}: {}", info.name, info.doc).expect("writing to a String");
        for p in info.params {
            writeln!(
                out,
                "      \"{} {}\" [{}]  {}",
                p.ty, p.name, p.default, p.doc
            )
            .expect("writing to a String");
        }
    }
    let groups: [(&str, &[nyquist_scene::info::ComponentInfo]); 9] = [
        ("Filters (PixelFilter; --filter NAME)", filter_infos()),
        (
            "Integrators (Integrator / SurfaceIntegrator; --integrator NAME)",
            integrator_infos(),
        ),
        ("Shapes (Shape)", shape_infos()),
        ("Materials (Material)", material_infos()),
        ("Textures (Texture)", texture_infos()),
        ("Lights (LightSource, AreaLightSource)", light_infos()),
        ("Cameras (Camera)", camera_infos()),
        ("Film (Film)", film_infos()),
        (
            "Media (MakeNamedMedium \"name\" \"string type\" ...)",
            nyquist_render::media::medium_infos(),
        ),
    ];
    for (title, infos) in groups {
        writeln!(out, "\n{title}:").expect("writing to a String");
        for info in infos {
            writeln!(out, "  {}: {}", info.name, info.doc).expect("writing to a String");
            for p in info.params {
                writeln!(
                    out,
                    "      \"{} {}\" [{}]  {}",
                    p.ty, p.name, p.default, p.doc
                )
                .expect("writing to a String");
            }
        }
    }
    print_stdout(&out);
    Ok(())
}

/// Prints to stdout, ending quietly if the reader went away (e.g. `| head`).
fn print_stdout(text: &str) {
    use std::io::Write as _;
    let mut out = std::io::stdout().lock();
    let _ = out.write_all(text.as_bytes()).and_then(|()| out.flush());
}
