//! Helpers shared by the integration tests.
#![allow(dead_code)]

use std::cell::Cell;
use std::path::{Path, PathBuf};

use nyquist_study::{
    NyquistBackend, Progress, Render, RenderBackend, RenderJob, StudyError, StudyOptions,
};

/// The repository's `studies/` folder.
pub fn studies_dir() -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../studies"))
}

/// A small pbrt-v3 scene (a checkered floor, a sphere, a disk area light
/// with 2 light samples): renders in milliseconds at the tests' sizes. The
/// cluster tests of the CLI crate use the same file.
pub const TINY_SCENE: &str = include_str!("../data/tiny.pbrt");
/// Writes [`TINY_SCENE`] as `dir/scene/tiny.pbrt` and returns its path.
pub fn tiny_scene(dir: &Path) -> PathBuf {
    let d = dir.join("scene");
    std::fs::create_dir_all(&d).unwrap();
    let p = d.join("tiny.pbrt");
    std::fs::write(&p, TINY_SCENE).unwrap();
    p
}

/// The real renderer, counting its renders (the cache tests check that an
/// unchanged job is not rendered again).
#[derive(Default)]
pub struct Counting {
    /// The renderer.
    pub inner: NyquistBackend,
    /// Renders so far.
    pub calls: Cell<usize>,
}

impl RenderBackend for Counting {
    fn id(&self) -> String {
        self.inner.id()
    }

    fn render(&self, job: &RenderJob) -> Result<Render, StudyError> {
        self.calls.set(self.calls.get() + 1);
        self.inner.render(job)
    }
}

/// Quiet study options writing to `out` (the tests' usual run).
pub fn quiet_options(out: PathBuf) -> StudyOptions {
    StudyOptions {
        output_dir: Some(out),
        progress: Progress::Never,
        ..Default::default()
    }
}
