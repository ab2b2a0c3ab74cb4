//! The graphics state, version rule, defaults and warnings, on small texts.

use glam::Vec3;
use nyquist_pbrt::{ParseOptions, ParsedScene, PbrtVersion, VersionReason, parse_str};
use nyquist_scene::params::ParamData;

fn parse(text: &str) -> ParsedScene {
    parse_as(text, None)
}

fn parse_as(text: &str, version: Option<PbrtVersion>) -> ParsedScene {
    let opts = ParseOptions {
        version,
        ..Default::default()
    };
    parse_str(text, "mem/scene.pbrt", &opts).unwrap_or_else(|e| panic!("{e}"))
}

fn close(a: Vec3, b: Vec3) -> bool {
    (a - b).length() < 1e-5
}

#[test]
fn attribute_blocks_scope_transform_material_and_orientation() {
    let p = parse(
        "WorldBegin
         Material \"plastic\"
         AttributeBegin
           Translate 1 0 0
           Material \"glass\"
           ReverseOrientation
           Shape \"sphere\"
           TransformBegin
             Translate 0 5 0
             Material \"mirror\"
             Shape \"sphere\"
           TransformEnd
           Shape \"sphere\"
         AttributeEnd
         Shape \"sphere\"
         WorldEnd",
    );
    let s = &p.scene;
    let kinds: Vec<&str> = s
        .shapes
        .iter()
        .map(|sh| s.materials[sh.material].desc.kind.as_str())
        .collect();
    // TransformEnd restores only the transform: the mirror stays.
    assert_eq!(kinds, ["glass", "mirror", "mirror", "plastic"]);
    let at: Vec<Vec3> = s
        .shapes
        .iter()
        .map(|sh| sh.object_to_world.point(Vec3::ZERO))
        .collect();
    assert!(close(at[0], Vec3::X));
    assert!(close(at[1], Vec3::new(1.0, 5.0, 0.0)));
    assert!(close(at[2], Vec3::X));
    assert!(close(at[3], Vec3::ZERO));
    let rev: Vec<bool> = s.shapes.iter().map(|sh| sh.reverse_orientation).collect();
    assert_eq!(rev, [true, true, true, false]);
    assert_eq!(s.materials[0].desc.kind, "matte");
    assert!(p.warnings.is_empty(), "{:?}", p.warnings);
}

#[test]
fn transforms_compose_like_pbrt() {
    let p = parse(
        "WorldBegin
         Rotate 90 0 0 1
         Shape \"sphere\"
         Identity
         Transform [1 0 0 0  0 1 0 0  0 0 1 0  1 2 3 1]
         Shape \"sphere\"
         ConcatTransform [2 0 0 0  0 2 0 0  0 0 2 0  0 0 0 1]
         CoordinateSystem \"here\"
         Identity
         Shape \"sphere\"
         CoordSysTransform \"here\"
         Shape \"sphere\"
         WorldEnd",
    );
    let s = &p.scene.shapes;
    // Rotate 90 about z takes x to y.
    assert!(close(s[0].object_to_world.vector(Vec3::X), Vec3::Y));
    // Transform's 16 numbers are column-major: translation last.
    assert!(close(
        s[1].object_to_world.point(Vec3::ZERO),
        Vec3::new(1.0, 2.0, 3.0)
    ));
    // ConcatTransform post-multiplies: the scale applies in object space.
    assert!(close(
        s[3].object_to_world.point(Vec3::X),
        Vec3::new(3.0, 2.0, 3.0)
    ));
    assert!(s[2].object_to_world.is_identity());
}

