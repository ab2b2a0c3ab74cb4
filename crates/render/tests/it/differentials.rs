//! Ray differentials carried through specular bounces filter textures seen
//! in mirrors.

use glam::Vec3;
use nyquist_render::builder::{SceneBuilder, float, int, params, rgb, string};
use nyquist_render::nyquist_scene::Transform;
use nyquist_render::nyquist_scene::params::ParamData;
use nyquist_render::{RenderOptions, Scene, render};

/// A camera looking at a flat mirror that shows a finely checkered wall
/// behind the camera (each pixel covers many checks).
fn scene(aamode: &str, mirror: bool) -> Scene {
    let mut b = SceneBuilder::new();
    b.film(16, 16)
        .look_at(Vec3::ZERO, Vec3::Z, Vec3::Y)
        .perspective(20.0);
    b.sampler("random", params(&[("pixelsamples", int(1))]));
    b.integrator("whitted", params(&[("maxdepth", int(3))]));
    if aamode == "constant" {
        b.texture(
            "fine",
            "spectrum",
            "constant",
            params(&[("value", rgb(0.5, 0.5, 0.5))]),
            Transform::IDENTITY,
        );
    } else {
        b.texture(
            "fine",
            "spectrum",
            "checkerboard",
            params(&[
                ("uscale", float(200.0)),
                ("vscale", float(200.0)),
                ("aamode", string(aamode)),
            ]),
            Transform::IDENTITY,
        );
    }
    let wall = b.material(
        "matte",
        params(&[("Kd", ParamData::Texture("fine".into()))]),
    );
    let (z, facing) = if mirror {
        (-20.0, [0, 3, 2, 0, 2, 1])
    } else {
        (30.0, [0, 1, 2, 0, 2, 3])
    };
    b.shape(
        "trianglemesh",
        params(&[
            (
                "P",
                ParamData::Point3(vec![
                    [-20.0, -20.0, z],
                    [20.0, -20.0, z],
                    [20.0, 20.0, z],
                    [-20.0, 20.0, z],
                ]),
            ),
            (
                "uv",
                ParamData::Float(vec![0.0, 0.0, 1.0, 0.0, 1.0, 1.0, 0.0, 1.0]),
            ),
            ("indices", ParamData::Int(facing.to_vec())),
        ]),
        Transform::IDENTITY,
        wall,
    );
    if mirror {
        let m = b.material("mirror", params(&[("Kr", rgb(1.0, 1.0, 1.0))]));
        b.shape(
            "trianglemesh",
            params(&[
                (
                    "P",
                    ParamData::Point3(vec![
                        [-2.0, -2.0, 5.0],
                        [2.0, -2.0, 5.0],
                        [2.0, 2.0, 5.0],
                        [-2.0, 2.0, 5.0],
                    ]),
                ),
                ("indices", ParamData::Int(vec![0, 1, 2, 0, 2, 3])),
            ]),
            Transform::IDENTITY,
            m,
        );
    }
    b.light(
        "point",
        params(&[
            (
                "from",
                ParamData::Point3(vec![[0.0, 0.0, if mirror { -10.0 } else { 15.0 }]]),
            ),
            ("I", rgb(100.0, 100.0, 100.0)),
        ]),
        Transform::IDENTITY,
    );
    Scene::build(&b.build()).unwrap()
}

/// Mean |textured / untextured - 1| over the pixels: 0 when every pixel
/// shows the checks' average (1/2, like the constant 0.5 wall).
fn deviation(aamode: &str, mirror: bool) -> f64 {
    let o = RenderOptions::default();
    let t = render(&scene(aamode, mirror), &o).unwrap().image;
    let c = render(&scene("constant", mirror), &o).unwrap().image;
    let mut sum = 0.0;
    for (a, b) in t.pixels.iter().zip(&c.pixels) {
        assert!(b[1] > 0.0);
        sum += (a[1] as f64 / b[1] as f64 - 1.0).abs();
    }
    sum / t.pixels.len() as f64
}

#[test]
fn closed_form_checks_stay_filtered_in_a_mirror() {
    // Seen directly and through the mirror, the closed form gives the
    // average; point sampling gives the noise of single checks (0 or 1).
    let direct = deviation("closedform", false);
    let mirrored = deviation("closedform", true);
    let aliased = deviation("none", true);
    assert!(direct < 0.02, "direct view: deviation {direct}");
    assert!(mirrored < 0.02, "mirror view: deviation {mirrored}");
    assert!(
        aliased > 0.5,
        "point-sampled mirror view: deviation {aliased}"
    );
}
