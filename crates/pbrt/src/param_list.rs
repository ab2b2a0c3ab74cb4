//! Parameter lists: `"type name" value` or `"type name" [ values ]`.
//!
//! Spellings are normalised into [`ParamData`]: `color`/`rgb` → `Rgb`,
//! `point`/`point3` → `Point3`, `vector`/`vector3` → `Vector3`,
//! `normal`/`normal3` → `Normal3`, `xyz` → `Rgb` (converted to linear sRGB).
//! `"float uv"` and `"float st"` stay floats: the shapes read them.

use nyquist_scene::params::ParamData;

use crate::error::ErrorKind;
use crate::lexer::{Lexer, Pos, PosError, Tok, Token, shorten};
use crate::version::PbrtVersion;

/// One parameter as read, before it gets a file name.
#[derive(Clone, Debug)]
pub(crate) struct RawParam {
    /// Where its declaration string starts.
    pub pos: Pos,
    /// Its name.
    pub name: String,
    /// Its values.
    pub data: ParamData,
    /// For a `spectrum` given by a string: the data is that one string, a
    /// spectrum name or an SPD file name, which the parser resolves.
    pub spectrum_ref: bool,
}

/// The parameter types the reader knows.
pub(crate) const TYPES: &[&str] = &[
    "integer",
    "float",
    "bool",
    "string",
    "point",
    "point2",
    "point3",
    "vector",
    "vector2",
    "vector3",
    "normal",
    "normal3",
    "color",
    "rgb",
    "xyz",
    "spectrum",
    "blackbody",
    "texture",
];

fn syntax(pos: Pos, message: String) -> PosError {
    PosError {
        pos,
        kind: ErrorKind::Syntax,
        message,
    }
}

/// The values of one parameter as tokens of one kind.
enum Values {
    Nums(Vec<f64>),
    Ints(Vec<i64>),
    Strs(Vec<String>),
}

/// Reads parameters until the next token is not a string. Warnings
/// (position, text) are appended to `warnings`.
pub(crate) fn parse_param_list(
    lex: &mut Lexer,
    version: PbrtVersion,
    warnings: &mut Vec<(Pos, String)>,
) -> Result<Vec<RawParam>, PosError> {
    let mut out: Vec<RawParam> = Vec::new();
    loop {
        match lex.peek()? {
            Some(Token {
                tok: Tok::Str(_), ..
            }) => {}
            _ => return Ok(out),
        }
        let Some(Token {
            tok: Tok::Str(decl),
            pos,
        }) = lex.next_token()?
        else {
            return Ok(out);
        };
        let words: Vec<&str> = decl.split_whitespace().collect();
        let (ty, name) = match words.as_slice() {
            [ty, name] => (*ty, *name),
            _ => {
                return Err(syntax(
                    pos,
                    format!(
                        "parameter declaration \"{}\" must be a type and a name, \
                         like \"float radius\"",
                        shorten(&decl)
                    ),
                ));
            }
        };
        if !TYPES.contains(&ty) {
            return Err(syntax(
                pos,
                format!(
                    "unknown parameter type \"{ty}\" in \"{}\"{}; expected one of: {}",
                    shorten(&decl),
                    nyquist_scene::suggest::did_you_mean(ty, TYPES.iter().copied()),
                    TYPES.join(", ")
                ),
            ));
        }
        let (values, bracketed) = read_values(lex, ty, &decl, pos, version)?;
        let spectrum_ref = ty == "spectrum" && matches!(values, Values::Strs(_));
        let Some(data) = convert(ty, name, &decl, pos, values, version, bracketed, warnings)?
        else {
            continue;
        };
        if let Some(old) = out.iter().position(|p| p.name == name) {
            warnings.push((
                pos,
                format!("parameter \"{name}\" is given twice; the later value is used"),
            ));
            out.remove(old);
        }
        out.push(RawParam {
            pos,
            name: name.to_string(),
            data,
            spectrum_ref,
        });
    }
}

fn wants_strings(ty: &str) -> bool {
    matches!(ty, "string" | "texture" | "bool")
}

