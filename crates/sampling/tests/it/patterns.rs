//! Exact pattern properties of each sampler: stratification, (0,m,2)-nets,
//! Hammersley's dimension layout and bases, Halton strata, best-candidate
//! sample counts and spacing, progressive pmj02 strata.

use crate::common::make;
use nyquist_sampling::base2::{generator_multiply, is_02_net, sobol2};
use nyquist_sampling::primes::PRIMES;
use nyquist_sampling::radical_inverse::{
    bits_to_f32, folded_radical_inverse_u32, radical_inverse_u32,
};
use nyquist_sampling::{ParamValue, Sampler};

fn s(v: &str) -> ParamValue {
    ParamValue::Str(v.to_string())
}

/// An f32 produced from a 32-bit fraction, back as that fraction (top 24 bits).
fn bits(v: f32) -> u32 {
    ((v as f64 * (1u64 << 24) as f64) as u32) << 8
}

/// The 2D values (dims `dim`, `dim + 1`) of all samples of a pixel.
fn pixel_points(smp: &mut dyn Sampler, pixel: [i32; 2], dim: u32) -> Vec<[u32; 2]> {
    smp.start_pixel(pixel);
    (0..smp.pixel_sample_count())
        .map(|i| {
            smp.start_sample(i);
            let cs = smp.camera_sample();
            let v = match dim {
                0 => cs.film,
                3 => cs.lens,
                _ => {
                    while smp.current_dimension() < dim {
                        smp.get_1d();
                    }
                    smp.get_2d()
                }
            };
            [bits(v[0]), bits(v[1])]
        })
        .collect()
}

#[test]
fn stratified_has_one_sample_per_stratum() {
    for (xs, ys, jitter) in [(4i64, 4i64, true), (3, 5, true), (4, 2, false)] {
        let params = vec![
            ("xsamples", ParamValue::Int(xs)),
            ("ysamples", ParamValue::Int(ys)),
            ("jitter", ParamValue::Bool(jitter)),
        ];
        let mut smp = make("stratified", &params, 0, [16, 16], 1);
        let n = (xs * ys) as usize;
        let arr1 = smp.request_1d_array(7);
        let arr2 = smp.request_2d_array(9);
        for pixel in [[0, 0], [5, 3], [-2, 7]] {
            smp.start_pixel(pixel);
            let mut film = vec![0u32; n];
            let mut lens = vec![0u32; n];
            let mut time = vec![0u32; n];
            let mut extra = vec![0u32; n];
            for i in 0..n as u32 {
                smp.start_sample(i);
                let cs = smp.camera_sample();
                let cell = |v: [f32; 2]| {
                    (v[1] as f64 * ys as f64) as usize * xs as usize
                        + (v[0] as f64 * xs as f64) as usize
                };
                film[cell(cs.film)] += 1;
                lens[cell(cs.lens)] += 1;
                time[(cs.time as f64 * n as f64) as usize] += 1;
                extra[(smp.get_1d() as f64 * n as f64) as usize] += 1;
                if !jitter {
                    for v in cs.film {
                        let k = v as f64 * xs.max(ys) as f64;
                        // cell centres: (k + 1/2) / n_axis for the axis' n
                        let ok = [xs, ys].iter().any(|&a| {
                            let t = v as f64 * a as f64 - 0.5;
                            (t - t.round()).abs() < 1e-6
                        });
                        assert!(ok, "uniform sample {v} is not a cell centre ({k})");
                    }
                }
                // Arrays: 1D stratified in 7 intervals, 2D a Latin hypercube of 9.
                let mut c1 = [0u32; 7];
                for &v in smp.array_1d(arr1) {
                    c1[(v as f64 * 7.0) as usize] += 1;
                }
                assert_eq!(c1, [1; 7]);
                let (mut cx, mut cy) = ([0u32; 9], [0u32; 9]);
                for v in smp.array_2d(arr2) {
                    cx[(v[0] as f64 * 9.0) as usize] += 1;
                    cy[(v[1] as f64 * 9.0) as usize] += 1;
                }
                assert_eq!((cx, cy), ([1; 9], [1; 9]));
            }
            for c in [&film, &lens, &time, &extra] {
                assert!(
                    c.iter().all(|&k| k == 1),
                    "{xs}x{ys} jitter {jitter}: {c:?}"
                );
            }
        }
    }
    // The "uniform" name: 1 sample per pixel is the pixel centre.
    let mut u = make(
        "uniform",
        &[
            ("xsamples", ParamValue::Int(1)),
            ("ysamples", ParamValue::Int(1)),
        ],
        0,
        [4, 4],
        0,
    );
    u.start_pixel([2, 2]);
    u.start_sample(0);
    assert_eq!(u.camera_sample().film, [0.5, 0.5]);
}

