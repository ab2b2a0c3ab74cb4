//! A reader for PLY files (Turk's polygon file format): ASCII and binary
//! little/big endian bodies; vertex positions, optional normals and texture
//! coordinates; faces as lists of indices, quads and larger polygons split
//! into triangles (fans). Other elements and properties are skipped.
//!
//! Every count is checked against the bytes left in the file before
//! anything is allocated, and every malformed or truncated file gives a
//! [`MeshError::Format`] naming the file and what is wrong.

use std::path::Path;

use glam::Vec3;

use super::{MeshData, MeshError};

/// Largest polygon accepted in a face list (a guard against corrupt counts).
pub const MAX_POLYGON_VERTICES: usize = 1024;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Format {
    Ascii,
    BinaryLe,
    BinaryBe,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Scalar {
    I8,
    U8,
    I16,
    U16,
    I32,
    U32,
    F32,
    F64,
}

impl Scalar {
    fn parse(s: &str) -> Option<Scalar> {
        Some(match s {
            "char" | "int8" => Scalar::I8,
            "uchar" | "uint8" => Scalar::U8,
            "short" | "int16" => Scalar::I16,
            "ushort" | "uint16" => Scalar::U16,
            "int" | "int32" => Scalar::I32,
            "uint" | "uint32" => Scalar::U32,
            "float" | "float32" => Scalar::F32,
            "double" | "float64" => Scalar::F64,
            _ => return None,
        })
    }

    fn size(self) -> usize {
        match self {
            Scalar::I8 | Scalar::U8 => 1,
            Scalar::I16 | Scalar::U16 => 2,
            Scalar::I32 | Scalar::U32 | Scalar::F32 => 4,
            Scalar::F64 => 8,
        }
    }

    fn is_integer(self) -> bool {
        !matches!(self, Scalar::F32 | Scalar::F64)
    }
}

#[derive(Clone, Debug)]
enum Property {
    Scalar {
        name: String,
        ty: Scalar,
    },
    List {
        name: String,
        count: Scalar,
        item: Scalar,
    },
}

impl Property {
    fn name(&self) -> &str {
        match self {
            Property::Scalar { name, .. } | Property::List { name, .. } => name,
        }
    }
}

#[derive(Clone, Debug)]
struct Element {
    name: String,
    count: usize,
    props: Vec<Property>,
}

impl Element {
    /// The fewest bytes one record can take in the body.
    fn min_record_bytes(&self, format: Format) -> usize {
        match format {
            // Each value is at least one character and one separator.
            Format::Ascii => 2 * self.props.len(),
            _ => self
                .props
                .iter()
                .map(|p| match p {
                    Property::Scalar { ty, .. } => ty.size(),
                    Property::List { count, .. } => count.size(),
                })
                .sum(),
        }
    }
}

/// Largest decompressed size of a gzip-compressed PLY file (`.ply.gz`).
pub const MAX_PLY_GZ_BYTES: u64 = 1 << 30;

/// Reads the PLY file at `path`; a name ending in `.gz` is read as
/// gzip-compressed (pbrt-v4's `.ply.gz`), up to [`MAX_PLY_GZ_BYTES`]
/// decompressed.
pub fn read_ply(path: &Path) -> Result<MeshData, MeshError> {
    let bytes = std::fs::read(path).map_err(|source| MeshError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let gz = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("gz"));
    if gz {
        use std::io::Read;
        let mut out = Vec::new();
        let mut dec = flate2::read::GzDecoder::new(&bytes[..]).take(MAX_PLY_GZ_BYTES + 1);
        dec.read_to_end(&mut out).map_err(|e| {
            MeshError::format(path, format!("cannot decompress the gzip data: {e}"))
        })?;
        if out.len() as u64 > MAX_PLY_GZ_BYTES {
            return Err(MeshError::format(
                path,
                format!("decompresses to more than {MAX_PLY_GZ_BYTES} bytes (MAX_PLY_GZ_BYTES)"),
            ));
        }
        return parse_ply(&out).map_err(|m| MeshError::format(path, m));
    }
    parse_ply(&bytes).map_err(|m| MeshError::format(path, m))
}

/// Parses PLY content; errors are messages (the caller adds the file name).
pub fn parse_ply(bytes: &[u8]) -> Result<MeshData, String> {
    let (format, elements, body_start) = parse_header(bytes)?;
    let body = &bytes[body_start..];
    // Refuse counts the file cannot hold before allocating for them.
    let mut need: u128 = 0;
    for e in &elements {
        need += e.count as u128 * e.min_record_bytes(format) as u128;
    }
    if need > body.len() as u128 {
        let e = elements
            .iter()
            .max_by_key(|e| e.count as u128 * e.min_record_bytes(format) as u128)
            .expect("non-empty");
        return Err(format!(
            "element \"{}\" claims {} records but the body has only {} bytes (truncated or corrupt file)",
            e.name,
            e.count,
            body.len()
        ));
    }
    let mut reader = match format {
        Format::Ascii => Body::Ascii(AsciiBody {
            text: body,
            pos: 0,
            line: header_lines(bytes, body_start),
        }),
        Format::BinaryLe => Body::Binary(BinaryBody {
            data: body,
            pos: 0,
            big_endian: false,
        }),
        Format::BinaryBe => Body::Binary(BinaryBody {
            data: body,
            pos: 0,
            big_endian: true,
        }),
    };
    let mut mesh = MeshData::default();
    let mut have_vertices = false;
    let mut have_faces = false;
    for e in &elements {
        match e.name.as_str() {
            "vertex" if !have_vertices => {
                read_vertices(e, &mut reader, &mut mesh)?;
                have_vertices = true;
            }
            "face" if !have_faces => {
                read_faces(e, &mut reader, &mut mesh)?;
                have_faces = true;
            }
            _ => skip_element(e, &mut reader)?,
        }
    }
    if !have_vertices {
        return Err("no \"vertex\" element".into());
    }
    if !have_faces {
        return Err("no \"face\" element".into());
    }
    let n = mesh.positions.len();
    if let Some((i, &v)) = mesh
        .indices
        .iter()
        .enumerate()
        .find(|&(_, &v)| v as usize >= n)
    {
        return Err(format!(
            "face {} refers to vertex {v}, but there are only {n} vertices",
            i / 3
        ));
    }
    Ok(mesh)
}

fn header_lines(bytes: &[u8], end: usize) -> usize {
    bytes[..end].iter().filter(|&&b| b == b'\n').count() + 1
}

fn parse_header(bytes: &[u8]) -> Result<(Format, Vec<Element>, usize), String> {
    let mut pos = 0usize;
    let mut line_no = 0usize;
    let mut next_line = |pos: &mut usize| -> Option<(usize, String)> {
        if *pos >= bytes.len() {
            return None;
        }
        let rest = &bytes[*pos..];
        // A header line without its newline means the file was cut short.
        let len = rest.iter().position(|&b| b == b'\n')?;
        let line = String::from_utf8_lossy(&rest[..len])
            .trim_end_matches('\r')
            .to_string();
        *pos += len + 1;
        line_no += 1;
        Some((line_no, line))
    };
    match next_line(&mut pos) {
        Some((_, l)) if l.trim() == "ply" => {}
        _ => return Err("not a PLY file (it does not start with \"ply\")".into()),
    }
    let mut format = None;
    let mut elements: Vec<Element> = Vec::new();
    loop {
        let Some((ln, line)) = next_line(&mut pos) else {
            return Err("header has no \"end_header\" line (truncated file?)".into());
        };
        let words: Vec<&str> = line.split_ascii_whitespace().collect();
        let bad = |what: &str| format!("header line {ln}: {what}: \"{line}\"");
        match words.first().copied() {
            None | Some("comment") | Some("obj_info") => {}
            Some("format") => {
                format = Some(match words.get(1).copied() {
                    Some("ascii") => Format::Ascii,
                    Some("binary_little_endian") => Format::BinaryLe,
                    Some("binary_big_endian") => Format::BinaryBe,
                    _ => return Err(bad("unknown format")),
                });
            }
            Some("element") => {
                if words.len() != 3 {
                    return Err(bad("expected \"element <name> <count>\""));
                }
                let count: usize = words[2].parse().map_err(|_| bad("bad element count"))?;
                elements.push(Element {
                    name: words[1].to_string(),
                    count,
                    props: Vec::new(),
                });
            }
            Some("property") => {
                let Some(e) = elements.last_mut() else {
                    return Err(bad("property before any element"));
                };
                let p = if words.get(1) == Some(&"list") {
                    if words.len() != 5 {
                        return Err(bad(
                            "expected \"property list <count type> <item type> <name>\"",
                        ));
                    }
                    let count = Scalar::parse(words[2]).ok_or_else(|| bad("unknown type"))?;
                    let item = Scalar::parse(words[3]).ok_or_else(|| bad("unknown type"))?;
                    if !count.is_integer() {
                        return Err(bad("list count type must be an integer type"));
                    }
                    Property::List {
                        name: words[4].to_string(),
                        count,
                        item,
                    }
                } else {
                    if words.len() != 3 {
                        return Err(bad("expected \"property <type> <name>\""));
                    }
                    Property::Scalar {
                        name: words[2].to_string(),
                        ty: Scalar::parse(words[1]).ok_or_else(|| bad("unknown type"))?,
                    }
                };
                e.props.push(p);
            }
            Some("end_header") => break,
            Some(_) => return Err(bad("unknown header keyword")),
        }
    }
    let format = format.ok_or("header has no \"format\" line")?;
    if elements.is_empty() {
        return Err("header declares no elements".into());
    }
    Ok((format, elements, pos))
}

enum Body<'a> {
    Ascii(AsciiBody<'a>),
    Binary(BinaryBody<'a>),
}

struct AsciiBody<'a> {
    text: &'a [u8],
    pos: usize,
    line: usize,
}

struct BinaryBody<'a> {
    data: &'a [u8],
    pos: usize,
    big_endian: bool,
}