/// Reads a bracketed list or a single value. Returns the values and whether
/// they were bracketed.
fn read_values(
    lex: &mut Lexer,
    ty: &str,
    decl: &str,
    decl_pos: Pos,
    version: PbrtVersion,
) -> Result<(Values, bool), PosError> {
    let mut values = if wants_strings(ty) || ty == "spectrum" {
        // spectrum may be numbers or a file name; decided by the first token.
        Values::Strs(Vec::new())
    } else if ty == "integer" {
        Values::Ints(Vec::new())
    } else {
        Values::Nums(Vec::new())
    };
    let first = lex.next_token()?;
    let bracketed = matches!(
        first,
        Some(Token {
            tok: Tok::LBracket,
            ..
        })
    );
    let mut pending = if bracketed { None } else { first };
    let mut count = 0usize;
    loop {
        let tok = match pending.take() {
            Some(t) => t,
            None if bracketed => match lex.next_token()? {
                Some(t) => t,
                None => {
                    return Err(syntax(
                        decl_pos,
                        format!(
                            "the value list of \"{}\" is not closed: the file ends before `]`",
                            shorten(decl)
                        ),
                    ));
                }
            },
            None => break,
        };
        match (&tok.tok, &mut values) {
            (Tok::RBracket, _) if bracketed => break,
            (Tok::Num { .. }, Values::Strs(v))
                if ty == "spectrum" && v.is_empty() && count == 0 =>
            {
                values = Values::Nums(Vec::new());
                pending = Some(tok);
                continue;
            }
            (Tok::Num { value, .. }, Values::Nums(v)) => v.push(*value),
            (Tok::Num { value, int }, Values::Ints(v)) => {
                let i = match int {
                    Some(i) => *i,
                    None if value.fract() == 0.0 && value.abs() < 9.0e15 => *value as i64,
                    None => {
                        return Err(syntax(
                            tok.pos,
                            format!("\"{}\" expects integers, found {value}", shorten(decl)),
                        ));
                    }
                };
                v.push(i);
            }
            (Tok::Str(s), Values::Strs(_)) if ty == "bool" && s != "true" && s != "false" => {
                return Err(syntax(
                    tok.pos,
                    format!(
                        "\"{}\" expects \"true\" or \"false\", found \"{}\"",
                        shorten(decl),
                        shorten(s)
                    ),
                ));
            }
            (Tok::Str(s), Values::Strs(v)) => v.push(s.clone()),
            // pbrt-v4 writes bools without quotes: [ true ].
            (Tok::Ident(w), Values::Strs(v))
                if ty == "bool" && version == PbrtVersion::V4 && (w == "true" || w == "false") =>
            {
                v.push(w.clone())
            }
            (Tok::Str(_) | Tok::Num { .. }, _) => {
                let expected = if matches!(values, Values::Strs(_)) {
                    "quoted strings"
                } else {
                    "numbers"
                };
                return Err(syntax(
                    tok.pos,
                    format!(
                        "\"{}\" expects {expected}, found {}",
                        shorten(decl),
                        tok.tok.describe()
                    ),
                ));
            }
            (Tok::LBracket, _) => {
                return Err(syntax(
                    tok.pos,
                    format!(
                        "unexpected `[` in the values of \"{}\" (lists do not nest)",
                        shorten(decl)
                    ),
                ));
            }
            (Tok::Ident(w), _) if bracketed => {
                let hint = match w.to_ascii_lowercase().as_str() {
                    "nan" | "inf" | "infinity" => {
                        ": NaN and infinity are not allowed in scene files"
                    }
                    "true" | "false" => {
                        ": bool values are quoted, like \"true\" (unquoted bools are pbrt-v4 \
                         syntax: read the file as pbrt-v4)"
                    }
                    _ => ": is a `]` missing?",
                };
                return Err(syntax(
                    tok.pos,
                    format!(
                        "expected a value or `]` in \"{}\", found `{}`{hint}",
                        shorten(decl),
                        shorten(w)
                    ),
                ));
            }
            (Tok::RBracket | Tok::Ident(_), _) => {
                let hint = match &tok.tok {
                    Tok::Ident(w)
                        if matches!(
                            w.to_ascii_lowercase().as_str(),
                            "nan" | "inf" | "infinity"
                        ) =>
                    {
                        ": NaN and infinity are not allowed in scene files"
                    }
                    _ => "",
                };
                return Err(syntax(
                    tok.pos,
                    format!(
                        "parameter \"{}\" has no value: expected `[`, a number or a quoted \
                         string, found {}{hint}",
                        shorten(decl),
                        tok.tok.describe()
                    ),
                ));
            }
        }
        count += 1;
        if !bracketed {
            break;
        }
    }
    if bracketed || pending.is_some() || count > 0 {
        return Ok((values, bracketed));
    }
    // Not bracketed and nothing read: the file ended after the declaration.
    Err(syntax(
        decl_pos,
        format!(
            "parameter \"{}\" has no value: the file ends after it",
            shorten(decl)
        ),
    ))
}

