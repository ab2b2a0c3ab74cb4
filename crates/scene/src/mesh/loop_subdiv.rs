//! Loop subdivision surfaces (Loop 1987), as pbrt's `loopsubdiv` shape:
//! the control mesh is refined `levels` times with Loop's vertex and edge
//! rules (boundary edges and vertices use the 1-D cubic B-spline rules), then
//! every vertex is moved to its limit position and given the limit normal
//! from the limit tangent masks (Hoppe et al. 1994 for boundary vertices).
//!
//! Edges shared by more than two triangles are treated as boundary
//! (creases); vertices with other than two boundary neighbours are kept
//! fixed (corners).

use std::collections::HashMap;
use std::f64::consts::PI;

use glam::{DVec3, Vec3};

use super::{MeshData, MeshError};

/// Largest triangle count subdivision may produce (4^levels × the control
/// mesh's triangles): 2^24 = 16,777,216 triangles, about 1.5 GB once in
/// the BVH.
pub const MAX_LOOP_TRIANGLES: u64 = 1 << 24;

/// Loop's even-vertex weight β(n) for an interior vertex of valence `n`
/// (Warren's simplification, as in pbrt).
fn beta(n: usize) -> f64 {
    if n == 3 {
        3.0 / 16.0
    } else {
        3.0 / (8.0 * n as f64)
    }
}

/// Weight of each neighbour in the limit position of an interior vertex.
fn limit_gamma(n: usize) -> f64 {
    1.0 / (n as f64 + 3.0 / (8.0 * beta(n)))
}

/// The edges of a triangle mesh and the vertices' neighbourhoods.
struct Topology {
    /// (a, b) with a < b, and the opposite vertices of up to two faces.
    edges: Vec<EdgeRec>,
    /// For each vertex, the edge-adjacent vertices.
    neighbours: Vec<Vec<u32>>,
    /// For each vertex, the other ends of its boundary edges.
    boundary: Vec<Vec<u32>>,
    /// For each face, the index of edge (v0 v1), (v1 v2), (v2 v0).
    face_edges: Vec<[u32; 3]>,
}

struct EdgeRec {
    v: [u32; 2],
    opposite: [u32; 2],
    faces: u32,
}

impl EdgeRec {
    fn is_boundary(&self) -> bool {
        self.faces != 2
    }
}

fn topology(nv: usize, indices: &[u32]) -> Topology {
    let nf = indices.len() / 3;
    let mut map: HashMap<(u32, u32), u32> = HashMap::with_capacity(nf * 3 / 2 + 8);
    let mut edges: Vec<EdgeRec> = Vec::with_capacity(nf * 3 / 2 + 8);
    let mut face_edges = Vec::with_capacity(nf);
    for f in indices.chunks_exact(3) {
        let mut fe = [0u32; 3];
        for k in 0..3 {
            let (a, b, c) = (f[k], f[(k + 1) % 3], f[(k + 2) % 3]);
            let key = (a.min(b), a.max(b));
            let id = *map.entry(key).or_insert_with(|| {
                edges.push(EdgeRec {
                    v: [key.0, key.1],
                    opposite: [c, c],
                    faces: 0,
                });
                (edges.len() - 1) as u32
            });
            let e = &mut edges[id as usize];
            if e.faces < 2 {
                e.opposite[e.faces as usize] = c;
            }
            e.faces += 1;
            fe[k] = id;
        }
        face_edges.push(fe);
    }
    let mut neighbours = vec![Vec::new(); nv];
    let mut boundary = vec![Vec::new(); nv];
    for e in &edges {
        let [a, b] = e.v;
        neighbours[a as usize].push(b);
        neighbours[b as usize].push(a);
        if e.is_boundary() {
            boundary[a as usize].push(b);
            boundary[b as usize].push(a);
        }
    }
    Topology {
        edges,
        neighbours,
        boundary,
        face_edges,
    }
}

