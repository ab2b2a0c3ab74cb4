//! Error metrics of an image `I` against a reference `R`, both linear RGB
//! of the same size, computed in f64 over the N pixels of a region and the
//! three channels c:
//!
//! - **RMSE** = √( (1/3N) Σ_pixels Σ_c (I − R)² );
//! - **relative MSE** = (1/N) Σ_pixels (1/3) Σ_c (I − R)² / (R² + ε), with
//!   ε = [`RELMSE_EPSILON`] = 0.01, the convention of the rendering
//!   literature (e.g. Rousselle, Knaus and Zwicker 2011);
//! - **MAE** = (1/3N) Σ_pixels Σ_c |I − R|;
//! - the **worst-0.1 % share** of a metric: the fraction of its sum held by
//!   the ⌈N/1000⌉ pixels with the largest contribution
//!   ([`WORST_FRACTION`]); and the relative MSE **without** those pixels
//!   (the trimmed relMSE, as in Müller et al.'s path-guiding evaluations),
//!   which a single outlier cannot own;
//! - **FLIP** (NVIDIA's perceptual difference, LDR-ꟻLIP through the `nv-flip`
//!   crate) of the tone-mapped 8-bit sRGB images at 67 pixels per degree,
//!   averaged over the pixels.
//!
//! Regions are the whole image or a named crop ([`crop_rect`]).

use nyquist_render::Image;

use crate::error::StudyError;

/// ε of the relative MSE: (I − R)² / (R² + ε).
pub const RELMSE_EPSILON: f64 = 0.01;

/// The fraction of pixels whose share of a metric is reported (0.1 %).
pub const WORST_FRACTION: f64 = 0.001;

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

    /// The whole of `img`.
    pub fn of(img: &Image) -> Self {
        PixelRect::full(img.width as u32, img.height as u32)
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

/// The metrics of one region (see the module documentation).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImageMetrics {
    /// Root-mean-square error over pixels and channels.
    pub rmse: f64,
    /// Relative mean squared error, ε = [`RELMSE_EPSILON`].
    pub rel_mse: f64,
    /// Mean absolute error over pixels and channels.
    pub mae: f64,
    /// Share of the squared error (Σ (I − R)²) held by the worst 0.1 % of pixels.
    pub mse_worst_share: f64,
    /// Share of the relative MSE held by the worst 0.1 % of pixels.
    pub rel_mse_worst_share: f64,
    /// The relative MSE without the worst 0.1 % of pixels (mean over the rest).
    pub rel_mse_trimmed: f64,
}

fn check_sizes(image: &Image, reference: &Image) -> Result<(), StudyError> {
    if (image.width, image.height) != (reference.width, reference.height) {
        return Err(StudyError::SizeMismatch {
            what: "image vs reference".into(),
            a: (image.width as u32, image.height as u32),
            b: (reference.width as u32, reference.height as u32),
        });
    }
    Ok(())
}

/// Sum of the `k` largest values and of all values.
fn top_and_total(values: &mut [f64], k: usize) -> (f64, f64) {
    let total: f64 = values.iter().sum();
    let k = k.min(values.len());
    if k == 0 {
        return (0.0, total);
    }
    let n = values.len();
    values.select_nth_unstable_by(n - k, f64::total_cmp);
    (values[n - k..].iter().sum(), total)
}

/// How many pixels of `n` form the worst [`WORST_FRACTION`]: ⌈n / 1000⌉.
pub fn worst_count(n: usize) -> usize {
    ((n as f64 * WORST_FRACTION).ceil() as usize).min(n)
}

/// The metrics of `image` against `reference` over `rect` (FLIP is separate:
/// [`flip_mean`]).
pub fn image_metrics(
    image: &Image,
    reference: &Image,
    rect: PixelRect,
) -> Result<ImageMetrics, StudyError> {
    check_sizes(image, reference)?;
    let mut sq = Vec::with_capacity((rect.width() * rect.height()) as usize);
    let mut rel = Vec::with_capacity(sq.capacity());
    let mut abs = 0.0f64;
    for y in rect.y0..rect.y1.min(image.height as u32) {
        for x in rect.x0..rect.x1.min(image.width as u32) {
            let a = image.get(x as usize, y as usize);
            let r = reference.get(x as usize, y as usize);
            let (mut s, mut q) = (0.0, 0.0);
            for c in 0..3 {
                let d = a[c] as f64 - r[c] as f64;
                s += d * d;
                q += d * d / ((r[c] as f64) * (r[c] as f64) + RELMSE_EPSILON);
                abs += d.abs();
            }
            sq.push(s);
            rel.push(q / 3.0);
        }
    }
    let n = sq.len();
    if n == 0 {
        return Ok(ImageMetrics {
            rmse: 0.0,
            rel_mse: 0.0,
            mae: 0.0,
            mse_worst_share: 0.0,
            rel_mse_worst_share: 0.0,
            rel_mse_trimmed: 0.0,
        });
    }
    let k = worst_count(n);
    let (sq_top, sq_total) = top_and_total(&mut sq, k);
    let (rel_top, rel_total) = top_and_total(&mut rel, k);
    let share = |top: f64, total: f64| if total > 0.0 { top / total } else { 0.0 };
    Ok(ImageMetrics {
        rmse: (sq_total / (3 * n) as f64).sqrt(),
        rel_mse: rel_total / n as f64,
        mae: abs / (3 * n) as f64,
        mse_worst_share: share(sq_top, sq_total),
        rel_mse_worst_share: share(rel_top, rel_total),
        rel_mse_trimmed: if n > k {
            (rel_total - rel_top).max(0.0) / (n - k) as f64
        } else {
            0.0
        },
    })
}

