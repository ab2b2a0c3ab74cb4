//! Camera conventions: pbrt-v3 raster/screen/camera spaces.

use glam::Vec3;
use nyquist_scene::camera::{Camera, camera_infos, create_camera};
use nyquist_scene::params::ParamData;
use nyquist_scene::scene_desc::{CameraDesc, NamedDesc};
use nyquist_scene::{ParamSet, Transform};

fn cam(kind: &str, ps: ParamSet, xf: Transform) -> CameraDesc {
    CameraDesc {
        desc: NamedDesc::new(kind).with_params(ps),
        camera_to_world: xf,
    }
}

/// The lens centre at mid-shutter.
const LENS: [f32; 2] = [0.5, 0.5];
const TIME: f32 = 0.5;

fn close(a: Vec3, b: Vec3, tol: f32) -> bool {
    (a - b).length() <= tol
}

#[test]
fn centre_pixel_ray_is_the_view_direction() {
    let eye = Vec3::new(1.0, 2.0, 3.0);
    let look = Vec3::new(-2.0, 0.5, -4.0);
    let world_to_camera = Transform::look_at(eye, look, Vec3::Y).unwrap();
    let desc = cam(
        "perspective",
        ParamSet::new().with("fov", ParamData::Float(vec![45.0])),
        world_to_camera.inverse(),
    );
    let c = create_camera(&desc, [640, 480]).unwrap();
    let (r, _) = c.generate_ray([320.0, 240.0], LENS, TIME).unwrap();
    assert!(close(r.o, eye, 1e-5));
    assert!(close(r.d, (look - eye).normalize(), 1e-6), "{:?}", r.d);
}

#[test]
fn fov_spans_the_shorter_axis() {
    // Landscape: the vertical edge rays are at ±fov/2.
    let fov = 30.0f32;
    let desc = cam(
        "perspective",
        ParamSet::new().with("fov", ParamData::Float(vec![fov as f64])),
        Transform::IDENTITY,
    );
    let c = create_camera(&desc, [400, 200]).unwrap();
    let (top, _) = c.generate_ray([200.0, 0.0], LENS, TIME).unwrap();
    let angle = top.d.y.atan2(top.d.z).to_degrees();
    assert!((angle - fov / 2.0).abs() < 1e-4, "{angle}");
    let (left, _) = c.generate_ray([0.0, 100.0], LENS, TIME).unwrap();
    // x edge: tan = 2 tan(fov/2), to the left (-x), raster y down = -y camera.
    let want = (2.0 * (fov / 2.0).to_radians().tan()).atan().to_degrees();
    assert!((left.d.x.atan2(left.d.z).to_degrees() + want).abs() < 1e-4);
    let (bottom, _) = c.generate_ray([200.0, 200.0], LENS, TIME).unwrap();
    assert!(bottom.d.y < 0.0);
    // Portrait: the horizontal edges are at ±fov/2.
    let c = create_camera(&desc, [100, 300]).unwrap();
    let (right, _) = c.generate_ray([100.0, 150.0], LENS, TIME).unwrap();
    assert!((right.d.x.atan2(right.d.z).to_degrees() - fov / 2.0).abs() < 1e-4);
}

#[test]
fn differentials_are_one_pixel_apart() {
    let desc = cam("perspective", ParamSet::new(), Transform::IDENTITY);
    let c = create_camera(&desc, [100, 100]).unwrap();
    let (r, d) = c.generate_ray([10.0, 20.0], LENS, TIME).unwrap();
    let (rx, _) = c.generate_ray([11.0, 20.0], LENS, TIME).unwrap();
    let (ry, _) = c.generate_ray([10.0, 21.0], LENS, TIME).unwrap();
    assert!(close(d.rx_d, rx.d, 1e-6) && close(d.ry_d, ry.d, 1e-6));
    assert!(close(d.rx_o, r.o, 1e-6));
}

#[test]
fn thin_lens_rays_meet_on_the_focal_plane() {
    let desc = cam(
        "perspective",
        ParamSet::new()
            .with("lensradius", ParamData::Float(vec![0.5]))
            .with("focaldistance", ParamData::Float(vec![7.0])),
        Transform::IDENTITY,
    );
    let c = create_camera(&desc, [64, 64]).unwrap();
    let mut focus = None;
    for lens in [[0.1, 0.2], [0.9, 0.5], [0.5, 0.95], [0.3, 0.7]] {
        let (r, _) = c.generate_ray([20.0, 40.0], lens, 0.0).unwrap();
        assert!(r.o.z == 0.0 && r.o.truncate().length() <= 0.5 + 1e-6);
        let p = r.at((7.0 - r.o.z) / r.d.z);
        match focus {
            None => focus = Some(p),
            Some(f) => assert!(close(p, f, 1e-4), "{p:?} vs {f:?}"),
        }
    }
}