/// One refinement step: new positions (even vertices first, then one per
/// edge) and four triangles per triangle.
fn refine(p: &[DVec3], indices: &[u32]) -> (Vec<DVec3>, Vec<u32>) {
    let topo = topology(p.len(), indices);
    let mut out = Vec::with_capacity(p.len() + topo.edges.len());
    for (i, &v) in p.iter().enumerate() {
        let b = &topo.boundary[i];
        let np = if !b.is_empty() {
            if b.len() == 2 {
                0.75 * v + 0.125 * (p[b[0] as usize] + p[b[1] as usize])
            } else {
                v
            }
        } else {
            let ring = &topo.neighbours[i];
            let n = ring.len();
            if n < 3 {
                v
            } else {
                let be = beta(n);
                let sum: DVec3 = ring.iter().map(|&j| p[j as usize]).sum();
                (1.0 - n as f64 * be) * v + be * sum
            }
        };
        out.push(np);
    }
    for e in &topo.edges {
        let (a, b) = (p[e.v[0] as usize], p[e.v[1] as usize]);
        out.push(if e.is_boundary() {
            0.5 * (a + b)
        } else {
            0.375 * (a + b) + 0.125 * (p[e.opposite[0] as usize] + p[e.opposite[1] as usize])
        });
    }
    let nv = p.len() as u32;
    let mut idx = Vec::with_capacity(indices.len() * 4);
    for (f, fe) in indices.chunks_exact(3).zip(&topo.face_edges) {
        let (m01, m12, m20) = (nv + fe[0], nv + fe[1], nv + fe[2]);
        idx.extend_from_slice(&[f[0], m01, m20]);
        idx.extend_from_slice(&[f[1], m12, m01]);
        idx.extend_from_slice(&[f[2], m20, m12]);
        idx.extend_from_slice(&[m01, m12, m20]);
    }
    (out, idx)
}

/// The one-ring of vertex `v` in order around it, from the faces that
/// contain it: `None` if the faces do not form a single fan (non-manifold).
/// For a boundary vertex the ring runs from one boundary neighbour to the
/// other.
fn ordered_ring(v: u32, faces: &[u32], indices: &[u32]) -> Option<(Vec<u32>, bool)> {
    // (next, prev) of v in each face, counter-clockwise.
    let corners: Vec<(u32, u32)> = faces
        .iter()
        .map(|&f| {
            let t = &indices[3 * f as usize..3 * f as usize + 3];
            let k = t.iter().position(|&x| x == v).expect("face contains v");
            (t[(k + 1) % 3], t[(k + 2) % 3])
        })
        .collect();
    let n = corners.len();
    if n == 0 {
        return None;
    }
    // The face after face i around v is the one whose `next` is i's `prev`.
    let find_next = |prev: u32| corners.iter().position(|c| c.0 == prev);
    // Start: a face nobody precedes (boundary), else any face.
    let start = (0..n)
        .find(|&i| !corners.iter().any(|c| c.1 == corners[i].0))
        .unwrap_or(0);
    let boundary = corners.iter().all(|c| c.1 != corners[start].0);
    let mut ring = Vec::with_capacity(n + 1);
    let mut cur = start;
    for step in 0..n {
        ring.push(corners[cur].0);
        let prev = corners[cur].1;
        match find_next(prev) {
            Some(nx) if nx != start => cur = nx,
            Some(_) => {
                // Closed fan: must have visited every face.
                return (!boundary && step == n - 1).then_some((ring, false));
            }
            None => {
                if !boundary || step != n - 1 {
                    return None;
                }
                ring.push(prev);
                return Some((ring, true));
            }
        }
    }
    None
}

/// Merges the vertices of a triangle mesh whose positions are bit-identical
/// (files often split vertices along uv or normal seams), so that
/// subdivision sees one connected surface instead of creases at the seams.
/// Returns the distinct positions in order of first use and the triangles
/// re-indexed to them.
pub fn weld(positions: &[Vec3], indices: &[u32]) -> (Vec<Vec3>, Vec<u32>) {
    let mut first: HashMap<[u32; 3], u32> = HashMap::with_capacity(positions.len());
    let mut welded = Vec::with_capacity(positions.len());
    let remapped = indices
        .iter()
        .map(|&i| {
            let v = positions[i as usize];
            *first
                .entry([v.x.to_bits(), v.y.to_bits(), v.z.to_bits()])
                .or_insert_with(|| {
                    welded.push(v);
                    (welded.len() - 1) as u32
                })
        })
        .collect();
    (welded, remapped)
}

