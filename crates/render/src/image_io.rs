//! Float images and their files: OpenEXR (linear float) and PNG (sRGB 8-bit).
//!
//! [`write_image`] picks the format by extension and writes atomically: the
//! bytes go to a temporary file in the same folder, which is then renamed
//! over the destination, so a reader never sees a half-written image.
//! [`read_image`] reads EXR (any of half/float/uint channels; R, G, B
//! required, A optional: pbrt-v1's references are half-float RGBA with
//! premultiplied alpha) and PNG (8 or 16 bit; values are returned as stored,
//! in [0, 1], *not* linearised: see [`srgb_to_linear`]). Image headers are
//! checked against a size limit before any pixel memory is allocated.

use std::io::Cursor;
use std::path::{Path, PathBuf};

use crate::error::RenderError;

/// A float RGB(A) image, rows top to bottom.
#[derive(Clone, Debug, PartialEq)]
pub struct Image {
    /// Width in pixels.
    pub width: usize,
    /// Height in pixels.
    pub height: usize,
    /// RGBA per pixel, row-major from the top-left; alpha is 1 when the
    /// source had none.
    pub pixels: Vec<[f32; 4]>,
    /// True if the source had an alpha channel.
    pub has_alpha: bool,
}

impl Image {
    /// A black image (alpha 1).
    pub fn new(width: usize, height: usize, has_alpha: bool) -> Self {
        Image {
            width,
            height,
            pixels: vec![[0.0, 0.0, 0.0, 1.0]; width * height],
            has_alpha,
        }
    }

    /// Pixel (x, y).
    #[inline]
    pub fn get(&self, x: usize, y: usize) -> [f32; 4] {
        self.pixels[y * self.width + x]
    }

    /// Mean RGB over the rectangle `[x0, x1) × [y0, y1)` (f64 sums).
    pub fn block_mean(&self, x0: usize, y0: usize, x1: usize, y1: usize) -> [f64; 3] {
        let mut s = [0.0f64; 3];
        let mut n = 0usize;
        for y in y0..y1.min(self.height) {
            for x in x0..x1.min(self.width) {
                let p = self.get(x, y);
                for c in 0..3 {
                    s[c] += p[c] as f64;
                }
                n += 1;
            }
        }
        if n > 0 {
            for v in &mut s {
                *v /= n as f64;
            }
        }
        s
    }
}

/// Largest image read from a file, in pixels (512 Mi pixels would need 8 GiB).
pub const MAX_READ_PIXELS: u64 = 1 << 27;

/// sRGB transfer function: linear value to encoded value in [0, 1] (clamped).
pub fn linear_to_srgb(v: f32) -> f32 {
    let v = if v.is_nan() { 0.0 } else { v.clamp(0.0, 1.0) };
    if v <= 0.003_130_8 {
        12.92 * v
    } else {
        1.055 * v.powf(1.0 / 2.4) - 0.055
    }
}

/// Inverse sRGB transfer function: encoded value in [0, 1] to linear.
pub fn srgb_to_linear(v: f32) -> f32 {
    if v <= 0.040_45 {
        v / 12.92
    } else {
        ((v + 0.055) / 1.055).powf(2.4)
    }
}

fn extension(path: &Path) -> String {
    path.extension()
        .and_then(|e| e.to_str())
        .unwrap_or("")
        .to_ascii_lowercase()
}

/// Where an image lies in a larger frame: a crop of a `full`-sized image
/// whose top-left pixel is `origin`. In an EXR file this is the data
/// window (the image's pixels) inside the display window (the full frame),
/// so that a crop composites onto the full image in a viewer.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ImageWindow {
    /// Width and height of the full frame.
    pub full: [usize; 2],
    /// Position of the image's top-left pixel in the full frame.
    pub origin: [i32; 2],
}

/// Encodes the image as an RGB float OpenEXR file in memory.
pub fn encode_exr(img: &Image) -> Result<Vec<u8>, String> {
    encode_exr_in(img, None)
}

