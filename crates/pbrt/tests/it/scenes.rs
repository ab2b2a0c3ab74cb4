//! Every shared pbrt scene parses, with concrete facts checked.

use glam::{Mat4, Vec3};
use nyquist_pbrt::{ParseOptions, ParsedScene, PbrtVersion, VersionReason, parse_file};
use nyquist_scene::params::ParamData;
use nyquist_scene::scene_desc::{NamedDesc, ShapeDesc};
use nyquist_scene::shared_folder as shared;

fn scene(rel: &str) -> ParsedScene {
    scene_with(rel, &ParseOptions::default())
}

fn scene_with(rel: &str, opts: &ParseOptions) -> ParsedScene {
    let path = shared().join("scenes").join(rel);
    match parse_file(&path, opts) {
        Ok(s) => s,
        Err(e) => panic!("{rel} failed to parse:\n{e}"),
    }
}

fn data<'a>(d: &'a NamedDesc, name: &str) -> &'a ParamData {
    &d.params
        .iter()
        .find(|p| p.name == name)
        .unwrap_or_else(|| panic!("{} has no parameter {name}", d.kind))
        .data
}

fn material_kind<'a>(p: &'a ParsedScene, s: &ShapeDesc) -> &'a str {
    &p.scene.materials[s.material].desc.kind
}

fn close(a: Vec3, b: Vec3, tol: f32) -> bool {
    (a - b).length() <= tol
}

#[test]
fn every_shared_scene_parses() {
    let mut found = Vec::new();
    let mut stack = vec![shared().join("scenes")];
    while let Some(dir) = stack.pop() {
        for e in std::fs::read_dir(&dir).expect("shared scenes folder") {
            let p = e.unwrap().path();
            if p.is_dir() {
                if p.file_name().is_some_and(|n| n != "geometry") {
                    stack.push(p);
                }
            } else if p.extension().is_some_and(|x| x == "pbrt") {
                found.push(p);
            }
        }
    }
    found.sort();
    // pbrt-v4 files have their own tests below.
    let (v4, found): (Vec<_>, Vec<_>) = found
        .into_iter()
        .partition(|p| p.components().any(|c| c.as_os_str() == "pbrt-v4"));
    assert_eq!(found.len(), 10, "{found:?}");
    assert_eq!(v4.len(), 14, "{v4:?}");
    for p in &found {
        let parsed = parse_file(p, &ParseOptions::default())
            .unwrap_or_else(|e| panic!("{}:\n{e}", p.display()));
        assert!(!parsed.scene.shapes.is_empty(), "{}", p.display());
        let want = if p.to_string_lossy().contains("pbrt-v1") {
            PbrtVersion::V1
        } else if p.to_string_lossy().contains("pbrt-v2") {
            PbrtVersion::V2
        } else {
            PbrtVersion::V3
        };
        assert_eq!(parsed.version, want, "{}", p.display());
        assert!(matches!(parsed.version_reason, VersionReason::Folder(_)));
    }
}

fn floats1(d: &NamedDesc, name: &str) -> f64 {
    match data(d, name) {
        ParamData::Float(v) if v.len() == 1 => v[0],
        other => panic!("{}: {name} is {other:?}", d.kind),
    }
}

fn spectrum_pairs<'a>(d: &'a NamedDesc, name: &str) -> &'a [f64] {
    match data(d, name) {
        ParamData::Spectrum(v) => v,
        other => panic!("{}: {name} is {other:?}, not a spectrum", d.kind),
    }
}

