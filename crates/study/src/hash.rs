//! A stable 64-bit hash (FNV-1a) for cache keys and scene digests.
//!
//! Rust's `DefaultHasher` is randomised per process and may change between
//! releases, so cache keys use FNV-1a, whose definition is fixed: start from
//! the offset basis 0xcbf29ce484222325, then for every byte `h = (h ^ byte) *
//! 0x100000001b3` (mod 2^64). Constants from the published FNV definition
//! (Fowler, Noll, Vo).

use std::path::{Path, PathBuf};

use crate::error::StudyError;

const OFFSET_BASIS: u64 = 0xcbf2_9ce4_8422_2325;
const PRIME: u64 = 0x0000_0100_0000_01b3;

/// An incremental FNV-1a hasher.
#[derive(Clone, Copy, Debug)]
pub struct Fnv1a(u64);

impl Default for Fnv1a {
    fn default() -> Self {
        Fnv1a(OFFSET_BASIS)
    }
}

impl Fnv1a {
    /// A fresh hasher.
    pub fn new() -> Self {
        Self::default()
    }

    /// Feeds bytes.
    pub fn write(&mut self, bytes: &[u8]) {
        let mut h = self.0;
        for &b in bytes {
            h ^= b as u64;
            h = h.wrapping_mul(PRIME);
        }
        self.0 = h;
    }

    /// The hash of everything fed so far.
    pub fn finish(&self) -> u64 {
        self.0
    }
}

/// FNV-1a of `bytes`.
pub fn fnv1a(bytes: &[u8]) -> u64 {
    let mut h = Fnv1a::new();
    h.write(bytes);
    h.finish()
}

/// A digest of a scene: FNV-1a over the relative path and content of every
/// scene input file (extensions in [`SCENE_INPUT_EXTENSIONS`]) in the scene
/// file's folder and its subfolders, in sorted order, so that editing the
/// scene, an included mesh or a texture invalidates the cached renders.
/// Folders holding a `CACHEDIR.TAG` (such as a study cache) are skipped.
/// Returned as 16 hex digits.
pub fn scene_digest(scene_file: &Path) -> Result<String, StudyError> {
    if !scene_file.is_file() {
        return Err(StudyError::io(
            scene_file,
            std::io::Error::new(std::io::ErrorKind::NotFound, "scene file not found"),
        ));
    }
    // A bare file name's parent is "" (not None): that is the current folder.
    let dir = match scene_file.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let mut files = Vec::new();
    collect_files(dir, &mut files)?;
    files.sort();
    let mut h = Fnv1a::new();
    for f in files {
        let rel = f.strip_prefix(dir).unwrap_or(&f);
        h.write(rel.to_string_lossy().as_bytes());
        h.write(&[0]);
        let bytes = std::fs::read(&f).map_err(|e| StudyError::io(&f, e))?;
        h.write(&(bytes.len() as u64).to_le_bytes());
        h.write(&bytes);
    }
    Ok(format!("{:016x}", h.finish()))
}

/// File extensions that count as scene input for [`scene_digest`].
pub const SCENE_INPUT_EXTENSIONS: &[&str] = &[
    "pbrt", "ply", "obj", "exr", "png", "tga", "pfm", "hdr", "spd", "jpg", "jpeg", "bmp",
];

fn collect_files(dir: &Path, out: &mut Vec<PathBuf>) -> Result<(), StudyError> {
    if dir.join("CACHEDIR.TAG").exists() {
        return Ok(());
    }
    let entries = std::fs::read_dir(dir).map_err(|e| StudyError::io(dir, e))?;
    for entry in entries {
        let entry = entry.map_err(|e| StudyError::io(dir, e))?;
        let path = entry.path();
        let ty = entry.file_type().map_err(|e| StudyError::io(&path, e))?;
        if ty.is_dir() {
            collect_files(&path, out)?;
        } else if ty.is_file()
            && path
                .extension()
                .and_then(|e| e.to_str())
                .is_some_and(|e| SCENE_INPUT_EXTENSIONS.contains(&e.to_ascii_lowercase().as_str()))
        {
            out.push(path);
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fnv1a_matches_published_test_vectors() {
        // Test vectors of the FNV-1a 64-bit definition.
        assert_eq!(fnv1a(b""), 0xcbf29ce484222325);
        assert_eq!(fnv1a(b"a"), 0xaf63dc4c8601ec8c);
        assert_eq!(fnv1a(b"foobar"), 0x85944171f73967e8);
    }

    #[test]
    fn incremental_equals_one_shot() {
        let mut h = Fnv1a::new();
        h.write(b"foo");
        h.write(b"bar");
        assert_eq!(h.finish(), fnv1a(b"foobar"));
    }
}
