//! [`create_shape`]: shapes from their scene descriptions, reading pbrt's
//! parameter names, and their self-description for `nyquist list`.

use std::sync::Arc;

use glam::Vec3;

use super::{BuiltShape, Cylinder, Disk, Sphere, TriangleMesh};
use crate::info::{ComponentInfo, Example, FloatParam, IntParam, ParamDoc};
use crate::mesh::{self, MeshData, MeshError};
use crate::params::{ParamData, ParamError, ParamSet};
use crate::scene_desc::ShapeDesc;

const ALPHA: FloatParam = FloatParam::new(
    "alpha",
    1.0,
    "ignored (warning): alpha cut-outs are not supported",
)
.listed_as("float texture");
const SHADOWALPHA: FloatParam =
    FloatParam::new("shadowalpha", 1.0, "ignored (warning)").listed_as("float texture");

const RADIUS: FloatParam = FloatParam::new("radius", 1.0, "radius");
const PHIMAX: FloatParam = FloatParam::new("phimax", 360.0, "sweep angle in degrees");
const SPHERE_ZMIN: ParamDoc =
    ParamDoc::derived("zmin", "float", "-radius", "lower z clipping plane");
const SPHERE_ZMAX: ParamDoc =
    ParamDoc::derived("zmax", "float", "radius", "upper z clipping plane");
const DISK_HEIGHT: FloatParam = FloatParam::new("height", 0.0, "z of the disk's plane");
const DISK_RADIUS: FloatParam = RADIUS.with_doc("outer radius");
const INNERRADIUS: FloatParam = FloatParam::new("innerradius", 0.0, "inner radius (annulus)");
const CYLINDER_ZMIN: FloatParam = FloatParam::new("zmin", -1.0, "lower end on the z axis");
const CYLINDER_ZMAX: FloatParam = FloatParam::new("zmax", 1.0, "upper end on the z axis");