/// Turns values into [`ParamData`], checking counts. `Ok(None)` drops the
/// parameter (after a warning).
#[allow(clippy::too_many_arguments)]
fn convert(
    ty: &str,
    name: &str,
    decl: &str,
    pos: Pos,
    values: Values,
    version: PbrtVersion,
    bracketed: bool,
    warnings: &mut Vec<(Pos, String)>,
) -> Result<Option<ParamData>, PosError> {
    let decl = shorten(decl);
    let n = match &values {
        Values::Nums(v) => v.len(),
        Values::Ints(v) => v.len(),
        Values::Strs(v) => v.len(),
    };
    if n == 0 {
        return Err(syntax(pos, format!("parameter \"{decl}\" has no values")));
    }
    let count_err = |what: &str| syntax(pos, format!("\"{decl}\" needs {what}, got {n} values"));
    let triples = |v: Vec<f64>| -> Result<Vec<[f64; 3]>, PosError> {
        if v.len() % 3 != 0 {
            return Err(count_err("a multiple of 3 numbers"));
        }
        Ok(v.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect())
    };
    let pairs = |v: Vec<f64>| -> Result<Vec<[f64; 2]>, PosError> {
        if v.len() % 2 != 0 {
            return Err(count_err("a multiple of 2 numbers"));
        }
        Ok(v.chunks_exact(2).map(|c| [c[0], c[1]]).collect())
    };
    let data = match (ty, values) {
        ("integer", Values::Ints(v)) => ParamData::Int(v),
        ("float", Values::Nums(v)) => ParamData::Float(v),
        ("point" | "point3", Values::Nums(v)) => ParamData::Point3(triples(v)?),
        ("vector" | "vector3", Values::Nums(v)) => ParamData::Vector3(triples(v)?),
        ("normal" | "normal3", Values::Nums(v)) => ParamData::Normal3(triples(v)?),
        ("point2", Values::Nums(v)) => ParamData::Point2(pairs(v)?),
        ("vector2", Values::Nums(v)) => ParamData::Vector2(pairs(v)?),
        ("color" | "rgb", Values::Nums(v)) => ParamData::Rgb(triples(v)?),
        ("xyz", Values::Nums(v)) => ParamData::Rgb(
            triples(v)?
                .into_iter()
                .map(|c| {
                    let rgb = nyquist_scene::spectrum::xyz_to_linear_srgb(c);
                    [rgb.r as f64, rgb.g as f64, rgb.b as f64]
                })
                .collect(),
        ),
        ("blackbody", Values::Nums(v)) => {
            if v.len() > 2 {
                return Err(count_err("1 value (kelvin) or 2 (kelvin, scale)"));
            }
            ParamData::Blackbody(v)
        }
        ("spectrum", Values::Nums(v)) => {
            if v.len() % 2 != 0 {
                return Err(count_err("(wavelength, value) pairs"));
            }
            ParamData::Spectrum(v)
        }
        ("spectrum", Values::Strs(v)) => {
            if v.len() != 1 {
                return Err(count_err("exactly 1 spectrum name or SPD file name"));
            }
            ParamData::Str(v)
        }
        ("string", Values::Strs(v)) => ParamData::Str(v),
        ("texture", Values::Strs(mut v)) => {
            if v.len() != 1 {
                return Err(count_err("exactly 1 texture name"));
            }
            ParamData::Texture(v.pop().unwrap_or_default())
        }
        ("bool", Values::Strs(v)) => {
            let mut out = Vec::with_capacity(v.len());
            for s in &v {
                match s.as_str() {
                    "true" => out.push(true),
                    "false" => out.push(false),
                    other => {
                        return Err(syntax(
                            pos,
                            format!(
                                "\"{decl}\" expects \"true\" or \"false\", found \"{}\"",
                                shorten(other)
                            ),
                        ));
                    }
                }
            }
            if version == PbrtVersion::V1 && !bracketed {
                warnings.push((pos, pbrt_v1_unbracketed_bool_note(name)));
                return Ok(None);
            }
            ParamData::Bool(out)
        }
        _ => {
            return Err(syntax(
                pos,
                format!("the values of \"{decl}\" do not match its type"),
            ));
        }
    };
    Ok(Some(data))
}

