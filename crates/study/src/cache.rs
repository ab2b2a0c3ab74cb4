//! The render cache: every finished render is stored as
//! `<dir>/<key>.exr` (32-bit float linear RGB, nyquist-render's writer)
//! with `<dir>/<key>.json` beside it (the job, the backend, seconds,
//! samples, array dimensions, image statistics). A study that stops can
//! resume: jobs whose key is present are not rendered again.
//!
//! Every file is written atomically (a temporary file in the same folder,
//! then a rename; `nyquist_render::image_io::write_atomically`), image
//! before metadata, so several processes (on several machines, over a
//! shared folder) may share one cache: the metadata is the completion
//! marker, written last, and it holds the FNV-1a digest of the image file's
//! bytes, which [`Cache::load`] checks. A process killed at any point
//! leaves at most an image without metadata, a stray temporary file or a
//! metadata file whose digest does not match; none of them is trusted, and
//! the job is rendered again; [`Cache::open`] deletes temporary files older
//! than a day ([`STALE_TEMPORARY_AGE`]). Two writers of the same key write the same
//! image bytes (renders are deterministic), so whichever rename comes last
//! leaves a valid entry.
//!
//! The key ([`cache_key`]) is FNV-1a (see [`crate::hash`]) over a canonical
//! serialisation of everything that determines the image: a schema tag, the
//! backend's id, the scene file's name and digest ([`crate::hash::scene_digest`]),
//! and the [`RenderJob`] with its parameter maps in sorted order.

use std::path::{Path, PathBuf};

use nyquist_render::image_io::{decode_exr, encode_exr, write_atomically};
use serde::{Deserialize, Serialize};

use crate::error::StudyError;
use crate::hash::fnv1a;
use crate::job::{Render, RenderJob};

/// Bumped when the meaning of a cached file changes.
const SCHEMA: &str = "nyquist-study-cache/1";

/// What [`cache_key`] hashes, serialised as compact JSON.
#[derive(Serialize)]
struct KeyMaterial<'a> {
    schema: &'a str,
    backend: &'a str,
    scene_file: String,
    scene_digest: &'a str,
    job: RenderJob,
}

/// The canonical text [`cache_key`] hashes (exposed for inspection and tests).
pub fn canonical_job_text(job: &RenderJob, scene_digest: &str, backend_id: &str) -> String {
    // The scene's folder differs between checkouts; its content does not.
    let scene_file = job
        .scene
        .file_name()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let mut j = job.clone();
    j.scene = PathBuf::from(&scene_file);
    let material = KeyMaterial {
        schema: SCHEMA,
        backend: backend_id,
        scene_file,
        scene_digest,
        job: j,
    };
    serde_json::to_string(&material).expect("a job always serialises")
}

/// The cache key of a job: 16 hex digits of FNV-1a over
/// [`canonical_job_text`].
pub fn cache_key(job: &RenderJob, scene_digest: &str, backend_id: &str) -> String {
    format!(
        "{:016x}",
        fnv1a(canonical_job_text(job, scene_digest, backend_id).as_bytes())
    )
}

/// The metadata stored beside each cached image.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct CacheMeta {
    /// The cache key (the file stem).
    pub key: String,
    /// The backend's id.
    pub backend: String,
    /// The scene digest used in the key.
    pub scene_digest: String,
    /// The job.
    pub job: RenderJob,
    /// The exact text the key was hashed from ([`canonical_job_text`]);
    /// [`Cache::load`] compares it, so a hash collision re-renders instead of
    /// returning the wrong image.
    pub canonical: String,
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Render seconds.
    pub seconds: f64,
    /// Camera samples taken.
    pub samples: u64,
    /// Mean of each channel over the image.
    pub mean_rgb: [f64; 3],
    /// Sample dimensions of the integrator's arrays (absent in entries of
    /// older versions).
    #[serde(default)]
    pub array_dimensions: Vec<[u32; 2]>,
    /// FNV-1a (16 hex digits) of the image file's bytes; an entry without
    /// it, or whose image does not match it, is not trusted.
    #[serde(default)]
    pub image_fnv1a: String,
}

/// How old a temporary file of the cache must be to count as left behind
/// by a killed writer: a write takes seconds, so a day is far beyond any
/// live one, on any machine sharing the folder.
pub const STALE_TEMPORARY_AGE: std::time::Duration = std::time::Duration::from_secs(24 * 3600);

