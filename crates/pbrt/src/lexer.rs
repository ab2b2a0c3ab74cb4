//! The tokenizer: bytes in, located tokens out.
//!
//! pbrt's lexical grammar is small: quoted strings with backslash escapes,
//! numbers, bare identifiers (directive names), `[` and `]`, and comments
//! from `#` to the end of the line. The lexer works on bytes so that a file
//! that is not UTF-8 gives a located error instead of a failed decode of the
//! whole file; comments may hold any bytes.

use std::sync::Arc;

use crate::error::ErrorKind;

/// A position in the source: byte offset, 1-based line and column
/// (columns count characters, a tab is one column).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub(crate) struct Pos {
    /// Byte offset.
    pub offset: usize,
    /// Line, from 1.
    pub line: u32,
    /// Column, from 1.
    pub col: u32,
}

/// The kinds of tokens.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Tok {
    /// A quoted string, escapes resolved.
    Str(String),
    /// A number; `int` is its value if it was written as an integer that
    /// fits an `i64`.
    Num { value: f64, int: Option<i64> },
    /// A bare word such as a directive name.
    Ident(String),
    /// `[`
    LBracket,
    /// `]`
    RBracket,
}

impl Tok {
    /// How the token is described in "found ..." messages.
    pub fn describe(&self) -> String {
        match self {
            Tok::Str(s) => format!("string \"{}\"", shorten(s)),
            Tok::Num { value, .. } => format!("number {value}"),
            Tok::Ident(s) => format!("`{}`", shorten(s)),
            Tok::LBracket => "`[`".into(),
            Tok::RBracket => "`]`".into(),
        }
    }
}

/// Cuts long text for messages.
pub(crate) fn shorten(s: &str) -> String {
    if s.chars().count() > 40 {
        let head: String = s.chars().take(37).collect();
        format!("{head}...")
    } else {
        s.to_string()
    }
}

/// A token and where it starts.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Token {
    /// What it is.
    pub tok: Tok,
    /// Where it starts.
    pub pos: Pos,
}

/// A failure at a position of the current file (tokenizer or parser).
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct PosError {
    /// Where.
    pub pos: Pos,
    /// Syntax or limit.
    pub kind: ErrorKind,
    /// What is wrong.
    pub message: String,
}

/// Streams the tokens of one file's bytes.
pub(crate) struct Lexer {
    src: Arc<[u8]>,
    pos: Pos,
    peeked: Option<Token>,
    max_token: usize,
}

fn is_delimiter(b: u8) -> bool {
    matches!(b, b' ' | b'\t' | b'\r' | b'\n' | b'[' | b']' | b'"' | b'#') || b == 0x0b || b == 0x0c
}

impl Lexer {
    /// A lexer over `src`; tokens longer than `max_token` bytes are errors.
    pub fn new(src: Arc<[u8]>, max_token: usize) -> Self {
        Lexer {
            src,
            pos: Pos {
                offset: 0,
                line: 1,
                col: 1,
            },
            peeked: None,
            max_token,
        }
    }

    /// The source bytes.
    pub fn source(&self) -> &Arc<[u8]> {
        &self.src
    }

    /// The next token without consuming it; `None` at the end of the file.
    pub fn peek(&mut self) -> Result<Option<&Token>, PosError> {
        if self.peeked.is_none() {
            self.peeked = self.scan()?;
        }
        Ok(self.peeked.as_ref())
    }

    /// Consumes and returns the next token.
    pub fn next_token(&mut self) -> Result<Option<Token>, PosError> {
        match self.peeked.take() {
            Some(t) => Ok(Some(t)),
            None => self.scan(),
        }
    }

    /// Where the lexer stands (after the last consumed or peeked token).
    pub fn here(&self) -> Pos {
        match &self.peeked {
            Some(t) => t.pos,
            None => self.pos,
        }
    }

    fn byte(&self) -> Option<u8> {
        self.src.get(self.pos.offset).copied()
    }

    /// Advances one byte, keeping line and column.
    fn bump(&mut self) {
        if let Some(b) = self.byte() {
            self.pos.offset += 1;
            if b == b'\n' {
                self.pos.line = self.pos.line.saturating_add(1);
                self.pos.col = 1;
            } else if b & 0xC0 != 0x80 {
                self.pos.col = self.pos.col.saturating_add(1);
            }
        }
    }

