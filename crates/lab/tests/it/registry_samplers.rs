//! The lab's metrics applied to the samplers of the registry.

use nyquist_lab::PointSet;
use nyquist_lab::metrics::{check_net_base2, check_strata, l2_star, pearson, periodogram};
use nyquist_lab::points::{
    CollectSpec, Coords, PixelBlock, RequestPattern, collect_points, create_with_spp,
};
use nyquist_lab::reference::radical_inverse;
use nyquist_lab::source::{PointSource, Randomisation, SamplerSource};
use nyquist_sampling::{ParamValue, SamplerParams};

fn hammersley_table(
    decorrelate: &str,
    spp: u32,
    block: PixelBlock,
    dims: u32,
) -> nyquist_lab::points::PointTable {
    let params = SamplerParams::new().with("decorrelate", ParamValue::Str(decorrelate.into()));
    let mut s = create_with_spp("hammersley", &params, spp, block.context(0)).unwrap();
    collect_points(
        s.as_mut(),
        &CollectSpec {
            pixels: block,
            dims,
            pattern: RequestPattern::pairs(),
        },
    )
    .unwrap()
}

#[test]
fn lowdiscrepancy_film_samples_are_0m2_nets() {
    for variant in ["study", "net"] {
        let params = SamplerParams::new().with("variant", ParamValue::Str(variant.into()));
        let src = SamplerSource::new("lowdiscrepancy", params).unwrap();
        for m in 0..=8 {
            for r in 0..4 {
                let pts = src.points(1 << m, r).unwrap();
                assert_eq!(pts.len(), 1 << m);
                assert_eq!(
                    check_net_base2(&pts).unwrap(),
                    None,
                    "{variant} m={m} r={r}"
                );
            }
        }
    }
}

#[test]
fn film_samples_of_net_samplers_are_0m2_nets() {
    // The registry documents these film patterns as (0, m, 2)-nets per pixel.
    for name in ["maxmindist", "paddedsobol", "pmj02"] {
        let src = SamplerSource::new(name, SamplerParams::new()).unwrap();
        for m in 0..=8 {
            for r in 0..3 {
                let pts = src.points(1 << m, r).unwrap();
                assert_eq!(pts.len(), 1 << m, "{name}");
                assert_eq!(check_net_base2(&pts).unwrap(), None, "{name} m={m} r={r}");
            }
        }
    }
}

#[test]
fn per_element_arrays_use_their_own_dimensions() {
    // The Hammersley sampler gives element e of a 2D array dimensions
    // 5 + 2e, 6 + 2e: collecting the array must give the same columns as
    // reading those dimensions with get_2d calls.
    let params = SamplerParams::new();
    let collect = |pattern: &str| {
        let mut s =
            create_with_spp("hammersley", &params, 8, PixelBlock::block(2, 2).context(0)).unwrap();
        collect_points(
            s.as_mut(),
            &CollectSpec {
                pixels: PixelBlock::block(2, 2),
                dims: 13,
                pattern: RequestPattern::parse(pattern).unwrap(),
            },
        )
        .unwrap()
    };
    let with_array = collect("a2x4");
    let with_gets = collect("");
    assert!(with_array.arrays.is_empty());
    assert_eq!(with_array.values, with_gets.values);
}

#[test]
fn offset_hammersley_pixel_zero_is_the_hammersley_set() {
    // With decorrelate = offset, pixel (0,0) uses indices 0..N: dims 0,1 are
    // (i/N, φ₂(i)), whose L2-star discrepancy has Halton & Zaremba's closed form.
    for m in [4u32, 6, 8] {
        let n = (1u32 << m) as f64;
        let t = hammersley_table("offset", 1 << m, PixelBlock::pixel([0, 0]), 2);
        let d = l2_star(&t.point_set(&[0, 1], Coords::Unit).unwrap());
        let mf = m as f64;
        let formula = mf * mf / 64.0 + 29.0 * mf / 192.0 + 3.0 / 8.0 - mf / (16.0 * n)
            + 1.0 / (4.0 * n)
            - 1.0 / (72.0 * n * n);
        assert!(((n * d).powi(2) - formula).abs() < 1e-9, "m={m}");
    }
}

#[test]
fn offset_hammersley_dims_7_8_are_the_halton_components_of_the_study_figure() {
    // g = p·N + i with p = y·width + x: dimension 7 is Φ₁₇(g), 8 is Φ₁₉(g)
    // (checked against the lab's own exact radical inverse).
    let block = PixelBlock::block(4, 4);
    let t = hammersley_table("offset", 16, block, 9);
    for r in 0..t.len() {
        let [x, y] = t.pixel[r];
        let g = ((y * 4 + x) * 16) as u64 + t.index[r] as u64;
        let row = t.row(r);
        assert!(
            (row[7] as f64 - radical_inverse(17, g)).abs() < 1e-6,
            "g={g}"
        );
        assert!(
            (row[8] as f64 - radical_inverse(19, g)).abs() < 1e-6,
            "g={g}"
        );
    }
}

