//! Every shape and camera is created from its declared parameters alone:
//! nothing but the examples of its required parameters, and then every
//! declared default given explicitly, which must build the same thing (so the
//! defaults `nyquist list` shows are the ones the factory uses). Leaving out
//! a required parameter is an error naming it.

use std::path::{Path, PathBuf};

use crate::common;
use glam::Vec3;
use nyquist_scene::camera::{Camera, camera_infos, create_camera};
use nyquist_scene::info::{ComponentInfo, ParamDefault};
use nyquist_scene::params::Param;
use nyquist_scene::scene_desc::{CameraDesc, NamedDesc};
use nyquist_scene::shapes::{create_shape, shape_infos};
use nyquist_scene::{BuiltShape, ParamSet, Transform};

/// The repository's root, against which file examples are resolved.
fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The required parameters' examples, and with `all` every other default
/// that has a value; `skip` is left out.
fn params(info: &ComponentInfo, all: bool, skip: Option<&str>) -> ParamSet {
    let mut ps = ParamSet::new();
    for p in info.params {
        if Some(p.name) == skip || !(all || p.default.is_required()) {
            continue;
        }
        if let Some(data) = p.default.data(&root()) {
            ps.add(Param::new(p.name, data, None));
        }
    }
    ps
}

/// What a built shape is: its geometry, area and sampled points.
fn fingerprint(s: &BuiltShape) -> String {
    match s {
        BuiltShape::Mesh(m) => format!(
            "{:?} {:?} {:?} {:?}",
            m.positions(),
            m.indices(),
            m.normals(),
            m.uvs()
        ),
        BuiltShape::Single(s) => {
            let samples: Vec<_> = [[0.1, 0.2], [0.5, 0.5], [0.9, 0.7]]
                .iter()
                .map(|&u| {
                    let q = s.sample_area(u);
                    (q.p, q.n, q.pdf)
                })
                .collect();
            format!("{:?} {} {samples:?}", s.bounds(), s.area())
        }
    }
}

#[test]
fn every_shape_is_created_from_its_declarations() {
    for info in shape_infos() {
        let mut w = Vec::new();
        let minimal = create_shape(
            &common::shape_desc(info.name, params(info, false, None)),
            &mut w,
        )
        .unwrap_or_else(|e| panic!("{}: {e}", info.name));
        let explicit = create_shape(
            &common::shape_desc(info.name, params(info, true, None)),
            &mut w,
        )
        .unwrap_or_else(|e| panic!("{} with its declared defaults: {e}", info.name));
        assert_eq!(
            fingerprint(&minimal),
            fingerprint(&explicit),
            "{}: the declared defaults are not the ones the factory uses",
            info.name
        );
        for p in info.params.iter().filter(|p| p.default.is_required()) {
            let e = create_shape(
                &common::shape_desc(info.name, params(info, false, Some(p.name))),
                &mut w,
            )
            .err()
            .unwrap_or_else(|| panic!("{} without {}", info.name, p.name));
            assert!(
                e.message.contains(&format!("\"{}\"", p.name))
                    || e.message.contains(&format!(" {}\"", p.name)),
                "{} without {}: {e}",
                info.name,
                p.name
            );
        }
    }
}

#[test]
fn every_camera_is_created_from_its_declarations() {
    for info in camera_infos() {
        assert!(!info.params.iter().any(|p| p.default.is_required()));
        let make = |ps: ParamSet| {
            let desc = CameraDesc {
                desc: NamedDesc::new(info.name).with_params(ps),
                camera_to_world: Transform::translate(Vec3::new(0.0, 0.0, -5.0)),
            };
            create_camera(&desc, [64, 48]).unwrap_or_else(|e| panic!("{}: {e}", info.name))
        };
        let (minimal, explicit) = (
            make(params(info, false, None)),
            make(params(info, true, None)),
        );
        for (film, lens, time) in [
            ([0.0, 0.0], [0.5, 0.5], 0.5),
            ([31.5, 7.25], [0.1, 0.9], 0.2),
        ] {
            let a = minimal.generate_ray(film, lens, time).unwrap();
            let b = explicit.generate_ray(film, lens, time).unwrap();
            assert_eq!(format!("{a:?}"), format!("{b:?}"), "{}", info.name);
        }
    }
}

#[test]
fn declarations_are_unique_and_typed() {
    for info in shape_infos().iter().chain(camera_infos()) {
        for (i, p) in info.params.iter().enumerate() {
            assert!(
                !info.params[..i].iter().any(|q| q.name == p.name),
                "{}: {} declared twice",
                info.name,
                p.name
            );
            // A listed value default has the declared type.
            let base = p.ty.split(' ').next().unwrap_or("");
            match p.default {
                ParamDefault::Float(_) => assert_eq!(base, "float", "{} {}", info.name, p.name),
                ParamDefault::Int(_) => assert_eq!(base, "integer", "{} {}", info.name, p.name),
                ParamDefault::Bool(_) => assert_eq!(base, "bool", "{} {}", info.name, p.name),
                _ => {}
            }
        }
    }
}
