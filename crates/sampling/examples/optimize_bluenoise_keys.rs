//! Regenerates `data/bluenoise_keys.bin`, the optimised per-pixel keys of the
//! `bluenoisesobol` sampler (see `nyquist_sampling::bluenoise_keys`):
//!
//! ```sh
//! cargo run --release -p nyquist-sampling --example optimize_bluenoise_keys -- \
//!     crates/sampling/data/bluenoise_keys.bin [SIDE] [SWEEPS]
//! ```
//!
//! One tile per optimised 2D dimension pair (sampler dimensions 0–1 film,
//! 5–6 the first array / get_2d; each pair's sequence is Sobol' 0–1 with its
//! own scramble) and pixel point count (1, 2, 4 … 256), on two threads.
//! Prints the energy before and after and the swaps accepted. The output is
//! the same bytes on every run (about 40 s on 2 idle cores).

use nyquist_sampling::bluenoise_keys::{OptimiseConfig, encode, optimise_tile};
use nyquist_sampling::bluenoise_sobol::tile_order;

fn main() {
    let mut args = std::env::args().skip(1);
    let out = args.next().unwrap_or_else(|| {
        eprintln!("usage: optimize_bluenoise_keys OUTPUT.bin [SIDE (128)] [SWEEPS (200)]");
        std::process::exit(2);
    });
    let parse = |v: Option<String>, d: u64, what: &str| -> u64 {
        v.map_or(d, |s| {
            s.parse().unwrap_or_else(|_| {
                eprintln!("bad {what}: {s}");
                std::process::exit(2)
            })
        })
    };
    let side = parse(args.next(), 128, "side") as usize;
    let sweeps = parse(args.next(), 200, "sweeps") as u32;
    let start = std::time::Instant::now();
    let jobs = tile_order();
    let run = |&(dim, log2_count): &(u32, u32)| {
        optimise_tile(&OptimiseConfig {
            side,
            sobol_dim: dim,
            log2_count,
            sweeps,
            seed: 0x6b65_7973 + dim as u64,
        })
    };
    // Two threads, each taking every other job; results back in job order.
    let (even, odd): (Vec<_>, Vec<_>) = std::thread::scope(|s| {
        let a = s.spawn(|| jobs.iter().step_by(2).map(run).collect::<Vec<_>>());
        let b = s.spawn(|| jobs.iter().skip(1).step_by(2).map(run).collect::<Vec<_>>());
        (
            a.join().expect("optimiser thread"),
            b.join().expect("optimiser thread"),
        )
    });
    let mut tiles = Vec::with_capacity(jobs.len());
    let (mut ea, mut eb) = (even.into_iter(), odd.into_iter());
    for k in 0..jobs.len() {
        tiles.push(if k % 2 == 0 { ea.next() } else { eb.next() }.expect("one result per job"));
    }
    for (tile, rep) in &tiles {
        println!(
            "pair at dimensions {}-{}, {} points: energy {:.4} -> {:.4} ({:.1} %), {} of {} swaps accepted",
            tile.sobol_dim,
            tile.sobol_dim + 1,
            1u32 << tile.log2_count,
            rep.energy_before,
            rep.energy_after,
            100.0 * rep.energy_after / rep.energy_before,
            rep.accepted,
            rep.proposed
        );
    }
    let keys: Vec<_> = tiles.into_iter().map(|(t, _)| t).collect();
    let bytes = encode(&keys);
    let tmp = format!("{out}.tmp");
    std::fs::write(&tmp, &bytes)
        .and_then(|()| std::fs::rename(&tmp, &out))
        .unwrap_or_else(|e| {
            eprintln!("{out}: {e}");
            std::process::exit(1)
        });
    println!(
        "wrote {out} ({} bytes) in {:.1} s",
        bytes.len(),
        start.elapsed().as_secs_f64()
    );
}
