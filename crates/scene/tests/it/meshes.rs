//! PLY, OBJ, Loop subdivision and NURBS on small handmade inputs with exact
//! expected results, and the errors for bad input.

use crate::common;

use std::path::{Path, PathBuf};

use glam::Vec3;
use nyquist_scene::mesh::loop_subdiv::{MAX_LOOP_TRIANGLES, subdivide, weld};
use nyquist_scene::mesh::nurbs::{NurbsPatch, tessellate};
use nyquist_scene::mesh::{MeshData, obj::read_obj, ply::read_ply};
use nyquist_scene::params::{Param, ParamData, SourceLoc};
use nyquist_scene::scene_desc::ShapeDesc;
use nyquist_scene::shapes::{BuiltShape, create_shape, loop_subdivision_of};
use nyquist_scene::{ParamSet, Ray};

fn write(dir: &Path, name: &str, bytes: &[u8]) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, bytes).unwrap();
    p
}

/// A unit square (a quad) and a triangle, with normals and uvs.
const ASCII_PLY: &str = "ply
format ascii 1.0
comment handmade
element vertex 5
property float x
property float y
property float z
property float nx
property float ny
property float nz
property float u
property float v
property uchar flags
element face 2
property uchar red
property list uchar int vertex_indices
element edge 1
property int vertex1
property int vertex2
end_header
0 0 0  0 0 1  0 0  7
1 0 0  0 0 1  1 0  7
1 1 0  0 0 1  1 1  7
0 1 0  0 0 1  0 1  7
0.5 0.5 2  0 1 0  0.25 0.75  7
255 4 0 1 2 3
0 3 0 1 4
0 1
";

fn check_square_and_triangle(m: &MeshData) {
    assert_eq!(m.positions.len(), 5);
    assert_eq!(m.positions[4], Vec3::new(0.5, 0.5, 2.0));
    assert_eq!(m.indices, vec![0, 1, 2, 0, 2, 3, 0, 1, 4]);
    assert_eq!(m.normals.as_ref().unwrap()[4], Vec3::Y);
    assert_eq!(m.uvs.as_ref().unwrap()[4], [0.25, 0.75]);
}

/// The same content as `ASCII_PLY` in binary.
fn binary_ply(big_endian: bool) -> Vec<u8> {
    let fmt = if big_endian {
        "binary_big_endian"
    } else {
        "binary_little_endian"
    };
    let header = ASCII_PLY
        .split("end_header\n")
        .next()
        .unwrap()
        .replace("format ascii 1.0", &format!("format {fmt} 1.0"));
    let mut b = format!("{header}end_header\n").into_bytes();
    let f32b = |v: f32| {
        if big_endian {
            v.to_be_bytes()
        } else {
            v.to_le_bytes()
        }
    };
    let i32b = |v: i32| {
        if big_endian {
            v.to_be_bytes()
        } else {
            v.to_le_bytes()
        }
    };
    let verts = [
        [0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0],
        [1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 1.0, 0.0],
        [1.0, 1.0, 0.0, 0.0, 0.0, 1.0, 1.0, 1.0],
        [0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 1.0],
        [0.5, 0.5, 2.0, 0.0, 1.0, 0.0, 0.25, 0.75],
    ];
    for v in verts {
        for x in v {
            b.extend_from_slice(&f32b(x));
        }
        b.push(7);
    }
    b.push(255);
    b.push(4);
    for i in [0, 1, 2, 3] {
        b.extend_from_slice(&i32b(i));
    }
    b.push(0);
    b.push(3);
    for i in [0, 1, 4] {
        b.extend_from_slice(&i32b(i));
    }
    b.extend_from_slice(&i32b(0));
    b.extend_from_slice(&i32b(1));
    b
}

#[test]
fn ply_ascii_and_binary_read_the_same_mesh() {
    let dir = tempfile::tempdir().unwrap();
    check_square_and_triangle(
        &read_ply(&write(dir.path(), "a.ply", ASCII_PLY.as_bytes())).unwrap(),
    );
    check_square_and_triangle(&read_ply(&write(dir.path(), "le.ply", &binary_ply(false))).unwrap());
    check_square_and_triangle(&read_ply(&write(dir.path(), "be.ply", &binary_ply(true))).unwrap());
}

