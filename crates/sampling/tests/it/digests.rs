//! Bit-exact regression digests: every registered sampler configuration, at
//! several sample counts and pixels, hashed (FNV-1a over the `f32` bits) over
//! all sample indices — camera sample, a 1D array of 3, 2D arrays of 16 and 5, and
//! 10 `get_1d`/`get_2d` calls each. The digests were computed with the
//! samplers as they were before the per-pixel caches were introduced, so any
//! change of a single value (cached study renders depend on them) fails here.
//!
//! `NYQUIST_PRINT_DIGESTS=1 cargo test --release -p nyquist-sampling --test it digests -- --nocapture`
//! prints the current digests in the table's format.

use crate::common;

use nyquist_sampling::{ArrayId, Sampler};

const FNV_OFFSET: u64 = 0xcbf2_9ce4_8422_2325;
const FNV_PRIME: u64 = 0x0000_0100_0000_01b3;

fn fnv1a(mut h: u64, x: f32) -> u64 {
    for b in x.to_bits().to_le_bytes() {
        h ^= b as u64;
        h = h.wrapping_mul(FNV_PRIME);
    }
    h
}

/// The digest of one configuration at `spp` samples per pixel.
pub(crate) fn digest(s: &mut dyn Sampler) -> u64 {
    let a1 = s.request_1d_array(3);
    let a2 = s.request_2d_array(16);
    let a3 = s.request_2d_array(5);
    let mut h = FNV_OFFSET;
    for pixel in [[0, 0], [3, 7], [31, 17], [12, 30]] {
        s.start_pixel(pixel);
        for i in 0..s.pixel_sample_count() {
            s.start_sample(i);
            let cs = s.camera_sample();
            for v in [cs.film[0], cs.film[1], cs.time, cs.lens[0], cs.lens[1]] {
                h = fnv1a(h, v);
            }
            for &v in s.array_1d(a1) {
                h = fnv1a(h, v);
            }
            for a in [a2, a3] {
                for &[x, y] in s.array_2d(a) {
                    h = fnv1a(fnv1a(h, x), y);
                }
            }
            for _ in 0..10 {
                h = fnv1a(h, s.get_1d());
                let [x, y] = s.get_2d();
                h = fnv1a(fnv1a(h, x), y);
            }
        }
    }
    h
}

/// Sample counts: 1, a power of two, a non-power of two (cycle walking in
/// the shuffles, a 3 × 2 stratified grid) and the default 16.
const SPPS: [i64; 4] = [1, 4, 6, 16];

