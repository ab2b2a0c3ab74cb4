//! The blue-noise pmj02 sampler: progressive (0,2) strata kept, minimum
//! distances larger than plain pmj02's, and the sampler's pixels.

use crate::common::make;
use nyquist_sampling::ParamValue;
use nyquist_sampling::base2::is_02_net;
use nyquist_sampling::pmj02::pmj02_tables;
use nyquist_sampling::pmj02bn::{pmj02bn_tables, torus_distance_sq};
use nyquist_sampling::radical_inverse::bits_to_f32;

/// Smallest toroidal distance between the points (brute force).
fn min_distance(pts: &[[u32; 2]]) -> f64 {
    let mut best = f64::INFINITY;
    for (a, &p) in pts.iter().enumerate() {
        for &q in &pts[a + 1..] {
            best = best.min(torus_distance_sq(p, q));
        }
    }
    best.sqrt()
}

/// Mean over the tables of the minimum distance of the first `n` points,
/// scaled by √n (so that a value is comparable across n: a hexagonal
/// lattice, the densest packing, has √n·d = (2/√3)^½ ≈ 1.075).
fn mean_scaled_min_distance(tables: &[Vec<[u32; 2]>], n: usize) -> f64 {
    tables
        .iter()
        .map(|t| min_distance(&t[..n]) * (n as f64).sqrt())
        .sum::<f64>()
        / tables.len() as f64
}

#[test]
fn pmj02bn_prefixes_are_nets() {
    for table in pmj02bn_tables() {
        for m in 0..=12u32 {
            assert!(is_02_net(&table[..1 << m], m), "m {m}");
        }
    }
    assert_ne!(pmj02bn_tables()[0][1], pmj02bn_tables()[1][1]);
}

/// Recorded with `NYQUIST_PRINT_DISTANCES=1 cargo test --release -p nyquist-sampling
/// --test it pmj02bn -- --nocapture` (see the crate README): mean over the 8
/// tables of √N × the minimum toroidal distance of the first N = 2^k points.
#[test]
fn pmj02bn_prefixes_are_farther_apart_than_pmj02() {
    let print = std::env::var_os("NYQUIST_PRINT_DISTANCES").is_some();
    let mut log_ratio = 0.0;
    for k in 1..=12u32 {
        let n = 1usize << k;
        let bn = mean_scaled_min_distance(pmj02bn_tables(), n);
        let plain = mean_scaled_min_distance(pmj02_tables(), n);
        let worst = |tables: &[Vec<[u32; 2]>]| {
            tables
                .iter()
                .map(|t| min_distance(&t[..n]) * (n as f64).sqrt())
                .fold(f64::INFINITY, f64::min)
        };
        let (bn_worst, plain_worst) = (worst(pmj02bn_tables()), worst(pmj02_tables()));
        if print {
            println!(
                "| {n} | {plain:.3} | {bn:.3} | {:.2} | {plain_worst:.3} | {bn_worst:.3} |",
                bn / plain
            );
        }
        // Larger on average over the tables, by a margin.
        // Larger on average over the tables at every N.
        assert!(bn > plain, "N {n}: pmj02bn {bn:.3} vs pmj02 {plain:.3}");
        log_ratio += (bn / plain).ln();
    }
    // By about a quarter over N = 2 … 4096 (geometric mean of the ratios;
    // 1.26 when recorded: the gain is large up to N = 32 and at 128 and 4096,
    // small at 64 and 512, where the strata leave few valid cells).
    let gain = (log_ratio / 12.0).exp();
    assert!(gain > 1.2, "geometric mean gain {gain:.3}");
}

#[test]
fn pmj02bn_pixels_are_progressive_nets_of_the_tables() {
    // The film samples of a pixel: every power-of-two prefix is a net, and the
    // pixel's points are table points under a distance-preserving symmetry.
    let sym = [("randomization", ParamValue::Str("symmetry".into()))];
    let mut s = make("pmj02bn", &sym, 256, [8, 8], 4);
    for pixel in [[2, 5], [7, 0]] {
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
        for m in 0..=8u32 {
            assert!(is_02_net(&pts[..1 << m], m), "pixel {pixel:?} prefix m {m}");
        }
        let found = pmj02bn_tables().iter().any(|t| {
            (0..32).any(|sym| {
                (0..256).all(|i| {
                    let q = nyquist_sampling::pmj02bn::symmetry(t[i], sym);
                    [bits_to_f32(q[0]), bits_to_f32(q[1])]
                        == [bits_to_f32(pts[i][0]), bits_to_f32(pts[i][1])]
                })
            })
        });
        assert!(found, "pixel {pixel:?}: not a table under a symmetry");
    }
}

#[test]
fn pmj02bn_rotation_keeps_the_tables_distances() {
    // Default randomisation: a Cranley–Patterson rotation of a table, whose
    // toroidal distances are those of the table (to f32 rounding).
    let mut s = make("pmj02bn", &[], 64, [8, 8], 4);
    for pixel in [[1, 1], [6, 3]] {
        s.start_pixel(pixel);
        let pts: Vec<[u32; 2]> = (0..64)
            .map(|i| {
                s.start_sample(i);
                let f = s.camera_sample().film;
                [
                    (f[0] as f64 * 4_294_967_296.0) as u32,
                    (f[1] as f64 * 4_294_967_296.0) as u32,
                ]
            })
            .collect();
        let d = min_distance(&pts);
        let matches = pmj02bn_tables()
            .iter()
            .any(|t| (min_distance(&t[..64]) - d).abs() < 1e-6);
        assert!(matches, "pixel {pixel:?}: min distance {d} is no table's");
    }
}