/// Per-pixel RMS error over the channels, sqrt((1/3) Σ_c (I − R)²), row-major;
/// what the false-colour error maps show.
pub fn pixel_errors(image: &Image, reference: &Image) -> Result<Vec<f32>, StudyError> {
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

/// The signed per-pixel error `image − reference`, the mean of the three
/// channels' differences, row by row: the field whose spectrum tells
/// white-noise error from blue-noise error
/// ([`nyquist_lab::metrics::field_spectrum`]).
pub fn signed_errors(image: &Image, reference: &Image) -> Result<Vec<f64>, StudyError> {
    check_sizes(image, reference)?;
    Ok(image
        .pixels
        .iter()
        .zip(&reference.pixels)
        .map(|(a, r)| (0..3).map(|c| a[c] as f64 - r[c] as f64).sum::<f64>() / 3.0)
        .collect())
}

/// The image mirrored left–right (a handedness mistake shows as a much
/// smaller error against the mirrored reference).
pub fn mirrored(img: &Image) -> Image {
    let mut out = img.clone();
    for (y, row) in out.pixels.chunks_mut(img.width.max(1)).enumerate() {
        for (x, p) in row.iter_mut().enumerate() {
            *p = img.get(img.width - 1 - x, y);
        }
    }
    out
}

/// Mean RGB over the whole image.
pub fn mean_rgb(img: &Image) -> [f64; 3] {
    img.block_mean(0, 0, img.width, img.height)
}

/// Mean LDR-ꟻLIP error of two 8-bit sRGB images of `width × height`
/// (row-major RGB bytes) at the default 67 pixels per degree (a 0.7 m
/// viewing distance from a 24-inch 4K monitor, FLIP's default).
pub fn flip_mean(width: u32, height: u32, test_rgb8: &[u8], reference_rgb8: &[u8]) -> f64 {
    let r = nv_flip::FlipImageRgb8::with_data(width, height, reference_rgb8);
    let t = nv_flip::FlipImageRgb8::with_data(width, height, test_rgb8);
    let map = nv_flip::flip(r, t, nv_flip::DEFAULT_PIXELS_PER_DEGREE);
    nv_flip::FlipPool::from_image(&map).mean() as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    fn img(w: usize, h: usize, px: Vec<[f32; 3]>) -> Image {
        let mut i = Image::new(w, h, false);
        for (d, s) in i.pixels.iter_mut().zip(px) {
            *d = [s[0], s[1], s[2], 1.0];
        }
        i
    }

    #[test]
    fn identical_images_have_zero_error() {
        let a = img(2, 1, vec![[0.3, 0.5, 0.7], [1.0, 2.0, 3.0]]);
        let m = image_metrics(&a, &a, PixelRect::of(&a)).unwrap();
        assert_eq!(
            (m.rmse, m.rel_mse, m.mae, m.rel_mse_worst_share),
            (0.0, 0.0, 0.0, 0.0)
        );
    }

    #[test]
    fn known_two_pixel_image() {
        // Reference: pixel 0 = (0, 0, 0), pixel 1 = (1, 1, 1).
        // Image: pixel 0 = (0.1, 0, 0), pixel 1 = (1, 1, 0.5).
        let r = img(2, 1, vec![[0.0; 3], [1.0; 3]]);
        let i = img(2, 1, vec![[0.1, 0.0, 0.0], [1.0, 1.0, 0.5]]);
        let m = image_metrics(&i, &r, PixelRect::of(&r)).unwrap();
        let d0 = 0.1f32 as f64;
        assert!((m.rmse - ((d0 * d0 + 0.25) / 6.0).sqrt()).abs() < 1e-12);
        let expect_rel = (d0 * d0 / 0.01 / 3.0 + 0.25 / 1.01 / 3.0) / 2.0;
        assert!((m.rel_mse - expect_rel).abs() < 1e-12, "{}", m.rel_mse);
        assert!((m.mae - (d0 + 0.5) / 6.0).abs() < 1e-12);
        // one worst pixel of two: pixel 0 holds d0²/0.01/3 of the relMSE sum
        let p0 = d0 * d0 / 0.01 / 3.0;
        assert!((m.rel_mse_worst_share - p0 / (2.0 * expect_rel)).abs() < 1e-12);
        assert!((m.mse_worst_share - 0.25 / (d0 * d0 + 0.25)).abs() < 1e-12);
        assert!((m.rel_mse_trimmed - 0.25 / 1.01 / 3.0).abs() < 1e-12);
    }

    #[test]
    fn one_outlier_pixel_cannot_own_the_trimmed_relmse_and_shows_in_the_share() {
        // 100 × 100 pixels, reference 0.5 everywhere, error 0.05 everywhere,
        // except one pixel where the reference is 0 and the image is 41 (the
        // Killeroo's light edge).
        let n = 100;
        let r = img(n, n, vec![[0.5; 3]; n * n]);
        let mut px = vec![[0.55f32; 3]; n * n];
        let mut rp = vec![[0.5f32; 3]; n * n];
        px[4321] = [41.0; 3];
        rp[4321] = [0.0; 3];
        let r2 = img(n, n, rp);
        let i = img(n, n, px);
        let clean =
            image_metrics(&img(n, n, vec![[0.55; 3]; n * n]), &r, PixelRect::of(&r)).unwrap();
        let m = image_metrics(&i, &r2, PixelRect::of(&r2)).unwrap();
        // The plain relMSE is owned by the outlier: 41² / 0.01 / 10⁴ = 16.81 ...
        let per = (0.55f32 as f64 - 0.5).powi(2) / (0.25 + 0.01);
        let expect = (41.0f64.powi(2) / 0.01 + per * (n * n - 1) as f64) / (n * n) as f64;
        assert!((m.rel_mse - expect).abs() < 1e-9, "{}", m.rel_mse);
        // ... its share says so: 16810 of 16810 + 9999 · 0.0096 = 99.4 % ...
        let share = (41.0f64.powi(2) / 0.01 + 9.0 * per) / (expect * (n * n) as f64);
        assert!(
            (m.rel_mse_worst_share - share).abs() < 1e-9 && share > 0.99,
            "{}",
            m.rel_mse_worst_share
        );
        // ... and without the worst 0.1 % (10 pixels) the figure is the clean
        // one (to the rounding of a sum that held 168100 before its small terms).
        assert!(
            (m.rel_mse_trimmed / clean.rel_mse - 1.0).abs() < 1e-9,
            "{} {}",
            m.rel_mse_trimmed,
            clean.rel_mse
        );
        assert_eq!(worst_count(n * n), 10);
    }

    #[test]
    fn crop_metrics_use_only_the_crop() {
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
        assert_eq!(image_metrics(&i, &r, left).unwrap().rmse, 0.0);
        let right = crop_rect([0.75, 1.0, 0.0, 1.0], 4, 2);
        let m = image_metrics(&i, &r, right).unwrap();
        let d = 0.7f32 as f64 - 0.5;
        assert!((m.rmse - d).abs() < 1e-12);
        assert!((m.rel_mse - d * d / (0.25 + 0.01)).abs() < 1e-12);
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
    fn size_mismatch_is_an_error_naming_both_sizes() {
        let a = img(1, 1, vec![[0.0; 3]]);
        let b = img(2, 1, vec![[0.0; 3]; 2]);
        let e = image_metrics(&a, &b, PixelRect::of(&a))
            .unwrap_err()
            .to_string();
        assert_eq!(
            e,
            "image size mismatch: image vs reference: (1, 1) vs (2, 1)"
        );
    }

    #[test]
    fn mirror_and_pixel_errors() {
        let a = img(3, 1, vec![[1.0; 3], [2.0; 3], [3.0; 3]]);
        let m = mirrored(&a);
        assert_eq!(
            m.pixels.iter().map(|p| p[0]).collect::<Vec<_>>(),
            vec![3.0, 2.0, 1.0]
        );
        let r = img(1, 1, vec![[0.0; 3]]);
        let i = img(1, 1, vec![[0.3, 0.0, 0.4]]);
        let e = pixel_errors(&i, &r).unwrap();
        let expect = (((0.3f32 as f64).powi(2) + (0.4f32 as f64).powi(2)) / 3.0).sqrt();
        assert!((e[0] as f64 - expect).abs() < 1e-7);
    }

    #[test]
    fn flip_is_zero_for_equal_images_and_grows_with_difference() {
        let (w, h) = (32u32, 32u32);
        let grey: Vec<u8> = vec![128; (w * h * 3) as usize];
        assert_eq!(flip_mean(w, h, &grey, &grey), 0.0);
        let mut noisy = grey.clone();
        for (k, v) in noisy.iter_mut().enumerate() {
            if (k / 3) % 7 == 0 {
                *v = 255;
            }
        }
        let mut worse = grey.clone();
        for (k, v) in worse.iter_mut().enumerate() {
            if (k / 3) % 2 == 0 {
                *v = 255;
            }
        }
        let (a, b) = (
            flip_mean(w, h, &noisy, &grey),
            flip_mean(w, h, &worse, &grey),
        );
        assert!(a > 0.0 && b > a && b <= 1.0, "{a} {b}");
    }
}
