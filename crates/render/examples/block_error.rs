//! Block-mean error of an image against a reference, as the pbrt-v1
//! reference tests measure it (`tests/it/references.rs`): values clamped to
//! [0, 1], averaged over `block`×`block` blocks, of the grey value
//! (r+g+b)/3 and of each channel. Prints the whole-image mean ratio, the
//! relative RMS of the block means (RMS of the differences over the
//! reference's mean) and their relative L1 (mean absolute difference over
//! the reference's mean).
//! An optional fourth argument `x0,y0,x1,y1` restricts the blocks to a
//! pixel rectangle.
//! `cargo run --release -p nyquist-render --example block_error -- ours.exr ref.exr 8 [x0,y0,x1,y1]`
use nyquist_render::read_image;

fn blocks(
    img: &nyquist_render::Image,
    b: usize,
    channel: Option<usize>,
    rect: [usize; 4],
) -> Vec<f64> {
    let mut out = Vec::new();
    let [x0, y0, x1, y1] = rect;
    for by in y0 / b..y1.min(img.height) / b {
        for bx in x0 / b..x1.min(img.width) / b {
            let mut s = 0.0;
            for y in by * b..(by + 1) * b {
                for x in bx * b..(bx + 1) * b {
                    let p = img.get(x, y);
                    s += match channel {
                        Some(c) => p[c].clamp(0.0, 1.0) as f64,
                        None => (0..3).map(|c| p[c].clamp(0.0, 1.0) as f64).sum::<f64>() / 3.0,
                    };
                }
            }
            out.push(s / (b * b) as f64);
        }
    }
    out
}

fn main() {
    let a: Vec<String> = std::env::args().skip(1).collect();
    let ours = read_image(std::path::Path::new(&a[0])).unwrap();
    let reference = read_image(std::path::Path::new(&a[1])).unwrap();
    let b: usize = a.get(2).map(|s| s.parse().unwrap()).unwrap_or(8);
    let rect: [usize; 4] = match a.get(3) {
        Some(r) => {
            let v: Vec<usize> = r.split(',').map(|x| x.parse().unwrap()).collect();
            [v[0], v[1], v[2], v[3]]
        }
        None => [0, 0, ours.width, ours.height],
    };
    for (name, ch) in [
        ("grey", None),
        ("red", Some(0)),
        ("green", Some(1)),
        ("blue", Some(2)),
    ] {
        let (x, y) = (blocks(&ours, b, ch, rect), blocks(&reference, b, ch, rect));
        let n = x.len() as f64;
        let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
        let rms = (x
            .iter()
            .zip(&y)
            .map(|(p, q)| (p - q) * (p - q))
            .sum::<f64>()
            / n)
            .sqrt();
        let l1 = x.iter().zip(&y).map(|(p, q)| (p - q).abs()).sum::<f64>() / n;
        println!(
            "{name:5}: mean ratio {:.4}  {b}x{b} block rel. RMS {:.4}  rel. L1 {:.4}",
            mx / my,
            rms / my,
            l1 / my
        );
    }
}
