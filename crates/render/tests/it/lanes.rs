//! The lane path tracer gives the scalar path tracer's image bit for bit:
//! each scene is rendered with the lanes (the default) and with
//! `RenderOptions::lanes` off, and the pixels' bits and the ray counts are
//! compared. The scenes cover both ways of sampling a light (mesh triangles
//! by the lanes, a sphere by its own `sample_li`), one- and two-sided
//! emitters, black matte (no lobe), the light strategies and sample counts
//! that leave a pixel's last lanes idle. Where the CPU has AVX2, the lanes
//! run as AVX2 code and the scalar reference as baseline code, so the
//! comparison also checks that the instruction set does not change a bit.

use std::path::PathBuf;

use nyquist_render::nyquist_scene::scene_desc::NamedDesc;
use nyquist_render::{RenderOptions, Scene, render};

fn same_image(scene: &Scene, what: &str, spp: u32, threads: usize) {
    same_image_with(scene, what, None, spp, threads);
}

/// The lane and scalar renders of `scene` (with `sampler` instead of the
/// scene's, if given) compared bit for bit.
fn same_image_with(
    scene: &Scene,
    what: &str,
    sampler: Option<NamedDesc>,
    spp: u32,
    threads: usize,
) {
    let opts = RenderOptions {
        sampler,
        resolution: Some([24, 20]),
        spp: Some(spp),
        threads: Some(threads),
        ..Default::default()
    };
    let lanes = render(scene, &opts).unwrap();
    let scalar = render(
        scene,
        &RenderOptions {
            lanes: false,
            avx2: false,
            ..opts.clone()
        },
    )
    .unwrap();
    assert!(lanes.stats.lanes && !scalar.stats.lanes, "{what}");
    assert_eq!(
        (lanes.stats.avx2, scalar.stats.avx2),
        (nyquist_render::tile_loop::avx2_available(), false),
        "{what}"
    );
    assert_eq!(lanes.stats.rays, scalar.stats.rays, "{what}");
    assert_eq!(lanes.stats.samples, scalar.stats.samples, "{what}");
    assert!(
        lanes.image.pixels.iter().any(|p| p[0] > 0.0),
        "{what}: black"
    );
    for (i, (a, b)) in lanes
        .image
        .pixels
        .iter()
        .zip(&scalar.image.pixels)
        .enumerate()
    {
        assert_eq!(
            a.map(f32::to_bits),
            b.map(f32::to_bits),
            "{what}: pixel {i}"
        );
    }
}

/// True if the render loop renders `scene` in lanes (an 8×8 render at 1 spp).
fn takes_the_lanes(scene: &Scene) -> bool {
    let opts = RenderOptions {
        resolution: Some([8, 8]),
        spp: Some(1),
        ..Default::default()
    };
    render(scene, &opts).unwrap().stats.lanes
}

#[test]
fn shipped_scenes_match_the_scalar_path_tracer() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenes");
    for name in ["simple-open", "mesh-open", "closed-box"] {
        let parsed =
            nyquist_pbrt::parse_file(dir.join(format!("{name}.pbrt")), &Default::default())
                .unwrap();
        let scene = Scene::build(&parsed.scene).unwrap();
        for (spp, threads) in [(8, 2), (7, 1)] {
            same_image(&scene, &format!("{name} spp {spp}"), spp, threads);
        }
    }
}