/// A triangle, for the examples.
const TRIANGLE: &[[f64; 3]] = &[[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];
/// A tetrahedron (control mesh of the Loop subdivision example).
const TETRAHEDRON: &[[f64; 3]] = &[
    [0.0, 0.0, 0.0],
    [1.0, 0.0, 0.0],
    [0.0, 1.0, 0.0],
    [0.0, 0.0, 1.0],
];
const TETRAHEDRON_INDICES: &[i64] = &[0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3];
/// A bilinear patch.
const PATCH: &[[f64; 3]] = &[
    [0.0, 0.0, 0.0],
    [1.0, 0.0, 0.0],
    [0.0, 1.0, 0.0],
    [1.0, 1.0, 0.0],
];

const MESH_P: ParamDoc = ParamDoc::required(
    "P",
    "point3[]",
    Example::Points(TRIANGLE),
    "vertex positions",
);
const MESH_INDICES: ParamDoc = ParamDoc::derived(
    "indices",
    "integer[]",
    "0 1 2 if P has 3 points",
    "three vertex indices per triangle",
);
const MESH_N: ParamDoc = ParamDoc::optional("N", "normal[]", "per-vertex shading normals");
const MESH_S: ParamDoc = ParamDoc::optional("S", "vector3[]", "per-vertex tangents");
const MESH_UV: ParamDoc = ParamDoc::derived(
    "uv",
    "float[] or point2[]",
    "(0,0) (1,0) (1,1)",
    "per-vertex (u, v); `st` is accepted too",
);
const MESH_ST: ParamDoc = ParamDoc::optional("st", "float[] or point2[]", "synonym of uv");
const BILINEAR_P: ParamDoc =
    ParamDoc::required("P", "point3[]", Example::Points(PATCH), "vertex positions");
const BILINEAR_INDICES: ParamDoc = ParamDoc::derived(
    "indices",
    "integer[]",
    "0 1 2 3 if P has 4 points",
    "four vertex indices per patch: p00 p10 p01 p11",
);
const BILINEAR_UV: ParamDoc = ParamDoc::derived(
    "uv",
    "point2[]",
    "(0,0) (1,0) (0,1) (1,1)",
    "per-vertex (u, v)",
);
const PLY_FILENAME: ParamDoc = ParamDoc::required(
    "filename",
    "string",
    Example::File("scenes/meshes/torus-knot.ply"),
    "PLY file (ASCII or binary; .ply.gz gzip-compressed), relative to the scene file",
);
const OBJ_FILENAME: ParamDoc = ParamDoc::required(
    "filename",
    "string",
    Example::File("scenes/meshes/tetrahedron.obj"),
    "Wavefront OBJ file (v, vt, vn, f; polygons fan-triangulated)",
);
const LEVELS: IntParam = IntParam::new("levels", 3, "subdivision levels (pbrt-v3 name)");
const NLEVELS: IntParam = IntParam::new("nlevels", 3, "subdivision levels (pbrt-v1/v2 name)");
const LOOP_INDICES: ParamDoc = ParamDoc::required(
    "indices",
    "integer[]",
    Example::Ints(TETRAHEDRON_INDICES),
    "three vertex indices per triangle of the control mesh",
);
const LOOP_P: ParamDoc = ParamDoc::required(
    "P",
    "point3[]",
    Example::Points(TETRAHEDRON),
    "control vertex positions",
);
const NU: ParamDoc =
    ParamDoc::required("nu", "integer", Example::Ints(&[2]), "control points in u");
const NV: ParamDoc =
    ParamDoc::required("nv", "integer", Example::Ints(&[2]), "control points in v");
const UORDER: ParamDoc = ParamDoc::required(
    "uorder",
    "integer",
    Example::Ints(&[2]),
    "order in u (degree + 1)",
);
const VORDER: ParamDoc = ParamDoc::required("vorder", "integer", Example::Ints(&[2]), "order in v");
const UKNOTS: ParamDoc = ParamDoc::required(
    "uknots",
    "float[]",
    Example::Floats(&[0.0, 0.0, 1.0, 1.0]),
    "nu + uorder knots",
);
const VKNOTS: ParamDoc = ParamDoc::required(
    "vknots",
    "float[]",
    Example::Floats(&[0.0, 0.0, 1.0, 1.0]),
    "nv + vorder knots",
);
const U0: ParamDoc = ParamDoc::derived("u0", "float", "uknots[uorder-1]", "start of the u range");
const U1: ParamDoc = ParamDoc::derived("u1", "float", "uknots[nu]", "end of the u range");
const V0: ParamDoc = ParamDoc::derived("v0", "float", "vknots[vorder-1]", "start of the v range");
const V1: ParamDoc = ParamDoc::derived("v1", "float", "vknots[nv]", "end of the v range");
const NURBS_P: ParamDoc = ParamDoc::required(
    "P",
    "point3[]",
    Example::Points(PATCH),
    "nu × nv control points, u fastest (or Pw)",
);
const NURBS_PW: ParamDoc = ParamDoc::optional(
    "Pw",
    "float[]",
    "rational control points (x y z w), instead of P",
);

static SHAPE_INFOS: [ComponentInfo; 9] = [
    ComponentInfo {
        name: "sphere",
        doc: "sphere about the origin, clipped in z and swept in phi",
        params: &[RADIUS.decl(), SPHERE_ZMIN, SPHERE_ZMAX, PHIMAX.decl()],
    },
    ComponentInfo {
        name: "disk",
        doc: "disk or annulus in the plane z = height, normal +z",
        params: &[
            DISK_HEIGHT.decl(),
            DISK_RADIUS.decl(),
            INNERRADIUS.decl(),
            PHIMAX.decl(),
        ],
    },
    ComponentInfo {
        name: "cylinder",
        doc: "open cylinder about the z axis",
        params: &[
            RADIUS.decl(),
            CYLINDER_ZMIN.decl(),
            CYLINDER_ZMAX.decl(),
            PHIMAX.decl(),
        ],
    },
    ComponentInfo {
        name: "trianglemesh",
        doc: "indexed triangle mesh",
        params: &[
            MESH_P,
            MESH_INDICES,
            MESH_N,
            MESH_S,
            MESH_UV,
            MESH_ST,
            ALPHA.decl(),
            SHADOWALPHA.decl(),
        ],
    },
    ComponentInfo {
        name: "plymesh",
        doc: "triangle mesh from a PLY file (ASCII, binary little/big endian; quads split)",
        params: &[PLY_FILENAME, ALPHA.decl(), SHADOWALPHA.decl()],
    },
    ComponentInfo {
        name: "bilinearmesh",
        doc: "pbrt-v4 bilinear patches: planar ones as two triangles, others tessellated 16x16",
        params: &[
            BILINEAR_P,
            BILINEAR_INDICES,
            MESH_N,
            BILINEAR_UV,
            ALPHA.decl(),
            SHADOWALPHA.decl(),
        ],
    },
    ComponentInfo {
        name: "objmesh",
        doc: "triangle mesh from a Wavefront OBJ file (also accepted as \"obj\")",
        params: &[OBJ_FILENAME],
    },
    ComponentInfo {
        name: "loopsubdiv",
        doc: "Loop subdivision surface, pushed to its limit positions and normals",
        params: &[LEVELS.decl(), NLEVELS.decl(), LOOP_INDICES, LOOP_P],
    },
    ComponentInfo {
        name: "nurbs",
        doc: "NURBS patch: order-2 (bilinear) patches exactly as quads, others tessellated 30×30",
        params: &[
            NU, NV, UORDER, VORDER, UKNOTS, VKNOTS, U0, U1, V0, V1, NURBS_P, NURBS_PW,
        ],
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
            let radius = positive(ps, RADIUS.name, RADIUS.read(ps)?)?;
            let zmin = ps.float(SPHERE_ZMIN.name, -radius)?;
            let zmax = ps.float(SPHERE_ZMAX.name, radius)?;
            let phimax = PHIMAX.read(ps)?;
            ps.check_all_used("Shape \"sphere\"", &info("sphere").param_names())?;
            BuiltShape::Single(Arc::new(Sphere::new(xf, rev, radius, zmin, zmax, phimax)))
        }
        "disk" => {
            let height = DISK_HEIGHT.read(ps)?;
            let radius = positive(ps, DISK_RADIUS.name, DISK_RADIUS.read(ps)?)?;
            let inner = INNERRADIUS.read(ps)?;
            if !(0.0..radius).contains(&inner) {
                return Err(ps.error_at(
                    "innerradius",
                    format!("\"innerradius\" {inner} must be in [0, radius = {radius})"),
                ));
            }
            let phimax = PHIMAX.read(ps)?;
            ps.check_all_used("Shape \"disk\"", &info("disk").param_names())?;
            BuiltShape::Single(Arc::new(Disk::new(xf, rev, height, radius, inner, phimax)))
        }
        "cylinder" => {
            let radius = positive(ps, RADIUS.name, RADIUS.read(ps)?)?;
            let zmin = CYLINDER_ZMIN.read(ps)?;
            let zmax = CYLINDER_ZMAX.read(ps)?;
            if zmin == zmax {
                return Err(ps.error_at("zmax", "cylinder has zmin == zmax"));
            }
            let phimax = PHIMAX.read(ps)?;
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
        "bilinearmesh" => {
            let data = read_bilinearmesh(ps)?;
            alpha_warnings(ps, &at(ps), warnings);
            ps.check_all_used(
                "Shape \"bilinearmesh\"",
                &info("bilinearmesh").param_names(),
            )?;
            mesh_shape(ps, "P", data, desc)?
        }
        "plymesh" => {
            let path = required_file(ps)?;
            for n in ["displacement", "edgelength"] {
                if ps.contains(n) {
                    ps.mark_used(n);
                    warnings.push(format!(
                        "{}\"{n}\" (pbrt-v4 displacement) is not supported and is ignored",
                        at(ps)
                    ));
                }
            }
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
            let (levels, lname) = loop_levels(ps)?;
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
            let indices = read_indices(ps, positions.len(), 3)?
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

/// The shape rewritten as a `loopsubdiv` shape `levels` levels finer: a
/// `trianglemesh`, `plymesh` or `objmesh` becomes the control mesh
/// (vertices at bit-identical positions merged by
/// [`mesh::loop_subdiv::weld`]) of a `levels`-level subdivision, and a
/// `loopsubdiv` gets `levels` more levels. Only shapes of at least
/// `min_triangles` triangles are rewritten; `None` for other shapes and
/// smaller meshes. Texture coordinates and the file's shading normals are
/// dropped: the limit surface has its own normals. Transform, material,
/// area light and media stay those of `desc`. `nyquist bench --subdivide`
/// makes heavier versions of scenes this way.
pub fn loop_subdivision_of(
    desc: &ShapeDesc,
    levels: u32,
    min_triangles: usize,
) -> Result<Option<ShapeDesc>, ParamError> {
    let ps = &desc.desc.params;
    let (data, own_levels) = match desc.desc.kind.as_str() {
        "trianglemesh" => (read_trianglemesh(ps)?, 0),
        "plymesh" => (
            mesh::ply::read_ply(&required_file(ps)?)
                .map_err(|e| ps.error_at("filename", e.to_string()))?,
            0,
        ),
        "objmesh" | "obj" => (
            mesh::obj::read_obj(&required_file(ps)?)
                .map_err(|e| ps.error_at("filename", e.to_string()))?,
            0,
        ),
        "loopsubdiv" => {
            let (own, _) = loop_levels(ps)?;
            let positions = ps.vec3s("P")?.unwrap_or_default();
            let indices = read_indices(ps, positions.len(), 3)?.unwrap_or_default();
            let data = MeshData {
                positions,
                indices,
                ..Default::default()
            };
            (data, own.clamp(0, 16) as u32)
        }
        _ => return Ok(None),
    };
    let triangles = (data.triangle_count() as u64).saturating_mul(1 << (2 * own_levels));
    if triangles < min_triangles as u64 {
        return Ok(None);
    }
    let (positions, indices) = mesh::loop_subdiv::weld(&data.positions, &data.indices);
    let mut params = ParamSet::new()
        .with(
            LEVELS.name,
            ParamData::Int(vec![(own_levels + levels) as i64]),
        )
        .with(
            "P",
            ParamData::Point3(
                positions
                    .iter()
                    .map(|v| [v.x as f64, v.y as f64, v.z as f64])
                    .collect(),
            ),
        )
        .with(
            "indices",
            ParamData::Int(indices.iter().map(|&i| i as i64).collect()),
        );
    params.loc = ps.loc.clone();
    let mut out = desc.clone();
    out.desc.kind = "loopsubdiv".into();
    out.desc.params = params;
    Ok(Some(out))
}

/// A `loopsubdiv`'s level count and the name it was given under:
/// pbrt-v3's `levels` if present, else pbrt-v1/v2's `nlevels` (or its default).
fn loop_levels(ps: &ParamSet) -> Result<(i64, &'static str), ParamError> {
    if ps.contains(LEVELS.name) {
        Ok((LEVELS.read(ps)?, LEVELS.name))
    } else {
        Ok((NLEVELS.read(ps)?, NLEVELS.name))
    }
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
    for name in [ALPHA.name, SHADOWALPHA.name] {
        if ps.contains(name) {
            ps.mark_used(name);
            warnings.push(format!("{at}\"{name}\" is not supported and is ignored"));
        }
    }
}

/// `integer indices`, `per_face` a face (3 for triangles, 4 for bilinear
/// patches), checked against the vertex count.
fn read_indices(
    ps: &ParamSet,
    vertex_count: usize,
    per_face: usize,
) -> Result<Option<Vec<u32>>, ParamError> {
    let Some(idx) = ps.ints("indices")? else {
        return Ok(None);
    };
    if idx.len() % per_face != 0 {
        return Err(ps.error_at(
            "indices",
            format!(
                "\"indices\" has {} values, not a multiple of {per_face}",
                idx.len()
            ),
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

/// A per-vertex `Vec3` parameter (`N`, `S`), checked against the vertex count.
fn read_per_vertex(
    ps: &ParamSet,
    name: &str,
    vertex_count: usize,
) -> Result<Option<Vec<Vec3>>, ParamError> {
    match ps.vec3s(name)? {
        Some(v) if v.len() != vertex_count => Err(ps.error_at(
            name,
            format!(
                "\"{name}\" has {} values for {vertex_count} points in \"P\"",
                v.len()
            ),
        )),
        v => Ok(v),
    }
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
    let indices = match read_indices(ps, n, 3)? {
        Some(i) => i,
        None if n == 3 => vec![0, 1, 2],
        None => return Err(ps.error_at("indices", "trianglemesh needs \"integer indices\"")),
    };
    let normals = read_per_vertex(ps, "N", n)?;
    let tangents = read_per_vertex(ps, "S", n)?;
    let uvs = read_uvs(ps, n)?;
    Ok(MeshData {
        positions,
        normals,
        tangents,
        uvs,
        indices,
    })
}

/// Tessellation of a non-planar bilinear patch, per side.
pub const BILINEAR_TESSELLATION: usize = 16;

/// pbrt-v4's `bilinearmesh`: patches P(u, v) = lerp(v, lerp(u, p00, p10),
/// lerp(u, p01, p11)) from four indices each. A planar patch is exactly two
/// triangles; a warped one is tessellated on a
/// [`BILINEAR_TESSELLATION`]² grid. The triangles keep the patch's
/// orientation (normal along ∂p/∂u × ∂p/∂v).
fn read_bilinearmesh(ps: &ParamSet) -> Result<MeshData, ParamError> {
    let positions = ps
        .vec3s("P")?
        .ok_or_else(|| ps.error_at("P", "bilinearmesh needs \"point3 P\""))?;
    let n = positions.len();
    let indices: Vec<usize> = match read_indices(ps, n, 4)? {
        Some(idx) => idx.into_iter().map(|v| v as usize).collect(),
        None if n == 4 => vec![0, 1, 2, 3],
        None => {
            return Err(ps.error_at("indices", "bilinearmesh needs \"integer indices\""));
        }
    };
    let normals = read_per_vertex(ps, "N", n)?;
    let uvs = read_uvs(ps, n)?;
    let mut out = MeshData {
        normals: normals.as_ref().map(|_| Vec::new()),
        uvs: Some(Vec::new()),
        ..Default::default()
    };
    let corner_uv = [[0.0f32, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 1.0]];
    for q in indices.chunks_exact(4) {
        let p = [
            positions[q[0]],
            positions[q[1]],
            positions[q[2]],
            positions[q[3]],
        ];
        let uv: [[f32; 2]; 4] = match &uvs {
            Some(u) => [u[q[0]], u[q[1]], u[q[2]], u[q[3]]],
            None => corner_uv,
        };
        // Planar if p11 lies in the plane of the other three.
        let nrm = (p[1] - p[0]).cross(p[2] - p[0]);
        let size = (p[1] - p[0])
            .length()
            .max((p[2] - p[0]).length())
            .max(1e-30);
        let planar = nrm.length() > 0.0 && (nrm.normalize().dot(p[3] - p[0])).abs() <= 1e-5 * size;
        let k = if planar { 1 } else { BILINEAR_TESSELLATION };
        let base = out.positions.len() as u32;
        let lerp2 =
            |a: [f32; 2], b: [f32; 2], t: f32| [a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t];
        for j in 0..=k {
            let v = j as f32 / k as f32;
            for i in 0..=k {
                let u = i as f32 / k as f32;
                let at = |c: [Vec3; 4]| c[0].lerp(c[1], u).lerp(c[2].lerp(c[3], u), v);
                out.positions.push(at(p));
                if let (Some(ns), Some(src)) = (out.normals.as_mut(), normals.as_ref()) {
                    ns.push(at([src[q[0]], src[q[1]], src[q[2]], src[q[3]]]).normalize_or_zero());
                }
                if let Some(us) = out.uvs.as_mut() {
                    us.push(lerp2(lerp2(uv[0], uv[1], u), lerp2(uv[2], uv[3], u), v));
                }
            }
        }
        let row = (k + 1) as u32;
        for j in 0..k as u32 {
            for i in 0..k as u32 {
                let v00 = base + j * row + i;
                let (v10, v01, v11) = (v00 + 1, v00 + row, v00 + row + 1);
                out.indices
                    .extend_from_slice(&[v00, v10, v11, v00, v11, v01]);
            }
        }
    }
    Ok(out)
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
