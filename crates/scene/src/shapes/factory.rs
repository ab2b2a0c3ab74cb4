//! [`create_shape`]: shapes from their scene descriptions, reading pbrt's
//! parameter names, and their self-description for `nyquist list`.

use std::sync::Arc;

use glam::Vec3;

use super::{BuiltShape, Cylinder, Disk, Sphere, TriangleMesh};
use crate::info::{ComponentInfo, ParamDoc, param_doc};
use crate::mesh::{self, MeshData, MeshError};
use crate::params::{ParamData, ParamError, ParamSet};
use crate::scene_desc::ShapeDesc;

const ALPHA_DOCS: [ParamDoc; 2] = [
    param_doc!(
        "alpha",
        "float texture",
        "1",
        "ignored (warning): alpha cut-outs are not supported"
    ),
    param_doc!("shadowalpha", "float texture", "1", "ignored (warning)"),
];

const SPHERE: &[ParamDoc] = &[
    param_doc!("radius", "float", "1", "radius"),
    param_doc!("zmin", "float", "-radius", "lower z clipping plane"),
    param_doc!("zmax", "float", "radius", "upper z clipping plane"),
    param_doc!("phimax", "float", "360", "sweep angle in degrees"),
];
const DISK: &[ParamDoc] = &[
    param_doc!("height", "float", "0", "z of the disk's plane"),
    param_doc!("radius", "float", "1", "outer radius"),
    param_doc!("innerradius", "float", "0", "inner radius (annulus)"),
    param_doc!("phimax", "float", "360", "sweep angle in degrees"),
];
const CYLINDER: &[ParamDoc] = &[
    param_doc!("radius", "float", "1", "radius"),
    param_doc!("zmin", "float", "-1", "lower end on the z axis"),
    param_doc!("zmax", "float", "1", "upper end on the z axis"),
    param_doc!("phimax", "float", "360", "sweep angle in degrees"),
];
const TRIANGLEMESH: &[ParamDoc] = &[
    param_doc!("P", "point3[]", "", "vertex positions (required)"),
    param_doc!(
        "indices",
        "integer[]",
        "0 1 2 if P has 3 points",
        "three vertex indices per triangle"
    ),
    param_doc!("N", "normal[]", "none", "per-vertex shading normals"),
    param_doc!("S", "vector3[]", "none", "per-vertex tangents"),
    param_doc!(
        "uv",
        "float[] or point2[]",
        "(0,0) (1,0) (1,1)",
        "per-vertex (u, v); `st` is accepted too"
    ),
    param_doc!("st", "float[] or point2[]", "none", "synonym of uv"),
    ALPHA_DOCS[0],
    ALPHA_DOCS[1],
];
const PLYMESH: &[ParamDoc] = &[
    param_doc!(
        "filename",
        "string",
        "",
        "PLY file (ASCII or binary), relative to the scene file"
    ),
    ALPHA_DOCS[0],
    ALPHA_DOCS[1],
];
const OBJMESH: &[ParamDoc] = &[param_doc!(
    "filename",
    "string",
    "",
    "Wavefront OBJ file (v, vt, vn, f; polygons fan-triangulated)"
)];
const LOOPSUBDIV: &[ParamDoc] = &[
    param_doc!(
        "levels",
        "integer",
        "3",
        "subdivision levels (pbrt-v3 name)"
    ),
    param_doc!(
        "nlevels",
        "integer",
        "3",
        "subdivision levels (pbrt-v1/v2 name)"
    ),
    param_doc!(
        "indices",
        "integer[]",
        "",
        "three vertex indices per triangle of the control mesh"
    ),
    param_doc!("P", "point3[]", "", "control vertex positions"),
];
const NURBS: &[ParamDoc] = &[
    param_doc!("nu", "integer", "", "control points in u"),
    param_doc!("nv", "integer", "", "control points in v"),
    param_doc!("uorder", "integer", "", "order in u (degree + 1)"),
    param_doc!("vorder", "integer", "", "order in v"),
    param_doc!("uknots", "float[]", "", "nu + uorder knots"),
    param_doc!("vknots", "float[]", "", "nv + vorder knots"),
    param_doc!("u0", "float", "uknots[uorder-1]", "start of the u range"),
    param_doc!("u1", "float", "uknots[nu]", "end of the u range"),
    param_doc!("v0", "float", "vknots[vorder-1]", "start of the v range"),
    param_doc!("v1", "float", "vknots[nv]", "end of the v range"),
    param_doc!(
        "P",
        "point3[]",
        "required unless Pw",
        "nu × nv control points, u fastest"
    ),
    param_doc!(
        "Pw",
        "float[]",
        "none",
        "rational control points (x y z w), instead of P"
    ),
];