/// Every sampler of the registry takes the lanes and draws each sample's
/// values as the scalar loop: sequence samplers (Halton, Sobol, Hammersley,
/// blue-noise Sobol) and the random sampler on a copy per lane
/// (each starts the pixel and its own sample index); samplers that build
/// tables per pixel (`Sampler::builds_pixel_tables`) on one sampler shared
/// by the lanes, which switch between their samples by cursor
/// (`Sampler::sample_cursor`, `resume_sample`).
#[test]
fn every_sampler_matches_the_scalar_path_tracer() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenes");
    let parsed = nyquist_pbrt::parse_file(dir.join("mesh-open.pbrt"), &Default::default()).unwrap();
    let scene = Scene::build(&parsed.scene).unwrap();
    let infos = nyquist_sampling::sampler_infos();
    assert!(infos.len() >= 14, "{} samplers", infos.len());
    let mut shared = Vec::new();
    for info in infos {
        let sampler = Some(NamedDesc::new(info.name));
        let params = nyquist_sampling::SamplerParams::new();
        let ctx = nyquist_sampling::SamplerContext::default();
        if nyquist_sampling::create_sampler(info.name, &params, ctx)
            .unwrap()
            .builds_pixel_tables()
        {
            shared.push(info.name);
        }
        for spp in [4, 6] {
            let what = format!("{} spp {spp}", info.name);
            same_image_with(&scene, &what, sampler.clone(), spp, 2);
        }
    }
    shared.sort_unstable();
    assert_eq!(
        shared,
        [
            "bestcandidate",
            "lowdiscrepancy",
            "maxmindist",
            "paddedsobol",
            "pmj02",
            "pmj02bn",
            "stratified",
            "uniform",
            "zsobol"
        ]
    );
}

#[test]
fn sphere_and_two_sided_lights_match_the_scalar_path_tracer() {
    for strategy in ["uniform", "power", "spatial"] {
        let text = format!(
            r#"
LookAt 0 2 6  0 1 0  0 1 0
Camera "perspective" "float fov" [40]
Sampler "random" "integer pixelsamples" [4]
Integrator "path" "integer maxdepth" [6] "string mis" ["pbrt-v4"]
    "string lightsamplestrategy" ["{strategy}"] "string roulette" ["pbrt-v4"]
WorldBegin
AttributeBegin
  AreaLightSource "diffuse" "rgb L" [4 4 4]
  Translate 1.5 3 0
  Shape "sphere" "float radius" [0.4]
AttributeEnd
AttributeBegin
  AreaLightSource "diffuse" "rgb L" [3 2 1] "bool twosided" true
  Material "matte" "rgb Kd" [0 0 0]
  Shape "trianglemesh" "integer indices" [0 1 2]
      "point P" [-2 1 -1  -1 3 -1  -2.5 3 0]
AttributeEnd
Material "matte" "rgb Kd" [0.6 0.5 0.4]
Shape "trianglemesh" "integer indices" [0 1 2 0 2 3]
    "point P" [-5 0 -5  5 0 -5  5 0 5  -5 0 5]
AttributeBegin
  Material "matte" "rgb Kd" [0.2 0.7 0.3]
  Translate 0 1 0
  Shape "sphere" "float radius" [1]
AttributeEnd
WorldEnd
"#
        );
        let parsed =
            nyquist_pbrt::parse_str(&text, "/virtual/lanes.pbrt", &Default::default()).unwrap();
        let scene = Scene::build(&parsed.scene).unwrap();
        for (spp, threads) in [(4, 2), (6, 1), (1, 1)] {
            same_image(&scene, &format!("{strategy} spp {spp}"), spp, threads);
        }
    }
}

