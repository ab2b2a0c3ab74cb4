//! The sample-pattern lab commands: `points`, `discrepancy`, `spectrum`,
//! `convergence` (thin wrappers over `nyquist-lab`).

use std::path::{Path, PathBuf};

use nyquist_lab::convergence::{
    ConvergenceConfig, Integrand, run_convergence, table_csv, table_markdown,
};
use nyquist_lab::curves::{
    Metric, metric_curves, metric_curves_csv, metric_curves_markdown, metric_plot,
};
use nyquist_lab::metrics::{MetricOptions, mean_report, measure, reports_csv, reports_markdown};
use nyquist_lab::plot::{
    Grid, ScatterPlot, convergence_figure, radial_spectrum_plot, spectrum_figure,
};
use nyquist_lab::points::{
    CollectSpec, Coords, PixelBlock, RequestPattern, collect_points, create_with_spp, parse_dims,
};
use nyquist_lab::source::{PointSource, Randomisation, SamplerSource, source_spectrum};
use nyquist_render::image_io::write_atomically;

use crate::output::check_outputs;
use crate::sampler_spec::{SamplerSpec, parse_spec_list, sampler_params};

/// The formats a plot is written in.
const PLOT: &[&str] = &["svg", "png"];

fn lab<T>(r: nyquist_lab::Result<T>) -> Result<T, String> {
    r.map_err(|e| e.to_string())
}

/// Writes `text` to `path` atomically, or prints it when no path is given.
fn emit(text: &str, path: Option<&Path>) -> Result<(), String> {
    match path {
        Some(p) => {
            write_atomically(p, text.as_bytes()).map_err(|e| e.to_string())?;
            eprintln!("wrote {}", p.display());
            Ok(())
        }
        None => {
            crate::print_stdout(text);
            Ok(())
        }
    }
}

/// Which pixels: one (`--pixel x,y`) or a block (`--pixels WxH[+X+Y]`).
#[derive(clap::Args, Debug)]
pub struct PixelArgs {
    /// One pixel, `x,y` (default 0,0).
    #[arg(long, conflicts_with = "pixels")]
    pub pixel: Option<String>,
    /// A block of pixels, `WxH` or `WxH+X+Y`.
    #[arg(long)]
    pub pixels: Option<String>,
}

impl PixelArgs {
    fn block(&self) -> Result<PixelBlock, String> {
        match (&self.pixel, &self.pixels) {
            (Some(p), _) => lab(p.parse::<PixelBlock>()),
            (None, Some(b)) => lab(b.parse::<PixelBlock>()),
            (None, None) => Ok(PixelBlock::pixel([0, 0])),
        }
    }
}

/// Arguments of `nyquist points`.
#[derive(clap::Args, Debug)]
pub struct PointsArgs {
    /// Sampler name (see `nyquist list`).
    #[arg(long)]
    pub sampler: String,
    /// Sampler parameter key=value (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Samples per pixel (grid samplers: the most square grid). Default: the count
    /// the --set parameters give (pixelsamples, xsamples × ysamples), else 16.
    #[arg(long)]
    pub spp: Option<u32>,
    #[command(flatten)]
    pub pixels: PixelArgs,
    /// The two dimensions to plot, `i,j` (all dimensions up to the larger are written).
    #[arg(long, default_value = "0,1")]
    pub dims: String,
    /// Calls after the camera sample: `1` get_1d, `2` get_2d, `a1xN`/`a2xN` arrays (default: get_2d pairs).
    #[arg(long, default_value = "")]
    pub pattern: String,
    /// Seed.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Output format of the values.
    #[arg(long, default_value = "csv", value_parser = ["csv", "json"])]
    pub format: String,
    /// Write the values here instead of standard output.
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// Also draw the 2D projection of dims i,j (.svg or .png).
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Grid drawn under the points: none, strata:NXxNY or elementary:M,K.
    #[arg(long, default_value = "none")]
    pub grid: String,
}