static SHAPE_INFOS: [ComponentInfo; 8] = [
    ComponentInfo {
        name: "sphere",
        doc: "sphere about the origin, clipped in z and swept in phi",
        params: SPHERE,
    },
    ComponentInfo {
        name: "disk",
        doc: "disk or annulus in the plane z = height, normal +z",
        params: DISK,
    },
    ComponentInfo {
        name: "cylinder",
        doc: "open cylinder about the z axis",
        params: CYLINDER,
    },
    ComponentInfo {
        name: "trianglemesh",
        doc: "indexed triangle mesh",
        params: TRIANGLEMESH,
    },
    ComponentInfo {
        name: "plymesh",
        doc: "triangle mesh from a PLY file (ASCII, binary little/big endian; quads split)",
        params: PLYMESH,
    },
    ComponentInfo {
        name: "objmesh",
        doc: "triangle mesh from a Wavefront OBJ file (also accepted as \"obj\")",
        params: OBJMESH,
    },
    ComponentInfo {
        name: "loopsubdiv",
        doc: "Loop subdivision surface, pushed to its limit positions and normals",
        params: LOOPSUBDIV,
    },
    ComponentInfo {
        name: "nurbs",
        doc: "NURBS patch: order-2 (bilinear) patches exactly as quads, others tessellated 30×30",
        params: NURBS,
    },
];

/// The shapes [`create_shape`] knows, with their parameters.
pub fn shape_infos() -> &'static [ComponentInfo] {
    &SHAPE_INFOS
}

fn info(name: &str) -> &'static ComponentInfo {
    SHAPE_INFOS
        .iter()
        .find(|i| i.name == name)
        .expect("shape info table")
}