/// (configuration label, digests for SPPS), computed before the caches.
pub(crate) const EXPECTED: &[(&str, [u64; 4])] = &[
    (
        "random",
        [
            0xe42da7ef2f1f23e3,
            0x846bbd08486b6c12,
            0xf0474412c3f92c3a,
            0x20171c10a729e48f,
        ],
    ),
    (
        "stratified",
        [
            0x59a27b771ed7c1de,
            0x2412907dc92eaed5,
            0xb1dadbc22964d299,
            0x723b7232a3fdee8d,
        ],
    ),
    (
        "stratified jitter=Bool(false)",
        [
            0x166f4fffe2f6f339,
            0x66f9b24a361f0dc9,
            0xf32497c1249364a1,
            0x4fea481ced3fd7b5,
        ],
    ),
    (
        "uniform",
        [
            0x166f4fffe2f6f339,
            0x66f9b24a361f0dc9,
            0xf32497c1249364a1,
            0x4fea481ced3fd7b5,
        ],
    ),
    (
        "bestcandidate",
        [
            0x3aa06eedb4251ff1,
            0x1b30b4778e398fd8,
            0x66d45c4568bc3044,
            0x07265d6a5e3bf167,
        ],
    ),
    (
        "lowdiscrepancy",
        [
            0x193965a7361d9f4c,
            0x9be3c16139722730,
            0x96765d13b58ab9df,
            0xd012587c8ff08310,
        ],
    ),
    (
        "lowdiscrepancy scramble=Str(\"larcher-pillichshammer\")",
        [
            0x5cb4899513a07d1c,
            0x7933e81c58f6c263,
            0x328e6cc82cd1cece,
            0xe6229facec431cd0,
        ],
    ),
    (
        "lowdiscrepancy variant=Str(\"net\")",
        [
            0xb58558bf4e0a135c,
            0x45cf7b7120eb5294,
            0xa82f8335ace8779d,
            0xdfb2ca0dc0e454e5,
        ],
    ),
    (
        "lowdiscrepancy scramble=Str(\"larcher-pillichshammer\") variant=Str(\"net\")",
        [
            0x94236d3e350b6628,
            0xe68cd632e6dc743b,
            0x934ea4f42a531d7c,
            0xe92de89d5c9f924d,
        ],
    ),
    (
        "hammersley decorrelate=Str(\"offset\")",
        [
            0x82c2346b24b1c8da,
            0x2f1d11a8843d1ca1,
            0xf1c27239f8769ac7,
            0x5d7d01bfc688c6ed,
        ],
    ),
    (
        "hammersley radicalinverse=Str(\"folded\") decorrelate=Str(\"offset\")",
        [
            0xd8ed219ad8d8526a,
            0x5e854c4e2caf2944,
            0x9539d55929360450,
            0x7c94c5de6944a66a,
        ],
    ),
    (
        "hammersley",
        [
            0xcce13f01f6aea80b,
            0x2a853c193a5c40c7,
            0x7c15c76ff5d3d484,
            0xe0b6361e8bd08dec,
        ],
    ),
    (
        "hammersley radicalinverse=Str(\"folded\")",
        [
            0x198afcac435719bf,
            0x9ac08904f4a60d0a,
            0x0fae820ad9b81177,
            0x4444d837f85d94d5,
        ],
    ),
    (
        "halton",
        [
            0x94fbab2a1297c283,
            0x97f6f525d91d8282,
            0x5d839734ed55cba2,
            0x5ae037537c945a45,
        ],
    ),
    (
        "sobol",
        [
            0x059c504e8a934362,
            0x06a7c2f607b49069,
            0xbadebaa5f8c8a40f,
            0x43eac888a113eca5,
        ],
    ),
    (
        "maxmindist",
        [
            0xef443e9cf19bdeef,
            0xd010a83bb1360772,
            0x9059ca032177797f,
            0x147a7df79f5417c0,
        ],
    ),
    (
        "zsobol",
        [
            0xcb715e6a8431d0ef,
            0x730f1b9122f84c68,
            0x308fa071439cbfc9,
            0x2b4a98b0da488490,
        ],
    ),
    (
        "zsobol randomization=Str(\"none\")",
        [
            0x9f5b6e3d7739c94d,
            0x73fd7afb01a7bc05,
            0x1590c6428cde97d3,
            0xc5220d1c0138bd38,
        ],
    ),
    (
        "zsobol randomization=Str(\"permutedigits\")",
        [
            0xb8d3d88aaf53da0b,
            0x9bba043e0abc6b9d,
            0x065ad4d92d2f4dbf,
            0x3c0e5b362cc058bb,
        ],
    ),
    (
        "zsobol randomization=Str(\"owen\")",
        [
            0xc30c66c8157b1c70,
            0xe61bf637e38b36b9,
            0x0ee3b9e6bcbe1611,
            0x9263fdc357c2eb4a,
        ],
    ),
    (
        "paddedsobol",
        [
            0x691222444e0b3cda,
            0x40613b5522831bb1,
            0xbf068e9d9eea8a94,
            0x0ea58507d7e405ac,
        ],
    ),
    // Added when the configurations came to be read from the registry
    // (recorded then, not before the caches: the registry had no such
    // configuration in the list before).
    (
        "paddedsobol randomization=Str(\"none\")",
        [
            0xa91dce6579dc6a65,
            0x23c1fd331243f97d,
            0x1161057926427565,
            0x514c3387177fef1d,
        ],
    ),
    (
        "paddedsobol randomization=Str(\"permutedigits\")",
        [
            0xec3a18917fc7a07a,
            0xa2978cf6b14af598,
            0x08e5168c621f16f8,
            0x3175c3aefdb3a173,
        ],
    ),
    (
        "paddedsobol randomization=Str(\"owen\")",
        [
            0xc8ea2367e5bd43cd,
            0x1ed59f4ee3c4ab81,
            0x05d8b97bea9ea48f,
            0x0e161b6388ffe0bd,
        ],
    ),
    // The pmj02 family's arrays changed on purpose (session 4): a pixel's
    // arrays are now together its first spp · n table points (1D: spp · n
    // strata) instead of each sample's own randomised first n, a (0,m,2)-net
    // over the pixel (test patterns::a_pixels_light_arrays_are_one_net).
    // Film, time, lens and get_1d/get_2d values are unchanged.
    (
        "pmj02",
        [
            0xa9a1357d35d8c550,
            0x24e20c9d85ca26bd,
            0x70004636a2737c05,
            0xd2ae7263cd892208,
        ],
    ),
    // Added with the sampler (not recorded before the caches; it never had them).
    (
        "pmj02bn",
        [
            0x357b6733b9982fb7,
            0xf4a9026625bd0b37,
            0x909602bb67aaef91,
            0x2f29ea82a422f99d,
        ],
    ),
    (
        "pmj02bn randomization=Str(\"symmetry\")",
        [
            0x916076038dc82c83,
            0xf56b437ae57267e5,
            0x7214f6a14618a0f7,
            0xd8f9df3d80328c21,
        ],
    ),
    (
        "bluenoisesobol",
        [
            0x37173c7da6a8796c,
            0xbde332300bd305aa,
            0xbc4a2fbe466caeff,
            0xe0516e2cce423821,
        ],
    ),
];