/// Runs `nyquist points`.
pub fn points(a: PointsArgs) -> Result<(), String> {
    check_outputs(&[(a.output.as_deref(), &[]), (a.plot.as_deref(), PLOT)])?;
    let params = sampler_params(&a.sampler, &a.set)?;
    let block = a.pixels.block()?;
    let (i, j) = lab(parse_dims(&a.dims))?;
    let pattern = lab(RequestPattern::parse(&a.pattern))?;
    let grid: Grid = lab(a.grid.parse())?;
    let info = nyquist_sampling::find_sampler(&a.sampler).map_err(|e| e.to_string())?;
    let given = params.iter().any(|(k, _)| info.count_params().contains(&k));
    let mut sampler = match a.spp {
        // The sampler's own parameters say how many.
        None if given => {
            nyquist_sampling::create_sampler(&a.sampler, &params, block.context(a.seed))
                .map_err(|e| e.to_string())?
        }
        spp => {
            let n = spp.unwrap_or(nyquist_sampling::registry::DEFAULT_SPP);
            if let Some(note) = info.layout(n).ok().and_then(|l| l.note()) {
                eprintln!("note: {note}");
            }
            lab(create_with_spp(
                &a.sampler,
                &params,
                n,
                block.context(a.seed),
            ))?
        }
    };
    let table = lab(collect_points(
        sampler.as_mut(),
        &CollectSpec {
            pixels: block,
            dims: i.max(j) + 1,
            pattern,
        },
    ))?;
    if let Some(plot) = &a.plot {
        let canvas = lab(lab(ScatterPlot::from_table(&table, i, j))?
            .with_grid(grid)
            .render())?;
        lab(canvas.save(plot))?;
        eprintln!("wrote {}", plot.display());
    }
    let text = if a.format == "json" {
        table.to_json()
    } else {
        table.to_csv()
    };
    emit(&text, a.output.as_deref())
}

/// Arguments of `nyquist discrepancy`.
#[derive(clap::Args, Debug)]
pub struct DiscrepancyArgs {
    /// Samplers, comma-separated, each `NAME[:key=value…]`.
    #[arg(long)]
    pub samplers: String,
    /// Samples per pixel.
    #[arg(long, default_value_t = 256)]
    pub spp: u32,
    #[command(flatten)]
    pub pixels: PixelArgs,
    /// Dimensions measured, `i,j`.
    #[arg(long, default_value = "0,1")]
    pub dims: String,
    /// Average over this many seeds.
    #[arg(long, default_value_t = 1)]
    pub seeds: u32,
    /// Table format.
    #[arg(long, default_value = "md", value_parser = ["md", "csv"])]
    pub format: String,
    /// Write the table here instead of standard output.
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// Also plot a metric against N (16 … --spp, powers of two) to this file (.svg/.png).
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Metric of the plot: l2star, star, centered, wraparound, symmetric, mindist.
    #[arg(long, default_value = "l2star")]
    pub metric: String,
}

/// Runs `nyquist discrepancy`.
pub fn discrepancy(a: DiscrepancyArgs) -> Result<(), String> {
    check_outputs(&[(a.output.as_deref(), &[]), (a.plot.as_deref(), PLOT)])?;
    let specs = parse_spec_list(&a.samplers)?;
    let block = a.pixels.block()?;
    let (i, j) = lab(parse_dims(&a.dims))?;
    if a.seeds == 0 {
        return Err("--seeds must be at least 1".into());
    }
    let coords = if block.count() > 1 {
        Coords::Block
    } else {
        Coords::Unit
    };
    let mut rows = Vec::new();
    for spec in &specs {
        let mut reports = Vec::new();
        for seed in 0..a.seeds as u64 {
            let mut s = lab(create_with_spp(
                &spec.name,
                &spec.params,
                a.spp,
                block.context(seed),
            ))?;
            let t = lab(collect_points(
                s.as_mut(),
                &CollectSpec {
                    pixels: block,
                    dims: i.max(j) + 1,
                    pattern: RequestPattern::pairs(),
                },
            ))?;
            let ps = lab(t.point_set(&[i, j], coords))?;
            reports.push(lab(measure(&ps, &MetricOptions::default()))?);
        }
        let report = mean_report(&reports).ok_or("no report")?;
        rows.push((spec.label.clone(), report));
    }
    let text = if a.format == "csv" {
        reports_csv(&rows)
    } else {
        reports_markdown(&rows)
    };
    emit(&text, a.output.as_deref())?;
    if let Some(plot) = &a.plot {
        let metric = lab(Metric::parse(&a.metric))?;
        let sources = sources(&specs, [i, j])?;
        let refs: Vec<&dyn PointSource> = sources.iter().map(|s| s as &dyn PointSource).collect();
        let sizes = nyquist_lab::convergence::powers_of_two(16, a.spp.max(16));
        let curves = lab(metric_curves(&refs, &sizes, a.seeds.max(4), metric))?;
        lab(lab(metric_plot(&curves))?.save(plot))?;
        eprintln!("wrote {}", plot.display());
        let table = if a.format == "csv" {
            metric_curves_csv(&curves)
        } else {
            metric_curves_markdown(&curves)
        };
        eprint!("{table}");
    }
    Ok(())
}