#[test]
fn study_correlation_of_high_hammersley_dimensions() {
    // The study: with the index advancing per pixel, dims 8 and 9 (bases 23
    // and 29) of the first pixel are Φ₂₃(i), Φ₂₉(i) = i/23, i/29 for i < 16: a line.
    let t = hammersley_table("offset", 16, PixelBlock::block(16, 16), 10);
    let p0 = t
        .pixel_rows([0, 0])
        .point_set(&[8, 9], Coords::Unit)
        .unwrap();
    assert!(pearson(&p0, 0, 1).unwrap() > 0.9999);
    // Pooled over 16×16 pixels, dims 7, 8 lie on a lattice of lines: the
    // periodogram has a peak near N (4096 points) where independent points
    // reach only ~10; Cranley–Patterson rotation per pixel breaks it up.
    let max_peak = |t: &nyquist_lab::points::PointTable| {
        let s = periodogram(&t.projection(7, 8, Coords::Unit).unwrap(), 32);
        let dc = s.power.len() / 2;
        s.power
            .iter()
            .enumerate()
            .filter(|(k, _)| *k != dc)
            .map(|(_, v)| *v)
            .fold(0.0, f64::max)
    };
    let offset = max_peak(&t);
    let cp = max_peak(&hammersley_table(
        "cranley-patterson",
        16,
        PixelBlock::block(16, 16),
        10,
    ));
    println!("max spectral peak, dims 7,8: offset {offset:.1}, cranley-patterson {cp:.1}");
    assert!(offset > 1000.0, "{offset}");
    assert!(cp < 300.0, "{cp}");
}

#[test]
fn seeded_samplers_change_with_the_seed() {
    // Not listed: sobol (unscrambled, seed-free by design) and halton (its
    // film dimensions are the plain radical inverses over the image).
    // The best-candidate film pattern is one fixed table tiled over the
    // image: the seed changes its time and lens shifts, the pixel its film
    // positions (and their count, spp only on average).
    let bc = SamplerSource::new("bestcandidate", SamplerParams::new()).unwrap();
    assert_eq!(bc.points(16, 0).unwrap(), bc.points(16, 1).unwrap());
    let bc_lens = bc.clone().with_dims(2, 3);
    assert_ne!(
        bc_lens.points(16, 0).unwrap(),
        bc_lens.points(16, 1).unwrap()
    );
    let bc_pix = bc.with_randomisation(Randomisation::Pixel);
    let counts: Vec<usize> = (0..32)
        .map(|r| bc_pix.points(16, r).unwrap().len())
        .collect();
    let mean = counts.iter().sum::<usize>() as f64 / 32.0;
    assert!((mean - 16.0).abs() < 3.0, "{counts:?}");
    for name in [
        "random",
        "stratified",
        "lowdiscrepancy",
        "hammersley",
        "zsobol",
        "paddedsobol",
        "pmj02",
    ] {
        let s = SamplerSource::new(name, SamplerParams::new()).unwrap();
        let a = s.points(64, 0).unwrap();
        assert_ne!(a, s.points(64, 1).unwrap(), "{name}");
        assert_eq!(a, s.points(64, 0).unwrap(), "{name} must be deterministic");
        // Accepted as a point set: 64 points, all inside the unit square.
        assert_eq!(PointSet::from_2d(&a).unwrap().len(), 64, "{name}");
    }
}

#[test]
fn stratified_and_uniform_samplers() {
    // Jittered strata: one film sample per cell of the most square x × y grid of N.
    let src = SamplerSource::new("stratified", SamplerParams::new()).unwrap();
    for (n, x, y) in [(16u32, 4u32, 4u32), (32, 8, 4), (100, 10, 10), (12, 4, 3)] {
        for r in 0..3 {
            let pts = src.points(n, r).unwrap();
            assert_eq!(pts.len() as u32, n);
            assert_eq!(check_strata(&pts, x, y).unwrap(), None, "n={n}");
        }
    }
    // The study's uniform sampler: cell centres of a 4 × 4 grid, so its
    // periodogram is N at multiples of 4 in both frequencies and 0 elsewhere.
    let uni = SamplerSource::new("uniform", SamplerParams::new()).unwrap();
    let pts = uni.points(16, 0).unwrap();
    let s = periodogram(&pts, 12);
    for ky in -12..=12i32 {
        for kx in -12..=12i32 {
            let expect = if kx % 4 == 0 && ky % 4 == 0 {
                16.0
            } else {
                0.0
            };
            assert!(
                (s.at(kx, ky) - expect).abs() < 1e-4,
                "({kx},{ky}): {}",
                s.at(kx, ky)
            );
        }
    }
}