#[test]
fn orthographic_maps_the_screen_window() {
    let desc = cam(
        "orthographic",
        ParamSet::new().with("screenwindow", ParamData::Float(vec![-2.0, 2.0, -1.0, 1.0])),
        Transform::translate(Vec3::new(0.0, 0.0, -5.0)),
    );
    let c = create_camera(&desc, [200, 100]).unwrap();
    let (r, d) = c.generate_ray([0.0, 0.0], LENS, TIME).unwrap();
    assert!(close(r.o, Vec3::new(-2.0, 1.0, -5.0), 1e-6));
    assert!(close(r.d, Vec3::Z, 1e-7));
    assert!(close(d.rx_o - r.o, Vec3::new(0.02, 0.0, 0.0), 1e-6));
    assert!(close(d.ry_o - r.o, Vec3::new(0.0, -0.02, 0.0), 1e-6));
}

#[test]
fn unknown_and_bad_parameters_are_errors() {
    let desc = cam(
        "perspective",
        ParamSet::new().with("fvo", ParamData::Float(vec![45.0])),
        Transform::IDENTITY,
    );
    let e = create_camera(&desc, [10, 10]).err().unwrap();
    assert!(
        e.message.contains("unknown parameter \"float fvo\""),
        "{}",
        e.message
    );
    let desc = cam(
        "perspective",
        ParamSet::new().with("screenwindow", ParamData::Float(vec![0.0, 1.0])),
        Transform::IDENTITY,
    );
    let e = create_camera(&desc, [10, 10]).err().unwrap();
    assert!(e.message.contains("needs 4 values"), "{}", e.message);
    let e = create_camera(
        &cam("fisheye", ParamSet::new(), Transform::IDENTITY),
        [10, 10],
    )
    .err()
    .unwrap();
    assert!(e.message.contains("unknown camera \"fisheye\""));
    assert_eq!(camera_infos().len(), 2);
}

#[test]
fn shutter_maps_time() {
    let desc = cam(
        "perspective",
        ParamSet::new()
            .with("shutteropen", ParamData::Float(vec![0.25]))
            .with("shutterclose", ParamData::Float(vec![0.75])),
        Transform::IDENTITY,
    );
    let c = create_camera(&desc, [10, 10]).unwrap();
    assert_eq!(c.generate_ray([5.0, 5.0], LENS, 0.5).unwrap().0.time, 0.5);
    assert_eq!(c.generate_ray([5.0, 5.0], LENS, 0.0).unwrap().0.time, 0.25);
}

#[test]
fn rays_without_differentials_are_the_same_rays() {
    let xf = Transform::look_at(Vec3::new(1.0, 2.0, 3.0), Vec3::ZERO, Vec3::Y)
        .unwrap()
        .inverse();
    for (kind, ps) in [
        ("perspective", ParamSet::new()),
        (
            "perspective",
            ParamSet::new()
                .with("lensradius", ParamData::Float(vec![0.3]))
                .with("focaldistance", ParamData::Float(vec![4.0])),
        ),
        ("orthographic", ParamSet::new()),
        (
            "orthographic",
            ParamSet::new()
                .with("lensradius", ParamData::Float(vec![0.2]))
                .with("focaldistance", ParamData::Float(vec![3.0])),
        ),
    ] {
        let c = create_camera(&cam(kind, ps, xf), [97, 61]).unwrap();
        for i in 0..500u32 {
            // Scattered film, lens and time samples.
            let u = |k: u32| ((i * 7919 + k * 104_729) % 1000) as f32 / 1000.0;
            let film = [u(1) * 97.0, u(2) * 61.0];
            let (lens, time) = ([u(3), u(4)], u(5));
            let (full, _) = c.generate_ray(film, lens, time).unwrap();
            let only = c.generate_ray_only(film, lens, time).unwrap();
            assert_eq!(
                (full.o, full.d, full.t_max, full.time),
                (only.o, only.d, only.t_max, only.time),
                "{kind} at {film:?}"
            );
        }
    }
}
