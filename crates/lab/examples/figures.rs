//! Writes the lab's figures and tables into a directory (default
//! `target/lab-figures`): scatter plots of the study's Hammersley
//! dimensions with and without Cranley–Patterson rotation, a Sobol' net
//! with its elementary intervals, a block of pixels, convergence curves
//! and spectra.
//!
//! `cargo run --release -p nyquist-lab --example figures [-- DIR]`

use std::path::{Path, PathBuf};

use nyquist_lab::convergence::{
    ConvergenceConfig, Integrand, run_convergence, table_csv, table_markdown,
};
use nyquist_lab::metrics::{average_periodogram, l2_star, pearson, star_discrepancy_2d};
use nyquist_lab::plot::{
    Grid, ScatterPlot, convergence_plot, radial_spectrum_plot, spectrum_heatmap,
};
use nyquist_lab::points::{
    CollectSpec, Coords, PixelBlock, RequestPattern, collect_points, create_with_spp,
};
use nyquist_lab::reference::{jittered, sobol_2d};
use nyquist_lab::source::{FnSource, PointSource, SamplerSource, point_sets};
use nyquist_lab::{PointSet, Result};
use nyquist_sampling::{ParamValue, SamplerParams};

fn save(c: &nyquist_lab::plot::Canvas, dir: &Path, name: &str) -> Result<()> {
    c.save(&dir.join(format!("{name}.svg")))?;
    c.save(&dir.join(format!("{name}.png")))?;
    println!("wrote {name}.svg/.png");
    Ok(())
}

fn main() -> Result<()> {
    let dir: PathBuf = std::env::args()
        .nth(1)
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("target/lab-figures"));
    std::fs::create_dir_all(&dir).map_err(|e| nyquist_lab::LabError::Io {
        path: dir.display().to_string(),
        source: e,
    })?;

    // The study's Hammersley dims 7, 8 (bases 17, 19) and 8, 9 over a block.
    for (decor, tag) in [("offset", "offset"), ("cranley-patterson", "cp")] {
        let params = SamplerParams::new().with("decorrelate", ParamValue::Str(decor.into()));
        let block = PixelBlock::block(16, 16);
        let mut s = create_with_spp("hammersley", &params, 16, block.context(0))?;
        let t = collect_points(
            s.as_mut(),
            &CollectSpec {
                pixels: block,
                dims: 10,
                pattern: RequestPattern::pairs(),
            },
        )?;
        for (i, j) in [(7, 8), (8, 9)] {
            let pts = t.projection(i, j, Coords::Unit)?;
            let ps = PointSet::from_2d(&pts)?;
            println!(
                "hammersley {decor} dims {i},{j}: r = {:.4}, L2* = {:.5}, D* = {:.5}",
                pearson(&ps, 0, 1)?,
                l2_star(&ps),
                star_discrepancy_2d(&pts)
            );
            let mut p = ScatterPlot::unit(
                pts,
                &format!("dimension {i}"),
                &format!("dimension {j}"),
                "",
            );
            p.title = format!("hammersley ({decor}) dims {i},{j}: 16×16 pixels × 16 spp");
            p.radius = 1.5;
            save(&p.render()?, &dir, &format!("hammersley_{tag}_dims{i}{j}"))?;
        }
        let film = ScatterPlot::from_table(&t.pixel_rows([0, 0]), 0, 1)?
            .with_grid(Grid::Strata { nx: 4, ny: 4 });
        save(&film.render()?, &dir, &format!("hammersley_{tag}_film"))?;
    }

    // A Sobol' (0,6,2)-net with its 2^2 × 2^4 elementary intervals.
    let p = ScatterPlot::unit(
        sobol_2d(6),
        "dimension 0",
        "dimension 1",
        "Sobol' (0,6,2)-net",
    )
    .with_grid(Grid::Elementary { m: 6, k: 2 });
    save(&p.render()?, &dir, "sobol_net")?;

    // A block of pixels of the stratified sampler.
    let block = PixelBlock {
        origin: [8, 4],
        size: [4, 3],
    };
    let mut s = create_with_spp("stratified", &SamplerParams::new(), 16, block.context(0))?;
    let t = collect_points(
        s.as_mut(),
        &CollectSpec {
            pixels: block,
            dims: 2,
            pattern: RequestPattern::pairs(),
        },
    )?;
    let p = ScatterPlot::from_table(&t, 0, 1)?.with_grid(Grid::Strata { nx: 4, ny: 4 });
    save(&p.render()?, &dir, "stratified_block")?;

    // Convergence: random and stratified from the registry, jittered by hand.
    let random = SamplerSource::new("random", SamplerParams::new())?;
    let strat = SamplerSource::new("stratified", SamplerParams::new())?;
    let ld = SamplerSource::new("lowdiscrepancy", SamplerParams::new())?;
    let jit = FnSource::new("jittered (reference)", |n, r| {
        let s = ((n as f64).sqrt().round() as u32).max(1);
        jittered(s, s, 1000 + r as u64)
    });
    let sources: Vec<&dyn PointSource> = vec![&random, &strat, &jit, &ld];
    let cfg = ConvergenceConfig::default();
    let curves = run_convergence(&sources, &cfg)?;
    std::fs::write(dir.join("convergence.md"), table_markdown(&curves)).ok();
    std::fs::write(dir.join("convergence.csv"), table_csv(&curves)).ok();
    print!("{}", table_markdown(&curves));
    for i in Integrand::all() {
        save(
            &convergence_plot(&curves, i)?,
            &dir,
            &format!("convergence_{}", i.name()),
        )?;
    }

    // L2-star discrepancy against N.
    let pmj = SamplerSource::new("pmj02", SamplerParams::new())?;
    let disc = nyquist_lab::curves::metric_curves(
        &[&random, &strat, &ld, &pmj],
        &nyquist_lab::convergence::powers_of_two(16, 1024),
        16,
        nyquist_lab::curves::Metric::L2Star,
    )?;
    for c in &disc {
        println!(
            "L2* slope {}: {:.3}",
            c.source,
            c.fit.map_or(f64::NAN, |f| f.slope)
        );
    }
    save(
        &nyquist_lab::curves::metric_plot(&disc)?,
        &dir,
        "discrepancy_l2star",
    )?;

    // Spectra of 64 randomisations of 256 points.
    let mut radial = Vec::new();
    for src in [&random as &dyn PointSource, &strat, &ld] {
        let sets = point_sets(src, 256, 64)?;
        let spec = average_periodogram(&sets, 48)?;
        save(
            &spectrum_heatmap(&spec, &format!("{} power spectrum", src.label()), None),
            &dir,
            &format!("spectrum_{}", src.label().split(' ').next().unwrap_or("x")),
        )?;
        radial.push((src.label(), spec.radial_average()));
    }
    save(
        &radial_spectrum_plot(&radial, "Radially averaged power spectra, 256 points")?,
        &dir,
        "spectrum_radial",
    )?;
    Ok(())
}