#[test]
fn low_discrepancy_variants_state_which_are_nets() {
    for m in 0..=12u32 {
        let spp = 1i64 << m;
        for (scramble, variant, is_net) in [
            ("sobol", "study", true),
            ("larcher-pillichshammer", "study", m < 3),
            ("sobol", "net", true),
            ("larcher-pillichshammer", "net", true),
        ] {
            let params = vec![("scramble", s(scramble)), ("variant", s(variant))];
            let mut smp = make("lowdiscrepancy", &params, spp, [8, 8], 9);
            for pixel in [[0, 0], [3, 1]] {
                for dim in [0u32, 3, 6] {
                    let pts = pixel_points(smp.as_mut(), pixel, dim);
                    assert_eq!(
                        is_02_net(&pts, m),
                        is_net,
                        "{scramble}/{variant}: m {m} dim {dim}"
                    );
                }
            }
        }
    }
    // Arrays: the net variant gives every sample's array its own net; the
    // study variant with Sobol' gives each sample an aligned block of the
    // (0,2)-sequence, also a net.
    for variant in ["study", "net"] {
        for scramble in ["sobol", "larcher-pillichshammer"] {
            let params = vec![("scramble", s(scramble)), ("variant", s(variant))];
            let mut smp = make("lowdiscrepancy", &params, 4, [8, 8], 2);
            let a = smp.request_2d_array(64);
            smp.start_pixel([1, 1]);
            for i in 0..4 {
                smp.start_sample(i);
                let pts: Vec<[u32; 2]> = smp
                    .array_2d(a)
                    .iter()
                    .map(|v| [bits(v[0]), bits(v[1])])
                    .collect();
                let expect = scramble == "sobol" || variant == "net";
                assert_eq!(is_02_net(&pts, 6), expect, "{scramble}/{variant} array");
            }
        }
    }
}

#[test]
fn hammersley_dimensions_and_bases() {
    // One 16-sample 2D light array: element j at dims 5 + 2j, 6 + 2j.
    for decorrelate in ["offset", "cranley-patterson"] {
        for ri in ["regular", "folded"] {
            let params = vec![("decorrelate", s(decorrelate)), ("radicalinverse", s(ri))];
            let mut a = make("hammersley", &params, 16, [20, 10], 4);
            let light = a.request_2d_array(16);
            assert_eq!(a.array_dimensions(light), 5..37);
            let mut b = make("hammersley", &params, 16, [20, 10], 4);
            for pixel in [[0, 0], [7, 3]] {
                a.start_pixel(pixel);
                b.start_pixel(pixel);
                for i in 0..16 {
                    a.start_sample(i);
                    b.start_sample(i);
                    assert_eq!(a.camera_sample(), b.camera_sample());
                    assert_eq!(a.current_dimension(), 37);
                    let mut dim_values = Vec::new();
                    for _ in 0..32 {
                        dim_values.push(b.get_1d());
                    }
                    for (j, v) in a.array_2d(light).iter().enumerate() {
                        assert_eq!(v[0], dim_values[2 * j], "{decorrelate}/{ri} light {j}");
                        assert_eq!(v[1], dim_values[2 * j + 1]);
                    }
                    // Offset mode: exact radical inverses of g = (y·width + x)·16 + i.
                    if decorrelate == "offset" {
                        let g = ((pixel[1] * 20 + pixel[0]) * 16) as u64 + i as u64;
                        let ri_k = |k: usize| {
                            if ri == "regular" {
                                radical_inverse_u32(k - 1, g)
                            } else {
                                folded_radical_inverse_u32(k - 1, g)
                            }
                        };
                        // light sample 1 is dims 7, 8: bases 17, 19 (the study's pair).
                        assert_eq!((PRIMES[6], PRIMES[7]), (17, 19));
                        let l1 = a.array_2d(light)[1];
                        assert_eq!(l1, [bits_to_f32(ri_k(7)), bits_to_f32(ri_k(8))]);
                        a.start_sample(i);
                        let cs = a.camera_sample();
                        assert_eq!(cs.film[0], i as f32 / 16.0);
                        assert_eq!(cs.film[1], bits_to_f32(ri_k(1)));
                        assert_eq!(cs.time, bits_to_f32(ri_k(2)));
                    }
                }
            }
        }
    }
    // Stratification in its bases: with 27 points per pixel the base-3 dimension
    // (dim 2) has exactly one value in each 1/27 interval — shifted toroidally
    // by Cranley–Patterson, so the gaps between sorted values are all 1/27.
    for decorrelate in ["offset", "cranley-patterson"] {
        let params = vec![("decorrelate", s(decorrelate))];
        let mut h = make("hammersley", &params, 27, [8, 8], 4);
        h.start_pixel(if decorrelate == "offset" {
            [0, 0]
        } else {
            [3, 5]
        });
        let mut t: Vec<f64> = (0..27)
            .map(|i| {
                h.start_sample(i);
                h.camera_sample().time as f64
            })
            .collect();
        t.sort_by(|a, b| a.partial_cmp(b).unwrap());
        for k in 0..27 {
            let gap = (t[(k + 1) % 27] - t[k]).rem_euclid(1.0);
            assert!((gap - 1.0 / 27.0).abs() < 1e-6, "{decorrelate}: gap {gap}");
        }
    }
    // Dims 0-1 of a 2^m-point Hammersley set (pixel 0, offset) form a (0,m,2)-net.
    for m in 0..=12u32 {
        let mut h = make(
            "hammersley",
            &[("decorrelate", s("offset"))],
            1 << m,
            [1, 1],
            0,
        );
        assert!(is_02_net(&pixel_points(h.as_mut(), [0, 0], 0), m), "m {m}");
    }
}

