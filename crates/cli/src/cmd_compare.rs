//! `nyquist compare`: error of an image against a reference (RMSE, relative
//! MSE, also against the reference mirrored left–right, which exposes a
//! handedness mistake), and optionally a false-colour error map.

use std::path::PathBuf;

use nyquist_render::image_io::{encode_rgb8_png, write_atomically};
use nyquist_render::read_image;
use nyquist_study::colormap::{error_map_rgb8, quantile};
use nyquist_study::metrics::{PixelRect, image_metrics, mean_rgb, mirrored, pixel_errors};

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

/// Runs `nyquist compare`.
pub fn run(args: CompareArgs) -> Result<(), String> {
    let image = read_image(&args.image).map_err(|e| e.to_string())?;
    let reference = read_image(&args.reference).map_err(|e| e.to_string())?;
    let whole = PixelRect::of(&image);
    let direct = image_metrics(&image, &reference, whole).map_err(|e| e.to_string())?;
    let flipped = image_metrics(&image, &mirrored(&reference), whole).map_err(|e| e.to_string())?;
    let (mi, mr) = (mean_rgb(&image), mean_rgb(&reference));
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
        let png = encode_rgb8_png(image.width as u32, image.height as u32, &rgb)
            .map_err(|e| format!("{}: {e}", path.display()))?;
        write_atomically(path, &png).map_err(|e| e.to_string())?;
        println!(
            "error map (0 to the 99th percentile, {scale:.4}): {}",
            path.display()
        );
    }
    Ok(())
}