/// Deletes the temporary files (`.<name>.<host>.<pid>.<n>.tmp`, see
/// `write_atomically`) older than [`STALE_TEMPORARY_AGE`] in `dir`; errors
/// are ignored (another process may delete the same file).
fn remove_stale_temporaries(dir: &Path) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    let now = std::time::SystemTime::now();
    for e in entries.flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        if !(name.starts_with('.') && name.ends_with(".tmp")) {
            continue;
        }
        let old = e
            .metadata()
            .and_then(|m| m.modified())
            .ok()
            .and_then(|t| now.duration_since(t).ok())
            .is_some_and(|age| age > STALE_TEMPORARY_AGE);
        if old {
            let _ = std::fs::remove_file(e.path());
        }
    }
}

/// A folder of cached renders.
#[derive(Clone, Debug)]
pub struct Cache {
    dir: PathBuf,
}

impl Cache {
    /// Opens (creating if needed) the cache folder.
    pub fn open(dir: &Path) -> Result<Cache, StudyError> {
        std::fs::create_dir_all(dir).map_err(|e| StudyError::io(dir, e))?;
        // The standard cache-directory tag: backup tools skip the folder, and
        // so does the scene digest if a cache sits inside a scene folder.
        let tag = dir.join("CACHEDIR.TAG");
        if !tag.exists() {
            write_atomically(
                &tag,
                b"Signature: 8a477f597d28d172789f06886806bc55\n# nyquist study render cache\n",
            )
            .map_err(|e| StudyError::Image {
                path: tag.clone(),
                message: e.to_string(),
            })?;
        }
        remove_stale_temporaries(dir);
        Ok(Cache {
            dir: dir.to_path_buf(),
        })
    }

    /// The cache folder.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// Where the image of `key` is stored.
    pub fn image_path(&self, key: &str) -> PathBuf {
        self.dir.join(format!("{key}.exr"))
    }

    /// Where the metadata of `key` is stored.
    pub fn meta_path(&self, key: &str) -> PathBuf {
        self.dir.join(format!("{key}.json"))
    }

    /// The cached render of `key`, if both files exist, the metadata's
    /// canonical text equals `canonical` and the image's bytes match the
    /// metadata's digest. A damaged or half-written entry counts as absent.
    pub fn load(&self, key: &str, canonical: &str) -> Option<(Render, CacheMeta)> {
        let meta_text = std::fs::read_to_string(self.meta_path(key)).ok()?;
        let meta: CacheMeta = serde_json::from_str(&meta_text).ok()?;
        if meta.key != key || meta.canonical != canonical {
            return None;
        }
        let path = self.image_path(key);
        let bytes = std::fs::read(&path).ok()?;
        if meta.image_fnv1a != format!("{:016x}", fnv1a(&bytes)) {
            return None;
        }
        let image = decode_exr(&bytes, &path).ok()?;
        if (image.width as u32, image.height as u32) != (meta.width, meta.height) {
            return None;
        }
        let render = Render {
            image,
            seconds: meta.seconds,
            samples: meta.samples,
            array_dimensions: meta.array_dimensions.clone(),
        };
        Some((render, meta))
    }

    /// The metadata of `key` alone (the image is not read or checked), if
    /// present and readable: for listings such as the measured seconds of
    /// `--plan`, never for the report.
    pub fn meta(&self, key: &str) -> Option<CacheMeta> {
        let text = std::fs::read_to_string(self.meta_path(key)).ok()?;
        serde_json::from_str::<CacheMeta>(&text)
            .ok()
            .filter(|m| m.key == key)
    }

    /// Stores a render and its metadata, each file atomically, image first,
    /// so an interrupted write never leaves an entry that [`Cache::load`]
    /// accepts.
    pub fn store(
        &self,
        key: &str,
        canonical: &str,
        job: &RenderJob,
        scene_digest: &str,
        backend_id: &str,
        render: &Render,
    ) -> Result<CacheMeta, StudyError> {
        let img = &render.image;
        let path = self.image_path(key);
        let bytes = encode_exr(img).map_err(|message| StudyError::Image {
            path: path.clone(),
            message,
        })?;
        let meta = CacheMeta {
            key: key.to_string(),
            backend: backend_id.to_string(),
            scene_digest: scene_digest.to_string(),
            job: job.clone(),
            canonical: canonical.to_string(),
            width: img.width as u32,
            height: img.height as u32,
            seconds: render.seconds,
            samples: render.samples,
            mean_rgb: img.block_mean(0, 0, img.width, img.height),
            array_dimensions: render.array_dimensions.clone(),
            image_fnv1a: format!("{:016x}", fnv1a(&bytes)),
        };
        write_atomically(&path, &bytes).map_err(|e| StudyError::Image {
            path: path.clone(),
            message: e.to_string(),
        })?;
        let mp = self.meta_path(key);
        let text = serde_json::to_string_pretty(&meta).expect("metadata serialises");
        write_atomically(&mp, text.as_bytes()).map_err(|e| StudyError::Image {
            path: mp.clone(),
            message: e.to_string(),
        })?;
        Ok(meta)
    }
}
