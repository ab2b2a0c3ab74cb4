//! The shipped best-candidate table (`data/best_candidate_table.bin`) is
//! bit-identical to the table the algorithm computes, so shipping it changes
//! no sample value (the bestcandidate digests check the samples too).

use nyquist_sampling::best_candidate::{
    TABLE_SIZE, best_candidate_table, compute_table, decode_table, encode_table,
};

#[test]
fn shipped_table_is_the_computed_table_bit_for_bit() {
    let computed = compute_table();
    let shipped = best_candidate_table();
    assert_eq!(computed.len(), TABLE_SIZE);
    assert_eq!(shipped.len(), TABLE_SIZE);
    for (k, (a, b)) in computed.iter().zip(shipped).enumerate() {
        assert_eq!(
            a.map(f32::to_bits),
            b.map(f32::to_bits),
            "sample {k}: computed {a:?}, shipped {b:?} (regenerate: cargo run --release -p nyquist-sampling --example write_best_candidate_table)"
        );
    }
    assert_eq!(decode_table(&encode_table(&computed)).unwrap(), computed);
}

#[test]
fn a_table_file_of_the_wrong_size_is_refused() {
    let err = decode_table(&[0u8; 100]).unwrap_err();
    assert_eq!(err, "100 bytes, expected 81920 (4096 samples of 5 f32)");
}
