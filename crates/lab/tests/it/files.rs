//! Figures and tables written to disk open as what they claim to be.

use std::path::PathBuf;

use nyquist_lab::convergence::{ConvergenceConfig, Integrand, run_convergence};
use nyquist_lab::metrics::periodogram;
use nyquist_lab::plot::{Grid, ScatterPlot, convergence_figure, spectrum_figure, spectrum_heatmap};
use nyquist_lab::reference::{random_points, sobol_2d};
use nyquist_lab::source::FnSource;

fn out_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("nyquist-lab-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Checks that every element opened is closed, in order (the writer emits
/// only `<svg>`, `<text>` and self-closing elements).
fn assert_well_formed(svg: &str) {
    let mut stack: Vec<String> = Vec::new();
    let mut rest = svg;
    while let Some(i) = rest.find('<') {
        let j = rest[i..].find('>').expect("unclosed tag") + i;
        let tag = &rest[i + 1..j];
        if let Some(name) = tag.strip_prefix('/') {
            assert_eq!(stack.pop().as_deref(), Some(name), "mismatched </{name}>");
        } else if !tag.ends_with('/') {
            stack.push(tag.split_whitespace().next().unwrap().to_string());
        }
        // Text content must not contain raw '<' or '&' (escaped by the writer).
        let next = rest[j + 1..].find('<').map_or(rest.len(), |k| k + j + 1);
        let content = &rest[j + 1..next];
        assert!(
            !content.contains('&')
                || content.contains("&amp;")
                || content.contains("&lt;")
                || content.contains("&gt;")
        );
        rest = &rest[next..];
    }
    assert!(stack.is_empty(), "unclosed elements {stack:?}");
}

#[test]
fn scatter_and_heatmap_files() {
    let dir = out_dir("scatter");
    let plot = ScatterPlot::unit(sobol_2d(5), "x", "y", "Sobol' <net> & grid")
        .with_grid(Grid::Elementary { m: 5, k: 2 })
        .render()
        .unwrap();
    for ext in ["svg", "png"] {
        plot.save(&dir.join(format!("s.{ext}"))).unwrap();
    }
    let svg = std::fs::read_to_string(dir.join("s.svg")).unwrap();
    assert_well_formed(&svg);
    assert!(svg.contains("Sobol' &lt;net&gt; &amp; grid"));
    assert_eq!(png_size(&dir.join("s.png")), (plot.width, plot.height));
    let e = plot.save(&dir.join("s.jpg")).unwrap_err().to_string();
    assert!(
        e.contains("s.jpg: plots are written as .svg or .png"),
        "{e}"
    );

    let h = spectrum_heatmap(&periodogram(&random_points(100, 1), 10), "random", None);
    h.save(&dir.join("h.svg")).unwrap();
    assert_well_formed(&std::fs::read_to_string(dir.join("h.svg")).unwrap());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn written_points_read_back_for_metrics() {
    use nyquist_lab::PointSet;
    use nyquist_lab::points::{
        CollectSpec, Coords, PixelBlock, RequestPattern, collect_points, create_with_spp,
    };
    use nyquist_sampling::SamplerParams;
    let block = PixelBlock::block(2, 1);
    let mut s = create_with_spp("random", &SamplerParams::new(), 8, block.context(3)).unwrap();
    let t = collect_points(
        s.as_mut(),
        &CollectSpec {
            pixels: block,
            dims: 8,
            pattern: RequestPattern::parse("a2x4").unwrap(),
        },
    )
    .unwrap();
    let back = PointSet::from_csv(&t.to_csv(), &["d7", "d2"]).unwrap();
    // The CSV holds the shortest decimal of each f32: read as f64 and cast
    // back to f32 it is the sampler's exact value.
    let exact = t.point_set(&[7, 2], Coords::Unit).unwrap();
    assert_eq!(back.len(), exact.len());
    for (a, b) in back.iter().zip(exact.iter()) {
        assert_eq!([a[0] as f32, a[1] as f32], [b[0] as f32, b[1] as f32]);
    }
    let elem = PointSet::from_csv(&t.to_csv(), &["d5[3]", "d6[3]"]).unwrap();
    assert_eq!(elem.len(), 16);
}

#[test]
fn convergence_figure_has_a_panel_per_integrand() {
    let dir = out_dir("conv");
    let src = FnSource::new("random", |n, r| random_points(n as usize, r as u64));
    let cfg = ConvergenceConfig {
        sizes: vec![16, 32, 64],
        randomisations: 8,
        integrands: vec![Integrand::Disk, Integrand::Gaussian, Integrand::Bilinear],
    };
    let curves = run_convergence(&[&src], &cfg).unwrap();
    let fig = convergence_figure(&curves).unwrap();
    let one = nyquist_lab::plot::convergence_plot(&curves, Integrand::Disk).unwrap();
    // Two panels per row: 3 integrands in 2 rows.
    assert_eq!((fig.width, fig.height), (2 * one.width, 2 * one.height));
    let svg = fig.to_svg();
    for i in ["disk", "gaussian", "bilinear"] {
        assert_eq!(
            svg.matches(&format!(">Integration error, {i} (exact"))
                .count(),
            1,
            "{i}"
        );
    }
    assert_eq!(svg.matches("<polyline").count(), 3);
    assert_well_formed(&svg);
    fig.save(&dir.join("conv.png")).unwrap();
    assert_eq!(png_size(&dir.join("conv.png")), (fig.width, fig.height));
    std::fs::remove_dir_all(&dir).ok();
}

/// Width and height of a PNG file, after decoding its pixels.
fn png_size(path: &std::path::Path) -> (u32, u32) {
    let file = std::io::BufReader::new(std::fs::File::open(path).unwrap());
    let mut reader = png::Decoder::new(file).read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    (info.width, info.height)
}

#[test]
fn spectrum_figure_has_a_panel_per_sampler_on_one_scale() {
    let a = periodogram(&random_points(64, 1), 6);
    let b = periodogram(&nyquist_lab::reference::regular_grid(8, 8), 6);
    let fig = spectrum_figure(&[("random".into(), a.clone()), ("grid".into(), b)]);
    let one = spectrum_heatmap(&a, "random", None);
    assert_eq!((fig.width, fig.height), (2 * one.width, one.height));
    let svg = fig.to_svg();
    assert!(
        svg.contains(">random (mean of") && svg.contains(">grid (mean of"),
        "{svg}"
    );
    // One colour scale: the two colour bars carry the same top label.
    let tops: Vec<&str> = svg
        .lines()
        .filter(|l| l.contains("font-size=\"11\" text-anchor=\"start\""))
        .filter_map(|l| l.split('>').nth(1)?.split('<').next())
        .collect();
    assert_eq!(tops.len(), 10, "{tops:?}");
    assert_eq!(tops[..5], tops[5..]);
    assert_well_formed(&svg);
}