    fn err(&self, pos: Pos, kind: ErrorKind, message: impl Into<String>) -> PosError {
        PosError {
            pos,
            kind,
            message: message.into(),
        }
    }

    fn too_long(&self, start: Pos, what: &str) -> PosError {
        self.err(
            start,
            ErrorKind::Limit,
            format!(
                "{what} is longer than the limit of {} bytes (raise ParseOptions::max_token_bytes \
                 if the file is genuine)",
                self.max_token
            ),
        )
    }

    /// The length of a valid UTF-8 sequence starting at the current byte, or
    /// `None` if the bytes there are not UTF-8.
    fn utf8_len_here(&self) -> Option<usize> {
        let b = self.byte()?;
        let len = match b {
            0x00..=0x7F => 1,
            0xC2..=0xDF => 2,
            0xE0..=0xEF => 3,
            0xF0..=0xF4 => 4,
            _ => return None,
        };
        let bytes = self.src.get(self.pos.offset..self.pos.offset + len)?;
        std::str::from_utf8(bytes).ok().map(|_| len)
    }

    fn skip_space_and_comments(&mut self) {
        while let Some(b) = self.byte() {
            match b {
                b' ' | b'\t' | b'\r' | b'\n' | 0x0b | 0x0c => self.bump(),
                b'#' => {
                    // Comments may hold any bytes: skip to the end of the line.
                    let rest = &self.src[self.pos.offset..];
                    let n = rest.iter().position(|&c| c == b'\n').unwrap_or(rest.len());
                    // Columns inside a comment never appear in a message.
                    self.pos.offset += n;
                }
                _ => break,
            }
        }
    }

    fn scan(&mut self) -> Result<Option<Token>, PosError> {
        self.skip_space_and_comments();
        let start = self.pos;
        let Some(b) = self.byte() else {
            return Ok(None);
        };
        let tok = match b {
            b'[' => {
                self.bump();
                Tok::LBracket
            }
            b']' => {
                self.bump();
                Tok::RBracket
            }
            b'"' => Tok::Str(self.scan_string(start)?),
            b'0'..=b'9' | b'+' | b'-' | b'.' => self.scan_number(start)?,
            b'A'..=b'Z' | b'a'..=b'z' | b'_' => Tok::Ident(self.scan_ident(start)?),
            _ => return Err(self.unexpected_char(start)),
        };
        Ok(Some(Token { tok, pos: start }))
    }

    fn unexpected_char(&self, at: Pos) -> PosError {
        match self.utf8_len_here() {
            Some(len) => {
                let s = std::str::from_utf8(&self.src[at.offset..at.offset + len]).unwrap_or("?");
                let c = s.chars().next().unwrap_or('?');
                let shown = if c.is_control() {
                    format!("U+{:04X}", c as u32)
                } else {
                    format!("'{c}'")
                };
                self.err(
                    at,
                    ErrorKind::Syntax,
                    format!(
                        "unexpected character {shown}; expected a directive, a quoted string, \
                         a number, `[` or `]`"
                    ),
                )
            }
            None => self.err(
                at,
                ErrorKind::Syntax,
                format!(
                    "invalid byte 0x{:02X}: the file is not UTF-8 text",
                    self.byte().unwrap_or(0)
                ),
            ),
        }
    }

