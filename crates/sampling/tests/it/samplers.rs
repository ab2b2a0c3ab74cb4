//! Properties every registered sampler must have: [0,1) ranges, order
//! independence, per-dimension uniformity, decorrelation across pixels where
//! claimed, and correct integration inside a real estimator loop.

use crate::common::*;
use nyquist_sampling::{
    ParamValue, Sampler, SamplerContext, SamplerError, SamplerParams, create_sampler, dims,
};

/// All values a pixel's samples produce: camera sample, one 1D and one 2D
/// array, then `extra` values from get_1d/get_2d alternately.
fn pixel_values(
    s: &mut dyn Sampler,
    pixel: [i32; 2],
    a1: nyquist_sampling::ArrayId,
    a2: nyquist_sampling::ArrayId,
    extra: usize,
) -> Vec<f32> {
    let mut out = Vec::new();
    s.start_pixel(pixel);
    for i in 0..s.pixel_sample_count() {
        s.start_sample(i);
        let cs = s.camera_sample();
        out.extend([cs.film[0], cs.film[1], cs.time, cs.lens[0], cs.lens[1]]);
        out.extend_from_slice(s.array_1d(a1));
        for v in s.array_2d(a2) {
            out.extend(v);
        }
        for k in 0..extra {
            if k % 2 == 0 {
                out.push(s.get_1d());
            } else {
                out.extend(s.get_2d());
            }
        }
    }
    out
}

#[test]
fn values_are_in_unit_interval_and_independent_of_pixel_order() {
    for (name, params) in configurations() {
        let lbl = label(name, &params);
        let mut a = make(name, &params, 16, [32, 32], 7);
        let n1 = a.round_count(8);
        let n2 = a.round_count(16);
        let a1 = a.request_1d_array(n1);
        let a2 = a.request_2d_array(n2);
        let pixels: Vec<[i32; 2]> = (0..12)
            .flat_map(|y| (0..12).map(move |x| [x - 2, y - 2]))
            .collect();
        let forward: Vec<Vec<f32>> = pixels
            .iter()
            .map(|&p| pixel_values(a.as_mut(), p, a1, a2, 12))
            .collect();
        for (p, vals) in pixels.iter().zip(&forward) {
            for &v in vals {
                assert!((0.0..1.0).contains(&v), "{lbl}: pixel {p:?} value {v}");
            }
        }
        // A clone visiting the pixels in reverse order gives the same values.
        let mut b = a.clone_box();
        for (p, vals) in pixels.iter().zip(&forward).rev() {
            assert_eq!(
                &pixel_values(b.as_mut(), *p, a1, a2, 12),
                vals,
                "{lbl}: pixel {p:?}"
            );
        }
        // A fresh sampler with the same seed, visiting only one pixel, agrees too.
        let mut c = make(name, &params, 16, [32, 32], 7);
        let c1 = c.request_1d_array(n1);
        let c2 = c.request_2d_array(n2);
        assert_eq!(
            pixel_values(c.as_mut(), pixels[77], c1, c2, 12),
            forward[77],
            "{lbl}"
        );
        // A different seed changes the values, unless the sampler is deterministic.
        let deterministic = (name == "hammersley"
            && params
                .iter()
                .any(|(_, v)| *v == ParamValue::Str("offset".into())))
            || name == "sobol";
        let mut d = make(name, &params, 16, [32, 32], 8);
        let d1 = d.request_1d_array(n1);
        let d2 = d.request_2d_array(n2);
        let other = pixel_values(d.as_mut(), pixels[77], d1, d2, 12);
        if deterministic {
            assert_eq!(other, forward[77], "{lbl}: seed should not matter");
        } else {
            assert_ne!(other, forward[77], "{lbl}: seed has no effect");
        }
    }
}

/// Chi-square statistic of `values` in `bins` equal bins.
fn chi_square(values: &[f32], bins: usize) -> f64 {
    let mut counts = vec![0u32; bins];
    for &v in values {
        counts[((v as f64 * bins as f64) as usize).min(bins - 1)] += 1;
    }
    let e = values.len() as f64 / bins as f64;
    counts.iter().map(|&c| (c as f64 - e).powi(2) / e).sum()
}

