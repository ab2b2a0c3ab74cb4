//! Fuzz target: any bytes given to the PLY reader must give a mesh or an
//! error, never a panic, and a mesh must have in-range indices.
#![no_main]

use libfuzzer_sys::fuzz_target;
use nyquist_scene::mesh::ply::parse_ply;

fuzz_target!(|data: &[u8]| {
    if let Ok(mesh) = parse_ply(data) {
        let n = mesh.positions.len();
        assert!(mesh.indices.iter().all(|&i| (i as usize) < n), "index out of range");
    }
});