#[test]
fn sample_values_are_bit_identical_to_the_recorded_digests() {
    let print = std::env::var_os("NYQUIST_PRINT_DIGESTS").is_some();
    let mut failures = Vec::new();
    let configs = common::configurations();
    for (name, params) in &configs {
        let lbl = common::label(name, params);
        let got: Vec<u64> = SPPS
            .iter()
            .map(|&spp| digest(&mut *common::make(name, params, spp, [32, 32], 7)))
            .collect();
        if print {
            println!(
                "    (\"{}\", [{}]),",
                lbl.replace('"', "\\\""),
                got.iter()
                    .map(|d| format!("0x{d:016x}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            );
        }
        match EXPECTED.iter().find(|(l, _)| *l == lbl) {
            Some((_, want)) if want[..] == got[..] => {}
            Some((_, want)) => failures.push(format!("{lbl}: got {got:x?}, want {want:x?}")),
            None => failures.push(format!("{lbl}: no recorded digest")),
        }
    }
    assert_eq!(
        EXPECTED.len(),
        configs.len(),
        "a recorded configuration is gone"
    );
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// Values of one pixel sample, read in the canonical order.
#[derive(PartialEq, Debug)]
struct SampleValues {
    camera: [f32; 5],
    a1: Vec<f32>,
    a2: Vec<[f32; 2]>,
    a3: Vec<[f32; 2]>,
    gets: Vec<f32>,
}

/// Arrays are computed when first read and shuffles when a pixel first asks
/// for a dimension: reading arrays late, in another order, twice or not at
/// all, and visiting pixels in another order must not change any value.
#[test]
fn lazy_arrays_and_cached_shuffles_do_not_depend_on_the_call_order() {
    for (name, params) in &common::configurations() {
        let lbl = common::label(name, params);
        let canonical = |s: &mut dyn Sampler, pixel: [i32; 2]| -> Vec<SampleValues> {
            let (a1, a2, a3) = (ArrayId(0), ArrayId(1), ArrayId(2));
            s.start_pixel(pixel);
            (0..s.pixel_sample_count())
                .map(|i| {
                    s.start_sample(i);
                    let cs = s.camera_sample();
                    SampleValues {
                        camera: [cs.film[0], cs.film[1], cs.time, cs.lens[0], cs.lens[1]],
                        a1: s.array_1d(a1).to_vec(),
                        a2: s.array_2d(a2).to_vec(),
                        a3: s.array_2d(a3).to_vec(),
                        gets: (0..6).flat_map(|_| [s.get_1d(), s.get_2d()[1]]).collect(),
                    }
                })
                .collect()
        };
        let request = |s: &mut dyn Sampler| {
            s.request_1d_array(3);
            s.request_2d_array(16);
            s.request_2d_array(5);
        };
        let pixels = [[0, 0], [3, 7], [31, 17]];
        let mut a = common::make(name, params, 6, [32, 32], 3);
        request(&mut *a);
        let want: Vec<Vec<SampleValues>> = pixels.iter().map(|&p| canonical(&mut *a, p)).collect();

        let mut b = common::make(name, params, 6, [32, 32], 3);
        request(&mut *b);
        for (pi, &pixel) in pixels.iter().enumerate().rev() {
            b.start_pixel(pixel);
            // Samples backwards; even samples read no array at all.
            for i in (0..b.pixel_sample_count()).rev() {
                b.start_sample(i);
                let w = &want[pi][i as usize];
                let cs = b.camera_sample();
                let gets: Vec<f32> = (0..6).flat_map(|_| [b.get_1d(), b.get_2d()[1]]).collect();
                assert_eq!(gets, w.gets, "{lbl} pixel {pixel:?} sample {i}");
                assert_eq!(
                    [cs.film[0], cs.film[1], cs.time, cs.lens[0], cs.lens[1]],
                    w.camera,
                    "{lbl}"
                );
                if i % 2 == 1 {
                    assert_eq!(b.array_2d(ArrayId(2)), &w.a3[..], "{lbl}");
                    assert_eq!(b.array_1d(ArrayId(0)), &w.a1[..], "{lbl}");
                    assert_eq!(b.array_2d(ArrayId(1)), &w.a2[..], "{lbl}");
                    assert_eq!(b.array_2d(ArrayId(2)), &w.a3[..], "{lbl}");
                    // The wrong kind reads as empty.
                    assert!(b.array_1d(ArrayId(1)).is_empty(), "{lbl}");
                }
            }
        }
        // A clone in the middle of a pixel continues identically.
        b.start_pixel(pixels[1]);
        b.start_sample(2);
        let _ = b.array_2d(ArrayId(1));
        let mut c = b.clone_box();
        assert_eq!(c.array_2d(ArrayId(1)), &want[1][2].a2[..], "{lbl}");
        c.start_sample(3);
        assert_eq!(c.array_2d(ArrayId(2)), &want[1][3].a3[..], "{lbl}");
    }
}

/// A sampler that gives cursors can trace several samples of a pixel
/// interleaved (as the lane path tracer does with one sampler for all its
/// lanes): switching samples with `sample_cursor` / `resume_sample` after
/// every value gives each sample exactly its values in sequence, arrays
/// included. Every sampler that builds pixel tables gives cursors.
#[test]
fn resumed_samples_give_the_values_of_uninterrupted_ones() {
    // Step `k` of a sample: camera values, the array, then 1D and 2D values.
    fn step(s: &mut dyn Sampler, k: usize) -> Vec<f32> {
        match k {
            0 => {
                let c = s.camera_sample();
                vec![c.film[0], c.film[1], c.time, c.lens[0], c.lens[1]]
            }
            1 => s.array_2d(ArrayId(0)).iter().flatten().copied().collect(),
            k if k % 2 == 0 => vec![s.get_1d()],
            _ => s.get_2d().to_vec(),
        }
    }
    const STEPS: usize = 9;
    let mut resuming = 0;
    for (name, params) in &common::configurations() {
        let lbl = common::label(name, params);
        let make = || {
            let mut s = common::make(name, params, 6, [32, 32], 5);
            s.request_2d_array(4);
            s
        };
        let mut probe = make();
        probe.start_pixel([0, 0]);
        probe.start_sample(0);
        if probe.sample_cursor().is_none() {
            assert!(!probe.builds_pixel_tables(), "{lbl}: tables but no cursor");
            continue;
        }
        resuming += 1;
        for pixel in [[0, 0], [5, 3]] {
            let mut a = make();
            a.start_pixel(pixel);
            let n = a.pixel_sample_count() as usize;
            let want: Vec<Vec<Vec<f32>>> = (0..n)
                .map(|i| {
                    a.start_sample(i as u32);
                    (0..STEPS).map(|k| step(&mut *a, k)).collect()
                })
                .collect();
            // Round robin over the samples (last first), one step each.
            let mut b = make();
            b.start_pixel(pixel);
            let mut cursors: Vec<_> = (0..n as u32)
                .map(|i| {
                    b.start_sample(i);
                    b.sample_cursor().unwrap()
                })
                .collect();
            let mut got = vec![Vec::new(); n];
            for k in 0..STEPS {
                for i in (0..n).rev() {
                    b.resume_sample(&cursors[i]);
                    got[i].push(step(&mut *b, k));
                    cursors[i] = b.sample_cursor().unwrap();
                }
            }
            assert_eq!(got, want, "{lbl} pixel {pixel:?}");
        }
    }
    assert!(resuming >= 8, "only {resuming} samplers resume samples");
}
