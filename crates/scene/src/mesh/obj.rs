//! A reader for Wavefront OBJ geometry: `v`, `vt`, `vn` and `f` (polygons
//! fan-triangulated; `v`, `v/vt`, `v//vn`, `v/vt/vn` references; negative
//! indices count back from the latest vertex). Other statements (`o`, `g`,
//! `s`, `usemtl`, `mtllib`, `l`, `p`, …) are ignored.
//!
//! Distinct (position, texture, normal) triples become distinct mesh
//! vertices. Texture coordinates are kept if any face vertex has one
//! (missing ones are (0, 0)); normals only if every face vertex has one.

use std::collections::HashMap;
use std::path::Path;

use glam::Vec3;

use super::{MeshData, MeshError};

/// Reads the OBJ file at `path`.
pub fn read_obj(path: &Path) -> Result<MeshData, MeshError> {
    let text = std::fs::read(path).map_err(|source| MeshError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let text = String::from_utf8_lossy(&text);
    parse_obj(&text).map_err(|m| MeshError::format(path, m))
}

/// Parses OBJ text; errors are messages with line numbers.
pub fn parse_obj(text: &str) -> Result<MeshData, String> {
    let mut v: Vec<Vec3> = Vec::new();
    let mut vt: Vec<[f32; 2]> = Vec::new();
    let mut vn: Vec<Vec3> = Vec::new();
    // Face corners as (v, vt, vn) zero-based, -1 for absent.
    let mut corners: Vec<[i64; 3]> = Vec::new();
    let mut poly: Vec<[i64; 3]> = Vec::new();
    for (ln0, raw) in text.lines().enumerate() {
        let ln = ln0 + 1;
        let line = raw.split('#').next().unwrap_or("").trim();
        let mut words = line.split_ascii_whitespace();
        let Some(kw) = words.next() else { continue };
        let num = |w: Option<&str>, what: &str| -> Result<f32, String> {
            let w = w.ok_or_else(|| format!("line {ln}: \"{kw}\" needs {what}"))?;
            w.parse::<f32>()
                .map_err(|_| format!("line {ln}: \"{w}\" is not a number"))
        };
        match kw {
            "v" => {
                let p = Vec3::new(
                    num(words.next(), "x y z")?,
                    num(words.next(), "x y z")?,
                    num(words.next(), "x y z")?,
                );
                if !p.is_finite() {
                    return Err(format!("line {ln}: non-finite vertex"));
                }
                v.push(p);
            }
            "vt" => {
                let u = num(words.next(), "u [v]")?;
                let t = match words.next() {
                    Some(w) => num(Some(w), "v")?,
                    None => 0.0,
                };
                vt.push([u, t]);
            }
            "vn" => vn.push(Vec3::new(
                num(words.next(), "x y z")?,
                num(words.next(), "x y z")?,
                num(words.next(), "x y z")?,
            )),
            "f" => {
                poly.clear();
                for w in words {
                    poly.push(parse_ref(w, ln, v.len(), vt.len(), vn.len())?);
                }
                if poly.len() < 3 {
                    return Err(format!(
                        "line {ln}: a face needs at least 3 vertices, got {}",
                        poly.len()
                    ));
                }
                for j in 1..poly.len() - 1 {
                    corners.extend_from_slice(&[poly[0], poly[j], poly[j + 1]]);
                }
            }
            _ => {}
        }
    }
    if corners.is_empty() {
        return Err("no faces".into());
    }
    let any_uv = corners.iter().any(|c| c[1] >= 0);
    let all_n = corners.iter().all(|c| c[2] >= 0);
    let plain = !any_uv && !all_n;
    let mut mesh = MeshData::default();
    if plain {
        // Positions are the vertices: no remapping needed.
        mesh.positions = v;
        mesh.indices = corners.iter().map(|c| c[0] as u32).collect();
        return Ok(mesh);
    }
    let mut map: HashMap<(i64, i64, i64), u32> = HashMap::with_capacity(corners.len());
    let mut uvs = Vec::new();
    let mut normals = Vec::new();
    mesh.indices.reserve(corners.len());
    for c in &corners {
        let key = (
            c[0],
            if any_uv { c[1] } else { -1 },
            if all_n { c[2] } else { -1 },
        );
        let next = mesh.positions.len() as u32;
        let idx = *map.entry(key).or_insert_with(|| {
            mesh.positions.push(v[c[0] as usize]);
            if any_uv {
                uvs.push(if c[1] >= 0 {
                    vt[c[1] as usize]
                } else {
                    [0.0, 0.0]
                });
            }
            if all_n {
                normals.push(vn[c[2] as usize]);
            }
            next
        });
        mesh.indices.push(idx);
    }
    mesh.uvs = any_uv.then_some(uvs);
    mesh.normals = all_n.then_some(normals);
    Ok(mesh)
}

/// One face corner `v[/vt[/vn]]` as zero-based indices (-1 if absent).
fn parse_ref(w: &str, ln: usize, nv: usize, nt: usize, nn: usize) -> Result<[i64; 3], String> {
    let mut out = [-1i64; 3];
    let counts = [nv, nt, nn];
    let names = ["vertex", "texture coordinate", "normal"];
    for (k, part) in w.split('/').enumerate() {
        if k > 2 {
            return Err(format!("line {ln}: bad face vertex \"{w}\""));
        }
        if part.is_empty() {
            if k == 0 {
                return Err(format!(
                    "line {ln}: face vertex \"{w}\" has no position index"
                ));
            }
            continue;
        }
        let i: i64 = part
            .parse()
            .map_err(|_| format!("line {ln}: \"{part}\" in \"{w}\" is not an index"))?;
        let n = counts[k] as i64;
        let z = if i > 0 { i - 1 } else { n + i };
        if i == 0 || z < 0 || z >= n {
            return Err(format!(
                "line {ln}: {} index {i} is out of range (there are {n} so far)",
                names[k]
            ));
        }
        out[k] = z;
    }
    Ok(out)
}