/// Subdivides the control mesh (`positions`, three `indices` per triangle)
/// `levels` times and returns the mesh at its limit positions with limit
/// normals.
pub fn subdivide(positions: &[Vec3], indices: &[u32], levels: u32) -> Result<MeshData, MeshError> {
    let control = MeshData {
        positions: positions.to_vec(),
        indices: indices.to_vec(),
        ..Default::default()
    };
    control.validate()?;
    let tris = (indices.len() / 3) as u64;
    let out_tris = if levels >= 32 {
        u64::MAX
    } else {
        tris.saturating_mul(1u64 << (2 * levels.min(31)))
    };
    if out_tris > MAX_LOOP_TRIANGLES {
        return Err(MeshError::TooLarge(format!(
            "loopsubdiv with {levels} levels would make {} triangles from {tris}, over the limit of MAX_LOOP_TRIANGLES = {MAX_LOOP_TRIANGLES}",
            if out_tris == u64::MAX {
                "more than 2^64".to_string()
            } else {
                out_tris.to_string()
            }
        )));
    }
    let mut p: Vec<DVec3> = positions.iter().map(|v| v.as_dvec3()).collect();
    let mut idx = indices.to_vec();
    for _ in 0..levels {
        let (np, ni) = refine(&p, &idx);
        p = np;
        idx = ni;
    }
    let topo = topology(p.len(), &idx);
    // Faces around each vertex, for normals.
    let mut vertex_faces: Vec<Vec<u32>> = vec![Vec::new(); p.len()];
    for (f, t) in idx.chunks_exact(3).enumerate() {
        for &v in t {
            vertex_faces[v as usize].push(f as u32);
        }
    }
    let mut limit = Vec::with_capacity(p.len());
    let mut normals = Vec::with_capacity(p.len());
    for (i, &v) in p.iter().enumerate() {
        let b = &topo.boundary[i];
        let lp = if !b.is_empty() {
            if b.len() == 2 {
                0.6 * v + 0.2 * (p[b[0] as usize] + p[b[1] as usize])
            } else {
                v
            }
        } else {
            let ring = &topo.neighbours[i];
            let n = ring.len();
            if n < 3 {
                v
            } else {
                let g = limit_gamma(n);
                let sum: DVec3 = ring.iter().map(|&j| p[j as usize]).sum();
                (1.0 - n as f64 * g) * v + g * sum
            }
        };
        limit.push(lp);
        // Orientation reference: the sum of the incident faces' normals.
        let face_sum: DVec3 = vertex_faces[i]
            .iter()
            .map(|&f| {
                let t = &idx[3 * f as usize..3 * f as usize + 3];
                let (a, b, c) = (p[t[0] as usize], p[t[1] as usize], p[t[2] as usize]);
                (b - a).cross(c - a)
            })
            .sum();
        let n = ordered_ring(i as u32, &vertex_faces[i], &idx)
            .and_then(|(ring, is_boundary)| limit_normal(v, &ring, is_boundary, &p))
            .map(|n| if n.dot(face_sum) < 0.0 { -n } else { n })
            .unwrap_or(face_sum);
        normals.push(n.normalize_or_zero().as_vec3());
    }
    Ok(MeshData {
        positions: limit.iter().map(|v| v.as_vec3()).collect(),
        normals: Some(normals),
        tangents: None,
        uvs: None,
        indices: idx,
    })
}

/// Cross product of the two limit tangents at `v` with ordered one-ring
/// `ring` (unnormalised, sign arbitrary); `None` if degenerate.
fn limit_normal(v: DVec3, ring: &[u32], boundary: bool, p: &[DVec3]) -> Option<DVec3> {
    let r = |i: usize| p[ring[i] as usize];
    let m = ring.len();
    let (s, t) = if !boundary {
        let mut s = DVec3::ZERO;
        let mut t = DVec3::ZERO;
        for i in 0..m {
            let a = 2.0 * PI * i as f64 / m as f64;
            s += a.cos() * r(i);
            t += a.sin() * r(i);
        }
        (s, t)
    } else {
        let s = r(m - 1) - r(0);
        let t = match m {
            0 | 1 => return None,
            2 => r(0) + r(1) - 2.0 * v,
            3 => r(1) - v,
            4 => -r(0) + 2.0 * r(1) + 2.0 * r(2) - r(3) - 2.0 * v,
            _ => {
                let theta = PI / (m - 1) as f64;
                let mut t = theta.sin() * (r(0) + r(m - 1));
                for i in 1..m - 1 {
                    t += (2.0 * theta.cos() - 2.0) * (i as f64 * theta).sin() * r(i);
                }
                -t
            }
        };
        (s, t)
    };
    let n = s.cross(t);
    (n.length_squared() > 0.0 && n.is_finite()).then_some(n)
}