/// Every shared pbrt-v4 file (14) is read as pbrt-v4 (its folder says so),
/// with pbrt-v4's defaults where it is silent; the four test files are
/// checked in detail below.
#[test]
fn pbrt_v4_scenes_parse_as_v4() {
    let dir = shared().join("scenes/pbrt-v4");
    let mut files = Vec::new();
    for sub in ["cornell-box", "killeroos", "veach-mis"] {
        for e in std::fs::read_dir(dir.join(sub)).expect("shared pbrt-v4 folder") {
            let p = e.unwrap().path();
            if p.extension().is_some_and(|x| x == "pbrt") {
                files.push(p);
            }
        }
    }
    files.sort();
    assert_eq!(files.len(), 14, "{files:?}");
    for p in &files {
        let parsed = parse_file(p, &ParseOptions::default())
            .unwrap_or_else(|e| panic!("{}:\n{e}", p.display()));
        assert_eq!(parsed.version, PbrtVersion::V4, "{}", p.display());
        assert_eq!(
            parsed.version_reason,
            VersionReason::Folder("pbrt-v4".into()),
            "{}",
            p.display()
        );
        let s = &parsed.scene;
        assert!(!s.shapes.is_empty(), "{}", p.display());
        assert_eq!(s.film.kind, "rgb", "{}", p.display());
        // pbrt-v4 has no WorldEnd: no warning about it, and no warning at all here.
        assert!(
            parsed.warnings.is_empty(),
            "{}: {:?}",
            p.display(),
            parsed.warnings
        );
        // No PixelFilter anywhere: pbrt-v4's Gaussian.
        assert_eq!(s.filter.kind, "gaussian");
        assert_eq!(floats1(&s.filter, "xradius"), 1.5);
        assert_eq!(floats1(&s.filter, "sigma"), 0.5);
        // The default material is pbrt-v4's diffuse.
        assert_eq!(s.materials[0].desc.kind, "diffuse");
    }
    // Syntax alone says pbrt-v4 too, outside the folder.
    let text = std::fs::read_to_string(dir.join("cornell-box/nyq-test.pbrt")).unwrap();
    let p = nyquist_pbrt::parse_str(&text, "/elsewhere/c.pbrt", &ParseOptions::default()).unwrap();
    assert_eq!(p.version, PbrtVersion::V4);
    assert!(
        matches!(&p.version_reason, VersionReason::Syntax(w, 8) if w == "Film \"rgb\""),
        "{:?}",
        p.version_reason
    );
}

#[test]
fn pbrt_v4_killeroo_coated_gold_facts() {
    let p = scene("pbrt-v4/killeroos/nyq-test.pbrt");
    let s = &p.scene;
    assert_eq!(data(&s.film, "xresolution"), &ParamData::Int(vec![256]));
    assert_eq!(data(&s.film, "yresolution"), &ParamData::Int(vec![192]));
    assert_eq!(s.sampler.kind, "zsobol");
    assert_eq!(data(&s.sampler, "pixelsamples"), &ParamData::Int(vec![16]));
    // No Integrator: pbrt-v4's volpath, maxdepth 5.
    assert_eq!(s.integrator.kind, "volpath");
    assert_eq!(data(&s.integrator, "maxdepth"), &ParamData::Int(vec![5]));
    // The gold killeroo: a coated conductor with SPD-file indices.
    let k = s
        .shapes
        .iter()
        .find(|sh| sh.desc.kind == "loopsubdiv")
        .expect("the killeroo");
    assert_eq!(data(&k.desc, "levels"), &ParamData::Int(vec![3]));
    let m = &s.materials[k.material].desc;
    assert_eq!(m.kind, "coatedconductor");
    let eta = spectrum_pairs(m, "conductor.eta");
    let kk = spectrum_pairs(m, "conductor.k");
    // spds/Au.eta.spd and Au.k.spd: 56 pairs from 298.757 nm.
    assert_eq!(eta.len(), 112);
    assert_eq!(&eta[..2], &[298.757050, 1.795]);
    assert_eq!(&kk[..2], &[298.757050, 1.920375]);
    assert_eq!(floats1(m, "interface.roughness"), 0.02);
    assert_eq!(floats1(m, "conductor.roughness"), 0.002);
    // The disk light 800 above, facing down (ReverseOrientation), rgb L kept.
    let disk = s.shapes.iter().find(|sh| sh.desc.kind == "disk").unwrap();
    assert!(disk.reverse_orientation);
    assert!(close(
        disk.object_to_world.point(Vec3::ZERO),
        Vec3::new(0.0, 0.0, 800.0),
        1e-4
    ));
    let al = disk.area_light.as_ref().unwrap();
    assert_eq!(al.kind, "diffuse");
    assert_eq!(data(al, "L"), &ParamData::Rgb(vec![[50.0; 3]]));
    // The distant light is in camera space (CoordSysTransform "camera").
    assert_eq!(s.lights.len(), 1);
    assert_eq!(s.lights[0].desc.kind, "distant");
    let to_world = s.lights[0].light_to_world;
    let cam = s.camera.camera_to_world;
    for v in [Vec3::X, Vec3::Y, Vec3::Z] {
        assert!(close(to_world.vector(v), cam.vector(v), 1e-5));
    }
    // The floor's palette-PNG lines, scaled by a float: pbrt-v4's "scale" texture.
    let sgrid = s.textures.iter().find(|t| t.name == "sgrid").unwrap();
    assert_eq!(sgrid.desc.kind, "scale");
    assert_eq!(data(&sgrid.desc, "tex"), &ParamData::Texture("grid".into()));
    assert_eq!(floats1(&sgrid.desc, "scale"), 0.5);
}