    fn scan_string(&mut self, start: Pos) -> Result<String, PosError> {
        self.bump(); // opening quote
        let mut out: Vec<u8> = Vec::new();
        loop {
            if out.len() > self.max_token {
                return Err(self.too_long(start, "a string"));
            }
            let Some(b) = self.byte() else {
                return Err(self.err(
                    start,
                    ErrorKind::Syntax,
                    "unterminated string: the file ends before the closing quote",
                ));
            };
            match b {
                b'"' => {
                    self.bump();
                    break;
                }
                b'\n' => {
                    return Err(self.err(
                        start,
                        ErrorKind::Syntax,
                        "unterminated string: no closing quote before the end of the line",
                    ));
                }
                b'\\' => {
                    let at = self.pos;
                    self.bump();
                    let c = match self.byte() {
                        Some(b'n') => b'\n',
                        Some(b't') => b'\t',
                        Some(b'r') => b'\r',
                        Some(b'b') => 0x08,
                        Some(b'f') => 0x0c,
                        Some(b'\\') => b'\\',
                        Some(b'"') => b'"',
                        Some(b'\'') => b'\'',
                        Some(b'\n') | None => {
                            return Err(self.err(
                                start,
                                ErrorKind::Syntax,
                                "unterminated string: no closing quote before the end of the line",
                            ));
                        }
                        Some(other) => {
                            let shown = if other.is_ascii_graphic() {
                                format!("\\{}", other as char)
                            } else {
                                format!("\\ followed by byte 0x{other:02X}")
                            };
                            return Err(self.err(
                                at,
                                ErrorKind::Syntax,
                                format!(
                                    "unknown escape sequence {shown} in string; expected one of \
                                     \\n \\t \\r \\b \\f \\\\ \\\" \\'"
                                ),
                            ));
                        }
                    };
                    self.bump();
                    out.push(c);
                }
                0x00..=0x7F => {
                    out.push(b);
                    self.bump();
                }
                _ => {
                    let Some(len) = self.utf8_len_here() else {
                        return Err(self.err(
                            self.pos,
                            ErrorKind::Syntax,
                            format!("invalid byte 0x{b:02X} in string: the file is not UTF-8 text"),
                        ));
                    };
                    for _ in 0..len {
                        out.push(self.byte().unwrap_or(b'?'));
                        self.bump();
                    }
                }
            }
        }
        // Every byte pushed was ASCII or a validated UTF-8 sequence.
        String::from_utf8(out).map_err(|_| {
            self.err(
                start,
                ErrorKind::Syntax,
                "string is not valid UTF-8".to_string(),
            )
        })
    }

    /// The bytes up to the next delimiter, as a word (numbers, identifiers).
    fn scan_word(&mut self, start: Pos, what: &str) -> Result<(usize, usize), PosError> {
        let from = self.pos.offset;
        while let Some(b) = self.byte() {
            if is_delimiter(b) {
                break;
            }
            if b >= 0x80 || b.is_ascii_control() {
                return Err(self.unexpected_char(self.pos));
            }
            self.bump();
            if self.pos.offset - from > self.max_token {
                return Err(self.too_long(start, what));
            }
        }
        Ok((from, self.pos.offset))
    }

    fn scan_ident(&mut self, start: Pos) -> Result<String, PosError> {
        let (from, to) = self.scan_word(start, "a word")?;
        let word = &self.src[from..to];
        if let Some(i) = word
            .iter()
            .position(|&c| !(c.is_ascii_alphanumeric() || c == b'_'))
        {
            let mut at = start;
            at.offset += i;
            at.col = at.col.saturating_add(i as u32);
            return Err(self.err(
                at,
                ErrorKind::Syntax,
                format!(
                    "unexpected character '{}' in word `{}`",
                    word[i] as char,
                    shorten(&String::from_utf8_lossy(word))
                ),
            ));
        }
        Ok(String::from_utf8_lossy(word).into_owned())
    }

    fn scan_number(&mut self, start: Pos) -> Result<Tok, PosError> {
        let (from, to) = self.scan_word(start, "a number")?;
        let text = std::str::from_utf8(&self.src[from..to]).unwrap_or("");
        let Some(is_int) = number_syntax(text) else {
            let lower = text.to_ascii_lowercase();
            let hint = if lower.contains("nan") || lower.contains("inf") {
                ": NaN and infinity are not allowed in scene files"
            } else {
                ""
            };
            return Err(self.err(
                start,
                ErrorKind::Syntax,
                format!("bad number `{}`{hint}", shorten(text)),
            ));
        };
        let value: f64 = text.parse().map_err(|_| {
            self.err(
                start,
                ErrorKind::Syntax,
                format!("bad number `{}`", shorten(text)),
            )
        })?;
        if !value.is_finite() {
            return Err(self.err(
                start,
                ErrorKind::Syntax,
                format!(
                    "number `{}` is out of range (it overflows to infinity)",
                    shorten(text)
                ),
            ));
        }
        let int = if is_int {
            text.parse::<i64>().ok()
        } else {
            None
        };
        Ok(Tok::Num { value, int })
    }
}

