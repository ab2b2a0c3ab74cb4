//! `cargo bench -p nyquist-sampling`: samples per second of every building
//! block and every registered sampler, with `sobol_burley::sample` as the
//! baseline measured in the same run. Prints a Markdown table.

use std::hint::black_box;
use std::time::{Duration, Instant};

use nyquist_sampling::base2::{larcher_pillichshammer, sobol2, van_der_corput};
use nyquist_sampling::owen::{
    exact_owen_scramble, fast_owen_scramble, sobol_owen, sobol_owen_f32, sobol_owen_shuffled,
};
use nyquist_sampling::permute::permutation_element;
use nyquist_sampling::radical_inverse::{
    DigitPermutations, folded_radical_inverse_u32, radical_inverse_u32,
    scrambled_radical_inverse_u32,
};
use nyquist_sampling::sobol::sobol_u32;
use nyquist_sampling::{ParamValue, SamplerContext, SamplerParams, create_sampler};

/// Runs `f` (which returns how many values it produced) repeatedly for about
/// `budget`, best of 5 rounds; returns values per second.
fn rate(budget: Duration, mut f: impl FnMut() -> u64) -> f64 {
    f(); // warm up (lazy tables)
    let mut best = 0.0f64;
    for _ in 0..5 {
        let start = Instant::now();
        let mut n = 0u64;
        while start.elapsed() < budget {
            n += f();
        }
        best = best.max(n as f64 / start.elapsed().as_secs_f64());
    }
    best
}

/// A building-block workload: `g(i, dim)` for 4 dimensions × 65536 indices.
fn block(budget: Duration, g: impl Fn(u32, u32) -> u32) -> f64 {
    rate(budget, || {
        let mut acc = 0u32;
        for dim in 0..4u32 {
            for i in 0..65536u32 {
                acc ^= g(black_box(i), black_box(dim));
            }
        }
        black_box(acc);
        4 * 65536
    })
}

fn main() {
    let budget = Duration::from_millis(
        std::env::var("NYQUIST_BENCH_MS")
            .ok()
            .and_then(|v| v.parse().ok())
            .unwrap_or(300),
    );
    let seed = 1_234_567_890u32;
    let mut rows: Vec<(String, f64)> = Vec::new();

    // The machine may be shared: measure the baseline first and last and keep the best.
    let baseline_first = block(budget, |i, d| sobol_burley::sample(i, d, seed).to_bits());
    rows.push(("sobol_burley::sample (baseline)".into(), baseline_first));
    rows.push((
        "owen::sobol_owen_f32 (Owen-scrambled Sobol')".into(),
        block(budget, |i, d| sobol_owen_f32(i, d, seed).to_bits()),
    ));
    rows.push((
        "owen::sobol_owen (u32)".into(),
        block(budget, |i, d| sobol_owen(i, d, seed)),
    ));
    rows.push((
        "owen::sobol_owen_shuffled (as sobol_burley: index shuffled too)".into(),
        block(budget, |i, d| sobol_owen_shuffled(i, d, seed)),
    ));
    rows.push((
        "sobol::sobol_u32 (plain Sobol')".into(),
        block(budget, |i, d| sobol_u32(i as u64, d as usize, 0)),
    ));
    rows.push((
        "owen::fast_owen_scramble".into(),
        block(budget, |i, d| fast_owen_scramble(i, d ^ seed)),
    ));
    rows.push((
        "owen::exact_owen_scramble".into(),
        block(budget, |i, d| exact_owen_scramble(i, d as u64)),
    ));
    rows.push((
        "base2::van_der_corput".into(),
        block(budget, van_der_corput),
    ));
    rows.push(("base2::sobol2".into(), block(budget, sobol2)));
    rows.push((
        "base2::larcher_pillichshammer".into(),
        block(budget, larcher_pillichshammer),
    ));
    rows.push((
        "radical_inverse_u32, bases 2, 3, 5, 7".into(),
        block(budget, |i, d| radical_inverse_u32(d as usize, i as u64)),
    ));
    rows.push((
        "radical_inverse_u32, bases 17 … 23".into(),
        block(budget, |i, d| radical_inverse_u32(6 + d as usize, i as u64)),
    ));
    rows.push((
        "folded_radical_inverse_u32, bases 2 … 7".into(),
        block(budget, |i, d| {
            folded_radical_inverse_u32(d as usize, i as u64)
        }),
    ));
    let perms = DigitPermutations::new(5, 16);
    rows.push((
        "scrambled_radical_inverse_u32, bases 2 … 7".into(),
        block(budget, |i, d| {
            scrambled_radical_inverse_u32(d as usize, i as u64, perms.get(d as usize))
        }),
    ));
    rows.push((
        "permute::permutation_element (n = 1000)".into(),
        block(budget, |i, d| permutation_element(i % 1000, 1000, d)),
    ));

    let baseline_last = block(budget, |i, d| sobol_burley::sample(i, d, seed).to_bits());
    let baseline = baseline_first.max(baseline_last);
    rows[0].1 = baseline;
    let mut sampler_rows: Vec<(String, f64, f64)> = Vec::new();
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
        let per_value = rate(budget, || {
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
        });
        let mut label = name.to_string();
        for (k, v) in params {
            if let ParamValue::Str(v) = v {
                label.push_str(&format!(" {k}={v}"));
            }
        }
        sampler_rows.push((label, per_value / 53.0, per_value));
    }

    println!(
        "Measured with `cargo bench -p nyquist-sampling` ({} ms per case, best of 5).\n",
        budget.as_millis()
    );
    println!("| building block | values / s | ratio to sobol_burley::sample |");
    println!("|---|---:|---:|");
    for (n, r) in &rows {
        println!("| {n} | {:.1} M | {:.2} |", r / 1e6, r / baseline);
    }
    println!();
    println!(
        "| sampler (16 spp, 16-sample 2D light array, 8 get_2d) | pixel samples / s | values / s | ratio to sobol_burley::sample |"
    );
    println!("|---|---:|---:|---:|");
    for (n, ps, vs) in &sampler_rows {
        println!(
            "| {n} | {:.2} M | {:.1} M | {:.2} |",
            ps / 1e6,
            vs / 1e6,
            vs / baseline
        );
    }
}