#[test]
fn named_materials_objects_and_instances() {
    let p = parse(
        "WorldBegin
         MakeNamedMaterial \"gold\" \"string type\" \"metal\" \"float roughness\" [0.1]
         Material \"plastic\"
         NamedMaterial \"gold\"
         ObjectBegin \"pair\"
           Translate 0 0 1
           Shape \"sphere\"
           Shape \"disk\"
         ObjectEnd
         Shape \"cylinder\"
         Translate 5 0 0
         ObjectInstance \"pair\"
         Translate 5 0 0
         ObjectInstance \"pair\"
         WorldEnd",
    );
    let s = &p.scene;
    let gold = &s.materials[s.shapes[0].material];
    assert_eq!(gold.name.as_deref(), Some("gold"));
    assert_eq!(gold.desc.kind, "metal");
    assert!(!gold.desc.params.contains("type"));
    assert!(gold.desc.params.contains("roughness"));
    assert_eq!(s.shapes.len(), 1, "object shapes are not world shapes");
    assert_eq!(s.objects.len(), 1);
    let obj = &s.objects[0];
    assert_eq!(obj.name, "pair");
    assert_eq!(obj.shapes.len(), 2);
    assert!(close(
        obj.shapes[0].object_to_world.point(Vec3::ZERO),
        Vec3::Z
    ));
    // ObjectEnd restores the transform: the cylinder is at the origin.
    assert!(s.shapes[0].object_to_world.is_identity());
    assert_eq!(s.instances.len(), 2);
    assert!(close(
        s.instances[1].instance_to_world.point(Vec3::ZERO),
        Vec3::new(10.0, 0.0, 0.0)
    ));
    assert_eq!(s.instances[1].loc.as_ref().unwrap().line, 14);
}

#[test]
fn locations_are_recorded_per_directive_and_parameter() {
    let p = parse("WorldBegin\n  Shape \"sphere\"\n     \"float radius\" [2]\nWorldEnd\n");
    let sh = &p.scene.shapes[0];
    let dloc = sh.desc.loc.as_ref().unwrap();
    assert_eq!((dloc.line, dloc.column), (2, 3));
    assert!(dloc.file.ends_with("mem/scene.pbrt"));
    let param = sh.desc.params.iter().next().unwrap();
    let ploc = param.loc.as_ref().unwrap();
    assert_eq!((ploc.line, ploc.column), (3, 6));
    assert_eq!(sh.desc.params.loc, sh.desc.loc);
    // Unknown-parameter errors from the renderer will point there.
    let e = sh
        .desc
        .params
        .check_all_used("Shape \"sphere\"", &[])
        .unwrap_err();
    assert_eq!(e.loc.unwrap().line, 3);
}

#[test]
fn version_rule_option_then_folder_then_syntax_then_v3() {
    let text = "Integrator \"path\"\nWorldBegin\nWorldEnd\n";
    let opts = ParseOptions::default();
    let p = parse_str(text, "x/scene.pbrt", &opts).unwrap();
    assert_eq!(p.version, PbrtVersion::V3);
    assert_eq!(
        p.version_reason,
        VersionReason::Syntax("Integrator".into(), 1)
    );
    let p = parse_str(text, "x/pbrt-v1/scene.pbrt", &opts).unwrap();
    assert_eq!(p.version, PbrtVersion::V1);
    assert_eq!(p.version_reason, VersionReason::Folder("pbrt-v1".into()));
    assert_eq!(
        p.version_note(),
        "read as pbrt-v1: the file is under a folder named pbrt-v1"
    );
    let forced = ParseOptions {
        version: Some(PbrtVersion::V2),
        ..Default::default()
    };
    let p = parse_str(text, "x/pbrt-v1/scene.pbrt", &forced).unwrap();
    assert_eq!(
        (p.version, p.version_reason),
        (PbrtVersion::V2, VersionReason::Explicit)
    );
    let p = parse_str(
        "SurfaceIntegrator \"directlighting\"\nWorldBegin\nWorldEnd",
        "s.pbrt",
        &opts,
    )
    .unwrap();
    assert_eq!(p.version, PbrtVersion::V2);
    let p = parse_str("WorldBegin\nWorldEnd", "s.pbrt", &opts).unwrap();
    assert_eq!(
        (p.version, p.version_reason),
        (PbrtVersion::V3, VersionReason::Default)
    );
}