/// Checks pbrt's number syntax `[+-]? (d+ (. d*)? | . d+) ([eE] [+-]? d+)?`.
/// Returns `Some(true)` for integers, `Some(false)` for other numbers and
/// `None` if `s` is not a number.
fn number_syntax(s: &str) -> Option<bool> {
    let b = s.as_bytes();
    let mut i = 0;
    if i < b.len() && (b[i] == b'+' || b[i] == b'-') {
        i += 1;
    }
    let int_start = i;
    while i < b.len() && b[i].is_ascii_digit() {
        i += 1;
    }
    let int_digits = i - int_start;
    let mut frac_digits = 0;
    let mut is_int = true;
    if i < b.len() && b[i] == b'.' {
        is_int = false;
        i += 1;
        let f = i;
        while i < b.len() && b[i].is_ascii_digit() {
            i += 1;
        }
        frac_digits = i - f;
    }
    if int_digits == 0 && frac_digits == 0 {
        return None;
    }
    if i < b.len() && (b[i] == b'e' || b[i] == b'E') {
        is_int = false;
        i += 1;
        if i < b.len() && (b[i] == b'+' || b[i] == b'-') {
            i += 1;
        }
        let e = i;
        while i < b.len() && b[i].is_ascii_digit() {
            i += 1;
        }
        if i == e {
            return None;
        }
    }
    (i == b.len()).then_some(is_int)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lex_all(s: &str) -> Result<Vec<Token>, PosError> {
        let mut l = Lexer::new(Arc::from(s.as_bytes()), 1 << 20);
        let mut v = Vec::new();
        while let Some(t) = l.next_token()? {
            v.push(t);
        }
        Ok(v)
    }

    #[test]
    fn tokens_and_positions() {
        let t = lex_all("Shape \"sphere\" # c\n  \"float radius\" [ -1.5e2 .5 3 ]").unwrap();
        let kinds: Vec<_> = t.iter().map(|t| t.tok.clone()).collect();
        assert_eq!(
            kinds,
            vec![
                Tok::Ident("Shape".into()),
                Tok::Str("sphere".into()),
                Tok::Str("float radius".into()),
                Tok::LBracket,
                Tok::Num {
                    value: -150.0,
                    int: None
                },
                Tok::Num {
                    value: 0.5,
                    int: None
                },
                Tok::Num {
                    value: 3.0,
                    int: Some(3)
                },
                Tok::RBracket,
            ]
        );
        assert_eq!((t[2].pos.line, t[2].pos.col), (2, 3));
        assert_eq!((t[4].pos.line, t[4].pos.col), (2, 20));
    }

    #[test]
    fn quotes_delimit_words_and_escapes_resolve() {
        let t = lex_all("PixelFilter\"box\" \"a\\\"b\\n\"").unwrap();
        assert_eq!(t[0].tok, Tok::Ident("PixelFilter".into()));
        assert_eq!(t[1].tok, Tok::Str("box".into()));
        assert_eq!(t[2].tok, Tok::Str("a\"b\n".into()));
    }

    #[test]
    fn number_grammar() {
        for ok in ["1", "-2", "+3", "1.", ".5", "-.5", "1e3", "2.5E-3"] {
            assert!(number_syntax(ok).is_some(), "{ok}");
        }
        for bad in ["-", ".", "1.2.3", "1e", "1e+", "--1", "1x", "nan", "0x10"] {
            assert!(number_syntax(bad).is_none(), "{bad}");
        }
    }

    #[test]
    fn columns_count_characters_not_bytes() {
        let t = lex_all("\"é\" 1").unwrap();
        assert_eq!(t[1].pos.col, 5);
    }

    #[test]
    fn errors_are_located() {
        let e = lex_all("Shape \"sph").unwrap_err();
        assert_eq!((e.pos.line, e.pos.col), (1, 7));
        let e = lex_all("1 2 @").unwrap_err();
        assert_eq!(e.pos.col, 5);
        let e = lex_all("\"a\u{1}\" \u{80}").unwrap_err();
        assert!(e.message.contains("unexpected character"), "{}", e.message);
        let mut l = Lexer::new(Arc::from(&b"\"ab\xff\""[..]), 100);
        let e = l.next_token().unwrap_err();
        assert_eq!(e.pos.col, 4);
        assert!(e.message.contains("0xFF"));
    }
}
