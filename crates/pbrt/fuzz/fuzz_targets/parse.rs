//! Fuzz target: any bytes given to the pbrt reader must give a scene or a
//! located error, never a panic. Includes resolve against a folder that does
//! not exist, so every run stays in memory.
#![no_main]

use libfuzzer_sys::fuzz_target;
use nyquist_pbrt::{ParseOptions, parse_bytes};

fuzz_target!(|data: &[u8]| {
    // The first byte picks the folder name, so all three version rules run.
    let dir = match data.first().map(|b| b % 4) {
        Some(0) => "pbrt-v1",
        Some(1) => "pbrt-v2",
        Some(2) => "pbrt-v3",
        _ => "plain",
    };
    let path = format!("/nonexistent-nyquist-fuzz/{dir}/input.pbrt");
    let opts = ParseOptions {
        // Small limits keep each run fast; the logic is the same.
        max_token_bytes: 4096,
        max_nesting: 256,
        ..Default::default()
    };
    if let Err(e) = parse_bytes(data, &path, &opts) {
        // Rendering the diagnostic must not panic either.
        let _ = e.to_string();
        assert!(e.loc.is_some(), "unlocated error: {e}");
    }
});
