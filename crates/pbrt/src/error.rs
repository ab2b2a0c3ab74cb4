//! Errors and warnings of the reader, with rendered diagnostics.
//!
//! An error names `file:line:column`, says what is wrong and what was
//! expected, shows the offending line with a caret under the column, and
//! lists the chain of `Include`s that led to the file:
//!
//! ```text
//! error: unknown directive `Shap`; did you mean Shape?
//!   --> scenes/a.pbrt:12:3
//!    |
//! 12 |   Shap "sphere"
//!    |   ^
//!    = included from scenes/main.pbrt:3:1
//! ```

use std::fmt;

use nyquist_scene::SourceLoc;

/// What kind of failure an error is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ErrorKind {
    /// A file could not be read (missing scene or Include file).
    Io,
    /// The text is not valid pbrt syntax (tokens, value lists, counts).
    Syntax,
    /// Valid syntax with invalid meaning (wrong block, unknown names,
    /// unbalanced blocks, cyclic includes, singular transforms).
    Semantic,
    /// A resource limit of [`crate::ParseOptions`] was exceeded.
    Limit,
}

/// A reader error: where, what, and the rendered diagnostic.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PbrtError {
    /// The kind of failure.
    pub kind: ErrorKind,
    /// Where it happened (`None` for a main file that cannot be read).
    pub loc: Option<SourceLoc>,
    /// What is wrong and what was expected, without location.
    pub message: String,
    /// The `Include` directives that led to `loc`'s file, innermost first.
    pub include_chain: Vec<SourceLoc>,
    /// The full diagnostic as [`fmt::Display`] prints it.
    pub rendered: String,
}

impl fmt::Display for PbrtError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.rendered)
    }
}

impl std::error::Error for PbrtError {}

impl PbrtError {
    /// Builds an error and renders its diagnostic. `source` is the text of
    /// `loc`'s file (for the snippet), if available.
    pub(crate) fn new(
        kind: ErrorKind,
        loc: Option<SourceLoc>,
        message: String,
        include_chain: Vec<SourceLoc>,
        source: Option<&[u8]>,
    ) -> Self {
        let rendered = render("error", loc.as_ref(), &message, &include_chain, source);
        PbrtError {
            kind,
            loc,
            message,
            include_chain,
            rendered,
        }
    }

    /// An error without a location (e.g. the main file cannot be read).
    pub(crate) fn unlocated(kind: ErrorKind, message: String) -> Self {
        Self::new(kind, None, message, Vec::new(), None)
    }

    /// `line:column` of the error, if located (handy in tests and logs).
    pub fn line_col(&self) -> Option<(u32, u32)> {
        self.loc.as_ref().map(|l| (l.line, l.column))
    }
}

/// The diagnostic of an error found at `loc` after reading (by the scene
/// builder or the renderer: an unknown shape, a bad parameter value, a film
/// over the size limit), in the reader's own form: `error: MESSAGE`, the
/// `--> file:line:column` arrow, and the line, read again from `loc`'s file,
/// with a caret under the column (no snippet if the file cannot be read).
pub fn diagnostic(message: &str, loc: &SourceLoc) -> String {
    let source = std::fs::read(&*loc.file).ok();
    render("error", Some(loc), message, &[], source.as_deref())
}

/// A harmless problem: the reader carried on.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Warning {
    /// Where (the directive or parameter), if known.
    pub loc: Option<SourceLoc>,
    /// What was ignored or assumed.
    pub message: String,
}

impl fmt::Display for Warning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.loc {
            Some(l) => write!(f, "{l}: warning: {}", self.message),
            None => write!(f, "warning: {}", self.message),
        }
    }
}

/// Longest stretch of a source line shown in a snippet (characters).
const SNIPPET_WIDTH: usize = 100;

/// Renders a diagnostic: header, location arrow, snippet with caret, chain.
fn render(
    severity: &str,
    loc: Option<&SourceLoc>,
    message: &str,
    chain: &[SourceLoc],
    source: Option<&[u8]>,
) -> String {
    let mut out = format!("{severity}: {message}");
    let Some(loc) = loc else {
        return out;
    };
    out.push_str(&format!("\n  --> {loc}"));
    if let Some((text, caret_col)) = source.and_then(|s| snippet(s, loc.line, loc.column)) {
        let num = loc.line.to_string();
        let pad = " ".repeat(num.len());
        let caret_pad: String = text
            .chars()
            .take(caret_col)
            .map(|c| if c == '\t' { '\t' } else { ' ' })
            .collect();
        out.push_str(&format!("\n{pad} |\n{num} | {text}\n{pad} | {caret_pad}^"));
    }
    for inc in chain {
        out.push_str(&format!("\n   = included from {inc}"));
    }
    out
}

/// The text of line `line` (1-based) of `source`, cut to a window around
/// `column`, and the caret's position (in characters) within that text.
fn snippet(source: &[u8], line: u32, column: u32) -> Option<(String, usize)> {
    let mut start = 0usize;
    let mut n = 1u32;
    if line > 1 {
        for (i, &b) in source.iter().enumerate() {
            if b == b'\n' {
                n += 1;
                if n == line {
                    start = i + 1;
                    break;
                }
            }
        }
        if n != line {
            return None;
        }
    }
    let end = source[start..]
        .iter()
        .position(|&b| b == b'\n')
        .map_or(source.len(), |p| start + p);
    let full = String::from_utf8_lossy(&source[start..end]);
    let full = full.trim_end_matches('\r');
    let chars: Vec<char> = full.chars().collect();
    let col = (column.max(1) - 1) as usize;
    let col = col.min(chars.len());
    let (from, to) = if chars.len() <= SNIPPET_WIDTH {
        (0, chars.len())
    } else {
        let from = col.saturating_sub(SNIPPET_WIDTH / 2);
        (from, (from + SNIPPET_WIDTH).min(chars.len()))
    };
    let mut text = String::new();
    let mut caret = col - from;
    if from > 0 {
        text.push_str("...");
        caret += 3;
    }
    text.extend(
        chars[from..to]
            .iter()
            .map(|&c| if c.is_control() && c != '\t' { ' ' } else { c }),
    );
    if to < chars.len() {
        text.push_str("...");
    }
    Some((text, caret))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::PathBuf;
    use std::sync::Arc;

    #[test]
    fn renders_caret_under_column_with_tabs_kept() {
        let src = b"WorldBegin\n\tShap \"sphere\"\n";
        let loc = SourceLoc {
            file: Arc::new(PathBuf::from("a.pbrt")),
            line: 2,
            column: 2,
        };
        let e = PbrtError::new(
            ErrorKind::Syntax,
            Some(loc),
            "unknown directive".into(),
            vec![],
            Some(src),
        );
        assert_eq!(
            e.to_string(),
            "error: unknown directive\n  --> a.pbrt:2:2\n  |\n2 | \tShap \"sphere\"\n  | \t^"
        );
    }

    #[test]
    fn long_lines_are_cut_around_the_column() {
        let mut line = "1 ".repeat(500);
        line.push('x');
        let (text, caret) = snippet(line.as_bytes(), 1, 1001).unwrap();
        assert!(text.starts_with("..."));
        assert_eq!(text.chars().nth(caret), Some('x'));
        assert!(text.chars().count() <= SNIPPET_WIDTH + 6);
    }
}