/// Scenes that mix constant Lambertian surfaces (shaded in the lanes) with
/// others (plastic, glass, mirror, metal, Oren–Nayar,
/// pbrt-v4's coated and conductor materials: each lane's scalar vertex) and
/// point, spot, distant, infinite and area lights (spheres and
/// triangles), so that paths switch between the two kinds of vertex; a lone
/// glass pane leaves the roulette's η scale other than 1 on the lanes.
#[test]
fn mixed_materials_and_lights_match_the_scalar_path_tracer() {
    let v3 = r#"
LookAt 0 2 6  0 1 0  0 1 0
Camera "perspective" "float fov" [45]
Sampler "halton" "integer pixelsamples" [4]
Integrator "path" "integer maxdepth" [7] "string mis" ["pbrt-v4"]
WorldBegin
LightSource "point" "point from" [2 4 2] "rgb I" [6 6 6]
LightSource "spot" "point from" [-2 4 2] "point to" [0 0 0] "rgb I" [9 7 5]
    "float coneangle" [30]
LightSource "distant" "point from" [1 3 1] "point to" [0 0 0] "rgb L" [0.5 0.5 0.6]
LightSource "infinite" "rgb L" [0.2 0.25 0.3]
AttributeBegin
  AreaLightSource "diffuse" "rgb L" [4 4 4]
  Translate 1.5 3 -1
  Shape "sphere" "float radius" [0.3]
AttributeEnd
Material "matte" "rgb Kd" [0.6 0.5 0.4]
Shape "trianglemesh" "integer indices" [0 1 2 0 2 3]
    "point P" [-5 0 -5  5 0 -5  5 0 5  -5 0 5]
AttributeBegin
  Material "plastic" "rgb Kd" [0.2 0.2 0.6] "rgb Ks" [0.4 0.4 0.4] "float roughness" [0.05]
  Translate -1.6 0.6 0
  Shape "sphere" "float radius" [0.6]
AttributeEnd
AttributeBegin
  Material "glass"
  Translate 0 0.6 0.8
  Shape "sphere" "float radius" [0.6]
AttributeEnd
AttributeBegin
  Material "mirror"
  Translate 1.6 0.6 0
  Shape "sphere" "float radius" [0.6]
AttributeEnd
AttributeBegin
  Material "matte" "float sigma" [25] "rgb Kd" [0.7 0.3 0.3]
  Translate 0 0.5 -1.5
  Shape "sphere" "float radius" [0.5]
AttributeEnd
AttributeBegin
  Material "metal" "float roughness" [0.1]
  Translate 0.8 1.8 -1
  Shape "sphere" "float radius" [0.3]
AttributeEnd
WorldEnd
"#;
    let v4 = r#"
LookAt 0 2 6  0 1 0  0 1 0
Camera "perspective" "float fov" [45]
Sampler "zsobol" "integer pixelsamples" [4]
Integrator "path" "integer maxdepth" [6]
WorldBegin
LightSource "distant" "point3 from" [1 3 1] "point3 to" [0 0 0] "rgb L" [1 1 1]
AttributeBegin
  AreaLightSource "diffuse" "rgb L" [3 3 3] "bool twosided" true
  Shape "trianglemesh" "integer indices" [0 1 2]
      "point3 P" [-2 2.5 -1  -1 3.5 -1  -2.5 3.5 0]
AttributeEnd
Material "diffuse" "rgb reflectance" [0.5 0.5 0.5]
Shape "trianglemesh" "integer indices" [0 1 2 0 2 3]
    "point3 P" [-5 0 -5  5 0 -5  5 0 5  -5 0 5]
AttributeBegin
  Material "coateddiffuse" "rgb reflectance" [0.3 0.5 0.2] "float roughness" [0.1]
  Translate -1.2 0.6 0
  Shape "sphere" "float radius" [0.6]
AttributeEnd
AttributeBegin
  Material "conductor" "float roughness" [0.05]
  Translate 1.2 0.6 0
  Shape "sphere" "float radius" [0.6]
AttributeEnd
AttributeBegin
  Material "dielectric" "float eta" [1.5]
  Translate 0 0.5 1.2
  Shape "sphere" "float radius" [0.5]
AttributeEnd
# A lone glass pane: paths beyond it have crossed one interface, so the
# roulette's η scale is not 1 at the Lambertian vertices behind it.
AttributeBegin
  Material "dielectric" "float eta" [1.5]
  Shape "trianglemesh" "integer indices" [0 1 2 0 2 3]
      "point3 P" [-1.5 0.2 2.5  1.5 0.2 2.5  1.5 1.6 2.5  -1.5 1.6 2.5]
AttributeEnd
WorldEnd
"#;
    for (what, text) in [("pbrt-v3 file, pbrt-v4 mis", v3), ("pbrt-v4 file", v4)] {
        let parsed =
            nyquist_pbrt::parse_str(text, "/virtual/mixed.pbrt", &Default::default()).unwrap();
        let scene = Scene::build(&parsed.scene).unwrap();
        for (spp, threads) in [(4, 2), (5, 1)] {
            same_image(&scene, &format!("{what} spp {spp}"), spp, threads);
        }
    }
}

