//! Error metrics of an image `I` against a reference `R`, both linear RGB of
//! the same size, computed in f64:
//!
//! - **RMSE** = sqrt( (1 / 3N) · Σ_pixels Σ_channels (I − R)² ), over the N
//!   pixels of the region and the three channels R, G, B.
//! - **relative MSE** = (1 / N) · Σ_pixels (1/3) · Σ_channels (I − R)² / (R² + ε)
//!   with ε = [`RELMSE_EPSILON`] = 0.01, which keeps dark reference pixels
//!   from dominating.
//!
//! Both are computed over the whole image and over each named crop
//! ([`crop_rect`] turns a crop window into pixels).

use crate::error::StudyError;
use crate::job::RenderedImage;

/// ε of the relative MSE: (I − R)² / (R² + ε).
pub const RELMSE_EPSILON: f64 = 0.01;

/// A half-open pixel rectangle `[x0, x1) × [y0, y1)`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PixelRect {
    /// First column.
    pub x0: u32,
    /// One past the last column.
    pub x1: u32,
    /// First row.
    pub y0: u32,
    /// One past the last row.
    pub y1: u32,
}

impl PixelRect {
    /// The whole of a `width × height` image.
    pub fn full(width: u32, height: u32) -> Self {
        PixelRect {
            x0: 0,
            x1: width,
            y0: 0,
            y1: height,
        }
    }

    /// Width in pixels.
    pub fn width(&self) -> u32 {
        self.x1 - self.x0
    }

    /// Height in pixels.
    pub fn height(&self) -> u32 {
        self.y1 - self.y0
    }
}

/// The pixels of crop window `[fx0, fx1, fy0, fy1]` (fractions, y down) in a
/// `width × height` image: columns floor(fx0·width) up to ceil(fx1·width),
/// rows likewise, clamped to the image and at least one pixel wide and high.
pub fn crop_rect(window: [f64; 4], width: u32, height: u32) -> PixelRect {
    let side = |f0: f64, f1: f64, n: u32| -> (u32, u32) {
        let a = ((f0 * n as f64).floor().max(0.0) as u32).min(n.saturating_sub(1));
        let b = ((f1 * n as f64).ceil() as u32).clamp(a + 1, n.max(a + 1));
        (a, b)
    };
    let (x0, x1) = side(window[0], window[1], width);
    let (y0, y1) = side(window[2], window[3], height);
    PixelRect { x0, x1, y0, y1 }
}

/// RMSE and relative MSE of one region.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ErrorMetrics {
    /// Root-mean-square error over pixels and channels.
    pub rmse: f64,
    /// Relative mean squared error (see the module documentation).
    pub rel_mse: f64,
}

fn check_sizes(image: &RenderedImage, reference: &RenderedImage) -> Result<(), StudyError> {
    if (image.width, image.height) != (reference.width, reference.height) {
        return Err(StudyError::SizeMismatch {
            what: "image vs reference".into(),
            a: (image.width, image.height),
            b: (reference.width, reference.height),
        });
    }
    Ok(())
}

/// RMSE and relative MSE of `image` against `reference` over `rect`.
pub fn error_metrics(
    image: &RenderedImage,
    reference: &RenderedImage,
    rect: PixelRect,
) -> Result<ErrorMetrics, StudyError> {
    check_sizes(image, reference)?;
    let mut sq = 0.0f64;
    let mut rel = 0.0f64;
    let mut n = 0u64;
    for y in rect.y0..rect.y1.min(image.height) {
        for x in rect.x0..rect.x1.min(image.width) {
            let a = image.pixel(x, y);
            let r = reference.pixel(x, y);
            let mut rel_px = 0.0;
            for c in 0..3 {
                let d = a[c] as f64 - r[c] as f64;
                sq += d * d;
                rel_px += d * d / ((r[c] as f64) * (r[c] as f64) + RELMSE_EPSILON);
            }
            rel += rel_px / 3.0;
            n += 1;
        }
    }
    if n == 0 {
        return Ok(ErrorMetrics {
            rmse: 0.0,
            rel_mse: 0.0,
        });
    }
    Ok(ErrorMetrics {
        rmse: (sq / (3 * n) as f64).sqrt(),
        rel_mse: rel / n as f64,
    })
}

/// Per-pixel RMS error over the channels, sqrt((1/3) Σ_c (I − R)²), row-major;
/// what the false-colour error maps show.
pub fn pixel_errors(
    image: &RenderedImage,
    reference: &RenderedImage,
) -> Result<Vec<f32>, StudyError> {
    check_sizes(image, reference)?;
    Ok(image
        .pixels
        .iter()
        .zip(&reference.pixels)
        .map(|(a, r)| {
            let s: f64 = (0..3)
                .map(|c| {
                    let d = a[c] as f64 - r[c] as f64;
                    d * d
                })
                .sum();
            (s / 3.0).sqrt() as f32
        })
        .collect())
}