impl Body<'_> {
    /// The next value, as f64 (exact for every PLY integer type).
    #[inline]
    fn value(&mut self, ty: Scalar) -> Result<f64, String> {
        match self {
            Body::Ascii(a) => a.value(ty),
            Body::Binary(b) => b.value(ty),
        }
    }
}

impl AsciiBody<'_> {
    fn value(&mut self, ty: Scalar) -> Result<f64, String> {
        let t = self.text;
        while self.pos < t.len() && t[self.pos].is_ascii_whitespace() {
            if t[self.pos] == b'\n' {
                self.line += 1;
            }
            self.pos += 1;
        }
        let start = self.pos;
        while self.pos < t.len() && !t[self.pos].is_ascii_whitespace() {
            self.pos += 1;
        }
        if start == self.pos {
            return Err("unexpected end of file (truncated data)".into());
        }
        let tok = std::str::from_utf8(&t[start..self.pos]).unwrap_or("?");
        let v: f64 = tok
            .parse()
            .map_err(|_| format!("line {}: \"{tok}\" is not a number", self.line))?;
        if ty.is_integer() && v.fract() != 0.0 {
            return Err(format!("line {}: \"{tok}\" is not an integer", self.line));
        }
        Ok(v)
    }
}

impl BinaryBody<'_> {
    #[inline]
    fn take<const N: usize>(&mut self) -> Result<[u8; N], String> {
        let end = self.pos + N;
        if end > self.data.len() {
            return Err(format!(
                "unexpected end of file at body byte {} (truncated data)",
                self.pos
            ));
        }
        let mut a = [0u8; N];
        a.copy_from_slice(&self.data[self.pos..end]);
        self.pos = end;
        if self.big_endian {
            a.reverse();
        }
        Ok(a)
    }

    #[inline]
    fn value(&mut self, ty: Scalar) -> Result<f64, String> {
        Ok(match ty {
            Scalar::I8 => i8::from_le_bytes(self.take::<1>()?) as f64,
            Scalar::U8 => u8::from_le_bytes(self.take::<1>()?) as f64,
            Scalar::I16 => i16::from_le_bytes(self.take::<2>()?) as f64,
            Scalar::U16 => u16::from_le_bytes(self.take::<2>()?) as f64,
            Scalar::I32 => i32::from_le_bytes(self.take::<4>()?) as f64,
            Scalar::U32 => u32::from_le_bytes(self.take::<4>()?) as f64,
            Scalar::F32 => f32::from_le_bytes(self.take::<4>()?) as f64,
            Scalar::F64 => f64::from_le_bytes(self.take::<8>()?),
        })
    }
}

