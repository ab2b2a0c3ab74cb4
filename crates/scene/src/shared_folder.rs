//! Where the shared folder is: the scenes, references and data that sit
//! beside a clone of the repository (`../shared`), used by the tests, the
//! benches and `nyquist bench`'s default scene list.

use std::path::PathBuf;

/// The environment variable that moves the shared folder.
pub const SHARED_ENV: &str = "NYQUIST_SHARED";

/// The shared folder: `$NYQUIST_SHARED` if set, else `shared` beside the
/// workspace this crate was built in (`<clone>/../shared`, written without
/// `..` so that messages name it plainly). The folder may not exist;
/// callers say what they need from it.
pub fn shared_folder() -> PathBuf {
    std::env::var_os(SHARED_ENV)
        .map(PathBuf::from)
        .unwrap_or_else(|| {
            // This crate is `<clone>/crates/scene`.
            let crate_dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
            match crate_dir.ancestors().nth(3) {
                Some(holder) => holder.join("shared"),
                None => crate_dir.join("../../../shared"),
            }
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_to_the_folder_beside_the_clone() {
        // The test process may have NYQUIST_SHARED set (CI does not); both
        // answers are checked against what they must be.
        let got = shared_folder();
        match std::env::var_os(SHARED_ENV) {
            Some(p) => assert_eq!(got, PathBuf::from(p)),
            None => {
                // `shared` in the folder that holds the clone (which exists
                // even where the shared folder does not).
                let clone = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
                let beside = clone
                    .canonicalize()
                    .unwrap()
                    .parent()
                    .unwrap()
                    .to_path_buf();
                assert_eq!(got.parent().unwrap().canonicalize().unwrap(), beside);
                assert_eq!(got.file_name().unwrap(), "shared");
                assert!(
                    !got.components()
                        .any(|c| c == std::path::Component::ParentDir),
                    "{}",
                    got.display()
                );
            }
        }
    }
}
