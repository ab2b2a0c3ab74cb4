//! Rewrites `data/best_candidate_table.bin`, the shipped best-candidate
//! table, from `nyquist_sampling::best_candidate::compute_table` (run from
//! the repository root):
//!
//!     cargo run --release -p nyquist-sampling --example write_best_candidate_table

use nyquist_sampling::best_candidate::{compute_table, encode_table};

fn main() {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("data/best_candidate_table.bin");
    let bytes = encode_table(&compute_table());
    let tmp = path.with_extension("bin.tmp");
    std::fs::write(&tmp, &bytes).expect("write the temporary table");
    std::fs::rename(&tmp, &path).expect("rename the table into place");
    println!("{}: {} bytes", path.display(), bytes.len());
}