/// Where each vertex attribute lives among the element's properties.
#[derive(Default)]
struct VertexLayout {
    pos: [Option<usize>; 3],
    normal: [Option<usize>; 3],
    uv: [Option<usize>; 2],
}

fn read_vertices(e: &Element, r: &mut Body, mesh: &mut MeshData) -> Result<(), String> {
    let mut lay = VertexLayout::default();
    for (i, p) in e.props.iter().enumerate() {
        if let Property::Scalar { name, .. } = p {
            match name.as_str() {
                "x" => lay.pos[0] = Some(i),
                "y" => lay.pos[1] = Some(i),
                "z" => lay.pos[2] = Some(i),
                "nx" => lay.normal[0] = Some(i),
                "ny" => lay.normal[1] = Some(i),
                "nz" => lay.normal[2] = Some(i),
                "u" | "s" | "texture_u" | "texture_s" => lay.uv[0] = Some(i),
                "v" | "t" | "texture_v" | "texture_t" => lay.uv[1] = Some(i),
                _ => {}
            }
        }
    }
    if lay.pos.iter().any(|p| p.is_none()) {
        return Err("element \"vertex\" lacks one of the properties x, y, z".into());
    }
    let has_n = lay.normal.iter().all(|p| p.is_some());
    let has_uv = lay.uv.iter().all(|p| p.is_some());
    mesh.positions = Vec::with_capacity(e.count);
    let mut normals = Vec::with_capacity(if has_n { e.count } else { 0 });
    let mut uvs = Vec::with_capacity(if has_uv { e.count } else { 0 });
    let mut vals = vec![0.0f64; e.props.len()];
    for vi in 0..e.count {
        for (k, p) in e.props.iter().enumerate() {
            vals[k] = match p {
                Property::Scalar { ty, .. } => r.value(*ty),
                Property::List { count, item, .. } => skip_list(r, *count, *item).map(|_| 0.0),
            }
            .map_err(|m| format!("{m}, in vertex {vi} of {}", e.count))?;
        }
        let g = |i: Option<usize>| vals[i.expect("checked")] as f32;
        mesh.positions
            .push(Vec3::new(g(lay.pos[0]), g(lay.pos[1]), g(lay.pos[2])));
        if has_n {
            normals.push(Vec3::new(
                g(lay.normal[0]),
                g(lay.normal[1]),
                g(lay.normal[2]),
            ));
        }
        if has_uv {
            uvs.push([g(lay.uv[0]), g(lay.uv[1])]);
        }
    }
    if let Some(i) = mesh.positions.iter().position(|p| !p.is_finite()) {
        return Err(format!("vertex {i} has a non-finite position"));
    }
    mesh.normals = has_n.then_some(normals);
    mesh.uvs = has_uv.then_some(uvs);
    Ok(())
}

