//! The path tracer's light choice (`lightsamplestrategy`) on a plane lit by
//! two point lights a thousand times apart in power: every strategy
//! converges to the same image (direct lighting of every light), and
//! choosing by power or by spatial estimate is far less noisy than
//! choosing uniformly.

use glam::Vec3;
use nyquist_render::builder::{SceneBuilder, int, params, rgb, string};
use nyquist_render::nyquist_scene::Transform;
use nyquist_render::nyquist_scene::params::ParamData;
use nyquist_render::{Image, RenderOptions, Scene, render};

fn scene(integrator: &str, p: &[(&str, ParamData)]) -> Scene {
    let mut b = SceneBuilder::new();
    b.film(48, 48)
        .look_at(Vec3::new(0.0, -3.0, 8.0), Vec3::ZERO, Vec3::Z)
        .perspective(50.0);
    b.sampler("random", params(&[("pixelsamples", int(16))]));
    b.integrator(integrator, params(p));
    let m = b.material("matte", params(&[("Kd", rgb(0.5, 0.5, 0.5))]));
    b.shape(
        "trianglemesh",
        params(&[
            (
                "P",
                ParamData::Point3(vec![
                    [-5.0, -5.0, 0.0],
                    [5.0, -5.0, 0.0],
                    [5.0, 5.0, 0.0],
                    [-5.0, 5.0, 0.0],
                ]),
            ),
            ("indices", ParamData::Int(vec![0, 1, 2, 0, 2, 3])),
        ]),
        Transform::IDENTITY,
        m,
    );
    for (from, i) in [([-1.0, 0.0, 2.0], 1000.0), ([1.5, 0.5, 2.0], 1.0)] {
        b.light(
            "point",
            params(&[("I", rgb(i, i, i)), ("from", ParamData::Point3(vec![from]))]),
            Transform::IDENTITY,
        );
    }
    Scene::build(&b.build()).unwrap()
}

fn image(s: &Scene, spp: u32) -> Image {
    render(
        s,
        &RenderOptions {
            spp: Some(spp),
            ..Default::default()
        },
    )
    .unwrap()
    .image
}

/// Mean ratio and relative RMS error against `reference`.
fn error(img: &Image, reference: &Image) -> (f64, f64) {
    let (mut a, mut b, mut e2) = (0.0f64, 0.0f64, 0.0f64);
    for (p, q) in img.pixels.iter().zip(&reference.pixels) {
        a += p[1] as f64;
        b += q[1] as f64;
        e2 += (p[1] as f64 - q[1] as f64).powi(2);
    }
    let n = img.pixels.len() as f64;
    (a / b, (e2 / n).sqrt() / (b / n))
}

#[test]
fn power_and_spatial_light_choice_agree_with_uniform_and_are_less_noisy() {
    // Reference: every light at every hit (point lights: no light noise).
    let reference = image(&scene("directlighting", &[("maxdepth", int(1))]), 64);
    let mut errors = Vec::new();
    for strategy in ["uniform", "power", "spatial"] {
        let s = scene(
            "path",
            &[
                ("maxdepth", int(1)),
                ("lightsamplestrategy", string(strategy)),
            ],
        );
        let (ratio, rel_rms) = error(&image(&s, 16), &reference);
        eprintln!("{strategy}: mean ratio {ratio:.4}, relative RMS error {rel_rms:.4}");
        assert!((ratio - 1.0).abs() < 0.02, "{strategy}: mean ratio {ratio}");
        errors.push(rel_rms);
    }
    assert!(
        errors[1] < 0.25 * errors[0],
        "power {} vs uniform {}",
        errors[1],
        errors[0]
    );
    assert!(
        errors[2] < 0.25 * errors[0],
        "spatial {} vs uniform {}",
        errors[2],
        errors[0]
    );
}

#[test]
fn path_defaults_to_spatial_up_to_64_lights_and_rejects_unknown_strategies() {
    let e = nyquist_render::create_integrator(
        &nyquist_render::nyquist_scene::scene_desc::NamedDesc::new("path")
            .with_params(params(&[("lightsamplestrategy", string("nearest"))])),
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("unknown light sample strategy \"nearest\""),
        "{e}"
    );
    let info = nyquist_render::integrator_infos()
        .iter()
        .find(|i| i.name == "path")
        .unwrap();
    let p = info
        .params
        .iter()
        .find(|p| p.name == "lightsamplestrategy")
        .unwrap();
    assert_eq!(
        p.default,
        nyquist_render::nyquist_scene::info::ParamDefault::Derived(
            "spatial up to 64 lights, power above"
        )
    );
    use nyquist_render::lights::LightStrategyKind;
    assert_eq!(LightStrategyKind::automatic(1), LightStrategyKind::Spatial);
    assert_eq!(LightStrategyKind::automatic(64), LightStrategyKind::Spatial);
    assert_eq!(LightStrategyKind::automatic(65), LightStrategyKind::Power);
}

#[test]
fn spatial_choice_is_the_same_for_any_thread_count() {
    // Voxel distributions are built lazily by whichever thread gets there
    // first; they depend on the voxel only.
    let s = scene(
        "path",
        &[
            ("maxdepth", int(2)),
            ("lightsamplestrategy", string("spatial")),
        ],
    );
    let with = |threads: usize| {
        render(
            &s,
            &RenderOptions {
                spp: Some(4),
                threads: Some(threads),
                ..Default::default()
            },
        )
        .unwrap()
        .image
    };
    let one = with(1);
    assert!(one.pixels == with(2).pixels && one.pixels == with(4).pixels);
}
