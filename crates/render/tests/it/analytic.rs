//! Renders with closed-form answers: white furnaces and the irradiance of
//! a disk light.

use crate::common;

use glam::Vec3;
use nyquist_render::builder::{SceneBuilder, float, int, params, rgb, string};
use nyquist_render::nyquist_scene::Transform;
use nyquist_render::nyquist_scene::params::ParamData;
use nyquist_render::{RenderOptions, Scene, render};

/// A closed sphere of radius 1 whose inside emits `le` and reflects with
/// albedo `a`, seen from its centre.
fn furnace(integrator: &str, a: f64, le: f64) -> SceneBuilder {
    let mut b = SceneBuilder::new();
    b.film(8, 8)
        .look_at(Vec3::ZERO, Vec3::Z, Vec3::Y)
        .perspective(90.0);
    b.sampler("random", params(&[("pixelsamples", int(64))]));
    b.integrator(integrator, params(&[("maxdepth", int(100))]));
    let m = b.material("matte", params(&[("Kd", rgb(a, a, a))]));
    b.shape_full(
        "sphere",
        params(&[]),
        Transform::IDENTITY,
        m,
        Some(params(&[
            ("L", rgb(le, le, le)),
            ("twosided", ParamData::Bool(vec![true])),
        ])),
        false,
    );
    b
}

#[test]
fn white_furnace_path_tracer_returns_emission_over_one_minus_albedo() {
    // Every point sees Le + a L everywhere: L = Le / (1 - a) = 2.
    let scene = Scene::build(&furnace("path", 0.5, 1.0).build()).unwrap();
    let r = render(&scene, &RenderOptions::default()).unwrap();
    let m = common::mean(&r.image);
    assert!((m - 2.0).abs() < 0.02 * 2.0, "furnace mean {m}, expected 2");
    // No pixel far off either (64 spp, Russian roulette noise).
    for p in &r.image.pixels {
        assert!((p[0] - 2.0).abs() < 0.3, "{p:?}");
    }
    assert_eq!(r.stats.discarded, 0);
}

#[test]
fn white_furnace_path_tracer_with_pbrt_v4_rules_returns_emission_over_one_minus_albedo() {
    // Every hit is on the light: each vertex's light sample and the
    // continuation ray's emission share it by MIS, weights summing to 1.
    let mut b = furnace("path", 0.5, 1.0);
    b.integrator(
        "path",
        params(&[
            ("maxdepth", int(100)),
            ("mis", string("pbrt-v4")),
            ("roulette", string("pbrt-v4")),
        ]),
    );
    let scene = Scene::build(&b.build()).unwrap();
    let r = render(&scene, &RenderOptions::default()).unwrap();
    let m = common::mean(&r.image);
    assert!((m - 2.0).abs() < 0.02 * 2.0, "furnace mean {m}, expected 2");
}

/// A diffuse sphere of albedo `a` filling the view under a uniform infinite
/// light of radiance 1: a convex surface sees the whole sky, so it reflects
/// exactly `a` in every pixel. Tolerance: four standard errors of the image
/// mean, estimated from the spread of the pixels (which all have mean `a`).
#[test]
fn sphere_under_a_uniform_sky_reflects_its_albedo_with_either_mis() {
    let a = 0.6;
    for mis in ["pbrt-v3", "pbrt-v4"] {
        let mut b = SceneBuilder::new();
        b.film(16, 16)
            .look_at(Vec3::new(0.0, 0.0, -1.5), Vec3::ZERO, Vec3::Y)
            .perspective(20.0);
        b.sampler("random", params(&[("pixelsamples", int(64))]));
        b.integrator(
            "path",
            params(&[("maxdepth", int(5)), ("mis", string(mis))]),
        );
        b.light(
            "infinite",
            params(&[("L", rgb(1.0, 1.0, 1.0))]),
            Transform::IDENTITY,
        );
        let m = b.material("matte", params(&[("Kd", rgb(a, a, a))]));
        b.shape("sphere", params(&[]), Transform::IDENTITY, m);
        let scene = Scene::build(&b.build()).unwrap();
        let r = render(&scene, &RenderOptions::default()).unwrap();
        let values: Vec<f64> = r.image.pixels.iter().map(|p| p[1] as f64).collect();
        let n = values.len() as f64;
        let mean = values.iter().sum::<f64>() / n;
        let var = values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0);
        let se = (var / n).sqrt();
        assert!(se < 0.01, "{mis}: standard error {se}");
        assert!(
            (mean - a).abs() < 4.0 * se,
            "{mis}: mean {mean} ± {se}, expected {a}"
        );
    }
}