#[test]
fn every_dimension_up_to_64_is_uniform() {
    // One value per pixel (sample index rotating with the pixel, so every index
    // is used) over 64 × 64 pixels: for samplers randomised per pixel these are
    // independent uniform values; for global sequences they are
    // low-discrepancy. 32 bins, 31 degrees of freedom: P(χ² > 70) < 1e-4.
    const BOUND: f64 = 70.0;
    for (name, params) in configurations() {
        if cell_centred(name, &params) {
            continue; // a grid of cell centres; tested exactly in tests/patterns.rs
        }
        if few_variants(name, &params) {
            continue; // 256 point sets by design; its nets are tested in tests/pmj02bn.rs
        }
        let lbl = label(name, &params);
        for two_d in [false, true] {
            let mut s = make(name, &params, 16, [64, 64], 3);
            let mut per_dim: Vec<Vec<f32>> = vec![Vec::new(); 64];
            if name == "bestcandidate" {
                // Its camera dimensions repeat with the 16 × 16-pixel table tile:
                // test them on all samples of one tile (the 4096 table points).
                for py in 0..16 {
                    for px in 0..16 {
                        s.start_pixel([px, py]);
                        for i in 0..s.pixel_sample_count() {
                            s.start_sample(i);
                            let cs = s.camera_sample();
                            let v = [cs.film[0], cs.film[1], cs.time, cs.lens[0], cs.lens[1]];
                            for (d, v) in v.into_iter().enumerate() {
                                per_dim[d].push(v);
                            }
                        }
                    }
                }
            }
            // Global sequences (one sequence over the image) are tested on all
            // their samples of 64 × 64 pixels: a prefix-like low-discrepancy set.
            let global =
                matches!(name, "halton" | "sobol" | "zsobol") || hammersley_offset(name, &params);
            let side = 64;
            for py in 0..side {
                for px in 0..side {
                    s.start_pixel([px, py]);
                    let n = s.pixel_sample_count();
                    if n == 0 {
                        continue;
                    }
                    let pixel_index = (py * 64 + px) as u64;
                    let k =
                        ((pixel_index.wrapping_mul(0x9e37_79b9_7f4a_7c15) >> 40) % n as u64) as u32;
                    let indices = if global { 0..n } else { k..k + 1 };
                    for i in indices {
                        s.start_sample(i);
                        let cs = s.camera_sample();
                        if name != "bestcandidate" {
                            let v = [cs.film[0], cs.film[1], cs.time, cs.lens[0], cs.lens[1]];
                            for (d, v) in v.into_iter().enumerate() {
                                per_dim[d].push(v);
                            }
                        }
                        while (s.current_dimension() as usize) < 64 {
                            let d = s.current_dimension() as usize;
                            if two_d && d + 1 < 64 {
                                let v = s.get_2d();
                                per_dim[d].push(v[0]);
                                per_dim[d + 1].push(v[1]);
                            } else {
                                per_dim[d].push(s.get_1d());
                            }
                        }
                    }
                }
            }
            for (d, vals) in per_dim.iter().enumerate() {
                if (d == 0 && hammersley_offset(name, &params)) || (d < 2 && name == "maxmindist") {
                    continue; // the same grid points in every pixel: tested in tests/patterns.rs
                }
                if unrandomised_per_pixel(name, &params) {
                    // Every value is one of the 16 multiples of 1/16, and all occur.
                    let mut seen = [false; 16];
                    for &v in vals {
                        let k = v * 16.0;
                        assert_eq!(k.fract(), 0.0, "{lbl}: dimension {d}: {v}");
                        seen[k as usize] = true;
                    }
                    assert!(seen.iter().all(|&s| s), "{lbl}: dimension {d}");
                    continue;
                }
                assert!(
                    vals.len() > 3500,
                    "{lbl}: dim {d} has {} values",
                    vals.len()
                );
                let chi2 = chi_square(vals, 32);
                assert!(
                    chi2 < BOUND,
                    "{lbl} (2d: {two_d}): dimension {d}: χ² = {chi2:.1}"
                );
            }
        }
    }
}

/// Sample correlation coefficient.
fn correlation(a: &[f32], b: &[f32]) -> f64 {
    let n = a.len() as f64;
    let ma = a.iter().map(|&v| v as f64).sum::<f64>() / n;
    let mb = b.iter().map(|&v| v as f64).sum::<f64>() / n;
    let (mut sab, mut saa, mut sbb) = (0.0, 0.0, 0.0);
    for (&x, &y) in a.iter().zip(b) {
        let (x, y) = (x as f64 - ma, y as f64 - mb);
        sab += x * y;
        saa += x * x;
        sbb += y * y;
    }
    sab / (saa * sbb).sqrt()
}