/// Builds a shape from its description.
///
/// Kinds: `sphere`, `disk`, `cylinder`, `trianglemesh`, `plymesh`,
/// `objmesh` (also `obj`), `loopsubdiv`, `nurbs`. Relative file names are
/// resolved against the scene file's folder. Unknown parameters are errors;
/// `alpha`/`shadowalpha` are accepted with a warning pushed to `warnings`.
pub fn create_shape(
    desc: &ShapeDesc,
    warnings: &mut Vec<String>,
) -> Result<BuiltShape, ParamError> {
    let ps = &desc.desc.params;
    let kind = desc.desc.kind.as_str();
    let xf = &desc.object_to_world;
    let rev = desc.reverse_orientation;
    let at = |ps: &ParamSet| {
        ps.loc
            .as_ref()
            .or(desc.desc.loc.as_ref())
            .map(|l| format!("{l}: "))
            .unwrap_or_default()
    };
    let shape = match kind {
        "sphere" => {
            let radius = positive(ps, "radius", ps.float("radius", 1.0)?)?;
            let zmin = ps.float("zmin", -radius)?;
            let zmax = ps.float("zmax", radius)?;
            let phimax = ps.float("phimax", 360.0)?;
            ps.check_all_used("Shape \"sphere\"", &info("sphere").param_names())?;
            BuiltShape::Single(Arc::new(Sphere::new(xf, rev, radius, zmin, zmax, phimax)))
        }
        "disk" => {
            let height = ps.float("height", 0.0)?;
            let radius = positive(ps, "radius", ps.float("radius", 1.0)?)?;
            let inner = ps.float("innerradius", 0.0)?;
            if !(0.0..radius).contains(&inner) {
                return Err(ps.error_at(
                    "innerradius",
                    format!("\"innerradius\" {inner} must be in [0, radius = {radius})"),
                ));
            }
            let phimax = ps.float("phimax", 360.0)?;
            ps.check_all_used("Shape \"disk\"", &info("disk").param_names())?;
            BuiltShape::Single(Arc::new(Disk::new(xf, rev, height, radius, inner, phimax)))
        }
        "cylinder" => {
            let radius = positive(ps, "radius", ps.float("radius", 1.0)?)?;
            let zmin = ps.float("zmin", -1.0)?;
            let zmax = ps.float("zmax", 1.0)?;
            if zmin == zmax {
                return Err(ps.error_at("zmax", "cylinder has zmin == zmax"));
            }
            let phimax = ps.float("phimax", 360.0)?;
            ps.check_all_used("Shape \"cylinder\"", &info("cylinder").param_names())?;
            BuiltShape::Single(Arc::new(Cylinder::new(xf, rev, radius, zmin, zmax, phimax)))
        }
        "trianglemesh" => {
            let data = read_trianglemesh(ps)?;
            alpha_warnings(ps, &at(ps), warnings);
            ps.check_all_used(
                "Shape \"trianglemesh\"",
                &info("trianglemesh").param_names(),
            )?;
            mesh_shape(ps, "P", data, desc)?
        }
        "plymesh" => {
            let path = required_file(ps)?;
            alpha_warnings(ps, &at(ps), warnings);
            ps.check_all_used("Shape \"plymesh\"", &info("plymesh").param_names())?;
            let data =
                mesh::ply::read_ply(&path).map_err(|e| ps.error_at("filename", e.to_string()))?;
            mesh_shape(ps, "filename", data, desc)?
        }
        "objmesh" | "obj" => {
            let path = required_file(ps)?;
            ps.check_all_used("Shape \"objmesh\"", &info("objmesh").param_names())?;
            let data =
                mesh::obj::read_obj(&path).map_err(|e| ps.error_at("filename", e.to_string()))?;
            mesh_shape(ps, "filename", data, desc)?
        }
        "loopsubdiv" => {
            let levels = if ps.contains("levels") {
                ps.int("levels", 3)?
            } else {
                ps.int("nlevels", 3)?
            };
            let lname = if ps.contains("levels") {
                "levels"
            } else {
                "nlevels"
            };
            if ps.contains("levels") && ps.contains("nlevels") {
                ps.mark_used("nlevels");
                warnings.push(format!(
                    "{}both \"levels\" and \"nlevels\" given: using \"levels\"",
                    at(ps)
                ));
            }
            if levels < 0 {
                return Err(ps.error_at(lname, format!("\"{lname}\" must be >= 0, got {levels}")));
            }
            let positions = ps
                .vec3s("P")?
                .ok_or_else(|| ps.error_at("P", "loopsubdiv needs \"point P\""))?;
            let indices = read_indices(ps, positions.len())?
                .ok_or_else(|| ps.error_at("indices", "loopsubdiv needs \"integer indices\""))?;
            ps.check_all_used("Shape \"loopsubdiv\"", &info("loopsubdiv").param_names())?;
            let data = mesh::loop_subdiv::subdivide(&positions, &indices, levels as u32)
                .map_err(|e| ps.error_at(lname, e.to_string()))?;
            mesh_shape(ps, "P", data, desc)?
        }
        "nurbs" => {
            let patch = read_nurbs(ps)?;
            ps.check_all_used("Shape \"nurbs\"", &info("nurbs").param_names())?;
            let data =
                mesh::nurbs::tessellate(&patch).map_err(|e| ps.error_at("P", e.to_string()))?;
            mesh_shape(ps, "P", data, desc)?
        }
        other => {
            return Err(ParamError {
                loc: desc.desc.loc.clone().or_else(|| ps.loc.clone()),
                message: crate::info::unknown_component("shape", other, &SHAPE_INFOS),
            });
        }
    };
    Ok(shape)
}