#[test]
fn ply_errors_name_the_file_and_the_problem() {
    let dir = tempfile::tempdir().unwrap();
    let err = |name: &str, bytes: &[u8]| -> String {
        let p = write(dir.path(), name, bytes);
        let e = read_ply(&p).unwrap_err().to_string();
        assert!(e.contains(name), "error does not name the file: {e}");
        e
    };
    let missing = read_ply(&dir.path().join("nope.ply"))
        .unwrap_err()
        .to_string();
    assert!(
        missing.contains("cannot read") && missing.contains("nope.ply"),
        "{missing}"
    );
    // Truncated binary body: every cut point gives an error, never a panic.
    let full = binary_ply(false);
    let body = full.windows(11).position(|w| w == b"end_header\n").unwrap() + 11;
    for cut in body..full.len() - 8 {
        let e = err("cut.ply", &full[..cut]);
        assert!(e.contains("truncated") || e.contains("claims"), "{e}");
    }
    let e = err("t.ply", &binary_ply(false)[..body + 40]);
    assert!(e.contains("truncated"), "{e}");
    // Truncated header.
    let e = err("h.ply", &ASCII_PLY.as_bytes()[..60]);
    assert!(e.contains("no \"end_header\""), "{e}");
    // Absurd counts are refused before allocating.
    let e = err(
        "big.ply",
        ASCII_PLY
            .replace("element vertex 5", "element vertex 4000000000")
            .as_bytes(),
    );
    assert!(e.contains("claims 4000000000 records"), "{e}");
    // Index out of range.
    let e = err(
        "idx.ply",
        ASCII_PLY.replace("0 3 0 1 4", "0 3 0 1 9").as_bytes(),
    );
    assert!(
        e.contains("refers to vertex 9, but there are only 5 vertices"),
        "{e}"
    );
    // Corrupt list length.
    let e = err(
        "len.ply",
        ASCII_PLY
            .replace("255 4 0 1 2 3", "255 200000 0 1 2 3")
            .as_bytes(),
    );
    assert!(e.contains("list length 200000 is out of range"), "{e}");
    // Bad number.
    let e = err(
        "num.ply",
        ASCII_PLY.replace("0.5 0.5 2", "0.5 zz 2").as_bytes(),
    );
    assert!(e.contains("\"zz\" is not a number"), "{e}");
    let e = err("notply.ply", b"hello\n");
    assert!(e.contains("not a PLY file"), "{e}");
    let e = err(
        "nox.ply",
        ASCII_PLY
            .replace("property float x\n", "property float w\n")
            .as_bytes(),
    );
    assert!(e.contains("lacks one of the properties x, y, z"), "{e}");
}

#[test]
fn pbrt_v3_buddha_ply_reads() {
    let m = read_ply(&common::scenes().join("buddha/pbrt-v3/geometry/buddha.ply")).unwrap();
    assert_eq!(m.positions.len(), 49_950);
    assert_eq!(m.triangle_count(), 100_000);
    let b = m
        .positions
        .iter()
        .fold(nyquist_scene::Bounds3::EMPTY, |b, p| b.union_point(*p));
    // The README: 0.20 tall, base at y = 0.04975.
    assert!(
        (b.min.y - 0.04975).abs() < 1e-4 && (b.diagonal().y - 0.20).abs() < 1e-3,
        "{b:?}"
    );
}

#[test]
fn obj_reads_polygons_negative_indices_and_attributes() {
    let text = "# comment
o thing
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
vt 0 0
vt 1 0
vt 1 1
vn 0 0 1
g group
usemtl m
f 1 2 3 4
f -4/-3 -3/-2 -2/-1
";
    let dir = tempfile::tempdir().unwrap();
    let m = read_obj(&write(dir.path(), "a.obj", text.as_bytes())).unwrap();
    assert_eq!(m.triangle_count(), 3);
    // Corners without vt get (0, 0); (v, vt) pairs are distinct vertices.
    let uvs = m.uvs.as_ref().unwrap();
    assert!(m.normals.is_none(), "not every corner has a normal");
    let corner = |k: usize| {
        (
            m.positions[m.indices[k] as usize],
            uvs[m.indices[k] as usize],
        )
    };
    assert_eq!(corner(0), (Vec3::ZERO, [0.0, 0.0]));
    assert_eq!(corner(5), (Vec3::new(0.0, 1.0, 0.0), [0.0, 0.0]));
    assert_eq!(corner(6), (Vec3::ZERO, [0.0, 0.0]));
    // (v1, no vt) and (v1, vt1) are distinct vertices even with equal values.
    assert_ne!(m.indices[0], m.indices[6]);
    assert_eq!(corner(7), (Vec3::new(1.0, 0.0, 0.0), [1.0, 0.0]));
    assert_eq!(corner(8), (Vec3::new(1.0, 1.0, 0.0), [1.0, 1.0]));
    assert_eq!(m.positions.len(), 7);
    // Plain faces keep the file's vertex numbering.
    let m = read_obj(&write(
        dir.path(),
        "b.obj",
        b"v 0 0 0\nv 1 0 0\nv 0 1 0\nv 5 5 5\nf 3 2 1\n",
    ))
    .unwrap();
    assert_eq!(m.positions.len(), 4);
    assert_eq!(m.indices, vec![2, 1, 0]);
    // v//vn everywhere keeps normals.
    let m = read_obj(&write(
        dir.path(),
        "c.obj",
        b"v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 -1\nf 1//1 2//1 3//1\n",
    ))
    .unwrap();
    assert_eq!(m.normals.unwrap(), vec![-Vec3::Z; 3]);
}