#[test]
fn randomised_samplers_decorrelate_neighbouring_pixels() {
    for (name, params) in configurations() {
        if !decorrelated_across_pixels(name, &params) {
            continue;
        }
        let lbl = label(name, &params);
        let mut s = make(name, &params, 16, [128, 128], 5);
        for dim in [0u32, 2, 3, 7, 8, 20] {
            let mut a = Vec::new();
            let mut b = Vec::new();
            for y in 0..40 {
                for x in 0..50 {
                    let mut value = |p: [i32; 2]| {
                        s.start_pixel(p);
                        s.start_sample(3);
                        s.camera_sample();
                        let mut v = [0.0; 5];
                        s.start_sample(3);
                        let cs = s.camera_sample();
                        v[0] = cs.film[0];
                        v[2] = cs.time;
                        v[3] = cs.lens[0];
                        if dim < 5 {
                            return v[dim as usize];
                        }
                        while s.current_dimension() < dim {
                            s.get_1d();
                        }
                        s.get_1d()
                    };
                    a.push(value([2 * x, y]));
                    b.push(value([2 * x + 1, y]));
                }
            }
            let r = correlation(&a, &b);
            // 2000 pairs: the standard error of r is about 0.022.
            assert!(
                r.abs() < 0.1,
                "{lbl}: dimension {dim}: neighbour correlation {r:.3}"
            );
        }
    }
}

/// Integrates f(film, time, light) = (1 + x)(1 + y²) · (1 + t) · mean_j 3u_j²(v_j + 1/2)
/// over each pixel, whose exact value is 2 · 1.5 · 1 = 3.
fn integrate(s: &mut dyn Sampler, pixels: usize) -> (f64, f64) {
    let n_light = s.round_count(16);
    let light = s.request_2d_array(n_light);
    let (mut sum, mut sum_sq) = (0.0, 0.0);
    for p in 0..pixels as i32 {
        s.start_pixel([p % 37, p / 37]);
        let n = s.pixel_sample_count();
        let mut est = 0.0;
        for i in 0..n {
            s.start_sample(i);
            let cs = s.camera_sample();
            let (x, y, t) = (cs.film[0] as f64, cs.film[1] as f64, cs.time as f64);
            let g = (1.0 + x) * (1.0 + y * y) * (1.0 + t);
            let h: f64 = s
                .array_2d(light)
                .iter()
                .map(|l| 3.0 * (l[0] as f64).powi(2) * (l[1] as f64 + 0.5))
                .sum::<f64>()
                / n_light as f64;
            est += g * h;
        }
        let est = if n > 0 { est / n as f64 } else { 3.0 };
        sum += est;
        sum_sq += (est - 3.0).powi(2);
    }
    (sum / pixels as f64, (sum_sq / pixels as f64).sqrt())
}

/// Integrates only the film part, (1 + x)(1 + y²), exact value 2.
fn integrate_film(s: &mut dyn Sampler, pixels: usize) -> f64 {
    let mut sum_sq = 0.0;
    for p in 0..pixels as i32 {
        s.start_pixel([p % 37, p / 37]);
        let n = s.pixel_sample_count();
        let mut est = 0.0;
        for i in 0..n {
            s.start_sample(i);
            let cs = s.camera_sample();
            let (x, y) = (cs.film[0] as f64, cs.film[1] as f64);
            est += (1.0 + x) * (1.0 + y * y);
        }
        let est = if n > 0 { est / n as f64 } else { 2.0 };
        sum_sq += (est - 2.0).powi(2);
    }
    (sum_sq / pixels as f64).sqrt()
}

/// The error of the film part, (1 + x)(1 + y²) with exact value 2, for the
/// 16 points `point(0..16)`.
fn film_error_of(point: impl Fn(u32) -> [f32; 2]) -> f64 {
    let sum: f64 = (0..16)
        .map(|i| {
            let [x, y] = point(i).map(|c| c as f64);
            (1.0 + x) * (1.0 + y * y)
        })
        .sum();
    sum / 16.0 - 2.0
}