#[test]
fn halton_finds_its_pixels_and_stratifies_them() {
    // 16 samples: film x offsets hit each 1/16 interval once; 27 samples:
    // film y offsets each 1/27 interval once.
    for (spp, axis, strata) in [(16i64, 0usize, 16u32), (27, 1, 27)] {
        let mut h = make("halton", &[], spp, [40, 30], 6);
        for pixel in [[0, 0], [13, 7], [39, 29], [-1, 2]] {
            let pts = pixel_points(h.as_mut(), pixel, 0);
            let mut seen = vec![0u32; strata as usize];
            for p in &pts {
                // A value exactly on a stratum boundary k/27 is stored just below
                // it (rounding toward zero); 2^-24 restores the exact stratum.
                let v = p[axis] as f64 / 4_294_967_296.0 + 1.0 / (1u32 << 24) as f64;
                seen[(v * strata as f64) as usize] += 1;
            }
            assert!(
                seen.iter().all(|&c| c == 1),
                "spp {spp} pixel {pixel:?}: {seen:?}"
            );
        }
    }
    // The global index of sample i in pixel p really lies in p:
    // floor(Φ2(g) 2^j) = p.x mod 2^j, floor(Φ3(g) 3^k) = p.y mod 3^k.
    let pat = {
        let mut p = nyquist_sampling::halton::HaltonPattern::new(16, [100, 50], 1);
        use nyquist_sampling::pattern::PixelPattern;
        p.start_pixel([77, 41]);
        p
    };
    for i in 0..16 {
        let g = pat.global_index(i);
        let x = (radical_inverse_u32(0, g) as u64 * 128) >> 32;
        let y = (radical_inverse_u32(1, g) as u64 * 81) >> 32;
        assert_eq!((x, y), (77, 41), "sample {i}");
    }
}

#[test]
fn sobol_family_pixels_are_nets() {
    for m in 0..=10u32 {
        for (name, params) in [
            ("sobol", vec![]),
            ("zsobol", vec![]),
            ("zsobol", vec![("randomization", s("owen"))]),
            ("zsobol", vec![("randomization", s("permutedigits"))]),
            ("paddedsobol", vec![]),
            ("paddedsobol", vec![("randomization", s("none"))]),
            ("pmj02", vec![]),
            ("pmj02bn", vec![("randomization", s("symmetry"))]),
        ] {
            let mut smp = make(name, &params, 1 << m, [64, 48], 12);
            for pixel in [[0, 0], [17, 33], [63, 47]] {
                for dim in [0u32, 3, 9] {
                    let pts = pixel_points(smp.as_mut(), pixel, dim);
                    // Global Sobol' film offsets, and every 2D pair of the others.
                    if name == "sobol" && dim != 0 {
                        continue;
                    }
                    assert!(
                        is_02_net(&pts, m),
                        "{name} {params:?}: m {m} pixel {pixel:?} dim {dim}"
                    );
                }
            }
        }
    }
}