#[test]
fn pbrt_v4_cornell_box_facts() {
    let p = scene("pbrt-v4/cornell-box/nyq-test.pbrt");
    let s = &p.scene;
    assert_eq!(s.integrator.kind, "path");
    assert_eq!(s.shapes.len(), 8);
    // The glass sphere: default eta, and an unquoted bool.
    let sphere = s.shapes.iter().find(|sh| sh.desc.kind == "sphere").unwrap();
    let glass = &s.materials[sphere.material].desc;
    assert_eq!(glass.kind, "dielectric");
    assert_eq!(data(glass, "remaproughness"), &ParamData::Bool(vec![false]));
    assert!(!glass.params.contains("eta"));
    // The tall block: silver by named spectra (metal-Ag-eta/k).
    let silver = s
        .materials
        .iter()
        .find(|m| m.desc.kind == "conductor")
        .map(|m| &m.desc)
        .unwrap();
    assert_eq!(
        &spectrum_pairs(silver, "eta")[..2],
        &[298.75705f32 as f64, 1.519f32 as f64]
    );
    assert_eq!(
        &spectrum_pairs(silver, "k")[..2],
        &[298.75705f32 as f64, 1.08f32 as f64]
    );
    assert_eq!(floats1(silver, "roughness"), 0.0025);
    // The quad light: rgb L and a float scale, one-sided.
    let light = s.shapes.iter().find(|sh| sh.area_light.is_some()).unwrap();
    let al = light.area_light.as_ref().unwrap();
    assert_eq!(data(al, "L"), &ParamData::Rgb(vec![[1.0; 3]]));
    assert_eq!(floats1(al, "scale"), 20.0);
    assert!(!al.params.contains("twosided"));
}

#[test]
fn pbrt_v4_veach_mis_and_killeroo_simple_facts() {
    let p = scene("pbrt-v4/veach-mis/nyq-test.pbrt");
    let s = &p.scene;
    let plates: Vec<_> = s
        .shapes
        .iter()
        .filter(|sh| sh.desc.kind == "plymesh")
        .collect();
    assert_eq!(plates.len(), 5);
    let rough: Vec<f64> = plates[..4]
        .iter()
        .map(|sh| {
            let m = &s.materials[sh.material].desc;
            assert_eq!(m.kind, "coateddiffuse");
            assert_eq!(data(m, "remaproughness"), &ParamData::Bool(vec![false]));
            floats1(m, "roughness")
        })
        .collect();
    assert_eq!(rough, [0.005, 0.02, 0.05, 0.1]);
    let lights: Vec<f64> = s
        .shapes
        .iter()
        .filter(|sh| sh.desc.kind == "sphere")
        .map(|sh| floats1(&sh.desc, "radius"))
        .collect();
    assert_eq!(lights, [0.5, 0.9, 0.3, 0.1, 0.03333]);
    assert_eq!(data(&s.integrator, "maxdepth"), &ParamData::Int(vec![5]));

    let p = scene("pbrt-v4/killeroos/nyq-test-simple.pbrt");
    let s = &p.scene;
    let loops: Vec<_> = s
        .shapes
        .iter()
        .filter(|sh| sh.desc.kind == "loopsubdiv")
        .collect();
    assert_eq!(loops.len(), 2);
    let kinds: Vec<(&str, f64)> = loops
        .iter()
        .map(|l| {
            let m = &s.materials[l.material].desc;
            (m.kind.as_str(), floats1(m, "roughness"))
        })
        .collect();
    assert_eq!(kinds, [("coateddiffuse", 0.025), ("coateddiffuse", 0.15)]);
    assert_eq!(s.integrator.kind, "volpath");
}

