//! The study's aliasing case, built through the Rust API: a checkerboard
//! ground plane seen at grazing angles up to the horizon (the shared
//! `checkerboard/pbrt-v1/checkerboard.pbrt`: planar mapping, `aamode none`,
//! a distant light, pbrt-v1's mirrored LookAt), 200×200.
//!
//! `cargo run --release -p nyquist-render --example checkerboard -- stratified mitchell out.png 16`

mod common;

use glam::Vec3;
use nyquist_render::builder::{SceneBuilder, params, rgb, string};
use nyquist_render::nyquist_scene::Transform;
use nyquist_render::nyquist_scene::params::ParamData;

/// pbrt-v1's `LookAt`: pbrt-v3's followed by a mirror in x (pbrt-v2's
/// notes: `Scale -1 1 1` before `LookAt` reproduces pbrt-v1 images).
fn v1_look_at(eye: Vec3, look: Vec3, up: Vec3) -> Transform {
    Transform::scale(Vec3::new(-1.0, 1.0, 1.0))
        .unwrap()
        .then_after(&Transform::look_at(eye, look, up).unwrap())
}

fn main() {
    let mut b = SceneBuilder::new();
    b.film(200, 200)
        .world_to_camera(v1_look_at(
            Vec3::new(0.0, -0.2, 5.0),
            Vec3::new(0.0, -1.0, 0.0),
            Vec3::Y,
        ))
        .perspective(30.0);
    b.integrator("directlighting", params(&[]));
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
    let t = Transform::translate(Vec3::new(0.25, 0.0, 0.0));
    b.texture(
        "checker",
        "spectrum",
        "checkerboard",
        params(&[
            ("mapping", string("planar")),
            ("v1", ParamData::Vector3(vec![[1.0, 0.0, 0.0]])),
            ("v2", ParamData::Vector3(vec![[0.0, 0.0, 1.0]])),
            ("aamode", string("none")),
        ]),
        t,
    );
    let m = b.material(
        "matte",
        params(&[("Kd", ParamData::Texture("checker".into()))]),
    );
    b.shape(
        "trianglemesh",
        params(&[
            (
                "P",
                ParamData::Point3(vec![
                    [-100.0, -1.0, -100.0],
                    [400.0, -1.0, -100.0],
                    [-100.0, -1.0, 400.0],
                    [400.0, -1.0, 400.0],
                ]),
            ),
            ("indices", ParamData::Int(vec![0, 1, 3, 0, 3, 2])),
        ]),
        t,
        m,
    );
    match nyquist_render::Scene::build(&b.build()) {
        Ok(scene) => common::run("checkerboard", &scene),
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(1);
        }
    }
}