#[test]
fn pmj02_tables_are_progressive_02_sequences() {
    // The film samples of a pixel: every power-of-two prefix is a net.
    let mut smp = make("pmj02", &[], 256, [8, 8], 4);
    let pts = pixel_points(smp.as_mut(), [2, 5], 0);
    for m in 0..=8u32 {
        assert!(is_02_net(&pts[..1 << m], m), "pixel prefix m {m}");
    }
    use nyquist_sampling::pmj02::pmj02_tables;
    for table in pmj02_tables() {
        // Every prefix of 2^m points is a (0,m,2)-net.
        for m in 0..=12u32 {
            assert!(is_02_net(&table[..1 << m], m), "m {m}");
        }
        // Even powers: the first 4^k points are also jittered in a 2^k × 2^k grid
        // (implied by the net property; checked directly for k = 3).
        let mut seen = [false; 64];
        for p in &table[..64] {
            let c = ((p[1] >> 29) * 8 + (p[0] >> 29)) as usize;
            assert!(!seen[c]);
            seen[c] = true;
        }
    }
    // Different tables differ (independent scrambles).
    assert_ne!(pmj02_tables()[0][1], pmj02_tables()[1][1]);
}

/// Smallest toroidal distance between points (32-bit fractions).
fn min_torus_distance(pts: &[[u32; 2]]) -> f64 {
    let f = |v: u32| v as f64 / 4_294_967_296.0;
    let mut best = f64::INFINITY;
    for (a, p) in pts.iter().enumerate() {
        for q in &pts[a + 1..] {
            let mut d2 = 0.0;
            for k in 0..2 {
                let d = (f(p[k]) - f(q[k])).abs();
                let d = d.min(1.0 - d);
                d2 += d * d;
            }
            best = best.min(d2);
        }
    }
    best.sqrt()
}

#[test]
fn max_min_dist_nets_are_nets_with_larger_spacing() {
    let mats = nyquist_sampling::low_discrepancy::max_min_dist_matrices();
    assert_eq!(mats.len(), 17);
    for m in 0..=12u32 {
        let n = 1u32 << m;
        let net: Vec<[u32; 2]> = (0..n)
            .map(|i| {
                [
                    if m == 0 { 0 } else { i << (32 - m) },
                    generator_multiply(&mats[m as usize], i as u64),
                ]
            })
            .collect();
        assert!(is_02_net(&net, m), "max-min-dist m {m}");
        // The sampler's film samples are exactly these points.
        let mut smp = make("maxmindist", &[], n as i64, [4, 4], 0);
        let mut got = pixel_points(smp.as_mut(), [1, 2], 0);
        let mut want: Vec<[u32; 2]> = net.iter().map(|p| [p[0] & !0xff, p[1] & !0xff]).collect();
        got.sort();
        want.sort();
        assert_eq!(got, want);
        if (2..=10).contains(&m) {
            let sobol: Vec<[u32; 2]> = (0..n).map(|i| [i << (32 - m), sobol2(i, 0)]).collect();
            assert!(
                min_torus_distance(&net) >= min_torus_distance(&sobol),
                "m {m}: max-min-dist {} < Sobol' {}",
                min_torus_distance(&net),
                min_torus_distance(&sobol)
            );
        }
    }
}