/// Least-squares slope of log(y) against log(x) over the points with
/// positive x and y; `None` with fewer than two distinct x. For error ∝
/// spp^k this returns k (−0.5 for plain Monte Carlo RMSE).
pub fn log_log_slope(points: &[(f64, f64)]) -> Option<f64> {
    let pts: Vec<(f64, f64)> = points
        .iter()
        .filter(|p| p.0 > 0.0 && p.1 > 0.0)
        .map(|p| (p.0.ln(), p.1.ln()))
        .collect();
    let n = pts.len() as f64;
    if pts.len() < 2 {
        return None;
    }
    let mx = pts.iter().map(|p| p.0).sum::<f64>() / n;
    let my = pts.iter().map(|p| p.1).sum::<f64>() / n;
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx) * (p.0 - mx)).sum();
    if sxx <= 1e-12 {
        return None;
    }
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    Some(sxy / sxx)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn img(w: u32, h: u32, px: Vec<[f32; 3]>) -> RenderedImage {
        RenderedImage {
            width: w,
            height: h,
            pixels: px,
            seconds: 0.0,
            samples: 0,
        }
    }

    #[test]
    fn identical_images_have_zero_error() {
        let a = img(2, 1, vec![[0.3, 0.5, 0.7], [1.0, 2.0, 3.0]]);
        let m = error_metrics(&a, &a, PixelRect::full(2, 1)).unwrap();
        assert_eq!(m.rmse, 0.0);
        assert_eq!(m.rel_mse, 0.0);
    }

    #[test]
    fn known_two_pixel_image() {
        // Reference: pixel 0 = (0, 0, 0), pixel 1 = (1, 1, 1).
        // Image: pixel 0 = (0.1, 0, 0), pixel 1 = (1, 1, 0.5).
        let r = img(2, 1, vec![[0.0; 3], [1.0; 3]]);
        let i = img(2, 1, vec![[0.1, 0.0, 0.0], [1.0, 1.0, 0.5]]);
        let m = error_metrics(&i, &r, PixelRect::full(2, 1)).unwrap();
        // squared errors: 0.01 (pixel 0, R) and 0.25 (pixel 1, B); 6 values
        let d0 = 0.1f32 as f64;
        let expect_rmse = ((d0 * d0 + 0.25) / 6.0).sqrt();
        assert!((m.rmse - expect_rmse).abs() < 1e-12, "{}", m.rmse);
        // relative: pixel 0: d0²/(0+0.01)/3, pixel 1: 0.25/(1+0.01)/3; mean of the two
        let expect_rel = (d0 * d0 / 0.01 / 3.0 + 0.25 / 1.01 / 3.0) / 2.0;
        assert!((m.rel_mse - expect_rel).abs() < 1e-12, "{}", m.rel_mse);
        // (1/3 + 0.0825) / 2 = 0.2079
        assert!((m.rel_mse - 0.20792).abs() < 1e-4);
    }

    #[test]
    fn crop_metrics_use_only_the_crop() {
        // 4x2 image: error only in the right column.
        let r = img(4, 2, vec![[0.5; 3]; 8]);
        let mut px = vec![[0.5; 3]; 8];
        px[3] = [0.7, 0.7, 0.7];
        px[7] = [0.7, 0.7, 0.7];
        let i = img(4, 2, px);
        let left = crop_rect([0.0, 0.5, 0.0, 1.0], 4, 2);
        assert_eq!(
            left,
            PixelRect {
                x0: 0,
                x1: 2,
                y0: 0,
                y1: 2
            }
        );
        assert_eq!(error_metrics(&i, &r, left).unwrap().rmse, 0.0);
        let right = crop_rect([0.75, 1.0, 0.0, 1.0], 4, 2);
        let m = error_metrics(&i, &r, right).unwrap();
        let d = 0.7f32 as f64 - 0.5;
        assert!((m.rmse - d).abs() < 1e-12);
        assert!((m.rel_mse - d * d / (0.25 + 0.01)).abs() < 1e-12);
        let whole = error_metrics(&i, &r, PixelRect::full(4, 2)).unwrap();
        assert!((whole.rmse - d / 2.0).abs() < 1e-12); // 2 of 8 pixels: sqrt(d²/4)
    }

    #[test]
    fn crop_rect_rounds_outwards_and_clamps() {
        assert_eq!(
            crop_rect([0.1, 0.2, 0.0, 1.0], 10, 10),
            PixelRect {
                x0: 1,
                x1: 2,
                y0: 0,
                y1: 10
            }
        );
        assert_eq!(
            crop_rect([0.11, 0.29, 0.5, 0.5], 10, 10),
            PixelRect {
                x0: 1,
                x1: 3,
                y0: 5,
                y1: 6
            }
        );
        assert_eq!(
            crop_rect([0.99, 1.0, 0.99, 1.0], 10, 10),
            PixelRect {
                x0: 9,
                x1: 10,
                y0: 9,
                y1: 10
            }
        );
    }

    #[test]
    fn size_mismatch_is_an_error() {
        let a = img(1, 1, vec![[0.0; 3]]);
        let b = img(2, 1, vec![[0.0; 3]; 2]);
        assert!(matches!(
            error_metrics(&a, &b, PixelRect::full(1, 1)),
            Err(StudyError::SizeMismatch { .. })
        ));
    }

    #[test]
    fn pixel_errors_are_rms_over_channels() {
        let r = img(1, 1, vec![[0.0; 3]]);
        let i = img(1, 1, vec![[0.3, 0.0, 0.4]]);
        let e = pixel_errors(&i, &r).unwrap();
        let expect = (((0.3f32 as f64).powi(2) + (0.4f32 as f64).powi(2)) / 3.0).sqrt();
        assert!((e[0] as f64 - expect).abs() < 1e-7);
    }

    #[test]
    fn slope_of_power_law() {
        let pts: Vec<(f64, f64)> = [1.0, 4.0, 16.0, 64.0]
            .iter()
            .map(|&s: &f64| (s, 3.0 * s.powf(-0.5)))
            .collect();
        assert!((log_log_slope(&pts).unwrap() + 0.5).abs() < 1e-12);
        assert_eq!(log_log_slope(&pts[..1]), None);
    }
}