#[test]
fn defaults_follow_the_version() {
    let text = "WorldBegin\nWorldEnd\n";
    let v1 = parse_as(text, Some(PbrtVersion::V1)).scene;
    let v3 = parse_as(text, Some(PbrtVersion::V3)).scene;
    let v2 = parse_as(text, Some(PbrtVersion::V2)).scene;
    assert_eq!(
        [
            v1.sampler.kind.as_str(),
            v1.filter.kind.as_str(),
            v1.integrator.kind.as_str()
        ],
        ["bestcandidate", "mitchell", "directlighting"]
    );
    assert_eq!(
        [
            v2.sampler.kind.as_str(),
            v2.filter.kind.as_str(),
            v2.integrator.kind.as_str()
        ],
        ["lowdiscrepancy", "box", "directlighting"]
    );
    assert_eq!(
        [
            v3.sampler.kind.as_str(),
            v3.filter.kind.as_str(),
            v3.integrator.kind.as_str()
        ],
        ["halton", "box", "path"]
    );
    let ps = |d: &nyquist_scene::scene_desc::NamedDesc, n: &str| {
        d.params
            .iter()
            .find(|p| p.name == n)
            .map(|p| p.data.clone())
    };
    assert_eq!(
        ps(&v3.sampler, "pixelsamples"),
        Some(ParamData::Int(vec![16]))
    );
    assert_eq!(
        ps(&v1.sampler, "pixelsamples"),
        Some(ParamData::Int(vec![4]))
    );
    for s in [&v1, &v3] {
        assert_eq!(ps(&s.film, "xresolution"), Some(ParamData::Int(vec![640])));
        assert_eq!(ps(&s.film, "yresolution"), Some(ParamData::Int(vec![480])));
        assert_eq!(
            ps(&s.film, "filename"),
            Some(ParamData::Str(vec!["pbrt.exr".into()]))
        );
        assert_eq!(s.camera.desc.kind, "perspective");
        assert!(s.camera.camera_to_world.is_identity());
        assert_eq!(s.materials.len(), 1);
    }
    // A named sampler without a count gets its version's count.
    let st = parse_as(
        "Sampler \"stratified\"\nWorldBegin\nWorldEnd",
        Some(PbrtVersion::V1),
    )
    .scene;
    assert_eq!(ps(&st.sampler, "xsamples"), Some(ParamData::Int(vec![2])));
    let st = parse_as(
        "Sampler \"stratified\"\nWorldBegin\nWorldEnd",
        Some(PbrtVersion::V3),
    )
    .scene;
    assert_eq!(ps(&st.sampler, "xsamples"), Some(ParamData::Int(vec![4])));
}

#[test]
fn pbrt_v1_ignores_unbracketed_bools_with_a_warning() {
    let text = "Sampler \"stratified\" \"bool jitter\" \"false\"\nWorldBegin\nWorldEnd\n";
    let v1 = parse_as(text, Some(PbrtVersion::V1));
    assert!(!v1.scene.sampler.params.contains("jitter"));
    assert_eq!(v1.warnings.len(), 1);
    assert!(v1.scene.warnings[0].starts_with("mem/scene.pbrt:1:22: warning: pbrt-v1 ignores"));
    let v3 = parse_as(text, Some(PbrtVersion::V3));
    assert!(v3.scene.sampler.params.contains("jitter"));
    let bracketed = parse_as(
        "Sampler \"stratified\" \"bool jitter\" [\"false\"]\nWorldBegin\nWorldEnd\n",
        Some(PbrtVersion::V1),
    );
    assert!(bracketed.scene.sampler.params.contains("jitter"));
}

