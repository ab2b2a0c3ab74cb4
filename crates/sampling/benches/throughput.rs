//! `cargo bench -p nyquist-sampling`: samples per second of every building
//! block and every registered sampler, with `sobol_burley::sample` as the
//! baseline measured in the same run. Prints a Markdown table.

use std::hint::black_box;
use std::time::{Duration, Instant};

use nyquist_sampling::base2::{larcher_pillichshammer, sobol2, van_der_corput};
use nyquist_sampling::owen::{
    exact_owen_scramble, fast_owen_scramble, sobol_owen, sobol_owen_f32, sobol_owen_shuffled,
};
use nyquist_sampling::permute::{Permutation, permutation_element, scratch_len};
use nyquist_sampling::radical_inverse::{
    DigitPermutations, folded_radical_inverse_u32, radical_inverse_u32,
    scrambled_radical_inverse_u32,
};
use nyquist_sampling::sobol::sobol_u32;
use nyquist_sampling::{ParamValue, SamplerContext, SamplerParams, create_sampler};

/// Values per second of one run of `f` (which returns how many values it
/// produced) repeated for about `budget`.
fn timed(budget: Duration, f: &mut dyn FnMut() -> u64) -> f64 {
    let start = Instant::now();
    let mut n = 0u64;
    while start.elapsed() < budget {
        n += f();
    }
    n as f64 / start.elapsed().as_secs_f64()
}

/// Measures `f` in 5 rounds, each right after a round of the baseline
/// `base`: returns the best rate of `f` and the median of the per-round
/// ratios `f / base` (robust when the machine is shared).
fn paired(
    budget: Duration,
    f: &mut dyn FnMut() -> u64,
    base: &mut dyn FnMut() -> u64,
) -> (f64, f64) {
    f(); // warm up (lazy tables)
    let mut best = 0.0f64;
    let mut ratios = Vec::new();
    for _ in 0..5 {
        let b = timed(budget / 2, base);
        let r = timed(budget / 2, f);
        best = best.max(r);
        ratios.push(r / b);
    }
    ratios.sort_by(|a, b| a.partial_cmp(b).unwrap());
    (best, ratios[2])
}

/// A building-block workload: `g(i, dim)` for 4 dimensions × 65536 indices.
fn block_fn(g: impl Fn(u32, u32) -> u32) -> impl FnMut() -> u64 {
    move || {
        let mut acc = 0u32;
        for dim in 0..4u32 {
            for i in 0..65536u32 {
                acc ^= g(black_box(i), black_box(dim));
            }
        }
        black_box(acc);
        4 * 65536
    }
}

