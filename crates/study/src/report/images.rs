//! The report's pictures as 8-bit sRGB: tone mapping (nyquist-render's
//! [`srgb8`] after an exposure), crops, integer nearest-neighbour zooms,
//! strips of crops side by side, and the files they go to.

use std::path::{Path, PathBuf};

use nyquist_render::Image;
use nyquist_render::image_io::{encode_png_rgb8, srgb8, write_atomically};

use crate::error::StudyError;
use crate::metrics::PixelRect;

/// An 8-bit RGB picture.
#[derive(Clone, Debug, PartialEq)]
pub struct Rgb8 {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// `width × height × 3` bytes, row-major from the top-left.
    pub bytes: Vec<u8>,
}

/// Tone maps linear RGB to 8-bit sRGB: multiply by 2^`exposure`, then
/// nyquist-render's [`srgb8`] (clamp to [0, 1], sRGB transfer, round).
pub fn tonemap(img: &Image, exposure: f32) -> Rgb8 {
    let bytes = if exposure == 0.0 {
        srgb8(img)
    } else {
        let k = exposure.exp2();
        let mut scaled = img.clone();
        for p in &mut scaled.pixels {
            for c in &mut p[..3] {
                *c *= k;
            }
        }
        srgb8(&scaled)
    };
    Rgb8 {
        width: img.width as u32,
        height: img.height as u32,
        bytes,
    }
}

impl Rgb8 {
    /// The pixels of `r`.
    pub fn crop(&self, r: PixelRect) -> Rgb8 {
        let mut out = Vec::with_capacity((r.width() * r.height() * 3) as usize);
        for y in r.y0..r.y1 {
            let i = ((y * self.width + r.x0) * 3) as usize;
            out.extend_from_slice(&self.bytes[i..i + (r.width() * 3) as usize]);
        }
        Rgb8 {
            width: r.width(),
            height: r.height(),
            bytes: out,
        }
    }

    /// Nearest-neighbour upscaling by an integer factor.
    pub fn upscale(&self, factor: u32) -> Rgb8 {
        let f = factor.max(1);
        let (ow, oh) = (self.width * f, self.height * f);
        let mut out = Vec::with_capacity((ow * oh * 3) as usize);
        for y in 0..oh {
            let sy = y / f;
            for x in 0..ow {
                let i = ((sy * self.width + x / f) * 3) as usize;
                out.extend_from_slice(&self.bytes[i..i + 3]);
            }
        }
        Rgb8 {
            width: ow,
            height: oh,
            bytes: out,
        }
    }
}

/// Places pictures side by side, top-aligned, with `gap` white pixels
/// between them, on a white background as tall as the tallest.
pub fn strip(images: &[Rgb8], gap: u32) -> Rgb8 {
    let h = images.iter().map(|i| i.height).max().unwrap_or(1);
    let w =
        images.iter().map(|i| i.width).sum::<u32>() + gap * images.len().saturating_sub(1) as u32;
    let mut out = vec![255u8; (w * h * 3) as usize];
    let mut x0 = 0;
    for im in images {
        for y in 0..im.height {
            let src = (y * im.width * 3) as usize;
            let dst = ((y * w + x0) * 3) as usize;
            out[dst..dst + (im.width * 3) as usize]
                .copy_from_slice(&im.bytes[src..src + (im.width * 3) as usize]);
        }
        x0 += im.width + gap;
    }
    Rgb8 {
        width: w.max(1),
        height: h,
        bytes: out,
    }
}

/// The integer zoom that makes a crop about 360 pixels wide (1 to 16).
pub fn zoom_factor(rect: PixelRect) -> u32 {
    (360 / rect.width().max(1)).clamp(1, 16)
}

/// On-page width of an image: small images are shown enlarged by an
/// integer factor (pixelated) so that they are at least about 240 pixels wide.
pub fn display_width(width: u32) -> u32 {
    width * (240 / width.max(1)).max(1)
}

/// Writes the report's files under one folder, atomically, and remembers
/// them (relative paths, in writing order).
#[derive(Debug)]
pub struct Output {
    dir: PathBuf,
    /// Files written, relative to the folder.
    pub files: Vec<String>,
}

impl Output {
    /// Writes into `dir` (which must exist).
    pub fn new(dir: &Path) -> Self {
        Output {
            dir: dir.to_path_buf(),
            files: Vec::new(),
        }
    }

    /// True if `rel` was written by this output already.
    pub fn has(&self, rel: &str) -> bool {
        self.files.iter().any(|f| f == rel)
    }

    /// Writes a picture as PNG at `rel`.
    pub fn png(&mut self, rel: &str, img: &Rgb8) -> Result<(), StudyError> {
        let path = self.dir.join(rel);
        let bytes = encode_png_rgb8(img.width, img.height, &img.bytes).map_err(|message| {
            StudyError::Image {
                path: path.clone(),
                message,
            }
        })?;
        self.bytes(rel, &bytes)
    }

    /// Writes text at `rel`.
    pub fn text(&mut self, rel: &str, text: &str) -> Result<(), StudyError> {
        self.bytes(rel, text.as_bytes())
    }

    fn bytes(&mut self, rel: &str, bytes: &[u8]) -> Result<(), StudyError> {
        let path = self.dir.join(rel);
        write_atomically(&path, bytes).map_err(|e| StudyError::Image {
            path: path.clone(),
            message: e.to_string(),
        })?;
        if !self.has(rel) {
            self.files.push(rel.to_string());
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tonemap_exposure_doubles_linear_values() {
        let mut a = Image::new(1, 1, false);
        a.pixels[0] = [0.25, 0.25, 0.25, 1.0];
        let mut b = Image::new(1, 1, false);
        b.pixels[0] = [0.5, 0.5, 0.5, 1.0];
        assert_eq!(tonemap(&a, 1.0), tonemap(&b, 0.0));
        // linear 0.5 -> sRGB 0.7354 -> 188
        assert_eq!(tonemap(&b, 0.0).bytes, vec![188, 188, 188]);
    }

    #[test]
    fn crop_upscale_and_strip() {
        let img = Rgb8 {
            width: 2,
            height: 1,
            bytes: vec![1, 2, 3, 4, 5, 6],
        };
        let big = img.upscale(2);
        assert_eq!((big.width, big.height), (4, 2));
        assert_eq!(&big.bytes[..12], &[1, 2, 3, 1, 2, 3, 4, 5, 6, 4, 5, 6]);
        let right = img.crop(PixelRect {
            x0: 1,
            x1: 2,
            y0: 0,
            y1: 1,
        });
        assert_eq!(right.bytes, vec![4, 5, 6]);
        let s = strip(&[right.clone(), big], 1);
        assert_eq!((s.width, s.height), (6, 2));
        // second row of the first tile is white padding, then the gap
        assert_eq!(&s.bytes[18..24], &[255; 6]);
    }
}
