//! Output paths are checked before any work: a render, a comparison or a
//! lab measurement that cannot write its result should fail at once, not
//! after the work.

use std::path::{Path, PathBuf};

/// Refuses an output path that cannot be written: an extension not in
/// `extensions` (any if empty), a missing or read-only folder, or a folder
/// in place of the file. The message names the path.
pub fn check_output(path: &Path, extensions: &[&str]) -> Result<(), String> {
    if !extensions.is_empty() {
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        if !ext.is_some_and(|e| extensions.contains(&e.as_str())) {
            let names: Vec<String> = extensions.iter().map(|e| format!(".{e}")).collect();
            return Err(format!(
                "output {}: unsupported format (use a {} file name)",
                path.display(),
                names.join(" or ")
            ));
        }
    }
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    if !dir.is_dir() {
        return Err(format!(
            "output {}: the folder {} does not exist",
            path.display(),
            dir.display()
        ));
    }
    let md = std::fs::metadata(&dir).map_err(|e| format!("output {}: {e}", path.display()))?;
    if md.permissions().readonly() {
        return Err(format!(
            "output {}: the folder {} is read-only",
            path.display(),
            dir.display()
        ));
    }
    if path.is_dir() {
        return Err(format!("output {}: is a folder", path.display()));
    }
    Ok(())
}

/// [`check_output`] for each path given.
pub fn check_outputs(paths: &[(Option<&Path>, &[&str])]) -> Result<(), String> {
    for (p, exts) in paths {
        if let Some(p) = p {
            check_output(p, exts)?;
        }
    }
    Ok(())
}