#[test]
fn obj_errors() {
    let dir = tempfile::tempdir().unwrap();
    let err = |name: &str, text: &str| {
        read_obj(&write(dir.path(), name, text.as_bytes()))
            .unwrap_err()
            .to_string()
    };
    let e = err("a.obj", "v 0 0 0\nv 1 0 0\nf 1 2 3\n");
    assert!(
        e.contains("a.obj") && e.contains("line 3: vertex index 3 is out of range"),
        "{e}"
    );
    let e = err("b.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2\n");
    assert!(
        e.contains("line 4: a face needs at least 3 vertices"),
        "{e}"
    );
    let e = err("c.obj", "v 0 x 0\n");
    assert!(e.contains("line 1: \"x\" is not a number"), "{e}");
    let e = err("d.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 -4\n");
    assert!(e.contains("index -4 is out of range"), "{e}");
    let e = err("e.obj", "v 0 0 0\n");
    assert!(e.contains("no faces"), "{e}");
    let e = read_obj(&dir.path().join("missing.obj"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("cannot read") && e.contains("missing.obj"));
}

fn tetra() -> (Vec<Vec3>, Vec<u32>) {
    (
        vec![
            Vec3::new(1.0, 1.0, 1.0),
            Vec3::new(1.0, -1.0, -1.0),
            Vec3::new(-1.0, 1.0, -1.0),
            Vec3::new(-1.0, -1.0, 1.0),
        ],
        // Outward (counter-clockwise seen from outside).
        vec![0, 1, 2, 0, 3, 1, 0, 2, 3, 1, 3, 2],
    )
}

#[test]
fn loop_level_zero_gives_limit_positions() {
    let (p, i) = tetra();
    let m = subdivide(&p, &i, 0).unwrap();
    assert_eq!(m.positions.len(), 4);
    assert_eq!(m.indices, i);
    // Valence 3: β = 3/16, γ = 1/(3 + 3/(8β)) = 1/5: limit = 2/5 v + 1/5 Σ others.
    let sum: Vec3 = p.iter().copied().sum();
    for (k, &pk) in p.iter().enumerate() {
        let want = 0.4 * pk + 0.2 * (sum - pk);
        assert!(
            (m.positions[k] - want).length() < 1e-6,
            "{k}: {:?} vs {want:?}",
            m.positions[k]
        );
        // Symmetry: the limit normal is radial and outward.
        let n = m.normals.as_ref().unwrap()[k];
        assert!((n - pk.normalize()).length() < 1e-5, "{n:?}");
    }
}

#[test]
fn loop_one_level_on_a_tetrahedron_has_exact_counts_and_positions() {
    let (p, i) = tetra();
    let m = subdivide(&p, &i, 1).unwrap();
    assert_eq!(m.positions.len(), 4 + 6);
    assert_eq!(m.triangle_count(), 16);
    // After one step an even vertex (valence 3, β = 3/16) is
    // 7/16 v + 3/16 Σ others = 7/16 v - 3/16 v (Σ of all four is 0), and an
    // odd vertex 3/8 (a + b) + 1/8 (c + d) = 1/4 (a + b) (again by Σ = 0).
    let even0 = 0.4375 * p[0] - 0.1875 * p[0];
    let odd = |a: usize, b: usize| 0.25 * (p[a] + p[b]);
    // Even vertices keep valence 3; their limit is 2/5 v + 1/5 Σ ring.
    let ring0: Vec3 = odd(0, 1) + odd(0, 2) + odd(0, 3);
    let want0 = 0.4 * even0 + 0.2 * ring0;
    assert!(
        (m.positions[0] - want0).length() < 1e-6,
        "{:?} vs {want0:?}",
        m.positions[0]
    );
    // Closed and convex: all normals point away from the centroid.
    for (k, n) in m.normals.as_ref().unwrap().iter().enumerate() {
        assert!(n.dot(m.positions[k]) > 0.0);
    }
}

#[test]
fn loop_boundary_rules_on_a_single_triangle() {
    let p = vec![
        Vec3::ZERO,
        Vec3::new(4.0, 0.0, 0.0),
        Vec3::new(0.0, 4.0, 0.0),
    ];
    let m = subdivide(&p, &[0, 1, 2], 1).unwrap();
    assert_eq!(m.positions.len(), 6);
    assert_eq!(m.triangle_count(), 4);
    // Even: 3/4 v + 1/8 (a + b); odd: midpoints; then limit 3/5 v + 1/5 (a + b)
    // along the boundary polygon of the refined mesh.
    let e0 = 0.75 * p[0] + 0.125 * (p[1] + p[2]);
    let m01 = 0.5 * (p[0] + p[1]);
    let m20 = 0.5 * (p[2] + p[0]);
    let want = 0.6 * e0 + 0.2 * (m01 + m20);
    assert!(
        (m.positions[0] - want).length() < 1e-6,
        "{:?} vs {want:?}",
        m.positions[0]
    );
    // Planar input stays planar with ±z normals, oriented like the faces (+z).
    for (q, n) in m.positions.iter().zip(m.normals.as_ref().unwrap()) {
        assert_eq!(q.z, 0.0);
        assert!((*n - Vec3::Z).length() < 1e-6, "{n:?}");
    }
}

#[test]
fn loop_subdivided_octahedron_approaches_a_smooth_surface() {
    let p = vec![Vec3::X, -Vec3::X, Vec3::Y, -Vec3::Y, Vec3::Z, -Vec3::Z];
    let i = vec![
        0, 2, 4, 2, 1, 4, 1, 3, 4, 3, 0, 4, 2, 0, 5, 1, 2, 5, 3, 1, 5, 0, 3, 5,
    ];
    let m = subdivide(&p, &i, 4).unwrap();
    assert_eq!(m.triangle_count(), 8 * 256);
    // Euler: V = F/2 + 2 for a closed triangle mesh of genus 0.
    assert_eq!(m.positions.len(), 8 * 256 / 2 + 2);
    let r: Vec<f32> = m.positions.iter().map(|q| q.length()).collect();
    let (lo, hi) = r
        .iter()
        .fold((f32::MAX, 0.0f32), |(a, b), &x| (a.min(x), b.max(x)));
    assert!(hi / lo < 1.3, "{lo} {hi}");
    for (q, n) in m.positions.iter().zip(m.normals.as_ref().unwrap()) {
        assert!(n.dot(q.normalize()) > 0.9, "normal {n:?} at {q:?}");
    }
}

fn point_param(p: &[Vec3]) -> ParamData {
    ParamData::Point3(
        p.iter()
            .map(|v| [v.x as f64, v.y as f64, v.z as f64])
            .collect(),
    )
}

fn index_param(i: &[u32]) -> ParamData {
    ParamData::Int(i.iter().map(|&x| x as i64).collect())
}

/// A `loopsubdiv` shape on the control mesh `p`, `i` with `levels` given
/// under the parameter name `name` (`levels` or `nlevels`).
fn loopsubdiv(p: &[Vec3], i: &[u32], name: &str, levels: i64) -> ShapeDesc {
    common::shape_desc(
        "loopsubdiv",
        ParamSet::new()
            .with("P", point_param(p))
            .with("indices", index_param(i))
            .with(name, ParamData::Int(vec![levels])),
    )
}

fn mesh_vertices(s: &BuiltShape) -> Vec<[Vec3; 3]> {
    let BuiltShape::Mesh(m) = s else {
        panic!("not a mesh")
    };
    (0..m.triangle_count() as u32)
        .map(|t| m.triangle_vertices(t))
        .collect()
}

#[test]
fn weld_merges_bit_identical_vertices_only() {
    // A tetrahedron written as four separate triangles (12 corners), plus a
    // corner 1 ulp away from vertex 0.
    let (p, i) = tetra();
    let mut corners: Vec<Vec3> = i.iter().map(|&k| p[k as usize]).collect();
    corners.push(Vec3::new(f32::from_bits(1.0f32.to_bits() + 1), 1.0, 1.0));
    let all: Vec<u32> = (0..corners.len() as u32).collect();
    let (welded, idx) = weld(&corners, &all);
    assert_eq!(welded.len(), 5);
    assert_eq!(&idx[..12], &[0, 1, 2, 0, 3, 1, 0, 2, 3, 1, 3, 2]);
    assert_eq!(idx[12], 4);
    assert_eq!(&welded[..4], &p[..]);
}

#[test]
fn loop_subdivision_of_a_mesh_is_the_loopsubdiv_of_its_welded_triangles() {
    let (p, i) = tetra();
    // The tetrahedron with split vertices, as a file with uv seams has them.
    let corners: Vec<Vec3> = i.iter().map(|&k| p[k as usize]).collect();
    let all: Vec<u32> = (0..12).collect();
    let mesh = common::shape_desc(
        "trianglemesh",
        ParamSet::new()
            .with("P", point_param(&corners))
            .with("indices", index_param(&all)),
    );
    let finer = loop_subdivision_of(&mesh, 2, 4).unwrap().unwrap();
    assert_eq!(finer.desc.kind, "loopsubdiv");
    let direct = loopsubdiv(&p, &i, "levels", 2);
    let a = mesh_vertices(&create_shape(&finer, &mut vec![]).unwrap());
    let b = mesh_vertices(&create_shape(&direct, &mut vec![]).unwrap());
    assert_eq!(a.len(), 4 * 16);
    assert_eq!(
        a, b,
        "welded control mesh subdivides as the shared-vertex one"
    );
    // A loopsubdiv gets more levels on the same control mesh: nlevels 1 + 2 = 3.
    let coarse = loopsubdiv(&p, &i, "nlevels", 1);
    let finer = loop_subdivision_of(&coarse, 2, 4).unwrap().unwrap();
    let three = loopsubdiv(&p, &i, "levels", 3);
    assert_eq!(
        mesh_vertices(&create_shape(&finer, &mut vec![]).unwrap()),
        mesh_vertices(&create_shape(&three, &mut vec![]).unwrap())
    );
    // Smaller meshes (the loopsubdiv counts 4 × 4 = 16 triangles) and other
    // shapes are left alone.
    assert!(loop_subdivision_of(&mesh, 2, 5).unwrap().is_none());
    assert!(loop_subdivision_of(&coarse, 2, 16).unwrap().is_some());
    assert!(loop_subdivision_of(&coarse, 2, 17).unwrap().is_none());
    let sphere = common::shape_desc("sphere", ParamSet::new());
    assert!(loop_subdivision_of(&sphere, 1, 0).unwrap().is_none());
}

#[test]
fn loop_levels_beyond_the_limit_are_refused() {
    let (p, i) = tetra();
    let e = subdivide(&p, &i, 12).unwrap_err().to_string();
    assert!(e.contains("MAX_LOOP_TRIANGLES = 16777216"), "{e}");
    assert!(e.contains("would make 67108864 triangles"), "{e}");
    assert_eq!(MAX_LOOP_TRIANGLES, 1 << 24);
    let e = subdivide(&p, &[0, 1, 7], 1).unwrap_err().to_string();
    assert!(e.contains("vertex index 7"), "{e}");
}

#[test]
fn loopsubdiv_shape_accepts_both_level_names() {
    let (p, i) = tetra();
    let ps = |name: &str| {
        ParamSet::new()
            .with(
                "P",
                ParamData::Point3(
                    p.iter()
                        .map(|v| [v.x as f64, v.y as f64, v.z as f64])
                        .collect(),
                ),
            )
            .with(
                "indices",
                ParamData::Int(i.iter().map(|&x| x as i64).collect()),
            )
            .with(name, ParamData::Int(vec![2]))
    };
    for name in ["levels", "nlevels"] {
        let s = create_shape(&common::shape_desc("loopsubdiv", ps(name)), &mut vec![]).unwrap();
        assert_eq!(s.part_count(), 4 * 16);
    }
    let e = create_shape(
        &common::shape_desc(
            "loopsubdiv",
            ps("nlevels").with("levels", ParamData::Int(vec![20])),
        ),
        &mut vec![],
    )
    .err()
    .unwrap();
    assert!(e.message.contains("MAX_LOOP_TRIANGLES"), "{}", e.message);
}

#[test]
fn bilinear_nurbs_is_exactly_two_triangles() {
    // The checkerboard scene's ground.
    let ps = ParamSet::new()
        .with("nu", ParamData::Int(vec![2]))
        .with("nv", ParamData::Int(vec![2]))
        .with("uorder", ParamData::Int(vec![2]))
        .with("vorder", ParamData::Int(vec![2]))
        .with("uknots", ParamData::Float(vec![0.0, 0.0, 1500.0, 1500.0]))
        .with("vknots", ParamData::Float(vec![0.0, 0.0, 1500.0, 1500.0]))
        .with("u0", ParamData::Float(vec![0.0]))
        .with("u1", ParamData::Float(vec![1500.0]))
        .with("v0", ParamData::Float(vec![0.0]))
        .with("v1", ParamData::Float(vec![1500.0]))
        .with(
            "P",
            ParamData::Point3(vec![
                [-100.0, -1.0, -100.0],
                [400.0, -1.0, -100.0],
                [-100.0, -1.0, 400.0],
                [400.0, -1.0, 400.0],
            ]),
        );
    let BuiltShape::Mesh(m) = create_shape(&common::shape_desc("nurbs", ps), &mut vec![]).unwrap()
    else {
        panic!("nurbs is a mesh")
    };
    assert_eq!(m.triangle_count(), 2);
    assert_eq!(m.positions().len(), 4);
    assert_eq!(m.positions()[3], Vec3::new(400.0, -1.0, 400.0));
    assert_eq!(m.uvs().unwrap()[1], [1500.0, 0.0]);
    // A ray down onto the plane hits at the bilinear uv.
    let bvh = nyquist_scene::Bvh::build(&[BuiltShape::Mesh(m)]);
    let h = bvh
        .intersect(&Ray::new(Vec3::new(150.0, 5.0, 25.0), -Vec3::Y))
        .unwrap();
    assert!((h.p.y + 1.0).abs() < 1e-5);
    assert!(
        (h.uv[0] - 750.0).abs() < 1e-2 && (h.uv[1] - 375.0).abs() < 1e-2,
        "{:?}",
        h.uv
    );
}

#[test]
fn general_nurbs_is_tessellated_on_the_surface() {
    // A quadratic (order-3) Bézier patch in u, linear in v: z = 4 u (1 - u) / 2·... on [0,1]².
    let patch = NurbsPatch {
        nu: 3,
        nv: 2,
        uorder: 3,
        vorder: 2,
        uknots: vec![0.0, 0.0, 0.0, 1.0, 1.0, 1.0],
        vknots: vec![0.0, 0.0, 1.0, 1.0],
        u_range: [0.0, 1.0],
        v_range: [0.0, 1.0],
        points: vec![
            [0.0, 0.0, 0.0, 1.0],
            [0.5, 0.0, 1.0, 1.0],
            [1.0, 0.0, 0.0, 1.0],
            [0.0, 1.0, 0.0, 1.0],
            [0.5, 1.0, 1.0, 1.0],
            [1.0, 1.0, 0.0, 1.0],
        ],
    };
    let m = tessellate(&patch).unwrap();
    assert_eq!(m.positions.len(), 900);
    assert_eq!(m.triangle_count(), 2 * 29 * 29);
    // Bernstein form: x = u, z = 2 u (1 - u), y = v.
    for (q, uv) in m.positions.iter().zip(m.uvs.as_ref().unwrap()) {
        let u = uv[0];
        assert!((q.x - u).abs() < 1e-6 && (q.y - uv[1]).abs() < 1e-6);
        assert!((q.z - 2.0 * u * (1.0 - u)).abs() < 1e-6, "{q:?} at {uv:?}");
    }
    // Normal ∝ ∂p/∂u × ∂p/∂v = (1, 0, 2 - 4u) × (0, 1, 0) = (4u - 2, 0, 1)·(-1)…
    let n = m.normals.as_ref().unwrap();
    let k = 14; // u = 14/29
    let u = 14.0f32 / 29.0;
    let want = Vec3::new(1.0, 0.0, 2.0 - 4.0 * u)
        .cross(Vec3::Y)
        .normalize();
    assert!((n[k] - want).length() < 1e-5, "{:?} vs {want:?}", n[k]);
    // Rational: a quarter circle from weights (1, √2/2, 1) on an order-3 patch.
    let w = std::f64::consts::FRAC_1_SQRT_2;
    let circle = NurbsPatch {
        points: vec![
            [1.0, 0.0, 0.0, 1.0],
            [w, w, 0.0, w],
            [0.0, 1.0, 0.0, 1.0],
            [1.0, 0.0, 1.0, 1.0],
            [w, w, w, w],
            [0.0, 1.0, 1.0, 1.0],
        ],
        ..patch
    };
    let m = tessellate(&circle).unwrap();
    for q in &m.positions {
        assert!((q.truncate().length() - 1.0).abs() < 1e-5, "{q:?}");
    }
}

#[test]
fn nurbs_parameter_errors() {
    let ps = ParamSet::new()
        .with("nu", ParamData::Int(vec![2]))
        .with("nv", ParamData::Int(vec![2]))
        .with("uorder", ParamData::Int(vec![2]))
        .with("vorder", ParamData::Int(vec![2]))
        .with("uknots", ParamData::Float(vec![0.0, 0.0, 1.0]))
        .with("vknots", ParamData::Float(vec![0.0, 0.0, 1.0, 1.0]))
        .with("P", ParamData::Point3(vec![[0.0; 3]; 4]));
    let e = create_shape(&common::shape_desc("nurbs", ps), &mut vec![])
        .err()
        .unwrap();
    assert!(
        e.message
            .contains("\"uknots\" has 3 knots, expected n + order = 4"),
        "{}",
        e.message
    );
}

#[test]
fn plymesh_and_objmesh_resolve_relative_names_and_report_errors() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "m.ply", ASCII_PLY.as_bytes());
    let scene = Arc::new(dir.path().join("scene.pbrt"));
    let loc = SourceLoc {
        file: scene,
        line: 7,
        column: 3,
    };
    let mut ps = ParamSet::new();
    ps.add(Param::new(
        "filename",
        ParamData::Str(vec!["m.ply".into()]),
        Some(loc.clone()),
    ));
    let s = create_shape(&common::shape_desc("plymesh", ps), &mut vec![]).unwrap();
    assert_eq!(s.part_count(), 3);
    let mut ps = ParamSet::new();
    ps.add(Param::new(
        "filename",
        ParamData::Str(vec!["gone.ply".into()]),
        Some(loc.clone()),
    ));
    let e = create_shape(&common::shape_desc("plymesh", ps), &mut vec![])
        .err()
        .unwrap();
    let msg = e.to_string();
    assert!(
        msg.contains("scene.pbrt:7:3") && msg.contains("gone.ply") && msg.contains("cannot read"),
        "{msg}"
    );
    // objmesh (and "obj") read the Buddha.
    let mut ps = ParamSet::new();
    ps.add(Param::new(
        "filename",
        ParamData::Str(vec![
            common::scenes()
                .join("meshes/buddha.obj")
                .display()
                .to_string(),
        ]),
        None,
    ));
    let s = create_shape(&common::shape_desc("obj", ps), &mut vec![]).unwrap();
    assert_eq!(s.part_count(), 100_000);
}