#[test]
fn best_candidate_counts_and_spacing() {
    for spp in [1i64, 4, 16] {
        let mut bc = make("bestcandidate", &[], spp, [64, 64], 3);
        let w = 64 / (spp as f64).sqrt() as i32;
        let mut total = 0;
        let mut hist = std::collections::BTreeMap::new();
        let mut raster = Vec::new();
        for y in 0..w {
            for x in 0..w {
                bc.start_pixel([x + w, y + 2 * w]); // any tile: the table repeats
                let n = bc.pixel_sample_count();
                *hist.entry(n).or_insert(0) += 1;
                total += n;
                for i in 0..n {
                    bc.start_sample(i);
                    let f = bc.camera_sample().film;
                    raster.push([
                        (x as f64 + f[0] as f64) / w as f64,
                        (y as f64 + f[1] as f64) / w as f64,
                    ]);
                }
            }
        }
        // The tile holds the whole 4096-sample table: spp per pixel on average.
        assert_eq!(total, 4096, "spp {spp}: {hist:?}");
        let f = |v: f64| (v * 4_294_967_296.0) as u32;
        let pts: Vec<[u32; 2]> = raster.iter().map(|p| [f(p[0]), f(p[1])]).collect();
        // Best-candidate spacing: far above the ~0.3/N of 4096 random points.
        let d = min_torus_distance(&pts);
        assert!(d > 0.35 / 64.0, "spp {spp}: min distance {d}");
    }
}

#[test]
fn halton_dimensions_beyond_the_stored_permutations_are_uniform() {
    // Dims ≥ 256 use hashed digit permutations: check dims 300 and 999 over
    // all samples of 32 × 16 pixels (χ², 32 bins, P(> 70) < 1e-4).
    let mut h = make("halton", &[], 16, [32, 16], 8);
    for dim in [300u32, 999] {
        let mut counts = [0u32; 32];
        let mut n = 0;
        for y in 0..16 {
            for x in 0..32 {
                h.start_pixel([x, y]);
                for i in 0..16 {
                    h.start_sample(i);
                    h.camera_sample();
                    while h.current_dimension() < dim {
                        h.get_1d();
                    }
                    let v = h.get_1d();
                    assert!((0.0..1.0).contains(&v));
                    counts[(v * 32.0) as usize] += 1;
                    n += 1;
                }
            }
        }
        let e = n as f64 / 32.0;
        let chi2: f64 = counts.iter().map(|&c| (c as f64 - e).powi(2) / e).sum();
        assert!(chi2 < 70.0, "dim {dim}: χ² {chi2}");
    }
}

#[test]
fn a_pixels_light_arrays_are_one_net() {
    // A pixel's 4 samples with 16 light samples each: the pixel's 64 array
    // points together are a (0,6,2)-net (for the pmj02 family the table's
    // first 64; a sample's 16 are an aligned block of them), the 1D arrays
    // one value per stratum (1/16 per sample, 1/64 together) — the
    // stratification a soft shadow's 64 light samples per pixel need. For
    // bluenoisesobol this holds since every pair reads Sobol' 0–1; reading
    // Sobol' 5–6, as before session 5, the 64 points were a (1,6,2)-net.
    let fixed = |v: f32| (v as f64 * 4_294_967_296.0) as u32;
    let sym = [("randomization", ParamValue::Str("symmetry".into()))];
    for (name, params) in [
        ("pmj02", &[][..]),
        ("pmj02bn", &sym[..]),
        ("bluenoisesobol", &[][..]),
        ("zsobol", &[][..]),
        ("paddedsobol", &[][..]),
    ] {
        let mut s = make(name, params, 4, [8, 8], 7);
        let a1 = s.request_1d_array(16);
        let a2 = s.request_2d_array(16);
        for pixel in [[0, 0], [5, 3]] {
            s.start_pixel(pixel);
            let (mut all2, mut all1) = (Vec::new(), Vec::new());
            for i in 0..4 {
                s.start_sample(i);
                let pts: Vec<[u32; 2]> = s
                    .array_2d(a2)
                    .iter()
                    .map(|&[x, y]| [fixed(x), fixed(y)])
                    .collect();
                all2.extend(pts);
                let strata: Vec<u32> = s.array_1d(a1).iter().map(|&v| (v * 16.0) as u32).collect();
                let mut sorted = strata.clone();
                sorted.sort_unstable();
                assert_eq!(sorted, (0..16).collect::<Vec<_>>(), "{name} 1D sample {i}");
                all1.extend(s.array_1d(a1).iter().map(|&v| (v * 64.0) as u32));
            }
            assert!(is_02_net(&all2, 6), "{name} pixel {pixel:?}: the 64 points");
            all1.sort_unstable();
            assert_eq!(
                all1,
                (0..64).collect::<Vec<_>>(),
                "{name} 1D: the 64 values"
            );
        }
    }
}