/// Encodes the image as an RGB float OpenEXR file whose data window is
/// `window`'s place in its display window (`None`: both are the image).
pub fn encode_exr_in(img: &Image, window: Option<ImageWindow>) -> Result<Vec<u8>, String> {
    use exr::prelude::*;
    let channels = SpecificChannels::rgb(|Vec2(x, y): Vec2<usize>| {
        let p = img.pixels[y * img.width + x];
        (p[0], p[1], p[2])
    });
    let window = window.unwrap_or(ImageWindow {
        full: [img.width, img.height],
        origin: [0, 0],
    });
    let layer = Layer::new(
        (img.width, img.height),
        LayerAttributes {
            layer_position: Vec2(window.origin[0], window.origin[1]),
            ..LayerAttributes::default()
        },
        Encoding::default(),
        channels,
    );
    let display = IntegerBounds::new((0, 0), (window.full[0], window.full[1]));
    let image = exr::image::Image::new(ImageAttributes::new(display), layer);
    let mut buf = Cursor::new(Vec::new());
    // Chunks compressed in parallel are written in the order they finish,
    // which would make the bytes differ from run to run: compress in order.
    image
        .write()
        .non_parallel()
        .to_buffered(&mut buf)
        .map_err(|e| e.to_string())?;
    Ok(buf.into_inner())
}

/// The image as 8-bit sRGB bytes, `R, G, B` per pixel row by row: each
/// linear value through [`linear_to_srgb`] (clamped to [0, 1], NaN as 0),
/// then `⌊255 v + ½⌋`.
pub fn srgb8(img: &Image) -> Vec<u8> {
    let mut bytes = Vec::with_capacity(img.width * img.height * 3);
    for p in &img.pixels {
        for &c in &p[..3] {
            bytes.push((linear_to_srgb(c) * 255.0 + 0.5) as u8);
        }
    }
    bytes
}

/// Encodes the image as an 8-bit sRGB PNG in memory (values clamped to [0, 1],
/// see [`srgb8`]).
pub fn encode_png(img: &Image) -> Result<Vec<u8>, String> {
    encode_png_rgb8(img.width as u32, img.height as u32, &srgb8(img))
}

/// Encodes 8-bit RGB rows (top to bottom, `3 × width` bytes each) as a PNG in memory:
/// fast deflate, adaptive filter (the settings of the `image` crate nyquist used before:
/// same bytes).
pub fn encode_png_rgb8(width: u32, height: u32, rgb: &[u8]) -> Result<Vec<u8>, String> {
    let mut out = Vec::new();
    let mut enc = png::Encoder::new(&mut out, width, height);
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
    enc.set_compression(png::Compression::Fast);
    enc.set_filter(png::Filter::Adaptive);
    let mut writer = enc.write_header().map_err(|e| e.to_string())?;
    writer.write_image_data(rgb).map_err(|e| e.to_string())?;
    writer.finish().map_err(|e| e.to_string())?;
    Ok(out)
}

/// Writes `bytes` to `path` atomically: a temporary file in the same folder
/// (named by host, process and a counter, so that writers on several
/// machines sharing the folder never write the same temporary file),
/// flushed, then renamed over `path`. A destination that exists and is not a
/// regular file (`/dev/null`, a named pipe, `/dev/stdout`) is written in
/// place instead: renaming over it would replace the device with a file.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> Result<(), RenderError> {
    use std::io::Write;
    if let Ok(md) = std::fs::metadata(path) {
        if md.is_dir() {
            return Err(RenderError::io(path, "cannot write: it is a folder"));
        }
        if !md.is_file() {
            return std::fs::OpenOptions::new()
                .write(true)
                .open(path)
                .and_then(|mut f| f.write_all(bytes))
                .map_err(|e| RenderError::io(path, format!("cannot write: {e}")));
        }
    }
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let name = path
        .file_name()
        .ok_or_else(|| RenderError::io(path, "not a file name"))?
        .to_string_lossy()
        .into_owned();
    let tmp = dir.join(format!(".{name}.{}.tmp", temp_tag()));
    let result = (|| -> std::io::Result<()> {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        drop(f);
        std::fs::rename(&tmp, path)
    })();
    if let Err(e) = result {
        let _ = std::fs::remove_file(&tmp);
        return Err(RenderError::io(path, format!("cannot write image: {e}")));
    }
    Ok(())
}

/// A tag unique to this write among every process that may share the
/// folder, also over a network file system: host name, process id and a
/// per-process counter (process ids repeat across machines).
fn temp_tag() -> String {
    use std::sync::atomic::{AtomicU64, Ordering};
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let host = std::fs::read_to_string("/proc/sys/kernel/hostname")
        .ok()
        .or_else(|| std::env::var("HOSTNAME").ok())
        .or_else(|| std::env::var("COMPUTERNAME").ok())
        .unwrap_or_default();
    let host: String = host
        .trim()
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' {
                c
            } else {
                '_'
            }
        })
        .collect();
    format!(
        "{host}.{}.{}",
        std::process::id(),
        COUNTER.fetch_add(1, Ordering::Relaxed)
    )
}