#[test]
fn harmless_unsupported_features_warn_with_location_and_carry_on() {
    let p = parse(
        "Option \"bool disablepixeljitter\" true
         ColorSpace \"aces2065-1\"
         VolumeIntegrator \"emission\"
         MakeNamedMedium \"fog\" \"string type\" \"homogeneous\"
         MediumInterface \"fog\" \"\"
         TransformTimes 0 1
         WorldBegin
         ActiveTransform EndTime
         Translate 100 0 0
         ActiveTransform All
         Shape \"sphere\"
         AttributeBegin
         Volume \"homogeneous\"
         WorldEnd",
    );
    let w: Vec<(u32, &str)> = p
        .warnings
        .iter()
        .map(|w| (w.loc.as_ref().unwrap().line, w.message.as_str()))
        .collect();
    let lines: Vec<u32> = w.iter().map(|x| x.0).collect();
    // Media are read (lines 4-5 give no warning): the sphere is inside "fog".
    assert_eq!(lines, [1, 2, 3, 6, 9, 13, 12], "{w:?}");
    assert!(w[4].1.contains("ActiveTransform EndTime is ignored"));
    assert!(
        w[6].1
            .contains("AttributeBegin has no matching AttributeEnd")
    );
    assert_eq!(p.scene.media.len(), 1);
    assert_eq!(p.scene.media[0].desc.kind, "homogeneous");
    let mi = p.scene.shapes[0].medium_interface.as_ref().unwrap();
    assert_eq!(mi.inside.as_deref(), Some("fog"));
    assert_eq!(mi.outside, None);
    assert_eq!(p.scene.camera_medium, None);
    // The end-time Translate did not move the sphere.
    assert!(p.scene.shapes[0].object_to_world.is_identity());
    assert!(
        p.scene
            .warnings
            .iter()
            .all(|s| s.contains("mem/scene.pbrt:"))
    );
}

#[test]
fn missing_worldend_is_a_warning_and_repeated_warnings_are_capped() {
    let mut text = String::from("WorldBegin\n");
    for _ in 0..20 {
        text.push_str("Volume \"x\"\n");
    }
    let p = parse(&text);
    assert_eq!(p.warnings.len(), 6, "{:#?}", p.warnings);
    assert!(p.warnings[4].message.contains("not shown"));
    assert!(p.warnings[5].message.contains("without WorldEnd"));
}

#[test]
fn textures_by_value_type_and_redefinition() {
    let p = parse(
        "WorldBegin
         Texture \"t\" \"float\" \"constant\" \"float value\" 1
         Texture \"t\" \"rgb\" \"constant\" \"rgb value\" [1 0 0]
         Texture \"t\" \"color\" \"checkerboard\"
         Material \"matte\" \"texture Kd\" \"t\" \"texture sigma\" \"t\"
         WorldEnd",
    );
    let t = &p.scene.textures;
    assert_eq!(t.len(), 2);
    assert_eq!(
        (t[0].value_type.as_str(), t[0].desc.kind.as_str()),
        ("float", "constant")
    );
    assert_eq!(
        (t[1].value_type.as_str(), t[1].desc.kind.as_str()),
        ("spectrum", "checkerboard")
    );
    assert_eq!(p.warnings.len(), 1);
    assert!(p.warnings[0].message.contains("redefined"));
}