#[test]
fn white_furnace_direct_lighting_returns_one_bounce() {
    // Emission plus one bounce of the enclosing emitter: Le (1 + a) = 1.5, for
    // light sampling and BSDF sampling combined by MIS.
    for strategy in ["all", "one"] {
        let mut b = furnace("directlighting", 0.5, 1.0);
        b.integrator("directlighting", params(&[("strategy", string(strategy))]));
        let scene = Scene::build(&b.build()).unwrap();
        let r = render(
            &scene,
            &RenderOptions {
                spp: Some(16),
                ..Default::default()
            },
        )
        .unwrap();
        let m = common::mean(&r.image);
        assert!(
            (m - 1.5).abs() < 0.01 * 1.5,
            "{strategy}: mean {m}, expected 1.5"
        );
    }
}

/// An enclosing cube of 12 emitting triangles (each its own area light).
#[test]
fn white_furnace_of_emitting_triangles() {
    let mut b = SceneBuilder::new();
    b.film(8, 8)
        .look_at(
            Vec3::new(0.1, -0.2, 0.05),
            Vec3::new(0.3, 0.4, 1.0),
            Vec3::Y,
        )
        .perspective(90.0);
    b.sampler("random", params(&[("pixelsamples", int(32))]));
    b.integrator("directlighting", params(&[]));
    let m = b.material("matte", params(&[("Kd", rgb(0.5, 0.5, 0.5))]));
    let p: Vec<[f64; 3]> = (0..8)
        .map(|i| {
            [
                if i & 1 == 0 { -1.0 } else { 1.0 },
                if i & 2 == 0 { -1.0 } else { 1.0 },
                if i & 4 == 0 { -1.0 } else { 1.0 },
            ]
        })
        .collect();
    let idx: Vec<i64> = vec![
        0, 1, 3, 0, 3, 2, 4, 6, 7, 4, 7, 5, 0, 4, 5, 0, 5, 1, 2, 3, 7, 2, 7, 6, 0, 2, 6, 0, 6, 4,
        1, 5, 7, 1, 7, 3,
    ];
    b.shape_full(
        "trianglemesh",
        params(&[
            ("P", ParamData::Point3(p)),
            ("indices", ParamData::Int(idx)),
        ]),
        Transform::IDENTITY,
        m,
        Some(params(&[
            ("L", rgb(1.0, 1.0, 1.0)),
            ("twosided", ParamData::Bool(vec![true])),
            ("nsamples", int(2)),
        ])),
        false,
    );
    let scene = Scene::build(&b.build()).unwrap();
    assert_eq!(scene.lights.len(), 12);
    let r = render(&scene, &RenderOptions::default()).unwrap();
    // 12 lights x 2 samples x 2 arrays requested at depth 0 (and further depths).
    assert_eq!(r.array_dimensions[0], 5..7);
    assert_eq!(r.array_dimensions[1], 7..9);
    assert_eq!(r.array_dimensions[2], 9..11);
    let m = common::mean(&r.image);
    assert!((m - 1.5).abs() < 0.015 * 1.5, "mean {m}, expected 1.5");
}

/// Irradiance at lateral distance `d` on a plane from a parallel disk of
/// radius `r` at height `h` with radiance `l` (view-factor closed form).
fn disk_irradiance(l: f64, r: f64, h: f64, d: f64) -> f64 {
    let a = h * h + d * d;
    std::f64::consts::PI * l / 2.0
        * (1.0 - (a - r * r) / ((a + r * r).powi(2) - 4.0 * r * r * d * d).sqrt())
}

#[test]
fn disk_light_irradiance_on_a_plane_matches_the_closed_form() {
    disk_irradiance_test("directlighting", &[], 1024);
}

#[test]
fn path_tracer_reproduces_the_disk_irradiance() {
    // Nothing else reflects (the disk is black): the path tracer's next-event
    // estimation with MIS must give the same closed form (one light sample
    // per camera sample, hence 4x the samples).
    disk_irradiance_test("path", &[], 4096);
}

#[test]
fn path_tracer_with_pbrt_v4_mis_reproduces_the_disk_irradiance() {
    // The continuation ray is the BSDF side of MIS: emission it finds is
    // weighted against the light sample's density.
    for roulette in ["pbrt-v3", "pbrt-v4"] {
        disk_irradiance_test(
            "path",
            &[("mis", string("pbrt-v4")), ("roulette", string(roulette))],
            4096,
        );
    }
}