fn positive(ps: &ParamSet, name: &str, v: f32) -> Result<f32, ParamError> {
    if v > 0.0 && v.is_finite() {
        Ok(v)
    } else {
        Err(ps.error_at(name, format!("\"{name}\" must be positive, got {v}")))
    }
}

fn mesh_shape(
    ps: &ParamSet,
    at: &str,
    data: MeshData,
    desc: &ShapeDesc,
) -> Result<BuiltShape, ParamError> {
    let m = TriangleMesh::new(data, &desc.object_to_world, desc.reverse_orientation)
        .map_err(|e: MeshError| ps.error_at(at, e.to_string()))?;
    Ok(BuiltShape::Mesh(Arc::new(m)))
}

fn required_file(ps: &ParamSet) -> Result<std::path::PathBuf, ParamError> {
    ps.filename("filename")?
        .ok_or_else(|| ps.error_at("filename", "missing \"string filename\""))
}

fn alpha_warnings(ps: &ParamSet, at: &str, warnings: &mut Vec<String>) {
    for name in ["alpha", "shadowalpha"] {
        if ps.contains(name) {
            ps.mark_used(name);
            warnings.push(format!("{at}\"{name}\" is not supported and is ignored"));
        }
    }
}

/// `integer indices`, checked against the vertex count.
fn read_indices(ps: &ParamSet, vertex_count: usize) -> Result<Option<Vec<u32>>, ParamError> {
    let Some(idx) = ps.ints("indices")? else {
        return Ok(None);
    };
    if idx.len() % 3 != 0 {
        return Err(ps.error_at(
            "indices",
            format!("\"indices\" has {} values, not a multiple of 3", idx.len()),
        ));
    }
    let mut out = Vec::with_capacity(idx.len());
    for (i, &v) in idx.iter().enumerate() {
        if v < 0 || v as usize >= vertex_count {
            return Err(ps.error_at(
                "indices",
                format!("index {v} (entry {i}) is out of range: \"P\" has {vertex_count} points"),
            ));
        }
        out.push(v as u32);
    }
    Ok(Some(out))
}

/// Per-vertex (u, v) from `uv` or `st`, given as `float` pairs (pbrt-v1–v3)
/// or `point2` (pbrt-v4).
fn read_uvs(ps: &ParamSet, vertex_count: usize) -> Result<Option<Vec<[f32; 2]>>, ParamError> {
    let name = if ps.contains("uv") { "uv" } else { "st" };
    let Some(p) = ps.find(name) else {
        return Ok(None);
    };
    let uvs: Vec<[f32; 2]> = match &p.data {
        ParamData::Float(v) => {
            if v.len() % 2 != 0 {
                return Err(ps.error_at(
                    name,
                    format!("\"{name}\" has an odd number ({}) of floats", v.len()),
                ));
            }
            v.chunks_exact(2)
                .map(|c| [c[0] as f32, c[1] as f32])
                .collect()
        }
        _ => ps.point2s(name)?.unwrap_or_default(),
    };
    if ps.contains("uv") && ps.contains("st") {
        ps.mark_used("st");
    }
    if uvs.len() != vertex_count {
        return Err(ps.error_at(
            name,
            format!(
                "\"{name}\" has {} pairs for {vertex_count} points in \"P\"",
                uvs.len()
            ),
        ));
    }
    Ok(Some(uvs))
}