#[test]
fn includes_resolve_against_the_including_file() {
    let dir = std::env::temp_dir().join(format!("nyquist-pbrt-inc-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("a/b")).unwrap();
    std::fs::write(dir.join("a/one.pbrt"), "Include \"b/two.pbrt\"\n").unwrap();
    std::fs::write(
        dir.join("a/b/two.pbrt"),
        "Shape \"plymesh\" \"string filename\" \"mesh.ply\"\n",
    )
    .unwrap();
    let p = parse_str(
        "WorldBegin\nInclude \"a/one.pbrt\"\nWorldEnd\n",
        dir.join("main.pbrt"),
        &ParseOptions::default(),
    )
    .unwrap();
    assert_eq!(p.files.len(), 3);
    let f = p.scene.shapes[0]
        .desc
        .params
        .filename("filename")
        .unwrap()
        .unwrap();
    assert_eq!(f, dir.join("a/b/mesh.ply"));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn an_include_missing_beside_its_includer_falls_back_to_the_main_folder() {
    let dir = std::env::temp_dir().join(format!("nyquist-pbrt-inc2-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("geometry")).unwrap();
    // pbrt-v3 style: the nested include names a path relative to the main file.
    std::fs::write(dir.join("geometry/a.pbrt"), "Include \"geometry/b.pbrt\"\n").unwrap();
    std::fs::write(dir.join("geometry/b.pbrt"), "Shape \"sphere\"\n").unwrap();
    let p = parse_str(
        "WorldBegin\nInclude \"geometry/a.pbrt\"\nWorldEnd\n",
        dir.join("main.pbrt"),
        &ParseOptions::default(),
    )
    .unwrap();
    assert_eq!(p.scene.shapes.len(), 1);
    assert_eq!(p.warnings.len(), 1);
    assert!(p.warnings[0].message.contains("relative to the main file"));
    assert_eq!(p.warnings[0].loc.as_ref().unwrap().line, 1);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn imagemap_of_v1_and_v2_files_is_not_flipped() {
    use nyquist_pbrt::{ParseOptions, PbrtVersion, parse_str};
    use nyquist_scene::params::ParamData;
    let text = "WorldBegin\nTexture \"t\" \"color\" \"imagemap\" \"string filename\" \"x.exr\"\nWorldEnd\n";
    for (v, flip) in [
        (PbrtVersion::V1, Some(false)),
        (PbrtVersion::V2, Some(false)),
        (PbrtVersion::V3, None),
    ] {
        let opts = ParseOptions {
            version: Some(v),
            ..ParseOptions::default()
        };
        let scene = parse_str(text, "t.pbrt", &opts).unwrap().scene;
        let p = scene.textures[0]
            .desc
            .params
            .iter()
            .find(|p| p.name == "flipy")
            .map(|p| p.data.clone());
        assert_eq!(p, flip.map(|f| ParamData::Bool(vec![f])), "{v:?}");
    }
}

#[test]
fn pbrt_v1_materials_pass_through_and_translucent_gets_its_versions_defaults() {
    let text = "WorldBegin
         Material \"bluepaint\"
         Shape \"sphere\"
         Material \"translucent\" \"color Kd\" [0.5 0.5 0.5]
         Shape \"sphere\"
         MakeNamedMaterial \"t\" \"string type\" \"translucent\"
         NamedMaterial \"t\"
         Shape \"sphere\"
         WorldEnd";
    let kd = |p: &ParsedScene, i: usize| {
        let m = &p.scene.materials[p.scene.shapes[i].material];
        (
            m.desc.kind.clone(),
            m.desc.params.find("Kd").map(|q| q.data.clone()),
            m.desc.params.find("Ks").map(|q| q.data.clone()),
        )
    };
    let v1 = parse_as(text, Some(PbrtVersion::V1));
    assert!(v1.warnings.is_empty(), "{:?}", v1.warnings);
    assert_eq!(kd(&v1, 0).0, "bluepaint");
    // pbrt-v1: Kd = Ks = 1 are the renderer's defaults, nothing is added.
    assert_eq!(kd(&v1, 2), ("translucent".into(), None, None));
    // pbrt-v2 and v3 default Kd and Ks to 0.25; a given Kd stays.
    let quarter = Some(ParamData::Rgb(vec![[0.25, 0.25, 0.25]]));
    for v in [PbrtVersion::V2, PbrtVersion::V3] {
        let p = parse_as(text, Some(v));
        assert_eq!(
            kd(&p, 1),
            (
                "translucent".into(),
                Some(ParamData::Rgb(vec![[0.5, 0.5, 0.5]])),
                quarter.clone()
            )
        );
        assert_eq!(
            kd(&p, 2),
            ("translucent".into(), quarter.clone(), quarter.clone())
        );
        // pbrt-v3's translucent has other lobes: one warning per directive, located.
        let n = p
            .warnings
            .iter()
            .filter(|w| w.message.contains("translucent"))
            .count();
        assert_eq!(
            n,
            if v == PbrtVersion::V3 { 2 } else { 0 },
            "{:?}",
            p.warnings
        );
    }
}

fn param(d: &nyquist_scene::scene_desc::NamedDesc, n: &str) -> Option<ParamData> {
    d.params
        .iter()
        .find(|p| p.name == n)
        .map(|p| p.data.clone())
}

#[test]
fn pbrt_v4_syntax_decides_the_version() {
    let opts = ParseOptions::default();
    let v = |text: &str| {
        let p = parse_str(text, "x/scene.pbrt", &opts).unwrap_or_else(|e| panic!("{e}"));
        (p.version, p.version_reason)
    };
    // pbrt-v4 syntax anywhere wins over pbrt-v3 syntax before it.
    assert_eq!(
        v("Integrator \"path\"\nFilm \"rgb\"\nWorldBegin\n"),
        (
            PbrtVersion::V4,
            VersionReason::Syntax("Film \"rgb\"".into(), 2)
        )
    );
    assert_eq!(
        v("WorldBegin\nShape \"sphere\" \"bool b\" [ false ]\n").0,
        PbrtVersion::V4
    );
    assert_eq!(
        v("WorldBegin\nMakeNamedMaterial \"m\" \"string type\" [ \"coateddiffuse\" ]\n"),
        (
            PbrtVersion::V4,
            VersionReason::Syntax("Material \"coateddiffuse\"".into(), 2)
        )
    );
    assert_eq!(
        v("ColorSpace \"srgb\"\nWorldBegin\n"),
        (
            PbrtVersion::V4,
            VersionReason::Syntax("ColorSpace".into(), 1)
        )
    );
    // A material name is only v4 syntax as a type, not as a texture name.
    assert_eq!(
        v("WorldBegin\nTexture \"diffuse\" \"color\" \"constant\"\nWorldEnd\n").0,
        PbrtVersion::V3
    );
    let p = parse_str("WorldBegin\n", "x/pbrt-v4/s.pbrt", &opts).unwrap();
    assert_eq!(
        (p.version, p.version_reason),
        (PbrtVersion::V4, VersionReason::Folder("pbrt-v4".into()))
    );
    assert_eq!(PbrtVersion::from_name("4"), Some(PbrtVersion::V4));
    assert_eq!(PbrtVersion::V4.to_string(), "pbrt-v4");
}

#[test]
fn pbrt_v4_defaults() {
    let s = parse_as("WorldBegin\n", Some(PbrtVersion::V4));
    // No "WorldEnd" in pbrt-v4: no warning for its absence.
    assert!(s.warnings.is_empty(), "{:?}", s.warnings);
    let s = s.scene;
    assert_eq!(
        [
            s.film.kind.as_str(),
            s.sampler.kind.as_str(),
            s.filter.kind.as_str(),
            s.integrator.kind.as_str(),
            s.materials[0].desc.kind.as_str()
        ],
        ["rgb", "zsobol", "gaussian", "volpath", "diffuse"]
    );
    assert_eq!(
        param(&s.film, "xresolution"),
        Some(ParamData::Int(vec![1280]))
    );
    assert_eq!(
        param(&s.film, "yresolution"),
        Some(ParamData::Int(vec![720]))
    );
    assert_eq!(
        param(&s.sampler, "pixelsamples"),
        Some(ParamData::Int(vec![16]))
    );
    assert_eq!(param(&s.filter, "sigma"), Some(ParamData::Float(vec![0.5])));
    assert_eq!(
        param(&s.integrator, "maxdepth"),
        Some(ParamData::Int(vec![5]))
    );
    // A filter named without parameters gets pbrt-v4's, not the renderer's.
    let s = parse_as(
        "PixelFilter \"gaussian\" \"float xradius\" [2]\nSampler \"pmj02bn\"\nWorldBegin\n",
        Some(PbrtVersion::V4),
    )
    .scene;
    assert_eq!(
        param(&s.filter, "xradius"),
        Some(ParamData::Float(vec![2.0]))
    );
    assert_eq!(
        param(&s.filter, "yradius"),
        Some(ParamData::Float(vec![1.5]))
    );
    assert_eq!(
        param(&s.sampler, "pixelsamples"),
        Some(ParamData::Int(vec![16]))
    );
    // ... and a pbrt-v3 file keeps the renderer's defaults.
    let s = parse_as(
        "PixelFilter \"gaussian\"\nWorldBegin\n",
        Some(PbrtVersion::V3),
    )
    .scene;
    assert!(!s.filter.params.contains("sigma"));
}

#[test]
fn pbrt_v4_path_tracers_get_pbrt_v4_mis_and_roulette() {
    let v4 = |s: &str| Some(ParamData::Str(vec![s.into()]));
    for integrator in ["", "Integrator \"path\"\n", "Integrator \"volpath\"\n"] {
        let s = parse_as(&format!("{integrator}WorldBegin\n"), Some(PbrtVersion::V4)).scene;
        assert_eq!(param(&s.integrator, "mis"), v4("pbrt-v4"), "{integrator}");
        assert_eq!(
            param(&s.integrator, "roulette"),
            v4("pbrt-v4"),
            "{integrator}"
        );
    }
    // The file's own choice stands.
    let s = parse_as(
        "Integrator \"path\" \"string mis\" \"pbrt-v3\"\nWorldBegin\n",
        Some(PbrtVersion::V4),
    )
    .scene;
    assert_eq!(param(&s.integrator, "mis"), v4("pbrt-v3"));
    assert_eq!(param(&s.integrator, "roulette"), v4("pbrt-v4"));
    // pbrt-v3 files, and other integrators, are left alone.
    let s = parse_as("Integrator \"path\"\nWorldBegin\n", Some(PbrtVersion::V3)).scene;
    assert!(!s.integrator.params.contains("mis"));
    let s = parse_as("Integrator \"bdpt\"\nWorldBegin\n", Some(PbrtVersion::V4)).scene;
    assert!(!s.integrator.params.contains("mis"));
}

#[test]
fn pbrt_v4_light_units_attributes_and_media() {
    let p = parse_as(
        "MakeNamedMedium \"smoke\" \"string type\" \"homogeneous\" \"rgb sigma_a\" [1 2 3]
           \"blackbody Le\" [ 6500 ]
         MediumInterface \"\" \"smoke\"
         Camera \"perspective\"
         WorldBegin
         LightSource \"point\" \"blackbody I\" [ 2700 ] \"float scale\" [ 3 ]
         LightSource \"spot\" \"rgb I\" [ 1 2 3 ]
         LightSource \"distant\" \"spectrum L\" \"stdillum-D65\"
         AttributeBegin
           Attribute \"shape\" \"float radius\" [ 2 ]
           MediumInterface \"smoke\" \"\"
           Shape \"sphere\"
           Shape \"sphere\" \"float radius\" [ 5 ]
         AttributeEnd
         Shape \"sphere\"",
        Some(PbrtVersion::V4),
    );
    let s = &p.scene;
    assert!(p.warnings.is_empty(), "{:?}", p.warnings);
    // Blackbody: the RGB of a luminance-1 spectrum; scale kept apart.
    let Some(ParamData::Rgb(bb)) = param(&s.lights[0].desc, "I") else {
        panic!("blackbody I was not converted");
    };
    let y = 0.212671 * bb[0][0] + 0.715160 * bb[0][1] + 0.072169 * bb[0][2];
    assert!((y - 1.0).abs() < 0.01 && bb[0][0] > bb[0][2], "{bb:?}");
    assert_eq!(
        param(&s.lights[0].desc, "scale"),
        Some(ParamData::Float(vec![3.0]))
    );
    // rgb stays; spots get pbrt-v4's smoothstep falloff.
    assert_eq!(
        param(&s.lights[1].desc, "I"),
        Some(ParamData::Rgb(vec![[1.0, 2.0, 3.0]]))
    );
    assert_eq!(
        param(&s.lights[1].desc, "falloff"),
        Some(ParamData::Str(vec!["smoothstep".into()]))
    );
    // D65 normalised to luminance 1 is white.
    let Some(ParamData::Rgb(w)) = param(&s.lights[2].desc, "L") else {
        panic!("spectrum L was not converted");
    };
    for c in w[0] {
        assert!((c - 1.0).abs() < 0.01, "{w:?}");
    }
    // Attribute "shape" defaults apply inside its block only; the file's own value wins.
    let radii: Vec<Option<ParamData>> = s
        .shapes
        .iter()
        .map(|sh| param(&sh.desc, "radius"))
        .collect();
    assert_eq!(
        radii,
        [
            Some(ParamData::Float(vec![2.0])),
            Some(ParamData::Float(vec![5.0])),
            None
        ]
    );
    assert_eq!(s.media.len(), 1);
    // A medium's blackbody Le gets the same units as a light's.
    assert!(matches!(
        param(&s.media[0].desc, "Le"),
        Some(ParamData::Rgb(_))
    ));
    assert_eq!(s.camera_medium.as_deref(), Some("smoke"));
    let mi = s.shapes[0].medium_interface.as_ref().unwrap();
    assert_eq!(
        (mi.inside.as_deref(), mi.outside.as_deref()),
        (Some("smoke"), None)
    );
    // Outside the attribute block the camera's interface ("" "smoke") is back.
    let mi = s.shapes[2].medium_interface.as_ref().unwrap();
    assert_eq!(
        (mi.inside.as_deref(), mi.outside.as_deref()),
        (None, Some("smoke"))
    );
}

#[test]
fn imagemaps_without_a_filter_get_ewa_as_in_pbrt_v1_to_v3() {
    let text = "WorldBegin
         Texture \"a\" \"color\" \"imagemap\" \"string filename\" \"a.exr\"
         Texture \"b\" \"color\" \"imagemap\" \"string filename\" \"a.exr\" \"bool trilinear\" [\"true\"]
         Texture \"c\" \"color\" \"imagemap\" \"string filename\" \"a.exr\" \"string filter\" \"bilinear\"
         Texture \"d\" \"float\" \"checkerboard\"
         WorldEnd";
    for v in [PbrtVersion::V1, PbrtVersion::V2, PbrtVersion::V3] {
        let p = parse_as(text, Some(v));
        let filter = |i: usize| {
            p.scene.textures[i]
                .desc
                .params
                .find("filter")
                .map(|q| q.data.clone())
        };
        assert_eq!(filter(0), Some(ParamData::Str(vec!["ewa".into()])), "{v:?}");
        assert_eq!(filter(1), None, "{v:?}: trilinear says it");
        assert_eq!(filter(2), Some(ParamData::Str(vec!["bilinear".into()])));
        assert_eq!(filter(3), None, "only imagemaps");
    }
    // pbrt-v4's own default is bilinear.
    let p = parse_as(text, Some(PbrtVersion::V4));
    assert_eq!(
        p.scene.textures[0]
            .desc
            .params
            .find("filter")
            .map(|q| q.data.clone()),
        Some(ParamData::Str(vec!["bilinear".into()]))
    );
}