#[test]
fn killeroo_v1_facts() {
    let p = scene("killeroo/pbrt-v1/killeroo-simple.pbrt");
    assert_eq!(p.version, PbrtVersion::V1);
    let s = &p.scene;
    let loops: Vec<_> = s
        .shapes
        .iter()
        .filter(|s| s.desc.kind == "loopsubdiv")
        .collect();
    assert_eq!(loops.len(), 2);
    for l in &loops {
        assert_eq!(data(&l.desc, "nlevels"), &ParamData::Int(vec![1]));
        assert_eq!(material_kind(&p, l), "plastic");
        // Both includes are read relative to the including file.
        assert!(
            l.desc
                .loc
                .as_ref()
                .unwrap()
                .file
                .ends_with("geometry/killeroo.pbrt")
        );
    }
    // The two killeroos have their own plastic.
    let kd: Vec<_> = loops
        .iter()
        .map(|l| data(&s.materials[l.material].desc, "Kd").clone())
        .collect();
    assert_eq!(kd[0], ParamData::Rgb(vec![[0.4, 0.2, 0.2]]));
    assert_eq!(kd[1], ParamData::Rgb(vec![[0.4, 0.5, 0.4]]));
    let spheres: Vec<_> = s
        .shapes
        .iter()
        .filter(|s| s.desc.kind == "sphere")
        .collect();
    assert_eq!(spheres.len(), 1);
    let light = spheres[0].area_light.as_ref().expect("the sphere emits");
    assert_eq!(light.kind, "area");
    assert_eq!(data(light, "nsamples"), &ParamData::Int(vec![8]));
    assert_eq!(data(light, "L"), &ParamData::Rgb(vec![[2000.0; 3]]));
    // The sphere sits at (150, 120, 20).
    let c = spheres[0].object_to_world.point(Vec3::ZERO);
    assert!(close(c, Vec3::new(150.0, 120.0, 20.0), 1e-4), "{c}");
    // Only the sphere emits.
    assert_eq!(
        s.shapes.iter().filter(|s| s.area_light.is_some()).count(),
        1
    );
    let tris: Vec<_> = s
        .shapes
        .iter()
        .filter(|s| s.desc.kind == "trianglemesh")
        .collect();
    assert_eq!(tris.len(), 2);
    assert_eq!(
        data(&tris[0].desc, "uv"),
        &ParamData::Float(vec![0.0, 0.0, 5.0, 0.0, 5.0, 5.0, 0.0, 5.0])
    );
    // Options: as written, then pbrt-v1 defaults.
    assert_eq!(s.sampler.kind, "lowdiscrepancy");
    assert_eq!(data(&s.sampler, "pixelsamples"), &ParamData::Int(vec![2]));
    assert_eq!(s.integrator.kind, "directlighting");
    assert_eq!(s.filter.kind, "mitchell");
    assert_eq!(data(&s.film, "xresolution"), &ParamData::Int(vec![300]));
    assert_eq!(
        data(&s.film, "filename"),
        &ParamData::Str(vec!["pbrt.exr".into()])
    );
    assert_eq!(p.files.len(), 3);
}