fn read_trianglemesh(ps: &ParamSet) -> Result<MeshData, ParamError> {
    let positions = ps
        .vec3s("P")?
        .ok_or_else(|| ps.error_at("P", "trianglemesh needs \"point P\""))?;
    let n = positions.len();
    let indices = match read_indices(ps, n)? {
        Some(i) => i,
        None if n == 3 => vec![0, 1, 2],
        None => return Err(ps.error_at("indices", "trianglemesh needs \"integer indices\"")),
    };
    let per_vertex = |name: &str| -> Result<Option<Vec<Vec3>>, ParamError> {
        match ps.vec3s(name)? {
            Some(v) if v.len() != n => Err(ps.error_at(
                name,
                format!("\"{name}\" has {} values for {n} points in \"P\"", v.len()),
            )),
            v => Ok(v),
        }
    };
    let normals = per_vertex("N")?;
    let tangents = per_vertex("S")?;
    let uvs = read_uvs(ps, n)?;
    Ok(MeshData {
        positions,
        normals,
        tangents,
        uvs,
        indices,
    })
}

fn read_nurbs(ps: &ParamSet) -> Result<mesh::nurbs::NurbsPatch, ParamError> {
    let count = |name: &str| -> Result<usize, ParamError> {
        match ps.ints(name)? {
            Some(v) if v.len() == 1 && v[0] >= 1 && v[0] <= 1 << 16 => Ok(v[0] as usize),
            Some(v) => Err(ps.error_at(
                name,
                format!("\"{name}\" must be one integer in [1, 65536], got {v:?}"),
            )),
            None => Err(ps.error_at(name, format!("nurbs needs \"integer {name}\""))),
        }
    };
    let nu = count("nu")?;
    let nv = count("nv")?;
    let uorder = count("uorder")?;
    let vorder = count("vorder")?;
    let knots = |name: &str, n: usize, order: usize| -> Result<Vec<f64>, ParamError> {
        let k = ps
            .floats(name)?
            .ok_or_else(|| ps.error_at(name, format!("nurbs needs \"float {name}\"")))?;
        if k.len() != n + order {
            return Err(ps.error_at(
                name,
                format!(
                    "\"{name}\" has {} knots, expected n + order = {}",
                    k.len(),
                    n + order
                ),
            ));
        }
        if k.windows(2).any(|w| w[1] < w[0]) {
            return Err(ps.error_at(name, format!("\"{name}\" is not non-decreasing")));
        }
        Ok(k)
    };
    if uorder > nu || vorder > nv {
        return Err(ps.error_at(
            "uorder",
            format!("order ({uorder}, {vorder}) exceeds the control points ({nu}, {nv})"),
        ));
    }
    let uknots = knots("uknots", nu, uorder)?;
    let vknots = knots("vknots", nv, vorder)?;
    let u0 = ps.float("u0", uknots[uorder - 1] as f32)? as f64;
    let u1 = ps.float("u1", uknots[nu] as f32)? as f64;
    let v0 = ps.float("v0", vknots[vorder - 1] as f32)? as f64;
    let v1 = ps.float("v1", vknots[nv] as f32)? as f64;
    let points: Vec<[f64; 4]> = if let Some(p) = ps.vec3s("P")? {
        p.iter()
            .map(|p| [p.x as f64, p.y as f64, p.z as f64, 1.0])
            .collect()
    } else if let Some(pw) = ps.floats("Pw")? {
        if pw.len() % 4 != 0 {
            return Err(ps.error_at("Pw", "\"Pw\" needs 4 floats per point"));
        }
        pw.chunks_exact(4)
            .map(|c| [c[0], c[1], c[2], c[3]])
            .collect()
    } else {
        return Err(ps.error_at("P", "nurbs needs \"point P\" or \"float Pw\""));
    };
    if points.len() != nu * nv {
        let name = if ps.contains("P") { "P" } else { "Pw" };
        return Err(ps.error_at(
            name,
            format!(
                "{} control points, expected nu × nv = {}",
                points.len(),
                nu * nv
            ),
        ));
    }
    Ok(mesh::nurbs::NurbsPatch {
        nu,
        nv,
        uorder,
        vorder,
        uknots,
        vknots,
        u_range: [u0, u1],
        v_range: [v0, v1],
        points,
    })
}