/// Writes an image, choosing the format by extension: `.exr` (linear float
/// RGB) or `.png` (sRGB 8-bit, clamped). Written atomically.
pub fn write_image(img: &Image, path: &Path) -> Result<(), RenderError> {
    write_image_in(img, path, None)
}

/// As [`write_image`], for an image that is a crop `window` of a larger
/// frame: an EXR records it as its data window inside the full display
/// window; a PNG holds the crop's pixels only.
pub fn write_image_in(
    img: &Image,
    path: &Path,
    window: Option<ImageWindow>,
) -> Result<(), RenderError> {
    let bytes = match extension(path).as_str() {
        "exr" => encode_exr_in(img, window),
        "png" => encode_png(img),
        other => {
            return Err(RenderError::io(
                path,
                format!("unsupported image format \".{other}\" (nyquist writes .exr and .png)"),
            ));
        }
    }
    .map_err(|e| RenderError::io(path, format!("cannot encode image: {e}")))?;
    write_atomically(path, &bytes)
}

/// The name under which an interrupted render's partial image is written:
/// `name.partial.ext` beside `path`.
pub fn partial_output_path(path: &Path) -> PathBuf {
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let ext = path.extension().map(|s| s.to_string_lossy().into_owned());
    let name = match ext {
        Some(e) => format!("{stem}.partial.{e}"),
        None => format!("{stem}.partial"),
    };
    path.with_file_name(name)
}

fn check_size(path: &Path, w: u64, h: u64) -> Result<(), RenderError> {
    if w == 0 || h == 0 || w * h > MAX_READ_PIXELS {
        return Err(RenderError::io(
            path,
            format!(
                "image of {w}x{h} pixels is empty or exceeds the read limit of {MAX_READ_PIXELS} pixels"
            ),
        ));
    }
    Ok(())
}

/// Reads an EXR or PNG file (by extension) as a float RGBA image. PNG
/// values are returned as stored (sRGB-encoded, in [0, 1]).
pub fn read_image(path: &Path) -> Result<Image, RenderError> {
    match extension(path).as_str() {
        "exr" => read_exr(path),
        "png" => read_png(path),
        other => Err(RenderError::io(
            path,
            format!("unsupported image format \".{other}\" (nyquist reads .exr and .png)"),
        )),
    }
}

/// Reads the first RGB(A) layer of an OpenEXR file.
pub fn read_exr(path: &Path) -> Result<Image, RenderError> {
    let bytes =
        std::fs::read(path).map_err(|e| RenderError::io(path, format!("cannot read: {e}")))?;
    decode_exr(&bytes, path)
}

/// Decodes the first RGB(A) layer of OpenEXR bytes (read from `path`, which
/// names the source in error messages).
pub fn decode_exr(bytes: &[u8], path: &Path) -> Result<Image, RenderError> {
    use exr::prelude::*;
    let meta = exr::meta::MetaData::read_from_buffered(Cursor::new(bytes), false)
        .map_err(|e| RenderError::io(path, format!("not a valid OpenEXR file: {e}")))?;
    let header = meta
        .headers
        .first()
        .ok_or_else(|| RenderError::io(path, "OpenEXR file has no layer"))?;
    let size = header.layer_size;
    check_size(path, size.width() as u64, size.height() as u64)?;
    let has_alpha = header
        .channels
        .list
        .iter()
        .any(|c| c.name.eq_case_insensitive("A"));
    let image = read()
        .no_deep_data()
        .largest_resolution_level()
        .rgba_channels(
            |res, _| crate::image_io::Image::new(res.width(), res.height(), false),
            |img: &mut crate::image_io::Image,
             pos: Vec2<usize>,
             (r, g, b, a): (f32, f32, f32, f32)| {
                let w = img.width;
                img.pixels[pos.y() * w + pos.x()] = [r, g, b, a];
            },
        )
        .first_valid_layer()
        .all_attributes()
        .from_buffered(Cursor::new(bytes))
        .map_err(|e| RenderError::io(path, format!("cannot decode OpenEXR: {e}")))?;
    let mut img = image.layer_data.channel_data.pixels;
    img.has_alpha = has_alpha;
    Ok(img)
}

