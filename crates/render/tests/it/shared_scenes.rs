//! Every shared scene builds and renders (small, few samples) with the
//! warnings the scenes' quirks call for.

use crate::common;

use nyquist_render::nyquist_scene::scene_desc::NamedDesc;
use nyquist_render::{RenderOptions, Scene, render};

fn render_small(rel: &str) -> (Scene, nyquist_render::RenderResult) {
    let path = common::shared_file(&format!("scenes/{rel}"));
    let parsed = nyquist_pbrt::parse_file(&path, &Default::default()).unwrap();
    let scene = Scene::build(&parsed.scene).unwrap_or_else(|e| panic!("{rel}: {e}"));
    let res = scene.film.resolution;
    let r = render(
        &scene,
        &RenderOptions {
            sampler: Some(NamedDesc::new("random")),
            spp: Some(1),
            resolution: Some([(res[0] / 8).max(8), (res[1] / 8).max(8)]),
            ..Default::default()
        },
    )
    .unwrap_or_else(|e| panic!("{rel}: {e}"));
    assert_eq!(r.stats.discarded, 0, "{rel}");
    assert!(common::mean(&r.image) > 1e-3, "{rel}: black image");
    (scene, r)
}

#[test]
fn buddha_v1_bluepaint_renders_without_a_warning() {
    let (scene, r) = render_small("buddha/pbrt-v1/buddha.pbrt");
    assert!(scene.warnings.is_empty(), "{:?}", scene.warnings);
    assert_eq!(r.integrator, "directlighting");
}

#[test]
fn buddha_v1_cylinder_area_light() {
    let (scene, _) = render_small("buddha/pbrt-v1/arealight-sampling.pbrt");
    assert_eq!(scene.lights.len(), 1);
    assert_eq!(scene.lights[0].n_samples(), 16);
}

#[test]
fn buddha_v3_metal_under_a_constant_sky() {
    let (scene, r) = render_small("buddha/pbrt-v3/buddha.pbrt");
    assert!(
        scene.warnings.iter().any(|w| w.contains("not found")),
        "{:?}",
        scene.warnings
    );
    assert_eq!(scene.infinite_lights.len(), 1);
    assert_eq!(r.integrator, "path");
}

#[test]
fn remaining_scenes_render() {
    for s in [
        "checkerboard/pbrt-v1/simple.pbrt",
        "killeroo/pbrt-v3/killeroo-simple.pbrt",
        "spheres/pbrt-v2/spheres-differentials-texfilt.pbrt",
        "spheres/pbrt-v3/spheres-differentials-texfilt.pbrt",
    ] {
        render_small(s);
    }
}