fn main() {
    let budget = Duration::from_millis(
        std::env::var("NYQUIST_BENCH_MS")
            .ok()
            .and_then(|v| v.parse().ok())
            .unwrap_or(300),
    );
    let seed = 1_234_567_890u32;

    let mut base = block_fn(|i, d| sobol_burley::sample(i, d, seed).to_bits());
    let mut rows: Vec<(String, f64, f64)> = Vec::new();
    let mut block = |name: &str, g: &mut dyn FnMut() -> u64, base: &mut dyn FnMut() -> u64| {
        let (r, ratio) = paired(budget, g, base);
        rows.push((name.to_string(), r, ratio));
    };
    let mut baseline_copy = block_fn(|i, d| sobol_burley::sample(i, d, seed).to_bits());
    block(
        "sobol_burley::sample (baseline, against itself)",
        &mut baseline_copy,
        &mut base,
    );
    block(
        "owen::sobol_owen_f32 (Owen-scrambled Sobol')",
        &mut block_fn(|i, d| sobol_owen_f32(i, d, seed).to_bits()),
        &mut base,
    );
    block(
        "owen::sobol_owen (u32)",
        &mut block_fn(|i, d| sobol_owen(i, d, seed)),
        &mut base,
    );
    block(
        "owen::sobol_owen_shuffled (as sobol_burley: index shuffled too)",
        &mut block_fn(|i, d| sobol_owen_shuffled(i, d, seed)),
        &mut base,
    );
    block(
        "sobol::sobol_u32 (plain Sobol')",
        &mut block_fn(|i, d| sobol_u32(i as u64, d as usize, 0)),
        &mut base,
    );
    block(
        "owen::fast_owen_scramble",
        &mut block_fn(|i, d| fast_owen_scramble(i, d ^ seed)),
        &mut base,
    );
    block(
        "owen::exact_owen_scramble",
        &mut block_fn(|i, d| exact_owen_scramble(i, d as u64)),
        &mut base,
    );
    block(
        "base2::van_der_corput",
        &mut block_fn(van_der_corput),
        &mut base,
    );
    block("base2::sobol2", &mut block_fn(sobol2), &mut base);
    block(
        "base2::larcher_pillichshammer",
        &mut block_fn(larcher_pillichshammer),
        &mut base,
    );
    block(
        "radical_inverse_u32, bases 2, 3, 5, 7",
        &mut block_fn(|i, d| radical_inverse_u32(d as usize, i as u64)),
        &mut base,
    );
    block(
        "radical_inverse_u32, bases 17 … 23",
        &mut block_fn(|i, d| radical_inverse_u32(6 + d as usize, i as u64)),
        &mut base,
    );
    block(
        "folded_radical_inverse_u32, bases 2 … 7",
        &mut block_fn(|i, d| folded_radical_inverse_u32(d as usize, i as u64)),
        &mut base,
    );
    let perms = DigitPermutations::new(5, 16);
    block(
        "scrambled_radical_inverse_u32, bases 2 … 7",
        &mut block_fn(|i, d| {
            scrambled_radical_inverse_u32(d as usize, i as u64, perms.get(d as usize))
        }),
        &mut base,
    );
    block(
        "permute::permutation_element (n = 1000)",
        &mut block_fn(|i, d| permutation_element(i % 1000, 1000, d)),
        &mut base,
    );
    let mut table = vec![0u32; scratch_len(1000)];
    block(
        "permute::Permutation::fill (n = 1000, whole permutations)",
        &mut || {
            let mut acc = 0u32;
            for seed in 0..262u32 {
                Permutation::new(1000, black_box(seed)).fill(&mut table);
                acc ^= table[(seed % 1000) as usize];
            }
            black_box(acc);
            262 * 1000
        },
        &mut base,
    );

    let mut sampler_rows: Vec<(String, f64, f64, f64)> = Vec::new();
    let s = |v: &str| ParamValue::Str(v.into());
    let configs: Vec<(&str, Vec<(&str, ParamValue)>)> = vec![
        ("random", vec![]),
        ("stratified", vec![]),
        ("uniform", vec![]),
        ("bestcandidate", vec![]),
        ("lowdiscrepancy", vec![]),
        (
            "lowdiscrepancy",
            vec![("scramble", s("larcher-pillichshammer"))],
        ),
        (
            "lowdiscrepancy",
            vec![
                ("scramble", s("larcher-pillichshammer")),
                ("variant", s("net")),
            ],
        ),
        ("hammersley", vec![("decorrelate", s("offset"))]),
        (
            "hammersley",
            vec![
                ("decorrelate", s("offset")),
                ("radicalinverse", s("folded")),
            ],
        ),
        ("hammersley", vec![]),
        ("hammersley", vec![("radicalinverse", s("folded"))]),
        ("halton", vec![]),
        ("sobol", vec![]),
        ("maxmindist", vec![]),
        ("zsobol", vec![]),
        ("zsobol", vec![("randomization", s("owen"))]),
        ("paddedsobol", vec![]),
        ("paddedsobol", vec![("randomization", s("owen"))]),
        ("pmj02", vec![]),
    ];
    for (name, params) in &configs {
        let mut p = SamplerParams::new();
        for (k, v) in params {
            p.set(k, v.clone());
        }
        let mut smp = create_sampler(
            name,
            &p,
            SamplerContext {
                resolution: [256, 256],
                seed: 7,
            },
        )
        .expect("sampler");
        let light = smp.request_2d_array(16);
        // One pixel sample: camera sample (5 values) + a 16-point light array
        // (32) + 8 get_2d (16) = 53 values.
        let mut px = 0i32;
        let mut work = || {
            let mut acc = 0.0f32;
            let mut values = 0u64;
            for _ in 0..16 {
                smp.start_pixel([px % 256, px / 256 % 256]);
                px += 1;
                for i in 0..smp.pixel_sample_count() {
                    smp.start_sample(i);
                    let cs = smp.camera_sample();
                    acc += cs.film[0] + cs.lens[1] + cs.time;
                    acc += smp.array_2d(light)[15][1];
                    for _ in 0..8 {
                        acc += smp.get_2d()[0];
                    }
                    values += 53;
                }
            }
            black_box(acc);
            values
        };
        let (per_value, ratio) = paired(budget, &mut work, &mut base);
        let mut label = name.to_string();
        for (k, v) in params {
            if let ParamValue::Str(v) = v {
                label.push_str(&format!(" {k}={v}"));
            }
        }
        sampler_rows.push((label, per_value / 53.0, per_value, ratio));
    }

    println!(
        "Measured with `cargo bench -p nyquist-sampling` ({} ms per case; rate: best of 5 rounds; ratio: median over the rounds of the case against a `sobol_burley::sample` round run just before it).\n",
        budget.as_millis()
    );
    println!("| building block | values / s | ratio to sobol_burley::sample |");
    println!("|---|---:|---:|");
    for (n, r, ratio) in &rows {
        println!("| {n} | {:.1} M | {ratio:.2} |", r / 1e6);
    }
    println!();
    println!(
        "| sampler (16 spp, 16-sample 2D light array, 8 get_2d) | pixel samples / s | values / s | ratio to sobol_burley::sample |"
    );
    println!("|---|---:|---:|---:|");
    for (n, ps, vs, ratio) in &sampler_rows {
        println!(
            "| {n} | {:.2} M | {:.1} M | {ratio:.2} |",
            ps / 1e6,
            vs / 1e6
        );
    }
}