use std::sync::Arc;

/// The numbers in the `[ … ]` after `key` in a pbrt file.
fn bracket_numbers(text: &str, key: &str) -> Vec<f64> {
    let start = text.find(key).expect("key") + key.len();
    let open = start + text[start..].find('[').unwrap() + 1;
    let close = open + text[open..].find(']').unwrap();
    text[open..close]
        .split_ascii_whitespace()
        .map(|w| w.parse().unwrap())
        .collect()
}

#[test]
fn killeroo_subdivides_and_spawned_rays_do_not_rehit() {
    let text =
        std::fs::read_to_string(common::scenes().join("killeroo/pbrt-v3/geometry/killeroo.pbrt"))
            .unwrap();
    let idx: Vec<i64> = bracket_numbers(&text, "\"integer indices\"")
        .iter()
        .map(|&v| v as i64)
        .collect();
    let p = bracket_numbers(&text, "\"point P\"");
    assert_eq!(p.len() % 3, 0);
    let ps = ParamSet::new()
        .with("nlevels", ParamData::Int(vec![1]))
        .with("indices", ParamData::Int(idx.clone()))
        .with(
            "P",
            ParamData::Point3(p.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect()),
        );
    let s = create_shape(&common::shape_desc("loopsubdiv", ps), &mut vec![]).unwrap();
    assert_eq!(s.part_count(), 4 * idx.len() / 3);
    let BuiltShape::Mesh(m) = &s else { panic!() };
    // Limit normals agree with the faces around them.
    let n = m.normals().unwrap();
    let mut agree = 0;
    for t in 0..m.triangle_count() as u32 {
        let [a, b, c] = m.triangle_vertices(t);
        let fnorm = (b - a).cross(c - a).normalize_or_zero();
        let [i0, _, _] = m.triangle_indices(t);
        if fnorm.dot(n[i0]) > 0.0 {
            agree += 1;
        }
    }
    assert!(
        agree as f64 > 0.99 * m.triangle_count() as f64,
        "{agree} of {}",
        m.triangle_count()
    );
    let bvh = nyquist_scene::Bvh::build(std::slice::from_ref(&s));
    let mut rng = common::Pcg::new(77);
    let (c, r) = bvh.bounds().bounding_sphere();
    let light = c + Vec3::new(0.0, 0.0, 3.0 * r);
    let mut hits = 0;
    for _ in 0..4000 {
        let o = c + rng.dir() * 2.0 * r;
        let target = rng.in_box(bvh.bounds().min, bvh.bounds().max);
        let Some(h) = bvh.intersect(&Ray::new(o, target - o)) else {
            continue;
        };
        hits += 1;
        let shadow = h.spawn_ray_to(light);
        if let Some(h2) = bvh.intersect(&shadow) {
            assert!(
                h2.sub_index != h.sub_index,
                "shadow ray re-hit its triangle at t = {}",
                h2.t
            );
        }
    }
    assert!(hits > 1000);
}