fn list_len(r: &mut Body, count: Scalar) -> Result<usize, String> {
    let n = r.value(count)?;
    if !(0.0..=MAX_POLYGON_VERTICES as f64).contains(&n) {
        return Err(format!(
            "list length {n} is out of range [0, {MAX_POLYGON_VERTICES}] (corrupt file?)"
        ));
    }
    Ok(n as usize)
}

fn skip_list(r: &mut Body, count: Scalar, item: Scalar) -> Result<(), String> {
    let n = list_len(r, count)?;
    for _ in 0..n {
        r.value(item)?;
    }
    Ok(())
}

fn read_faces(e: &Element, r: &mut Body, mesh: &mut MeshData) -> Result<(), String> {
    let list = e
        .props
        .iter()
        .position(|p| {
            matches!(p, Property::List { .. })
                && (p.name() == "vertex_indices" || p.name() == "vertex_index")
        })
        .ok_or("element \"face\" has no list property \"vertex_indices\"")?;
    mesh.indices = Vec::with_capacity(3 * e.count);
    let mut poly: Vec<u32> = Vec::with_capacity(16);
    for fi in 0..e.count {
        let ctx = |m: String| format!("{m}, in face {fi} of {}", e.count);
        for (k, p) in e.props.iter().enumerate() {
            match p {
                Property::Scalar { ty, .. } => {
                    r.value(*ty).map_err(ctx)?;
                }
                Property::List { count, item, .. } if k == list => {
                    let n = list_len(r, *count).map_err(ctx)?;
                    if n < 3 {
                        return Err(ctx(format!("a polygon with {n} vertices")));
                    }
                    poly.clear();
                    for _ in 0..n {
                        let v = r.value(*item).map_err(ctx)?;
                        if v < 0.0 || v.fract() != 0.0 || v > u32::MAX as f64 {
                            return Err(ctx(format!("vertex index {v} is not a valid index")));
                        }
                        poly.push(v as u32);
                    }
                    for j in 1..n - 1 {
                        mesh.indices
                            .extend_from_slice(&[poly[0], poly[j], poly[j + 1]]);
                    }
                }
                Property::List { count, item, .. } => skip_list(r, *count, *item).map_err(ctx)?,
            }
        }
    }
    Ok(())
}

fn skip_element(e: &Element, r: &mut Body) -> Result<(), String> {
    for i in 0..e.count {
        for p in &e.props {
            let res = match p {
                Property::Scalar { ty, .. } => r.value(*ty).map(|_| ()),
                Property::List { count, item, .. } => skip_list(r, *count, *item),
            };
            res.map_err(|m| format!("{m}, in element \"{}\" {i} of {}", e.name, e.count))?;
        }
    }
    Ok(())
}
