//! `nyquist compare`: error of an image against a reference (RMSE, relative
//! MSE, also against the reference mirrored left–right, which exposes a
//! handedness mistake), and optionally a false-colour error map.

use std::path::PathBuf;

use nyquist_render::image_io::{encode_png_rgb8, write_atomically};
use nyquist_render::{Image, read_image};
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
    /// Also measure inside this window, x0,x1,y0,y1 as fractions of the image (y down).
    #[arg(long, value_parser = crate::parse_crop)]
    pub window: Option<[f32; 4]>,
    /// Also compare block means over NxN reference pixels (the image may be
    /// smaller than the reference by an integer factor dividing N).
    #[arg(long)]
    pub block: Option<usize>,
    /// Clip each channel at this value before comparing block means.
    #[arg(long, default_value_t = f32::INFINITY)]
    pub clip: f32,
}

/// Reads an image as linear RGB (PNG values are sRGB-decoded).
pub fn read_linear(path: &std::path::Path) -> Result<Image, String> {
    let mut img = read_image(path).map_err(|e| e.to_string())?;
    if path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("png"))
    {
        for p in &mut img.pixels {
            for c in p.iter_mut().take(3) {
                *c = nyquist_render::image_io::srgb_to_linear(*c);
            }
        }
    }
    Ok(img)
}

/// Runs `nyquist compare`.
pub fn run(args: CompareArgs) -> Result<(), String> {
    // Before reading and measuring: a map that cannot be written fails now.
    if let Some(p) = &args.error_map {
        crate::output::check_output(p, &["png"])?;
    }
    let image = read_image(&args.image).map_err(|e| e.to_string())?;
    let reference = read_image(&args.reference).map_err(|e| e.to_string())?;
    if let Some(n) = args.block {
        let c = nyquist_render::compare::compare_blocks(&image, &reference, n, args.clip)?;
        println!(
            "grey values clipped at {}: whole-image mean {:+.2} %, {n}x{n}-block mean relative L1 {:.2} % ({} blocks)",
            args.clip,
            100.0 * c.mean_error,
            100.0 * c.block_rel_l1,
            c.blocks
        );
        if image.width != reference.width {
            return Ok(());
        }
    }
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
    if let Some(w) = args.window {
        let (iw, ih) = (image.width as f32, image.height as f32);
        let rect = PixelRect {
            x0: (w[0] * iw).floor() as u32,
            x1: ((w[1] * iw).ceil() as u32).min(image.width as u32),
            y0: (w[2] * ih).floor() as u32,
            y1: ((w[3] * ih).ceil() as u32).min(image.height as u32),
        };
        let m = image_metrics(&image, &reference, rect).map_err(|e| e.to_string())?;
        println!(
            "window x {}..{} y {}..{}: RMSE {:.6}  relMSE {:.6}",
            rect.x0, rect.x1, rect.y0, rect.y1, m.rmse, m.rel_mse
        );
    }
    if flipped.rmse < 0.7 * direct.rmse {
        println!(
            "note: the mirrored reference matches much better: one of the images is mirrored left-right"
        );
    }
    if let Some(path) = &args.error_map {
        let errors = pixel_errors(&image, &reference).map_err(|e| e.to_string())?;
        let scale = quantile(&errors, 0.99).max(1e-12);
        let rgb = error_map_rgb8(&errors, scale);
        let png = encode_png_rgb8(image.width as u32, image.height as u32, &rgb)
            .map_err(|e| format!("{}: {e}", path.display()))?;
        write_atomically(path, &png).map_err(|e| e.to_string())?;
        println!(
            "error map (0 to the 99th percentile, {scale:.4}): {}",
            path.display()
        );
    }
    Ok(())
}