#[test]
fn corrupted_mesh_files_never_panic() {
    use nyquist_scene::mesh::obj::parse_obj;
    use nyquist_scene::mesh::ply::parse_ply;
    let mut rng = common::Pcg::new(123);
    let sources = [
        ASCII_PLY.as_bytes().to_vec(),
        binary_ply(false),
        binary_ply(true),
    ];
    for _ in 0..3000 {
        let mut b = sources[rng.next_u32() as usize % 3].clone();
        for _ in 0..1 + rng.next_u32() % 4 {
            let i = rng.next_u32() as usize % b.len();
            b[i] = rng.next_u32() as u8;
        }
        if rng.f32() < 0.3 {
            b.truncate(rng.next_u32() as usize % b.len());
        }
        // Any outcome but a panic; a success must be a consistent mesh.
        if let Ok(m) = parse_ply(&b) {
            m.validate().unwrap();
        }
    }
    let obj = "v 0 0 0\nv 1 0 0\nv 1 1 0\nvt 0 0\nvn 0 0 1\nf 1/1/1 2/1/1 3/1/1\nf -1 -2 -3\n";
    for _ in 0..3000 {
        let mut b = obj.as_bytes().to_vec();
        for _ in 0..1 + rng.next_u32() % 3 {
            let i = rng.next_u32() as usize % b.len();
            b[i] = b"0123456789-/ vfnt\n."[rng.next_u32() as usize % 19];
        }
        if let Ok(m) = parse_obj(&String::from_utf8_lossy(&b)) {
            m.validate().unwrap();
        }
    }
}

