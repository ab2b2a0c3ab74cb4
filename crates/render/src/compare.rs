//! Comparing a render with a reference of the same view, possibly at a
//! lower resolution: the ratio of whole-image means and the relative L1
//! distance of block means, on the grey value (r + g + b)/3 of each pixel
//! after clipping each channel at `clip` (which keeps rare fireflies, such
//! as a glass sphere's caustic paths, from deciding a comparison).

use crate::image_io::Image;

/// How two images compare.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BlockComparison {
    /// mean(image) / mean(reference) − 1.
    pub mean_error: f64,
    /// Σ |block mean of image − block mean of reference| / Σ reference block means.
    pub block_rel_l1: f64,
    /// Number of blocks compared.
    pub blocks: usize,
}

fn grey(img: &Image, x: usize, y: usize, clip: f32) -> f64 {
    let p = img.get(x, y);
    (p[0].min(clip) as f64 + p[1].min(clip) as f64 + p[2].min(clip) as f64) / 3.0
}

/// Block means of `img` over `block`×`block` pixels (whole blocks only), row-major.
pub fn block_means(img: &Image, block: usize, clip: f32) -> Vec<f64> {
    let (bw, bh) = (img.width / block, img.height / block);
    let mut out = Vec::with_capacity(bw * bh);
    for by in 0..bh {
        for bx in 0..bw {
            let mut s = 0.0;
            for y in by * block..(by + 1) * block {
                for x in bx * block..(bx + 1) * block {
                    s += grey(img, x, y, clip);
                }
            }
            out.push(s / (block * block) as f64);
        }
    }
    out
}

/// Compares `image` with `reference` on blocks of `ref_block` reference
/// pixels; `image` may be smaller than the reference by an integer factor
/// (its blocks are then `ref_block / factor` pixels). Errors if the sizes
/// do not fit.
pub fn compare_blocks(
    image: &Image,
    reference: &Image,
    ref_block: usize,
    clip: f32,
) -> Result<BlockComparison, String> {
    if image.width == 0 || image.height == 0 || reference.width % image.width != 0 {
        return Err(format!(
            "the image ({}x{}) must be the reference's size ({}x{}) divided by an integer",
            image.width, image.height, reference.width, reference.height
        ));
    }
    let factor = reference.width / image.width;
    if image.height * factor != reference.height || ref_block % factor != 0 || ref_block == 0 {
        return Err(format!(
            "the image ({}x{}) must be the reference's size ({}x{}) divided by an integer that \
             divides the block size {ref_block}",
            image.width, image.height, reference.width, reference.height
        ));
    }
    let a = block_means(image, ref_block / factor, clip);
    let b = block_means(reference, ref_block, clip);
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len().max(1) as f64;
    let (ma, mb) = (mean(&a), mean(&b));
    let l1: f64 = a.iter().zip(&b).map(|(x, y)| (x - y).abs()).sum();
    let total: f64 = b.iter().sum();
    Ok(BlockComparison {
        mean_error: if mb > 0.0 {
            ma / mb - 1.0
        } else {
            f64::INFINITY
        },
        block_rel_l1: if total > 0.0 {
            l1 / total
        } else {
            f64::INFINITY
        },
        blocks: a.len(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn identical_halved_and_scaled_images() {
        let mut r = Image::new(16, 16, false);
        for (i, p) in r.pixels.iter_mut().enumerate() {
            let v = (i % 7) as f32;
            *p = [v, v, v, 1.0];
        }
        let c = compare_blocks(&r, &r, 8, 100.0).unwrap();
        assert_eq!((c.mean_error, c.block_rel_l1, c.blocks), (0.0, 0.0, 4));
        // A half-resolution image of 2x2 averages matches on 8x8 blocks.
        let mut h = Image::new(8, 8, false);
        for y in 0..8 {
            for x in 0..8 {
                let m = r.block_mean(2 * x, 2 * y, 2 * x + 2, 2 * y + 2);
                h.pixels[y * 8 + x] = [m[0] as f32, m[1] as f32, m[2] as f32, 1.0];
            }
        }
        let c = compare_blocks(&h, &r, 8, 100.0).unwrap();
        assert!(c.mean_error.abs() < 1e-12 && c.block_rel_l1 < 1e-12);
        // 10 % brighter: +10 % mean, 10 % L1; clipping at 3 changes both.
        let mut b = r.clone();
        for p in b.pixels.iter_mut() {
            for v in p.iter_mut().take(3) {
                *v *= 1.1;
            }
        }
        let c = compare_blocks(&b, &r, 8, 100.0).unwrap();
        assert!((c.mean_error - 0.1).abs() < 1e-6 && (c.block_rel_l1 - 0.1).abs() < 1e-6);
        assert!(compare_blocks(&b, &r, 8, 3.0).unwrap().mean_error < 0.1);
        assert!(compare_blocks(&Image::new(5, 5, false), &r, 8, 1.0).is_err());
    }
}