fn disk_irradiance_test(integrator: &str, extra: &[(&str, ParamData)], spp: i64) {
    let (h, radius) = (2.0f64, 1.0f64);
    let half = 3.0f64;
    let n = 24u32;
    let mut b = SceneBuilder::new();
    b.film(n, n)
        .look_at(Vec3::new(0.0, 1.0, 0.0), Vec3::ZERO, Vec3::Z);
    b.camera(
        "orthographic",
        params(&[(
            "screenwindow",
            ParamData::Float(vec![-half, half, -half, half]),
        )]),
    );
    b.sampler("random", params(&[("pixelsamples", int(spp))]));
    b.integrator(integrator, params(extra));
    let white = b.material("matte", params(&[("Kd", rgb(1.0, 1.0, 1.0))]));
    b.shape(
        "trianglemesh",
        params(&[
            (
                "P",
                ParamData::Point3(vec![
                    [-50.0, 0.0, -50.0],
                    [50.0, 0.0, -50.0],
                    [50.0, 0.0, 50.0],
                    [-50.0, 0.0, 50.0],
                ]),
            ),
            ("indices", ParamData::Int(vec![0, 1, 2, 2, 3, 0])),
        ]),
        Transform::IDENTITY,
        white,
    );
    // Disk normal +z rotated to -y, at height h.
    let to_world = Transform::translate(Vec3::new(0.0, h as f32, 0.0))
        .then_after(&Transform::rotate(90.0, Vec3::X).unwrap());
    let black = b.material("matte", params(&[("Kd", rgb(0.0, 0.0, 0.0))]));
    b.shape_full(
        "disk",
        params(&[("radius", float(radius))]),
        to_world,
        black,
        Some(params(&[("L", rgb(1.0, 1.0, 1.0)), ("nsamples", int(4))])),
        false,
    );
    let scene = Scene::build(&b.build()).unwrap();
    let r = render(&scene, &RenderOptions::default()).unwrap();
    let mut max_rel = 0.0f64;
    let (mut sum, mut sum_exact) = (0.0, 0.0);
    for j in 0..n as usize {
        for i in 0..n as usize {
            let x = -half + (i as f64 + 0.5) / n as f64 * 2.0 * half;
            let y = half - (j as f64 + 0.5) / n as f64 * 2.0 * half;
            // Average the closed form over the pixel (box filter) by a 4x4 grid.
            let mut e = 0.0;
            for a in 0..4 {
                for c in 0..4 {
                    let dx = x + (a as f64 - 1.5) / 4.0 * 2.0 * half / n as f64;
                    let dy = y + (c as f64 - 1.5) / 4.0 * 2.0 * half / n as f64;
                    e += disk_irradiance(1.0, radius, h, (dx * dx + dy * dy).sqrt());
                }
            }
            let expected = e / 16.0 / std::f64::consts::PI;
            let got = r.image.get(i, j)[1] as f64;
            max_rel = max_rel.max((got - expected).abs() / expected);
            sum += got;
            sum_exact += expected;
        }
    }
    // Centre value: R²/(h² + R²) = 0.2 for a white plane.
    assert!((disk_irradiance(1.0, 1.0, 2.0, 0.0) / std::f64::consts::PI - 0.2).abs() < 1e-12);
    // 1024 spp x 4 light samples: the per-pixel noise is about 1%.
    assert!(
        max_rel < 0.04,
        "{integrator}: largest per-pixel relative error {max_rel}"
    );
    assert!(
        (sum / sum_exact - 1.0).abs() < 0.005,
        "image mean ratio {}",
        sum / sum_exact
    );
}

#[test]
fn pbrt_v1_sample_layout_requests_a_component_array_per_light() {
    let mut b = furnace("directlighting", 0.5, 1.0);
    b.integrator(
        "directlighting",
        params(&[("samplelayout", string("pbrt-v1")), ("maxdepth", int(5))]),
    );
    let scene = Scene::build(&b.build()).unwrap();
    let r = render(
        &scene,
        &RenderOptions {
            spp: Some(16),
            ..Default::default()
        },
    )
    .unwrap();
    // One light (nsamples 1): light 2D at 5-6, BSDF 2D at 7-8, component 1D at 9; requested once.
    assert_eq!(r.array_dimensions, vec![5..7, 7..9, 9..10]);
    let m = common::mean(&r.image);
    assert!((m - 1.5).abs() < 0.01 * 1.5, "mean {m}, expected 1.5");
}