#[test]
fn gzip_compressed_ply_reads_like_the_plain_one() {
    use std::io::Write;
    let dir = tempfile::tempdir().unwrap();
    let mut gz = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::default());
    gz.write_all(&binary_ply(false)).unwrap();
    let bytes = gz.finish().unwrap();
    check_square_and_triangle(&read_ply(&write(dir.path(), "m.ply.gz", &bytes)).unwrap());
    // Corrupt gzip data: an error naming the file.
    let bad = write(dir.path(), "bad.ply.gz", &bytes[..bytes.len() / 2]);
    let e = read_ply(&bad).unwrap_err().to_string();
    assert!(e.contains("bad.ply.gz") && e.contains("decompress"), "{e}");
}

#[test]
fn bilinear_patches_planar_and_warped() {
    let p3 = |v: &[[f64; 3]]| ParamData::Point3(v.to_vec());
    // A planar 2 x 1 patch: two triangles, area 2, normal +z (dp/du x dp/dv).
    let planar = ParamSet::new().with(
        "P",
        p3(&[
            [0.0, 0.0, 0.0],
            [2.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [2.0, 1.0, 0.0],
        ]),
    );
    let s = create_shape(&common::shape_desc("bilinearmesh", planar), &mut Vec::new()).unwrap();
    assert_eq!(s.part_count(), 2);
    assert!((s.area() - 2.0).abs() < 1e-5);
    let hit = s
        .part(0)
        .intersect(&Ray::new(Vec3::new(0.9, 0.2, 1.0), -Vec3::Z))
        .or_else(|| {
            s.part(1)
                .intersect(&Ray::new(Vec3::new(0.9, 0.2, 1.0), -Vec3::Z))
        })
        .unwrap();
    assert!((hit.n - Vec3::Z).length() < 1e-5);
    // A hyperbolic paraboloid z = xy over the unit square: 16 x 16 cells of
    // two triangles; its area ∫∫ √(1 + x² + y²) is 1.2808, which the
    // tessellation matches to 0.1 %.
    let warped = ParamSet::new()
        .with(
            "P",
            p3(&[
                [0.0, 0.0, 0.0],
                [1.0, 0.0, 0.0],
                [0.0, 1.0, 0.0],
                [1.0, 1.0, 1.0],
            ]),
        )
        .with("indices", ParamData::Int(vec![0, 1, 2, 3]));
    let s = create_shape(&common::shape_desc("bilinearmesh", warped), &mut Vec::new()).unwrap();
    assert_eq!(s.part_count(), 2 * 16 * 16);
    let a = s.area();
    assert!((a - 1.2808).abs() < 0.0015, "{a}");
    // Bad index counts are located errors.
    let bad = ParamSet::new()
        .with("P", p3(&[[0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]))
        .with("indices", ParamData::Int(vec![0, 1, 2]));
    let e = create_shape(&common::shape_desc("bilinearmesh", bad), &mut Vec::new())
        .err()
        .unwrap();
    assert!(e.message.contains("not a multiple of 4"), "{e}");
}