#[test]
fn checkerboard_nurbs_and_texture() {
    let p = scene("checkerboard/pbrt-v1/checkerboard.pbrt");
    let s = &p.scene;
    assert_eq!(s.shapes.len(), 1);
    let nurbs = &s.shapes[0];
    assert_eq!(nurbs.desc.kind, "nurbs");
    for k in ["nu", "nv", "uorder", "vorder"] {
        assert_eq!(data(&nurbs.desc, k), &ParamData::Int(vec![2]));
    }
    assert_eq!(
        data(&nurbs.desc, "uknots"),
        &ParamData::Float(vec![0.0, 0.0, 1500.0, 1500.0])
    );
    let ParamData::Point3(pts) = data(&nurbs.desc, "P") else {
        panic!("P is not point3");
    };
    assert_eq!(pts.len(), 4);
    assert_eq!(pts[3], [400.0, -1.0, 400.0]);
    let m = &s.materials[nurbs.material];
    assert_eq!(m.desc.kind, "matte");
    assert_eq!(data(&m.desc, "Kd"), &ParamData::Texture("checker".into()));
    assert_eq!(s.textures.len(), 1);
    let t = &s.textures[0];
    assert_eq!(
        (t.name.as_str(), t.value_type.as_str(), t.desc.kind.as_str()),
        ("checker", "spectrum", "checkerboard")
    );
    assert_eq!(
        data(&t.desc, "mapping"),
        &ParamData::Str(vec!["planar".into()])
    );
    assert_eq!(
        data(&t.desc, "v1"),
        &ParamData::Vector3(vec![[1.0, 0.0, 0.0]])
    );
    assert_eq!(
        data(&t.desc, "aamode"),
        &ParamData::Str(vec!["none".into()])
    );
    assert!(close(
        t.texture_to_world.point(Vec3::ZERO),
        Vec3::new(0.25, 0.0, 0.0),
        1e-6
    ));
    // pbrt-v1 defaults where the file is silent.
    assert_eq!(s.sampler.kind, "bestcandidate");
    assert_eq!(data(&s.sampler, "pixelsamples"), &ParamData::Int(vec![4]));
    assert_eq!(s.filter.kind, "mitchell");
    assert_eq!(data(&s.filter, "xwidth"), &ParamData::Float(vec![2.0]));
    assert_eq!(data(&s.filter, "B"), &ParamData::Float(vec![1.0 / 3.0]));
    assert_eq!(data(&s.filter, "C"), &ParamData::Float(vec![1.0 / 3.0]));
    assert_eq!(s.integrator.kind, "directlighting");
    assert_eq!(data(&s.integrator, "maxdepth"), &ParamData::Int(vec![5]));
    assert_eq!(
        data(&s.integrator, "strategy"),
        &ParamData::Str(vec!["all".into()])
    );
    assert_eq!(s.camera.desc.kind, "perspective");
    assert_eq!(data(&s.camera.desc, "fov"), &ParamData::Float(vec![30.0]));
    assert_eq!(data(&s.film, "yresolution"), &ParamData::Int(vec![200]));
    assert_eq!(s.lights.len(), 1);
    assert_eq!(s.lights[0].desc.kind, "distant");
}

#[test]
fn spheres_over_plane_has_10_glass_and_22_mirror_spheres() {
    let p = scene("spheres/pbrt-v1/spheres-over-plane.pbrt");
    let s = &p.scene;
    let spheres: Vec<_> = s
        .shapes
        .iter()
        .filter(|s| s.desc.kind == "sphere")
        .collect();
    assert_eq!(spheres.len(), 32);
    let glass = spheres
        .iter()
        .filter(|s| material_kind(&p, s) == "glass")
        .count();
    let mirror = spheres
        .iter()
        .filter(|s| material_kind(&p, s) == "mirror")
        .count();
    assert_eq!((glass, mirror), (10, 22));
    // Unbracketed floats work: the first glass sphere.
    assert_eq!(
        data(&spheres[0].desc, "radius"),
        &ParamData::Float(vec![1.339750])
    );
    assert!(close(
        spheres[0].object_to_world.point(Vec3::ZERO),
        Vec3::new(-2.070704, 1.361941, -2.933278),
        1e-5
    ));
    // The disk light, the ground's scaled image texture.
    let disk = s.shapes.iter().find(|s| s.desc.kind == "disk").unwrap();
    assert_eq!(
        data(disk.area_light.as_ref().unwrap(), "nsamples"),
        &ParamData::Int(vec![4])
    );
    assert_eq!(s.textures.len(), 2);
    assert_eq!(s.textures[1].desc.kind, "scale");
    assert_eq!(
        data(&s.textures[1].desc, "tex1"),
        &ParamData::Texture("grid".into())
    );
    let img = s.textures[0]
        .desc
        .params
        .filename("filename")
        .unwrap()
        .unwrap();
    assert!(img.ends_with("spheres/pbrt-v1/textures/lines.exr"));
    assert!(img.exists());
    assert_eq!(data(&s.integrator, "maxdepth"), &ParamData::Int(vec![10]));
    assert_eq!(s.filter.kind, "mitchell");
    assert_eq!(data(&s.sampler, "pixelsamples"), &ParamData::Int(vec![2]));
}

