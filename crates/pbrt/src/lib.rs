//! nyquist-pbrt: reads pbrt-v1/v2/v3/v4 scene files into a nyquist
//! [`SceneDescription`](nyquist_scene::SceneDescription).
//!
//! ```no_run
//! let parsed = nyquist_pbrt::parse_file("scene.pbrt", &Default::default())?;
//! println!("{}", parsed.version_note());
//! for w in &parsed.warnings {
//!     eprintln!("{w}");
//! }
//! # Ok::<(), nyquist_pbrt::PbrtError>(())
//! ```
//!
//! Modules: `lexer` (tokens with line and column), `param_list`
//! (typed parameter lists), `parser` (directives, graphics state, `Include`),
//! [`version`] (which pbrt version, pbrt-v1's `LookAt`), [`defaults`] (what
//! each version renders when a file is silent), [`error`] (diagnostics).

#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod defaults;
pub mod error;
mod lexer;
mod options;
mod param_list;
mod parser;
mod state;
pub mod version;

use std::path::Path;
use std::sync::Arc;

pub use error::{ErrorKind, PbrtError, Warning, diagnostic};
pub use options::{ParseOptions, ParsedScene};
pub use version::{PbrtVersion, VersionReason};

/// Reads the scene file `path` and everything it includes.
pub fn parse_file(path: impl AsRef<Path>, opts: &ParseOptions) -> Result<ParsedScene, PbrtError> {
    let path = path.as_ref();
    let bytes = parser::read_limited(path, opts.max_file_bytes).map_err(|(kind, why)| {
        PbrtError::unlocated(
            kind,
            format!("cannot read the scene file {}: {why}", path.display()),
        )
    })?;
    parse_bytes(&bytes, path, opts)
}

/// Reads scene text as if it were the file `virtual_path` (which need not
/// exist): `Include`s are resolved against its folder, and its folder name
/// takes part in choosing the pbrt version.
pub fn parse_str(
    text: &str,
    virtual_path: impl AsRef<Path>,
    opts: &ParseOptions,
) -> Result<ParsedScene, PbrtError> {
    parse_bytes(text.as_bytes(), virtual_path, opts)
}

/// Like [`parse_str`] for bytes that may not be UTF-8 (they give a located
/// error if they are not).
pub fn parse_bytes(
    bytes: &[u8],
    virtual_path: impl AsRef<Path>,
    opts: &ParseOptions,
) -> Result<ParsedScene, PbrtError> {
    let path = virtual_path.as_ref();
    if bytes.len() as u64 > opts.max_file_bytes {
        return Err(PbrtError::unlocated(
            ErrorKind::Limit,
            format!(
                "the scene file {} is {} bytes, more than the limit of {} bytes \
                 (raise ParseOptions::max_file_bytes to read it)",
                path.display(),
                bytes.len(),
                opts.max_file_bytes
            ),
        ));
    }
    let src: Arc<[u8]> = Arc::from(bytes);
    let (version, reason) = choose_version(opts, path, &src);
    parser::Parser::new(opts, version, path, src).run(reason)
}

/// The version rule (see [`version`]): explicit option, then a `pbrt-vN`
/// ancestor folder, then version-specific syntax in the main file, then v3.
pub fn choose_version(
    opts: &ParseOptions,
    path: &Path,
    main_text: &[u8],
) -> (PbrtVersion, VersionReason) {
    if let Some(v) = opts.version {
        return (v, VersionReason::Explicit);
    }
    if let Some((v, dir)) = version::version_from_path(path) {
        return (v, VersionReason::Folder(dir));
    }
    let mut lex = lexer::Lexer::new(Arc::from(main_text), opts.max_token_bytes);
    if let Some((v, what, line)) = version::version_from_syntax(&mut lex) {
        return (v, VersionReason::Syntax(what, line));
    }
    (PbrtVersion::V3, VersionReason::Default)
}
