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

/// The shared folder (scenes), honouring NYQUIST_SHARED.
pub fn shared_dir() -> PathBuf {
    std::env::var_os("NYQUIST_SHARED")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../../shared")))
}

/// A small pbrt-v3 scene (a checkered floor, a sphere, a disk area light
/// with 2 light samples): renders in milliseconds at the tests' sizes.
pub const TINY_SCENE: &str = r#"LookAt 0 2 -4  0 0.3 0  0 1 0
Camera "perspective" "float fov" [45]
Film "image" "integer xresolution" [24] "integer yresolution" [16]
Sampler "random" "integer pixelsamples" [4]
Integrator "directlighting"
WorldBegin
AttributeBegin
  AreaLightSource "diffuse" "rgb L" [8 8 8] "integer nsamples" [2]
  Translate 0.5 3 0
  Rotate 90 1 0 0
  Shape "disk" "float radius" [1]
AttributeEnd
Texture "checks" "spectrum" "checkerboard" "float uscale" [8] "float vscale" [8]
    "rgb tex1" [0.9 0.9 0.9] "rgb tex2" [0.1 0.1 0.1]
AttributeBegin
  Material "matte" "texture Kd" "checks"
  Shape "trianglemesh" "integer indices" [0 1 2 0 2 3]
      "point P" [-4 0 -4  4 0 -4  4 0 4  -4 0 4] "float uv" [0 0 1 0 1 1 0 1]
AttributeEnd
AttributeBegin
  Material "matte" "rgb Kd" [0.5 0.2 0.1]
  Translate 0 0.5 0
  Shape "sphere" "float radius" [0.5]
AttributeEnd
WorldEnd
"#;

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
