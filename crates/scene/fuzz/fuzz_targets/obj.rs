//! Fuzz target: any text given to the OBJ reader must give a mesh or an
//! error, never a panic, and a mesh must have in-range indices.
#![no_main]

use libfuzzer_sys::fuzz_target;
use nyquist_scene::mesh::obj::parse_obj;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        if let Ok(mesh) = parse_obj(text) {
            let n = mesh.positions.len();
            assert!(mesh.indices.iter().all(|&i| (i as usize) < n), "index out of range");
        }
    }
});