#[test]
fn buddha_v1_mesh_and_material() {
    let p = scene("buddha/pbrt-v1/buddha.pbrt");
    let s = &p.scene;
    assert_eq!(s.shapes.len(), 4);
    let happy = &s.shapes[3];
    let ParamData::Int(idx) = data(&happy.desc, "indices") else {
        panic!()
    };
    assert_eq!(idx.len(), 300_000);
    // pbrt-v1's measured bluepaint is passed to the renderer, which has it.
    assert_eq!(material_kind(&p, happy), "bluepaint");
    assert!(p.warnings.is_empty(), "{:?}", p.warnings);
    // happy.pbrt's own Translate 0 -0.04975 0 inside its AttributeBegin.
    assert!(close(
        happy.object_to_world.point(Vec3::ZERO),
        Vec3::new(0.0, -0.04975, 0.0),
        1e-7
    ));
    let disk = &s.shapes[0];
    assert_eq!(disk.desc.kind, "disk");
    assert_eq!(
        data(disk.area_light.as_ref().unwrap(), "nsamples"),
        &ParamData::Int(vec![8])
    );
    assert_eq!(s.sampler.kind, "lowdiscrepancy");
    assert_eq!(s.filter.kind, "box");
    assert_eq!(s.integrator.kind, "directlighting");
    let a = scene("buddha/pbrt-v1/arealight-sampling.pbrt");
    let cyl = &a.scene.shapes[0];
    assert_eq!(cyl.desc.kind, "cylinder");
    assert_eq!(
        data(cyl.area_light.as_ref().unwrap(), "nsamples"),
        &ParamData::Int(vec![16])
    );
}

#[test]
fn v3_scenes_get_v3_defaults_and_keep_their_own() {
    let b = scene("buddha/pbrt-v3/buddha.pbrt");
    assert_eq!(b.version, PbrtVersion::V3);
    let s = &b.scene;
    assert_eq!(s.integrator.kind, "path");
    assert_eq!(data(&s.integrator, "maxdepth"), &ParamData::Int(vec![5]));
    assert_eq!(s.sampler.kind, "halton");
    assert_eq!(data(&s.sampler, "pixelsamples"), &ParamData::Int(vec![32]));
    let ply = s.shapes.iter().find(|s| s.desc.kind == "plymesh").unwrap();
    let f = ply.desc.params.filename("filename").unwrap().unwrap();
    assert!(f.ends_with("buddha/pbrt-v3/geometry/buddha.ply") && f.exists());
    assert_eq!(material_kind(&b, ply), "metal");
    assert_eq!(s.lights[0].desc.kind, "infinite");

    let k = scene("killeroo/pbrt-v3/killeroo-simple.pbrt");
    assert_eq!(k.scene.integrator.kind, "path");
    assert_eq!(k.scene.filter.kind, "box");
    assert_eq!(
        data(&k.scene.filter, "xwidth"),
        &ParamData::Float(vec![0.5])
    );

    let sp = scene("spheres/pbrt-v3/spheres-differentials-texfilt.pbrt");
    let lines = sp
        .scene
        .textures
        .iter()
        .find(|t| t.name == "lines-tex")
        .unwrap();
    // pbrt-v3 keeps an unbracketed bool.
    assert_eq!(data(&lines.desc, "trilinear"), &ParamData::Bool(vec![true]));
    assert_eq!(data(&lines.desc, "uscale"), &ParamData::Float(vec![100.0]));
    assert_eq!(sp.scene.integrator.kind, "directlighting");
    let tri = &sp.scene.shapes[0];
    assert_eq!(
        data(&tri.desc, "st"),
        &ParamData::Float(vec![0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 1.0, 1.0])
    );

    let v2 = scene("spheres/pbrt-v2/spheres-differentials-texfilt.pbrt");
    assert_eq!(v2.version, PbrtVersion::V2);
    assert_eq!(v2.scene.integrator.kind, "directlighting");
    let kinds: Vec<_> = v2
        .scene
        .shapes
        .iter()
        .map(|s| material_kind(&v2, s))
        .collect();
    assert_eq!(kinds, vec!["matte", "mirror", "glass"]);
}