/// pbrt-v4's default integrator, `volpath`, renders a scene without media
/// with its path tracer, so the lanes take it; with a medium it does not.
#[test]
fn volpath_without_media_takes_the_lanes() {
    let scene_text = |medium: &str| {
        format!(
            r#"
LookAt 0 2 6  0 1 0  0 1 0
Camera "perspective" "float fov" [40]
{medium}
WorldBegin
AttributeBegin
  AreaLightSource "diffuse" "rgb L" [4 4 4]
  Translate 0 3 0
  Shape "sphere" "float radius" [0.4]
AttributeEnd
Material "diffuse" "rgb reflectance" [0.5 0.4 0.3]
Shape "sphere" "float radius" [1]
Material "conductor"
Translate 1.5 0 0
Shape "sphere" "float radius" [0.5]
WorldEnd
"#
        )
    };
    let parse = |text: &str| {
        let parsed = nyquist_pbrt::parse_str(
            text,
            "/virtual/volpath.pbrt",
            &nyquist_pbrt::ParseOptions {
                version: Some(nyquist_pbrt::PbrtVersion::V4),
                ..Default::default()
            },
        )
        .unwrap();
        Scene::build(&parsed.scene).unwrap()
    };
    let scene = parse(&scene_text(""));
    same_image(&scene, "volpath, no media", 5, 2);
    let fog = parse(&scene_text(
        r#"MakeNamedMedium "fog" "string type" "homogeneous" "rgb sigma_a" [0.05 0.05 0.05]
    "rgb sigma_s" [0.1 0.1 0.1]
MediumInterface "" "fog""#,
    ));
    assert!(!takes_the_lanes(&fog), "volpath with a medium");
}

#[test]
fn scenes_outside_the_subset_take_the_scalar_loop() {
    // No constant Lambertian material anywhere (the light's included), or
    // pbrt-v3's MIS.
    for (what, material, mis) in [
        ("plastic", r#""plastic""#, "pbrt-v4"),
        ("oren-nayar", r#""matte" "float sigma" [20]"#, "pbrt-v4"),
        ("pbrt-v3 mis", r#""matte""#, "pbrt-v3"),
    ] {
        let text = format!(
            r#"
LookAt 0 2 6  0 1 0  0 1 0
Camera "perspective" "float fov" [40]
Integrator "path" "string mis" ["{mis}"]
WorldBegin
Material {material}
AttributeBegin
  AreaLightSource "diffuse" "rgb L" [4 4 4]
  Translate 0 3 0
  Shape "sphere" "float radius" [0.4]
AttributeEnd
Shape "sphere" "float radius" [1]
WorldEnd
"#
        );
        let parsed =
            nyquist_pbrt::parse_str(&text, "/virtual/scalar.pbrt", &Default::default()).unwrap();
        let scene = Scene::build(&parsed.scene).unwrap();
        assert!(!takes_the_lanes(&scene), "{what}");
    }
}

/// The shared pbrt-v4 scenes the lanes take (the Cornell boxes with their
/// conductor and dielectric variants, Veach's MIS scene with its coated
/// plates, the killeroos under pbrt-v4's default `volpath`, one with motion
/// blur) give the scalar loop's image bit for bit.
#[test]
fn shared_pbrt_v4_scenes_match_the_scalar_path_tracer() {
    for rel in [
        "scenes/pbrt-v4/cornell-box/cornell-box.pbrt",
        "scenes/pbrt-v4/cornell-box/cornell-box-silver.pbrt",
        "scenes/pbrt-v4/cornell-box/cornell-box-specular.pbrt",
        "scenes/pbrt-v4/cornell-box/smallpt.pbrt",
        "scenes/pbrt-v4/veach-mis/veach-mis.pbrt",
        "scenes/pbrt-v4/veach-mis/veach-mis-colorized.pbrt",
        "scenes/pbrt-v4/killeroos/killeroo-simple.pbrt",
        "scenes/pbrt-v4/killeroos/killeroo-moving.pbrt",
    ] {
        let parsed =
            nyquist_pbrt::parse_file(crate::common::shared_file(rel), &Default::default()).unwrap();
        let scene = Scene::build(&parsed.scene).unwrap();
        same_image(&scene, rel, 5, 2);
    }
}