#[test]
fn every_sampler_integrates_a_smooth_function() {
    let mut random = make("random", &[], 16, [64, 64], 11);
    let (_, random_rms) = integrate(random.as_mut(), 400);
    let random_film = integrate_film(make("random", &[], 16, [64, 64], 11).as_mut(), 400);
    for (name, params) in configurations() {
        let lbl = label(name, &params);
        let mut s = make(name, &params, 16, [64, 64], 11);
        let (mean, rms) = integrate(s.as_mut(), 400);
        // The mean of 400 pixel estimates: random sampling's standard error is
        // about random_rms / 20; allow 5 of those. maxmindist's film pattern is
        // pbrt-v3's unrandomised net (i/N, C i), the same in every pixel: its
        // error is the deterministic quadrature error of a 16-point net
        // anchored at the origin, below 1/N relative.
        let tolerance = if name == "maxmindist" {
            3.0 / 16.0
        } else {
            5.0 * random_rms / 20.0
        };
        if unrandomised_per_pixel(name, &params) {
            // The same points, anchored at 0, in every pixel: the error does
            // not average out, and the increasing integrand is underestimated.
            assert!(
                mean < 3.0 - tolerance,
                "{lbl}: mean {mean:.4} (random rms {random_rms:.4})"
            );
        } else {
            assert!(
                (mean - 3.0).abs() < tolerance,
                "{lbl}: mean {mean:.4} (random rms {random_rms:.4})"
            );
        }
        let film = integrate_film(make(name, &params, 16, [64, 64], 11).as_mut(), 400);
        if name == "random" {
            continue;
        }
        if name == "maxmindist" {
            // Deterministic: every pixel has the error of the net (i/N, C i) itself.
            let m = nyquist_sampling::low_discrepancy::max_min_dist_matrices();
            let c = &m[4];
            let error = film_error_of(|i| {
                let y = nyquist_sampling::base2::generator_multiply(c, i as u64);
                [
                    i as f32 / 16.0,
                    nyquist_sampling::radical_inverse::bits_to_f32(y),
                ]
            });
            assert!(
                (film - error.abs()).abs() < 1e-6,
                "{lbl}: film rms {film} vs net error {error}"
            );
            continue;
        }
        if unrandomised_per_pixel(name, &params) {
            // Deterministic too: every pixel's film points are the first 16
            // Sobol' points of dimensions 0 and 1.
            let sobol = nyquist_sampling::sobol::sobol_f32;
            let error = film_error_of(|i| [sobol(i as u64, 0, 0), sobol(i as u64, 1, 0)]);
            assert!(
                (film - error.abs()).abs() < 1e-6,
                "{lbl}: film rms {film} vs net error {error}"
            );
            continue;
        }
        // Every pattern stratifies the film better than independent samples.
        assert!(
            film < 0.5 * random_film,
            "{lbl}: film rms {film:.5} vs random {random_film:.5}"
        );
        if name == "hammersley" {
            // The study's n-dimensional Hammersley: the 16 light samples come
            // from dimensions 5–36, radical inverses in bases 13 … 151 > spp,
            // which for i < 16 are just i/b: all light coordinates of a pixel
            // move together with the sample index — the study's correlation.
            // Per pixel it does worse than independent samples (the shadow
            // artifact as a number), with rotations as without.
            assert!(
                rms > random_rms,
                "{lbl}: rms {rms:.4} vs random {random_rms:.4}"
            );
        } else if name != "bestcandidate" {
            // Stratified and low-discrepancy patterns beat independent samples per pixel.
            assert!(
                rms < 0.8 * random_rms,
                "{lbl}: per-pixel rms {rms:.4} vs random {random_rms:.4}"
            );
        }
    }
}

