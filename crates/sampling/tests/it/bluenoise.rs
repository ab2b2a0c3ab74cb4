//! The screen-space blue-noise samplers: `bluenoisesobol` (Heitz et al.
//! 2019, optimised keys) against white-noise Owen-scrambled Sobol'
//! (`paddedsobol`) and `zsobol` (Ahmed & Wonka 2020), on integrands that are
//! not the optimiser's test set.

use crate::common::make;
use nyquist_sampling::base2::is_02_net;

/// Per-pixel errors over a `side × side` image of integrating `f` over the
/// film offset with `spp` samples.
fn film_errors(
    name: &str,
    spp: i64,
    side: i32,
    seed: u64,
    f: &dyn Fn(f64, f64) -> f64,
    exact: f64,
) -> Vec<f64> {
    let mut s = make(name, &[], spp, [side as u32, side as u32], seed);
    let mut e = Vec::with_capacity((side * side) as usize);
    for y in 0..side {
        for x in 0..side {
            s.start_pixel([x, y]);
            let n = s.pixel_sample_count();
            let mut sum = 0.0;
            for i in 0..n {
                s.start_sample(i);
                let p = s.camera_sample().film;
                sum += f(p[0] as f64, p[1] as f64);
            }
            e.push(sum / n as f64 - exact);
        }
    }
    e
}

/// Share of the error's power passed by a 3 × 3 box blur (toroidal),
/// relative to white noise's (1/9): about 1 for independent errors, below for
/// blue noise.
fn low_pass_ratio(e: &[f64], side: usize) -> f64 {
    let at = |x: i64, y: i64| {
        e[y.rem_euclid(side as i64) as usize * side + x.rem_euclid(side as i64) as usize]
    };
    let mut low = 0.0;
    for y in 0..side as i64 {
        for x in 0..side as i64 {
            let mut b = 0.0;
            for dy in -1..=1 {
                for dx in -1..=1 {
                    b += at(x + dx, y + dy);
                }
            }
            low += (b / 9.0).powi(2);
        }
    }
    let total: f64 = e.iter().map(|v| v * v).sum();
    low / total * 9.0
}

fn mean_square(e: &[f64]) -> f64 {
    e.iter().map(|v| v * v).sum::<f64>() / e.len() as f64
}

#[test]
fn bluenoisesobol_film_pixels_are_progressive_nets() {
    let mut s = make("bluenoisesobol", &[], 256, [300, 200], 3);
    for pixel in [[0, 0], [129, 77], [299, 199]] {
        s.start_pixel(pixel);
        let pts: Vec<[u32; 2]> = (0..256)
            .map(|i| {
                s.start_sample(i);
                let f = s.camera_sample().film;
                [
                    (f[0] as f64 * 4_294_967_296.0) as u32,
                    (f[1] as f64 * 4_294_967_296.0) as u32,
                ]
            })
            .collect();
        for m in 0..=8 {
            assert!(is_02_net(&pts[..1 << m], m), "pixel {pixel:?} m {m}");
        }
    }
}

#[test]
fn optimised_keys_spread_the_error_as_blue_noise() {
    // A soft edge and a disk, neither among the optimiser's half-planes.
    let edge = |x: f64, y: f64| if 0.8 * x + 0.6 * y < 0.63 { 1.0 } else { 0.0 };
    let disk = |x: f64, y: f64| {
        if (x - 0.45).powi(2) + (y - 0.55).powi(2) < 0.1 {
            1.0
        } else {
            0.0
        }
    };
    let edge_area = nyquist_sampling::bluenoise_keys::clipped_area([0.8, 0.6], 0.63);
    let disk_area = std::f64::consts::PI * 0.1;
    let print = std::env::var_os("NYQUIST_PRINT_BLUE_NOISE").is_some();
    let mut failures = Vec::new();
    for spp in [1i64, 4, 16, 64] {
        for (fname, f, exact) in [
            ("edge", &edge as &dyn Fn(f64, f64) -> f64, edge_area),
            ("disk", &disk, disk_area),
        ] {
            let side = 128;
            let mut row = Vec::new();
            for name in ["bluenoisesobol", "paddedsobol", "zsobol"] {
                // Two seeds each: mean of the ratios and of the MSEs.
                let (mut ratio, mut mse) = (0.0, 0.0);
                for seed in [1, 2] {
                    let e = film_errors(name, spp, side, seed, f, exact);
                    ratio += low_pass_ratio(&e, side as usize) / 2.0;
                    mse += mean_square(&e) / 2.0;
                }
                row.push((name, ratio, mse));
            }
            if print {
                println!(
                    "| {fname} | {spp} | {} |",
                    row.iter()
                        .map(|(_, r, m)| format!("{r:.3} | {:.2e}", m.sqrt()))
                        .collect::<Vec<_>>()
                        .join(" | ")
                );
            }
            let (bn, pad) = (row[0], row[1]);
            // White noise: the blur keeps 1/9 of independent errors' power.
            if (pad.1 - 1.0).abs() > 0.15 {
                failures.push(format!("{fname} spp {spp}: paddedsobol {pad:?}"));
            }
            // Blue noise: much less at low frequencies …
            if bn.1 > low_pass_bound(spp) {
                failures.push(format!("{fname} spp {spp}: bluenoisesobol {bn:?}"));
            }
            // … at about the same mean square error.
            if bn.2 > 1.25 * pad.2 {
                failures.push(format!("{fname} spp {spp}: MSE {bn:?} vs {pad:?}"));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// The bound on `bluenoisesobol`'s low-pass ratio (white noise: 1). Recorded
/// with the shipped keys (`NYQUIST_PRINT_BLUE_NOISE=1 cargo test --release -p
/// nyquist-sampling --test it bluenoise -- --nocapture`, table in the crate
/// README): 0.37–0.66 up to 16 spp, 0.85–0.87 at 64 (the optimiser's 128
/// half-planes generalise less to other edges at higher counts).
fn low_pass_bound(spp: i64) -> f64 {
    if spp <= 16 { 0.7 } else { 0.9 }
}