fn sources(specs: &[SamplerSpec], dims: [u32; 2]) -> Result<Vec<SamplerSource>, String> {
    specs
        .iter()
        .map(|s| {
            // Samplers whose points do not depend on the seed are randomised by
            // moving to another pixel instead (see nyquist_lab::source::Randomisation).
            let offset_hammersley = matches!(s.name.as_str(), "hammersley" | "hammersleyld")
                && s.params.get("decorrelate")
                    == Some(&nyquist_sampling::ParamValue::Str("offset".into()));
            let deterministic = matches!(s.name.as_str(), "sobol" | "bestcandidate")
                || offset_hammersley
                || s.params.iter().any(|(k, _)| k == "seed");
            let src =
                lab(SamplerSource::new(&s.name, s.params.clone()))?.with_dims(dims[0], dims[1]);
            // The source's label (name and parameters) names it in tables and legends.
            Ok(if deterministic {
                src.with_randomisation(Randomisation::Pixel)
            } else {
                src
            })
        })
        .collect()
}

/// Arguments of `nyquist spectrum`.
#[derive(clap::Args, Debug)]
pub struct SpectrumArgs {
    /// Samplers, comma-separated, each `NAME[:key=value…]` (spectrum of their points).
    #[arg(long, required_unless_present = "error", conflicts_with = "error")]
    pub samplers: Option<String>,
    /// Rendered image(s) whose per-pixel error against --reference is analysed (repeatable).
    #[arg(long, requires = "reference")]
    pub error: Vec<PathBuf>,
    /// The reference image of --error (same size).
    #[arg(long)]
    pub reference: Option<PathBuf>,
    /// Annuli of the radial average of an error spectrum (0 … 0.5 cycles per pixel).
    #[arg(long, default_value_t = 32)]
    pub bins: usize,
    /// Points per set (samples per pixel).
    #[arg(long, default_value_t = 1024)]
    pub spp: u32,
    /// Dimensions, `i,j`.
    #[arg(long, default_value = "0,1")]
    pub dims: String,
    /// Randomisations averaged.
    #[arg(long, default_value_t = 16)]
    pub randomisations: u32,
    /// Largest frequency |k| on each axis.
    #[arg(long, default_value_t = 64)]
    pub kmax: u32,
    /// Heat maps of the 2D spectra, one panel per sampler on one colour scale (.svg/.png).
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Radial averages of all samplers (.svg/.png).
    #[arg(long)]
    pub radial: Option<PathBuf>,
    /// Write the radial averages (CSV) here instead of standard output.
    #[arg(short, long)]
    pub output: Option<PathBuf>,
}

/// Runs `nyquist spectrum`.
pub fn spectrum(a: SpectrumArgs) -> Result<(), String> {
    check_outputs(&[
        (a.output.as_deref(), &[]),
        (a.plot.as_deref(), PLOT),
        (a.radial.as_deref(), PLOT),
    ])?;
    if !a.error.is_empty() {
        return error_spectrum(&a);
    }
    let specs = parse_spec_list(a.samplers.as_deref().unwrap_or_default())?;
    let (i, j) = lab(parse_dims(&a.dims))?;
    if a.randomisations == 0 || a.kmax == 0 {
        return Err("--randomisations and --kmax must be at least 1".into());
    }
    let srcs = sources(&specs, [i, j])?;
    let mut radials = Vec::new();
    let mut spectra = Vec::new();
    let mut csv = String::new();
    for src in &srcs {
        let s = lab(source_spectrum(src, a.spp, a.randomisations, a.kmax))?;
        let r = s.radial_average();
        csv.push_str(&format!("# {}\n{}", src.label(), r.to_csv()));
        radials.push((src.label(), r));
        spectra.push((format!("{}, dims {i},{j}", src.label()), s));
    }
    if let Some(p) = &a.plot {
        lab(spectrum_figure(&spectra).save(p))?;
        eprintln!("wrote {}", p.display());
    }
    if let Some(p) = &a.radial {
        let title = format!("radially averaged power spectrum, {} points", a.spp);
        lab(lab(radial_spectrum_plot(&radials, &title))?.save(p))?;
        eprintln!("wrote {}", p.display());
    }
    emit(&csv, a.output.as_deref())
}