/// Reads a PNG file (grey, grey-alpha, RGB, RGBA or palette; 1 to 16 bit) as float RGBA,
/// each sample divided by its maximum (255 or 65535).
pub fn read_png(path: &Path) -> Result<Image, RenderError> {
    let bytes =
        std::fs::read(path).map_err(|e| RenderError::io(path, format!("cannot read: {e}")))?;
    let mut decoder = png::Decoder::new_with_limits(
        Cursor::new(&bytes),
        png::Limits {
            bytes: (MAX_READ_PIXELS * 16) as usize,
        },
    );
    // Palette to RGB(A), low bit depths to 8 bit, tRNS to alpha.
    decoder.set_transformations(png::Transformations::EXPAND);
    let mut reader = decoder
        .read_info()
        .map_err(|e| RenderError::io(path, format!("not a valid PNG file: {e}")))?;
    let (w, h) = (reader.info().width, reader.info().height);
    check_size(path, w as u64, h as u64)?;
    let size = reader
        .output_buffer_size()
        .ok_or_else(|| RenderError::io(path, "PNG image too large to decode"))?;
    let mut buf = vec![0u8; size];
    let frame = reader
        .next_frame(&mut buf)
        .map_err(|e| RenderError::io(path, format!("cannot decode PNG: {e}")))?;
    let channels = frame.color_type.samples();
    let sixteen = frame.bit_depth == png::BitDepth::Sixteen;
    let sample = |i: usize| -> f32 {
        if sixteen {
            (u16::from_be_bytes([buf[2 * i], buf[2 * i + 1]]) as f32 / 65535.0).clamp(0.0, 1.0)
        } else {
            (buf[i] as f32 / 255.0).clamp(0.0, 1.0)
        }
    };
    let has_alpha = matches!(
        frame.color_type,
        png::ColorType::GrayscaleAlpha | png::ColorType::Rgba
    );
    let mut img = Image::new(w as usize, h as usize, has_alpha);
    let row = frame.line_size / if sixteen { 2 } else { 1 };
    for y in 0..h as usize {
        for x in 0..w as usize {
            let i = y * row + x * channels;
            img.pixels[y * w as usize + x] = match channels {
                1 => [sample(i), sample(i), sample(i), 1.0],
                2 => [sample(i), sample(i), sample(i), sample(i + 1)],
                3 => [sample(i), sample(i + 1), sample(i + 2), 1.0],
                _ => [sample(i), sample(i + 1), sample(i + 2), sample(i + 3)],
            };
        }
    }
    Ok(img)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample_image() -> Image {
        let mut img = Image::new(7, 3, false);
        for y in 0..3 {
            for x in 0..7 {
                img.pixels[y * 7 + x] = [x as f32 * 0.25, y as f32 * 1.5, 0.125, 1.0];
            }
        }
        img
    }

    #[test]
    fn exr_round_trip_is_exact() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("a.exr");
        let img = sample_image();
        write_image(&img, &path).unwrap();
        let back = read_image(&path).unwrap();
        assert_eq!(back.width, 7);
        assert_eq!(back.height, 3);
        assert_eq!(back.pixels, img.pixels);
        // No temporary file is left behind.
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    }

    #[test]
    fn png_is_srgb_encoded_and_clamped() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("a.png");
        let mut img = Image::new(3, 1, false);
        img.pixels = vec![
            [0.0, 0.5, 2.0, 1.0],
            [0.2159, 1.0, -1.0, 1.0],
            [f32::NAN, 0.0, 0.0, 1.0],
        ];
        write_image(&img, &path).unwrap();
        let back = read_image(&path).unwrap();
        let b = |v: f32| (v * 255.0).round() as u32;
        // linear 0.5 -> sRGB 0.7354 -> 188; 0.2159 -> 0.5020 -> 128
        assert_eq!(
            [
                b(back.pixels[0][0]),
                b(back.pixels[0][1]),
                b(back.pixels[0][2])
            ],
            [0, 188, 255]
        );
        assert_eq!(
            [
                b(back.pixels[1][0]),
                b(back.pixels[1][1]),
                b(back.pixels[1][2])
            ],
            [128, 255, 0]
        );
        assert_eq!(b(back.pixels[2][0]), 0);
        assert!((srgb_to_linear(linear_to_srgb(0.3)) - 0.3).abs() < 1e-6);
    }

    #[test]
    fn errors_name_the_path() {
        let dir = tempfile::tempdir().unwrap();
        let e = write_image(&sample_image(), &dir.path().join("a.tiff"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("a.tiff") && e.contains("unsupported"), "{e}");
        let e = write_image(&sample_image(), &dir.path().join("no/such/dir/a.exr"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("no/such/dir/a.exr"), "{e}");
        let bad = dir.path().join("bad.exr");
        std::fs::write(&bad, b"this is not an exr file").unwrap();
        let e = read_image(&bad).unwrap_err().to_string();
        assert!(e.contains("bad.exr"), "{e}");
        // A truncated real file.
        let good = dir.path().join("good.exr");
        write_image(&sample_image(), &good).unwrap();
        let bytes = std::fs::read(&good).unwrap();
        let cut = dir.path().join("cut.exr");
        std::fs::write(&cut, &bytes[..bytes.len() / 2]).unwrap();
        let e = read_image(&cut).unwrap_err().to_string();
        assert!(e.contains("cut.exr: not a valid OpenEXR file"), "{e}");
        let badpng = dir.path().join("bad.png");
        std::fs::write(&badpng, b"\x89PNG\r\n\x1a\nbroken").unwrap();
        assert!(
            read_image(&badpng)
                .unwrap_err()
                .to_string()
                .contains("bad.png")
        );
    }

    #[test]
    fn partial_name_is_marked() {
        assert_eq!(
            partial_output_path(Path::new("out/x.exr")),
            PathBuf::from("out/x.partial.exr")
        );
    }
}

#[cfg(test)]
mod window_tests {
    use super::*;

    #[test]
    fn a_crop_is_the_data_window_inside_the_full_display_window() {
        let dir = tempfile::tempdir().unwrap();
        let mut img = Image::new(5, 3, false);
        img.pixels[7] = [1.0, 2.0, 3.0, 1.0];
        let window = ImageWindow {
            full: [20, 10],
            origin: [4, 6],
        };
        let path = dir.path().join("crop.exr");
        write_image_in(&img, &path, Some(window)).unwrap();
        let meta = exr::meta::MetaData::read_from_file(&path, false).unwrap();
        let h = &meta.headers[0];
        assert_eq!(h.shared_attributes.display_window.position.x(), 0);
        assert_eq!(h.shared_attributes.display_window.position.y(), 0);
        assert_eq!(h.shared_attributes.display_window.size.x(), 20);
        assert_eq!(h.shared_attributes.display_window.size.y(), 10);
        assert_eq!(h.own_attributes.layer_position.x(), 4);
        assert_eq!(h.own_attributes.layer_position.y(), 6);
        assert_eq!((h.layer_size.x(), h.layer_size.y()), (5, 3));
        // The pixels read back are the crop's.
        let back = read_image(&path).unwrap();
        assert_eq!((back.width, back.height), (5, 3));
        assert_eq!(back.pixels, img.pixels);
        // A PNG stays crop-sized.
        let png = dir.path().join("crop.png");
        write_image_in(&img, &png, Some(window)).unwrap();
        let back = read_image(&png).unwrap();
        assert_eq!((back.width, back.height), (5, 3));
        // The whole frame as its own window writes the same bytes as no window.
        let whole = ImageWindow {
            full: [5, 3],
            origin: [0, 0],
        };
        assert_eq!(
            encode_exr_in(&img, Some(whole)).unwrap(),
            encode_exr(&img).unwrap()
        );
    }
}

#[cfg(test)]
mod exr_bytes_tests {
    use super::*;

    #[test]
    fn exr_encoding_is_byte_deterministic() {
        // Large enough for many compressed chunks, with values that compress unevenly.
        let mut img = Image::new(640, 480, false);
        for (i, p) in img.pixels.iter_mut().enumerate() {
            let v = ((i as u32).wrapping_mul(2654435761) >> 8) as f32 / (1u32 << 24) as f32;
            *p = [v, v * 0.5, if i % 7 == 0 { 0.0 } else { 1.0 - v }, 1.0];
        }
        let first = encode_exr(&img).unwrap();
        for _ in 0..4 {
            assert!(
                encode_exr(&img).unwrap() == first,
                "EXR bytes differ between encodings"
            );
        }
    }
}

#[cfg(all(test, unix))]
mod special_file_tests {
    use super::*;
    use std::os::unix::fs::FileTypeExt;

    #[test]
    fn writing_to_dev_null_keeps_the_device() {
        write_atomically(Path::new("/dev/null"), b"bytes").unwrap();
        let md = std::fs::metadata("/dev/null").unwrap();
        assert!(
            md.file_type().is_char_device(),
            "/dev/null was replaced by a file"
        );
    }

    #[test]
    fn a_folder_is_refused() {
        let d = tempfile::tempdir().unwrap();
        let err = write_atomically(d.path(), b"x").unwrap_err().to_string();
        assert!(err.contains("folder"), "{err}");
    }

    #[test]
    fn regular_files_are_replaced_whole() {
        let d = tempfile::tempdir().unwrap();
        let p = d.path().join("a.txt");
        std::fs::write(&p, b"old old old").unwrap();
        write_atomically(&p, b"new").unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"new");
        let leftovers = std::fs::read_dir(d.path()).unwrap().count();
        assert_eq!(leftovers, 1, "temporary file left behind");
    }
}
