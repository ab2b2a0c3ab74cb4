//! Shared helpers of the integration tests.
#![allow(dead_code)]

use std::path::PathBuf;

/// The shared folder (scenes, references).
pub use nyquist_scene::shared_folder as shared;

/// A file of the shared folder (`rel` below it). Panics, naming the path,
/// when it is missing: these tests need `../shared` beside the clone or
/// `NYQUIST_SHARED` (see the README), and must not pass without it.
pub fn shared_file(rel: &str) -> PathBuf {
    let path = shared().join(rel);
    assert!(
        path.exists(),
        "{} is missing: put the shared folder beside the clone or set NYQUIST_SHARED",
        path.display()
    );
    path
}

/// Mean of all pixels' RGB average.
pub fn mean(img: &nyquist_render::Image) -> f64 {
    let m = img.block_mean(0, 0, img.width, img.height);
    (m[0] + m[1] + m[2]) / 3.0
}