/// `nyquist spectrum --error IMAGE --reference REF`: the radially averaged
/// power spectrum of each image's per-pixel error (mean of R, G, B, linear).
fn error_spectrum(a: &SpectrumArgs) -> Result<(), String> {
    let reference = a.reference.as_deref().ok_or("--error needs --reference")?;
    if a.bins == 0 {
        return Err("--bins must be at least 1".into());
    }
    let ref_img = crate::cmd_compare::read_linear(reference)?;
    let mut radials = Vec::new();
    let mut csv = String::new();
    for path in &a.error {
        let img = crate::cmd_compare::read_linear(path)?;
        if (img.width, img.height) != (ref_img.width, ref_img.height) {
            return Err(format!(
                "{}: {}×{} pixels, but the reference {} has {}×{}",
                path.display(),
                img.width,
                img.height,
                reference.display(),
                ref_img.width,
                ref_img.height
            ));
        }
        let error = nyquist_study::metrics::signed_errors(&img, &ref_img)
            .map_err(|e| format!("{}: {e}", path.display()))?;
        let s = lab(nyquist_lab::metrics::field_spectrum(
            &error, img.width, img.height,
        ))
        .map_err(|e| format!("{}: {e}", path.display()))?;
        let r = s.radial_average(a.bins);
        let [rx, ry] = nyquist_lab::metrics::neighbour_correlation(&error, img.width, img.height);
        let label = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| path.display().to_string());
        csv.push_str(&format!(
            "# {} (mean square {:e}, mean {:e}, power below 1/8 cycle per pixel vs white noise {:.3}, neighbour correlation x {:.3} y {:.3})\n{}",
            path.display(),
            r.mean_square,
            s.mean,
            r.low_frequency_ratio(0.125),
            rx,
            ry,
            r.to_csv()
        ));
        radials.push((label, r));
    }
    if let Some(p) = a.radial.as_ref().or(a.plot.as_ref()) {
        let title = format!("per-pixel error spectrum against {}", reference.display());
        lab(lab(nyquist_lab::plot::error_spectrum_plot(&radials, &title))?.save(p))?;
        eprintln!("wrote {}", p.display());
    }
    emit(&csv, a.output.as_deref())
}

/// Arguments of `nyquist convergence`.
#[derive(clap::Args, Debug)]
pub struct ConvergenceArgs {
    /// Samplers, comma-separated, each `NAME[:key=value…]`.
    #[arg(long)]
    pub samplers: String,
    /// Dimensions integrated over, `i,j`.
    #[arg(long, default_value = "0,1")]
    pub dims: String,
    /// Smallest N (rounded to a power of two).
    #[arg(long, default_value_t = 16)]
    pub min: u32,
    /// Largest N.
    #[arg(long, default_value_t = 4096)]
    pub max: u32,
    /// Randomisations M per N.
    #[arg(long, default_value_t = 64)]
    pub randomisations: u32,
    /// Integrands, comma-separated: disk, triangle, gaussian, bilinear, halfplanes (default: these five), disk-shifted.
    #[arg(long)]
    pub integrands: Option<String>,
    /// Table format.
    #[arg(long, default_value = "md", value_parser = ["md", "csv"])]
    pub format: String,
    /// Write the table here instead of standard output.
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// Log-log plots of RMSE against N in one figure, one panel per integrand (.svg/.png).
    #[arg(long)]
    pub plot: Option<PathBuf>,
}

/// Runs `nyquist convergence`.
pub fn convergence(a: ConvergenceArgs) -> Result<(), String> {
    check_outputs(&[(a.output.as_deref(), &[]), (a.plot.as_deref(), PLOT)])?;
    let specs = parse_spec_list(&a.samplers)?;
    let (i, j) = lab(parse_dims(&a.dims))?;
    if a.min == 0 || a.max < a.min || a.randomisations == 0 {
        return Err("need 1 <= --min <= --max and --randomisations >= 1".into());
    }
    let integrands = match &a.integrands {
        None => Integrand::all(),
        Some(list) => list
            .split(',')
            .map(|s| lab(Integrand::parse(s.trim())))
            .collect::<Result<_, _>>()?,
    };
    let cfg = ConvergenceConfig {
        sizes: nyquist_lab::convergence::powers_of_two(a.min, a.max),
        randomisations: a.randomisations,
        integrands,
    };
    let srcs = sources(&specs, [i, j])?;
    let refs: Vec<&dyn PointSource> = srcs.iter().map(|s| s as &dyn PointSource).collect();
    let curves = lab(run_convergence(&refs, &cfg))?;
    let text = if a.format == "csv" {
        table_csv(&curves)
    } else {
        table_markdown(&curves)
    };
    emit(&text, a.output.as_deref())?;
    if let Some(p) = &a.plot {
        lab(lab(convergence_figure(&curves))?.save(p))?;
        eprintln!("wrote {}", p.display());
    }
    Ok(())
}