/// pbrt-v1's parser dropped a bool whose value was not in brackets; the
/// reader does the same for pbrt-v1 files, so that they render as pbrt-v1
/// rendered them.
fn pbrt_v1_unbracketed_bool_note(name: &str) -> String {
    format!(
        "pbrt-v1 ignores an unbracketed bool value: \"bool {name}\" is dropped as pbrt-v1 did \
         (write [\"true\"] with brackets, or read the file as pbrt-v2/v3, to use it)"
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::Arc;

    type Parsed = (Vec<RawParam>, Vec<(Pos, String)>);

    fn parse(s: &str, v: PbrtVersion) -> Result<Parsed, PosError> {
        let mut lex = Lexer::new(Arc::from(s.as_bytes()), 1 << 20);
        let mut w = Vec::new();
        let p = parse_param_list(&mut lex, v, &mut w)?;
        Ok((p, w))
    }

    #[test]
    fn spellings_normalise_and_single_values_work() {
        let (p, _) = parse(
            "\"color Kd\" [.5 .5 .8] \"point P\" [0 0 0 1 1 1] \"float radius\" 1.5 \
             \"integer indices\" [0 1 2] \"string mapping\" \"planar\" \"float uv\" [0 0 5 0] \
             \"bool b\" [\"true\"] \"texture Kd2\" \"checks\" Shape",
            PbrtVersion::V3,
        )
        .unwrap();
        let d: Vec<_> = p
            .iter()
            .map(|p| (p.name.as_str(), p.data.clone()))
            .collect();
        assert_eq!(d[0], ("Kd", ParamData::Rgb(vec![[0.5, 0.5, 0.8]])));
        assert_eq!(d[1], ("P", ParamData::Point3(vec![[0.0; 3], [1.0; 3]])));
        assert_eq!(d[2], ("radius", ParamData::Float(vec![1.5])));
        assert_eq!(d[3], ("indices", ParamData::Int(vec![0, 1, 2])));
        assert_eq!(d[4], ("mapping", ParamData::Str(vec!["planar".into()])));
        assert_eq!(d[5], ("uv", ParamData::Float(vec![0.0, 0.0, 5.0, 0.0])));
        assert_eq!(d[6], ("b", ParamData::Bool(vec![true])));
        assert_eq!(d[7], ("Kd2", ParamData::Texture("checks".into())));
    }

    #[test]
    fn pbrt_v1_drops_unbracketed_bools_only() {
        let src = "\"bool jitter\" \"false\" \"bool other\" [\"false\"]";
        let (p, w) = parse(src, PbrtVersion::V1).unwrap();
        assert_eq!(p.len(), 1);
        assert_eq!(p[0].name, "other");
        assert_eq!(w.len(), 1);
        assert!(w[0].1.contains("pbrt-v1 ignores"));
        let (p, w) = parse(src, PbrtVersion::V3).unwrap();
        assert_eq!(p.len(), 2);
        assert_eq!(p[0].data, ParamData::Bool(vec![false]));
        assert!(w.is_empty());
    }

    #[test]
    fn counts_and_types_are_checked() {
        let e = parse("\"point P\" [0 0]", PbrtVersion::V3).unwrap_err();
        assert!(e.message.contains("multiple of 3"), "{}", e.message);
        let e = parse("\"integer n\" [1.5]", PbrtVersion::V3).unwrap_err();
        assert_eq!(e.pos.col, 14);
        let e = parse("\"float r\" [\"a\"]", PbrtVersion::V3).unwrap_err();
        assert!(e.message.contains("expects numbers"), "{}", e.message);
        let e = parse("\"flt r\" 1", PbrtVersion::V3).unwrap_err();
        assert!(e.message.contains("unknown parameter type"));
        let e = parse("\"float r\" [1 2", PbrtVersion::V3).unwrap_err();
        assert!(e.message.contains("not closed"));
        let (p, _) = parse("\"integer n\" [2.0]", PbrtVersion::V3).unwrap();
        assert_eq!(p[0].data, ParamData::Int(vec![2]));
    }
}