/// The camera frame v3 rules give for killeroo-simple, worked by hand:
/// LookAt 400 20 30  0 63 -110  0 0 1, then Rotate -5 0 0 1, so
/// camera-to-world = Rz(+5°) · LookAt⁻¹.
fn killeroo_expected_v3() -> (Vec3, Vec3, Vec3) {
    let eye = Vec3::new(400.0, 20.0, 30.0);
    let dir = (Vec3::new(0.0, 63.0, -110.0) - eye).normalize();
    let right = Vec3::Z.cross(dir).normalize();
    let r = Mat4::from_rotation_z(5f32.to_radians());
    (
        r.transform_point3(eye),
        r.transform_vector3(dir),
        r.transform_vector3(right),
    )
}

#[test]
fn lookat_handedness_v1_mirrors_camera_x_against_v3() {
    let (eye, dir, right) = killeroo_expected_v3();
    let v3 = scene("killeroo/pbrt-v3/killeroo-simple.pbrt");
    let v1 = scene("killeroo/pbrt-v1/killeroo-simple.pbrt");
    let c3 = v3.scene.camera.camera_to_world;
    let c1 = v1.scene.camera.camera_to_world;
    for c in [c3, c1] {
        assert!(
            close(c.point(Vec3::ZERO), eye, 1e-3),
            "{}",
            c.point(Vec3::ZERO)
        );
        assert!(close(c.vector(Vec3::Z), dir, 1e-5));
    }
    assert!(close(c3.vector(Vec3::X), right, 1e-5));
    assert!(close(c1.vector(Vec3::X), -right, 1e-5));
    assert!(!c3.swaps_handedness());
    assert!(c1.swaps_handedness());
    // The same v1 file forced to v3 rules comes out like the v3 file.
    let forced = scene_with(
        "killeroo/pbrt-v1/killeroo-simple.pbrt",
        &ParseOptions {
            version: Some(PbrtVersion::V3),
            ..Default::default()
        },
    );
    assert_eq!(forced.version_reason, VersionReason::Explicit);
    let cf = forced.scene.camera.camera_to_world;
    assert!(close(cf.vector(Vec3::X), right, 1e-5));
    // And v3 defaults then apply: the file names directlighting itself,
    // but the filter becomes box.
    assert_eq!(forced.scene.filter.kind, "box");
}

#[test]
fn coordsys_camera_places_the_light_in_camera_space() {
    let p = scene("checkerboard/pbrt-v1/simple.pbrt");
    let s = &p.scene;
    let l = &s.lights[0];
    assert_eq!(l.desc.kind, "distant");
    let c = s.camera.camera_to_world;
    let lt = l.light_to_world;
    for v in [Vec3::X, Vec3::Y, Vec3::Z] {
        assert!(close(lt.vector(v), c.vector(v), 1e-6));
    }
    assert!(close(
        lt.point(Vec3::ZERO),
        Vec3::new(0.0, 10.0, 100.0),
        1e-4
    ));
    assert_eq!(s.shapes[0].desc.kind, "disk");
    assert_eq!(s.sampler.kind, "bestcandidate");
    assert_eq!(data(&s.sampler, "pixelsamples"), &ParamData::Int(vec![4]));
    assert_eq!(
        data(&s.film, "filename"),
        &ParamData::Str(vec!["simple.exr".into()])
    );
}
