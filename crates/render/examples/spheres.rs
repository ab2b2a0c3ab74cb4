//! The reflection/refraction case, built through the Rust API: a mirror
//! sphere and a glass sphere over a finely checkered plane under a distant
//! light (the layout of the shared `spheres/pbrt-v3` scene, with a
//! checkerboard instead of its line texture), `directlighting` to depth 10.
//!
//! `cargo run --release -p nyquist-render --example spheres -- halton gaussian out.exr 16`

mod common;

use glam::Vec3;
use nyquist_render::builder::{SceneBuilder, float, int, params, rgb, string};
use nyquist_render::nyquist_scene::Transform;
use nyquist_render::nyquist_scene::params::ParamData;

fn main() {
    let mut b = SceneBuilder::new();
    b.film(500, 250)
        .look_at(Vec3::new(2.0, 2.0, 5.0), Vec3::new(0.0, -0.4, 0.0), Vec3::Y)
        .perspective(30.0);
    b.integrator("directlighting", params(&[("maxdepth", int(10))]));
    b.light(
        "distant",
        params(&[
            ("from", ParamData::Point3(vec![[0.0, 10.0, 0.0]])),
            ("to", ParamData::Point3(vec![[0.0, 0.0, 0.0]])),
            (
                "L",
                rgb(
                    std::f64::consts::PI,
                    std::f64::consts::PI,
                    std::f64::consts::PI,
                ),
            ),
        ]),
        Transform::IDENTITY,
    );
    b.texture(
        "checks",
        "spectrum",
        "checkerboard",
        params(&[
            ("uscale", float(100.0)),
            ("vscale", float(100.0)),
            ("tex1", rgb(0.9, 0.9, 0.9)),
            ("tex2", rgb(0.1, 0.1, 0.1)),
            ("aamode", string("closedform")),
        ]),
        Transform::IDENTITY,
    );
    let ground = b.material(
        "matte",
        params(&[("Kd", ParamData::Texture("checks".into()))]),
    );
    b.shape(
        "trianglemesh",
        params(&[
            (
                "P",
                ParamData::Point3(vec![
                    [-100.0, -1.0, -100.0],
                    [400.0, -1.0, -100.0],
                    [400.0, -1.0, 400.0],
                    [-100.0, -1.0, 400.0],
                ]),
            ),
            ("indices", ParamData::Int(vec![0, 2, 1, 0, 3, 2])),
            (
                "uv",
                ParamData::Float(vec![0.0, 0.0, 1.0, 0.0, 1.0, 1.0, 0.0, 1.0]),
            ),
        ]),
        Transform::IDENTITY,
        ground,
    );
    let mirror = b.material("mirror", params(&[]));
    b.shape(
        "sphere",
        params(&[]),
        Transform::translate(Vec3::new(-1.3, 0.0, 0.0)),
        mirror,
    );
    let glass = b.material("glass", params(&[]));
    b.shape(
        "sphere",
        params(&[]),
        Transform::translate(Vec3::new(1.3, 0.0, 0.0)),
        glass,
    );
    match nyquist_render::Scene::build(&b.build()) {
        Ok(scene) => common::run("spheres", &scene),
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(1);
        }
    }
}