#[test]
fn registry_checks_names_and_parameters() {
    let ctx = SamplerContext::default();
    for info in nyquist_sampling::sampler_infos() {
        for name in std::iter::once(info.name).chain(info.aliases.iter().copied()) {
            let s = create_sampler(name, &SamplerParams::new(), ctx).unwrap();
            assert_eq!(s.samples_per_pixel(), 16, "{name}: default pixelsamples");
        }
        let bad = SamplerParams::new().with("nosuchparam", ParamValue::Int(1));
        let err = create_sampler(info.name, &bad, ctx)
            .err()
            .expect("unknown parameter rejected");
        assert!(err.to_string().contains("nosuchparam"), "{err}");
    }
    let err = create_sampler("nosuch", &SamplerParams::new(), ctx)
        .err()
        .unwrap();
    assert!(err.to_string().contains("unknown sampler"));
    let p = SamplerParams::new().with("scramble", ParamValue::Str("owen".into()));
    let err = create_sampler("lowdiscrepancy", &p, ctx).err().unwrap();
    assert!(
        err.to_string().contains("sobol, larcher-pillichshammer"),
        "{err}"
    );
    let p = SamplerParams::new().with("jitter", ParamValue::Int(1));
    assert_eq!(
        create_sampler("stratified", &p, ctx).err(),
        Some(SamplerError::BadParameter {
            sampler: "stratified".into(),
            param: "jitter".into(),
            message: "expected bool, got integer".into(),
        })
    );
    let p = SamplerParams::new()
        .with("xsamples", ParamValue::Int(3))
        .with("ysamples", ParamValue::Int(2));
    assert_eq!(
        create_sampler("stratified", &p, ctx)
            .unwrap()
            .samples_per_pixel(),
        6
    );
    let p = SamplerParams::new().with("pixelsamples", ParamValue::Int(8));
    assert_eq!(
        create_sampler("stratified", &p, ctx)
            .unwrap()
            .samples_per_pixel(),
        8
    );
    let p = SamplerParams::new()
        .with("xsamples", ParamValue::Int(2))
        .with("ysamples", ParamValue::Int(3));
    assert_eq!(
        create_sampler("random", &p, ctx)
            .unwrap()
            .samples_per_pixel(),
        6
    );
    let p = SamplerParams::new().with("pixelsamples", ParamValue::Int(5));
    assert_eq!(
        create_sampler("lowdiscrepancy", &p, ctx)
            .unwrap()
            .samples_per_pixel(),
        8
    );
    // The "uniform" name does not take jitter.
    let p = SamplerParams::new().with("jitter", ParamValue::Bool(true));
    assert_eq!(
        create_sampler("uniform", &p, ctx).err().map(|e| e.to_string()),
        Some(
            "sampler \"uniform\" has no parameter \"jitter\" (its parameters: xsamples, ysamples, pixelsamples, dimensions, seed)"
                .to_string()
        )
    );
    assert_eq!(dims::CAMERA, 5);
}

/// Correlation of the per-pixel integration errors of horizontally adjacent
/// pixels over a 64 × 64 image (film integrand sin(6x) cos(5y) + xy).
fn neighbour_error_correlation(name: &str, spp: i64) -> f64 {
    let mut s = make(name, &[], spp, [64, 64], 5);
    let exact = ((1.0 - 6.0f64.cos()) / 6.0) * (5.0f64.sin() / 5.0) + 0.25;
    let mut e = vec![0f64; 64 * 64];
    for y in 0..64 {
        for x in 0..64 {
            s.start_pixel([x, y]);
            let n = s.pixel_sample_count();
            let mut est = 0.0;
            for i in 0..n {
                s.start_sample(i);
                let f = s.camera_sample().film;
                let (a, b) = (f[0] as f64, f[1] as f64);
                est += (a * 6.0).sin() * (b * 5.0).cos() + a * b;
            }
            e[(y * 64 + x) as usize] = est / n as f64 - exact;
        }
    }
    let num: f64 = (0..64)
        .flat_map(|y| (0..63).map(move |x| (y, x)))
        .map(|(y, x)| e[y * 64 + x] * e[y * 64 + x + 1])
        .sum();
    let den: f64 = e.iter().map(|v| v * v).sum();
    num / den * 64.0 / 63.0
}

#[test]
fn zsobol_spreads_error_as_blue_noise() {
    // Ahmed & Wonka's Morton ordering gives neighbouring pixels complementary
    // blocks of one sequence: their errors are anti-correlated. Padded Sobol'
    // randomises each pixel independently: no correlation (standard error of
    // r over 4032 pairs ≈ 0.016).
    for spp in [4, 16] {
        let z = neighbour_error_correlation("zsobol", spp);
        assert!(z < -0.06, "zsobol spp {spp}: r = {z:.3}");
        let p = neighbour_error_correlation("paddedsobol", spp);
        assert!(p.abs() < 0.06, "paddedsobol spp {spp}: r = {p:.3}");
    }
}

