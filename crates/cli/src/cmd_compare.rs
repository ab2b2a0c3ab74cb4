//! `nyquist compare`: error of an image against a reference (RMSE, relative
//! MSE, also against the reference mirrored left–right, which exposes a
//! handedness mistake), and optionally a false-colour error map.

use std::path::PathBuf;

use nyquist_render::{Image, read_image};
use nyquist_study::RenderedImage;
use nyquist_study::colormap::{error_map_rgb8, quantile};
use nyquist_study::image_io::write_png;
use nyquist_study::metrics::{PixelRect, error_metrics, pixel_errors};

/// Arguments of `nyquist compare`.
#[derive(clap::Args, Debug)]
pub struct CompareArgs {
    /// The image to judge (.exr or .png).
    pub image: PathBuf,
    /// The reference (.exr or .png), same size.
    pub reference: PathBuf,
    /// Write a false-colour map of the per-pixel RMS error here (.png).
    #[arg(long)]
    pub error_map: Option<PathBuf>,
}

fn to_rendered(img: &Image) -> RenderedImage {
    RenderedImage {
        width: img.width as u32,
        height: img.height as u32,
        pixels: img.pixels.iter().map(|p| [p[0], p[1], p[2]]).collect(),
        seconds: 0.0,
        samples: 0,
    }
}

fn mean(img: &RenderedImage) -> [f64; 3] {
    let mut s = [0.0f64; 3];
    for p in &img.pixels {
        for c in 0..3 {
            s[c] += p[c] as f64;
        }
    }
    let n = img.pixels.len().max(1) as f64;
    [s[0] / n, s[1] / n, s[2] / n]
}

fn mirrored(img: &RenderedImage) -> RenderedImage {
    let w = img.width as usize;
    let mut out = img.clone();
    for (y, row) in out.pixels.chunks_mut(w).enumerate() {
        for (x, p) in row.iter_mut().enumerate() {
            *p = img.pixels[y * w + (w - 1 - x)];
        }
    }
    out
}

/// Runs `nyquist compare`.
pub fn run(args: CompareArgs) -> Result<(), String> {
    // Before reading and measuring: a map that cannot be written fails now.
    if let Some(p) = &args.error_map {
        crate::output::check_output(p, &["png"])?;
    }
    let image = to_rendered(&read_image(&args.image).map_err(|e| e.to_string())?);
    let reference = to_rendered(&read_image(&args.reference).map_err(|e| e.to_string())?);
    let whole = PixelRect {
        x0: 0,
        x1: image.width,
        y0: 0,
        y1: image.height,
    };
    let direct = error_metrics(&image, &reference, whole).map_err(|e| e.to_string())?;
    let flipped = error_metrics(&image, &mirrored(&reference), whole).map_err(|e| e.to_string())?;
    let (mi, mr) = (mean(&image), mean(&reference));
    println!(
        "image      {}  {}x{}  mean RGB {:.5} {:.5} {:.5}",
        args.image.display(),
        image.width,
        image.height,
        mi[0],
        mi[1],
        mi[2]
    );
    println!(
        "reference  {}  mean RGB {:.5} {:.5} {:.5}",
        args.reference.display(),
        mr[0],
        mr[1],
        mr[2]
    );
    println!(
        "ratio of means (image / reference): {:.4} {:.4} {:.4}",
        mi[0] / mr[0],
        mi[1] / mr[1],
        mi[2] / mr[2]
    );
    println!("RMSE {:.6}  relMSE {:.6}", direct.rmse, direct.rel_mse);
    println!(
        "against the mirrored reference: RMSE {:.6}  relMSE {:.6}",
        flipped.rmse, flipped.rel_mse
    );
    if flipped.rmse < 0.7 * direct.rmse {
        println!(
            "note: the mirrored reference matches much better: one of the images is mirrored left-right"
        );
    }
    if let Some(path) = &args.error_map {
        let errors = pixel_errors(&image, &reference).map_err(|e| e.to_string())?;
        let scale = quantile(&errors, 0.99).max(1e-12);
        let rgb = error_map_rgb8(&errors, scale);
        write_png(path, image.width, image.height, &rgb).map_err(|e| e.to_string())?;
        println!(
            "error map (0 to the 99th percentile, {scale:.4}): {}",
            path.display()
        );
    }
    Ok(())
}