#[test]
fn sample_indices_beyond_the_count_still_give_valid_values() {
    // Progressive renderers may ask for more samples than configured.
    for (name, params) in configurations() {
        let lbl = label(name, &params);
        let mut s = make(name, &params, 4, [16, 16], 2);
        let a = s.request_2d_array(4);
        s.start_pixel([3, 3]);
        for i in [4u32, 5, 17, 1000] {
            s.start_sample(i);
            let cs = s.camera_sample();
            for v in [
                cs.film[0],
                cs.film[1],
                cs.time,
                cs.lens[0],
                cs.lens[1],
                s.get_1d(),
            ]
            .into_iter()
            .chain(s.array_2d(a).iter().flatten().copied())
            {
                assert!((0.0..1.0).contains(&v), "{lbl}: index {i}: {v}");
            }
        }
    }
}

#[test]
fn global_sobol_neighbours_share_their_error() {
    // pbrt-v3's global Sobol' sampler is unscrambled: pixel p's film offsets
    // are the Sobol' points falling in p, and adjacent pixels get nearly the
    // same offset pattern, so their errors on a smooth film integrand are
    // strongly correlated (the issue measured r ≈ 0.86 at 4 spp; see the
    // crate README, question 3). Not a defect of the port: the same points.
    // At 16 spp the correlation is gone (r = -0.16 measured): only 4 spp is asserted.
    let print = std::env::var_os("NYQUIST_PRINT_CORRELATION").is_some();
    let spp = 4;
    let r = neighbour_error_correlation("sobol", spp);
    if print {
        println!("sobol spp {spp}: r = {r:.3}");
    }
    assert!(r > 0.5, "sobol spp {spp}: r = {r:.3}");
}

/// `camera_sample` (which a sampler may override, as `random` does) gives
/// the values and leaves the dimension that its definition's calls —
/// `get_2d`, `get_1d`, `get_2d` — give, at a sample's start and elsewhere.
#[test]
fn camera_samples_are_the_calls_they_stand_for() {
    for (name, params) in configurations() {
        let lbl = label(name, &params);
        let mut a = make(name, &params, 16, [32, 32], 3);
        let n = a.round_count(4);
        let arr = a.request_2d_array(n);
        for pixel in [[0, 0], [5, 9]] {
            for index in [0, 1, 7] {
                for skip in [0, 1, 5] {
                    let mut b = a.clone_box();
                    for s in [&mut a, &mut b] {
                        s.start_pixel(pixel);
                        s.start_sample(index);
                        for _ in 0..skip {
                            s.get_1d();
                        }
                    }
                    let cs = a.camera_sample();
                    let (film, time, lens) = (b.get_2d(), b.get_1d(), b.get_2d());
                    let at = format!("{lbl}: pixel {pixel:?} sample {index} after {skip}");
                    assert_eq!((cs.film, cs.time, cs.lens), (film, time, lens), "{at}");
                    assert_eq!(a.current_dimension(), b.current_dimension(), "{at}");
                    assert_eq!(a.get_2d(), b.get_2d(), "{at}: the next value");
                    assert_eq!(a.array_2d(arr), b.array_2d(arr), "{at}: the array");
                }
            }
        }
    }
}

/// The random sampler's `get_1d_2d` (the lanes' draw per path vertex) is
/// `get_1d` then `get_2d`: the same values, dimension and next value, with
/// and without arrays, at the camera dimensions' end and later.
#[test]
fn random_get_1d_2d_is_the_two_calls() {
    use nyquist_sampling::random::RandomSampler;
    for arrays in [false, true] {
        let mut a = RandomSampler::new(16, 7);
        if arrays {
            a.request_1d_array(3);
            a.request_2d_array(2);
        }
        for index in [0, 5] {
            for skip in [0, 1, 4] {
                let mut b = a.clone();
                for s in [&mut a, &mut b] {
                    s.start_pixel([3, 11]);
                    s.start_sample(index);
                    s.camera_sample();
                    for _ in 0..skip {
                        s.get_1d();
                    }
                }
                let at = format!("arrays {arrays}, sample {index}, after {skip}");
                assert_eq!(a.get_1d_2d(), (b.get_1d(), b.get_2d()), "{at}");
                assert_eq!(a.current_dimension(), b.current_dimension(), "{at}");
                assert_eq!(a.get_1d(), b.get_1d(), "{at}: the next value");
            }
        }
    }
}
