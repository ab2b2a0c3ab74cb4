//! Property tests of the shapes: rays aimed at sampled points hit them,
//! rays spawned off the surface do not re-hit it, areas and sampling
//! densities integrate to their closed forms.

use std::f32::consts::PI;
use std::sync::Arc;

use crate::common::Pcg;
use glam::Vec3;
use nyquist_scene::params::ParamData;
use nyquist_scene::scene_desc::{NamedDesc, ShapeDesc};
use nyquist_scene::shapes::{BuiltShape, Shape, create_shape, shape_infos};
use nyquist_scene::{ParamSet, Ray, Transform};

fn desc(kind: &str, ps: ParamSet, xf: Transform, reverse: bool) -> ShapeDesc {
    ShapeDesc {
        desc: NamedDesc::new(kind).with_params(ps),
        object_to_world: xf,
        reverse_orientation: reverse,
        material: 0,
        area_light: None,
        medium_interface: None,
    }
}

fn f(v: &[f64]) -> ParamData {
    ParamData::Float(v.to_vec())
}

fn build(kind: &str, ps: ParamSet, xf: Transform, reverse: bool) -> Arc<dyn Shape> {
    let mut w = Vec::new();
    match create_shape(&desc(kind, ps, xf, reverse), &mut w).unwrap() {
        BuiltShape::Single(s) => s,
        BuiltShape::Mesh(m) => {
            assert_eq!(m.triangle_count(), 1);
            BuiltShape::Mesh(m).part(0)
        }
    }
}

/// Transforms the tests run under: identity, a rigid motion with uniform
/// scale, a handedness-swapping one, and a non-uniform scale.
fn transforms() -> Vec<(Transform, &'static str)> {
    let rigid = Transform::translate(Vec3::new(3.0, -1.0, 2.0))
        .then_after(&Transform::rotate(33.0, Vec3::new(1.0, 2.0, -0.5)).unwrap())
        .then_after(&Transform::scale(Vec3::splat(2.5)).unwrap());
    let mirror = Transform::scale(Vec3::new(-1.0, 1.0, 1.0))
        .unwrap()
        .then_after(&rigid);
    let squash = Transform::rotate(-20.0, Vec3::Y)
        .unwrap()
        .then_after(&Transform::scale(Vec3::new(1.0, 0.5, 2.0)).unwrap());
    vec![
        (Transform::IDENTITY, "identity"),
        (rigid, "rigid+scale"),
        (mirror, "mirror"),
        (squash, "non-uniform"),
    ]
}

/// Shapes under test: (name, params, planar, object-space centre for the
/// "outward" side of curved shapes: None for planar shapes; `axis` true
/// for the cylinder whose outward side is away from the z axis).
fn shapes() -> Vec<(&'static str, &'static str, ParamSet)> {
    vec![
        (
            "sphere",
            "sphere",
            ParamSet::new().with("radius", f(&[1.3])),
        ),
        (
            "sphere",
            "partial sphere",
            ParamSet::new()
                .with("radius", f(&[0.8]))
                .with("zmin", f(&[-0.3]))
                .with("zmax", f(&[0.6]))
                .with("phimax", f(&[250.0])),
        ),
        (
            "disk",
            "disk",
            ParamSet::new()
                .with("radius", f(&[1.5]))
                .with("height", f(&[0.25])),
        ),
        (
            "disk",
            "partial annulus",
            ParamSet::new()
                .with("radius", f(&[1.5]))
                .with("innerradius", f(&[0.5]))
                .with("phimax", f(&[300.0])),
        ),
        (
            "cylinder",
            "cylinder",
            ParamSet::new()
                .with("radius", f(&[0.7]))
                .with("zmin", f(&[-0.5]))
                .with("zmax", f(&[1.0])),
        ),
        (
            "cylinder",
            "partial cylinder",
            ParamSet::new()
                .with("radius", f(&[0.7]))
                .with("phimax", f(&[120.0])),
        ),
        (
            "trianglemesh",
            "triangle",
            ParamSet::new().with(
                "P",
                ParamData::Point3(vec![[0.0, 0.0, 0.0], [2.0, 0.1, 0.0], [0.3, 1.5, 0.4]]),
            ),
        ),
    ]
}
/// One shape under test: a shape of [`shapes`] under a transform of
/// [`transforms`] in one orientation.
struct Case {
    shape: Arc<dyn Shape>,
    kind: &'static str,
    name: &'static str,
    xf: Transform,
    xname: &'static str,
    reverse: bool,
}

/// Every shape under every transform, in each of `orientations` (reverse
/// orientation or not): transforms outermost, then orientations, then shapes.
fn cases(orientations: &[bool]) -> Vec<Case> {
    let mut out = Vec::new();
    for (xf, xname) in transforms() {
        for &reverse in orientations {
            for (kind, name, ps) in shapes() {
                out.push(Case {
                    shape: build(kind, ps, xf, reverse),
                    kind,
                    name,
                    xf,
                    xname,
                    reverse,
                });
            }
        }
    }
    out
}

/// The side of the tangent plane at `p` (object-space quantities mapped
/// through `xf`) from which a ray leaving cannot come back to the shape.
fn outward(kind: &str, xf: &Transform, p: Vec3) -> Option<Vec3> {
    let po = xf.inverse().point(p);
    let n_obj = match kind {
        "sphere" => po,
        "cylinder" => Vec3::new(po.x, po.y, 0.0),
        _ => return None,
    };
    Some(xf.normal(n_obj).normalize())
}

#[test]
fn rays_toward_sampled_points_hit_them() {
    let mut rng = Pcg::new(1);
    for Case {
        shape: s,
        kind,
        name,
        xf,
        xname,
        reverse,
    } in cases(&[false, true])
    {
        let scale = s.bounds().diagonal().length();
        for _ in 0..2000 {
            let q = s.sample_area(rng.u2());
            // Origin on the outer side of the tangent plane (curved
            // shapes are convex there); either side for planar ones.
            let mut w = rng.dir();
            let side = outward(kind, &xf, q.p).unwrap_or(q.n);
            if w.dot(side) < 0.0 && outward(kind, &xf, q.p).is_some() {
                w = -w;
            }
            if w.dot(side).abs() < 0.05 {
                continue;
            }
            let o = q.p + w * scale * rng.range(0.1, 3.0);
            let ray = Ray::new(o, q.p - o);
            let hit = s.intersect(&ray).unwrap_or_else(|| {
                panic!(
                    "{name} ({xname}, rev {reverse}): ray toward {:?} missed",
                    q.p
                )
            });
            assert!(
                (hit.p - q.p).length() <= 2e-4 * scale,
                "{name} ({xname}): hit {:?} vs {:?}",
                hit.p,
                q.p
            );
            assert!((hit.t - 1.0).abs() < 1e-3, "{name}: t = {}", hit.t);
            assert!(
                hit.n.dot(q.n) > 0.99,
                "{name} ({xname}, rev {reverse}): normals disagree"
            );
            assert!(((hit.p - q.p).abs().cmple(hit.p_error + 2e-4 * scale)).all());
            assert!(s.intersect_p(&ray));
            // Stopping short of the point misses it.
            let short = Ray {
                t_max: 0.999,
                ..ray
            };
            assert!(!s.intersect_p(&short), "{name}: hit before the point");
        }
    }
}

#[test]
fn rays_leaving_the_surface_do_not_rehit_it() {
    let mut rng = Pcg::new(2);
    for Case {
        shape: s,
        kind,
        name,
        xf,
        xname,
        ..
    } in cases(&[false])
    {
        for _ in 0..3000 {
            let q = s.sample_area(rng.u2());
            let o = q.p + rng.dir() * s.bounds().diagonal().length() * 2.0;
            let Some(hit) = s.intersect(&Ray::new(o, q.p - o)) else {
                continue;
            };
            let mut d = rng.dir();
            // Planar shapes: both sides must be clean.
            if let Some(out) = outward(kind, &xf, hit.p)
                && d.dot(out) < 0.0
            {
                d = -d;
            }
            let r = hit.spawn_ray(d);
            assert!(
                !s.intersect_p(&r),
                "{name} ({xname}): spawned ray re-hit at {:?}",
                s.intersect(&r).map(|h| h.t)
            );
            // And towards a point off the surface (shadow-ray form).
            let target = hit.p + d * 3.0;
            assert!(
                !s.intersect_p(&hit.spawn_ray_to(target)),
                "{name}: shadow ray re-hit"
            );
        }
    }
}

/// A sphere of radius 2 under `transforms()[1]`, with its world centre and
/// radius.
fn placed_sphere() -> (Arc<dyn Shape>, Vec3, f32) {
    let s = build(
        "sphere",
        ParamSet::new().with("radius", f(&[2.0])),
        transforms()[1].0,
        false,
    );
    (s, Vec3::new(3.0, -1.0, 2.0), 5.0)
}

#[test]
fn rays_into_a_sphere_hit_the_far_side_not_the_start() {
    let mut rng = Pcg::new(3);
    let (s, c, r) = placed_sphere();
    for _ in 0..2000 {
        let p0 = c + rng.dir() * (3.0 * r);
        let hit = s
            .intersect(&Ray::new(p0, c + rng.dir() * 0.5 * r - p0))
            .unwrap();
        let mut d = rng.dir();
        if d.dot(hit.n) > 0.0 {
            d = -d;
        }
        let back = s
            .intersect(&hit.spawn_ray(d))
            .expect("inward ray must exit");
        assert!((back.p - hit.p).length() > 1e-3 * r || d.dot(hit.n) > -1e-3);
        assert!(((back.p - c).length() - r).abs() < 1e-4 * r);
    }
}

/// Rays from outside a sphere heading away from its centre miss it (the
/// case the sphere's test settles before solving its quadratic); the same
/// rays reversed, aimed through it, hit it on the side they come from.
#[test]
fn rays_heading_away_from_a_sphere_miss_it() {
    let mut rng = Pcg::new(5);
    let (s, c, r) = placed_sphere();
    for i in 0..2000 {
        // From 1.001 to 3 radii out (the first ones just off the surface).
        let dist = if i < 200 {
            1.001
        } else {
            1.0 + 2.0 * rng.f32()
        };
        let p0 = c + rng.dir() * (dist * r);
        let toward = c + rng.dir() * (0.5 * r) - p0;
        assert!(
            s.intersect(&Ray::new(p0, -toward)).is_none(),
            "{p0} {toward}"
        );
        assert!(!s.intersect_p(&Ray::new(p0, -toward)));
        let hit = s.intersect(&Ray::new(p0, toward)).expect("aimed through");
        assert!(((hit.p - c).length() - r).abs() < 1e-4 * r);
        assert!((hit.p - p0).length() < (c - p0).length());
    }
}

fn closed_form_area(name: &str) -> f32 {
    match name {
        "sphere" => 4.0 * PI * 1.3 * 1.3,
        "partial sphere" => 250f32.to_radians() * 0.8 * 0.9,
        "disk" => PI * 1.5 * 1.5,
        "partial annulus" => 300f32.to_radians() / 2.0 * (1.5 * 1.5 - 0.25),
        "cylinder" => 2.0 * PI * 0.7 * 1.5,
        "partial cylinder" => 120f32.to_radians() * 0.7 * 2.0,
        "triangle" => 0.5 * (Vec3::new(2.0, 0.1, 0.0).cross(Vec3::new(0.3, 1.5, 0.4))).length(),
        _ => unreachable!(),
    }
}

#[test]
fn areas_match_closed_forms_and_area_pdfs_integrate() {
    let mut rng = Pcg::new(4);
    for Case {
        shape: s,
        name,
        xname,
        ..
    } in cases(&[false])
    {
        let want_obj = closed_form_area(name);
        if xname == "identity" {
            assert!(
                (s.area() - want_obj).abs() < 1e-5 * want_obj,
                "{name}: {} vs {want_obj}",
                s.area()
            );
        }
        if xname == "rigid+scale" || xname == "mirror" {
            let want = want_obj * 2.5 * 2.5;
            assert!(
                (s.area() - want).abs() < 1e-4 * want,
                "{name} ({xname}): {}",
                s.area()
            );
        }
        // E[1/pdf] over area samples is the world area, for any transform.
        let n = 20000;
        let est: f64 = (0..n)
            .map(|_| 1.0 / s.sample_area(rng.u2()).pdf as f64)
            .sum::<f64>()
            / n as f64;
        let a = s.area() as f64;
        assert!(
            (est - a).abs() < 0.02 * a,
            "{name} ({xname}): E[1/pdf] {est} vs area {a}"
        );
    }
}

#[test]
fn sphere_cone_sampling_matches_the_solid_angle() {
    let mut rng = Pcg::new(5);
    let s = build(
        "sphere",
        ParamSet::new().with("radius", f(&[1.0])),
        Transform::translate(Vec3::new(0.0, 0.0, 3.0)),
        false,
    );
    let p = Vec3::ZERO;
    let cos_max = (1.0f32 - 1.0 / 9.0).sqrt();
    let omega = 2.0 * PI * (1.0 - cos_max);
    // Monte Carlo over uniform directions: fraction hitting × 4π.
    let n = 200_000;
    let hits = (0..n)
        .filter(|_| s.intersect_p(&Ray::new(p, rng.dir())))
        .count();
    let mc = hits as f32 / n as f32 * 4.0 * PI;
    let sigma = (omega * (4.0 * PI - omega) / n as f32).sqrt();
    assert!((mc - omega).abs() < 4.0 * sigma, "MC {mc} vs {omega}");
    for _ in 0..2000 {
        let ss = s.sample_toward(p, rng.u2()).unwrap();
        assert!((ss.pdf - 1.0 / omega).abs() < 1e-4 / omega);
        assert!(((ss.p - Vec3::new(0.0, 0.0, 3.0)).length() - 1.0).abs() < 1e-5);
        // The sampled point is visible from p (on the near side).
        let wi = (ss.p - p).normalize();
        let hit = s.intersect(&Ray::new(p, wi)).unwrap();
        assert!((hit.p - ss.p).length() < 1e-4);
        assert!((s.pdf_toward(p, wi) - ss.pdf).abs() < 1e-6 * ss.pdf);
    }
    assert_eq!(s.pdf_toward(p, Vec3::new(1.0, 0.0, 0.0)), 0.0);
    // Inside: area sampling converted; E[1/pdf] = 4π.
    let q = Vec3::new(0.2, 0.1, 3.3);
    let est: f32 = (0..20000)
        .map(|_| 1.0 / s.sample_toward(q, rng.u2()).unwrap().pdf)
        .sum::<f32>()
        / 20000.0;
    assert!((est - 4.0 * PI).abs() < 0.05 * 4.0 * PI, "{est}");
}

#[test]
fn solid_angle_estimates_agree_for_every_shape() {
    // E[1/pdf] of sample_toward = the solid angle, which a direction-space
    // Monte Carlo count also estimates; pdf_toward agrees with sample_toward.
    let mut rng = Pcg::new(6);
    for (kind, name, ps) in shapes() {
        let s = build(kind, ps, transforms()[1].0, false);
        let c = s.bounds().centroid();
        let p = c + Vec3::new(0.3, 1.0, -0.6).normalize() * s.bounds().diagonal().length() * 1.2;
        let n = 400_000;
        let hits = (0..n)
            .filter(|_| s.intersect_p(&Ray::new(p, rng.dir())))
            .count();
        let frac = hits as f64 / n as f64;
        let four_pi = 4.0 * std::f64::consts::PI;
        let mc = frac * four_pi;
        let sigma_mc = four_pi * (frac * (1.0 - frac) / n as f64).sqrt();
        let m = 40_000;
        let (mut sum, mut sum2) = (0.0f64, 0.0f64);
        for _ in 0..m {
            let ss = s.sample_toward(p, rng.u2()).unwrap();
            let x = 1.0 / ss.pdf as f64;
            sum += x;
            sum2 += x * x;
        }
        let est = sum / m as f64;
        let sigma_est = ((sum2 / m as f64 - est * est).max(0.0) / m as f64).sqrt();
        let tol = 4.0 * (sigma_mc * sigma_mc + sigma_est * sigma_est).sqrt() + 0.005 * mc;
        if kind == "cylinder" || name == "partial sphere" {
            // Both walls of a cylinder (or of an open partial sphere) can lie
            // along one direction: area sampling counts surface, the count
            // counts directions, so it may only be larger.
            assert!(est >= mc - tol, "{name}: {est} < {mc} - {tol}");
        } else {
            assert!(
                (est - mc).abs() < tol,
                "{name}: sample_toward {est} vs MC {mc} ± {tol}"
            );
        }
        for _ in 0..500 {
            let ss = s.sample_toward(p, rng.u2()).unwrap();
            let wi = (ss.p - p).normalize();
            let hit = s.intersect(&Ray::new(p, wi)).unwrap();
            if (hit.p - ss.p).length() > 1e-3 || ss.n.dot(wi).abs() < 0.1 {
                continue; // hidden behind another part, or too grazing to compare
            }
            let pdf = s.pdf_toward(p, wi);
            assert!(
                (pdf - ss.pdf).abs() < 2e-3 * ss.pdf,
                "{name}: pdf_toward {pdf} vs {}",
                ss.pdf
            );
        }
    }
}

#[test]
fn shape_parameter_errors() {
    let mut w = Vec::new();
    let e = create_shape(
        &desc(
            "sphere",
            ParamSet::new().with("radiu", f(&[1.0])),
            Transform::IDENTITY,
            false,
        ),
        &mut w,
    )
    .err()
    .unwrap();
    assert!(
        e.message
            .contains("unknown parameter \"float radiu\" for Shape \"sphere\""),
        "{}",
        e.message
    );
    let e = create_shape(
        &desc(
            "sphere",
            ParamSet::new().with("radius", ParamData::Int(vec![1])),
            Transform::IDENTITY,
            false,
        ),
        &mut w,
    )
    .err()
    .unwrap();
    assert!(
        e.message.contains("has type integer, expected float"),
        "{}",
        e.message
    );
    let e = create_shape(
        &desc("torus", ParamSet::new(), Transform::IDENTITY, false),
        &mut w,
    )
    .err()
    .unwrap();
    assert!(e.message.contains("unknown shape \"torus\""));
    let tri = |idx: Vec<i64>| {
        ParamSet::new()
            .with(
                "P",
                ParamData::Point3(vec![
                    [0.0; 3],
                    [1.0, 0.0, 0.0],
                    [0.0, 1.0, 0.0],
                    [1.0, 1.0, 0.0],
                ]),
            )
            .with("indices", ParamData::Int(idx))
    };
    let e = create_shape(
        &desc(
            "trianglemesh",
            tri(vec![0, 1, 4]),
            Transform::IDENTITY,
            false,
        ),
        &mut w,
    )
    .err()
    .unwrap();
    assert!(
        e.message
            .contains("index 4 (entry 2) is out of range: \"P\" has 4 points"),
        "{}",
        e.message
    );
    let e = create_shape(
        &desc(
            "trianglemesh",
            tri(vec![0, 1, 2, 3]),
            Transform::IDENTITY,
            false,
        ),
        &mut w,
    )
    .err()
    .unwrap();
    assert!(e.message.contains("not a multiple of 3"), "{}", e.message);
    let e = create_shape(
        &desc(
            "trianglemesh",
            tri(vec![0, 1, 2]).with("uv", f(&[0.0, 0.0, 1.0, 0.0])),
            Transform::IDENTITY,
            false,
        ),
        &mut w,
    )
    .err()
    .unwrap();
    assert!(
        e.message.contains("\"uv\" has 2 pairs for 4 points"),
        "{}",
        e.message
    );
    let e = create_shape(
        &desc(
            "trianglemesh",
            tri(vec![0, 1, 2]).with("N", ParamData::Normal3(vec![[0.0, 0.0, 1.0]])),
            Transform::IDENTITY,
            false,
        ),
        &mut w,
    )
    .err()
    .unwrap();
    assert!(
        e.message.contains("\"N\" has 1 values for 4 points"),
        "{}",
        e.message
    );
    // alpha is accepted with a warning.
    let ok = create_shape(
        &desc(
            "trianglemesh",
            tri(vec![0, 1, 2]).with("alpha", ParamData::Texture("a".into())),
            Transform::IDENTITY,
            false,
        ),
        &mut w,
    );
    assert_eq!(format!("{:?}", ok.unwrap()), "Mesh(1 triangles)");
    assert_eq!(w.len(), 1);
    assert!(w[0].contains("\"alpha\" is not supported"));
    assert!(shape_infos().iter().any(|i| i.name == "loopsubdiv"));
}

#[test]
fn triangle_normals_follow_pbrt_rules() {
    let mut w: Vec<String> = Vec::new();
    let p = ParamData::Point3(vec![[0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]);
    let mk = |ps: ParamSet, rev: bool, xf: Transform| match create_shape(
        &desc("trianglemesh", ps, xf, rev),
        &mut Vec::new(),
    )
    .unwrap()
    {
        BuiltShape::Mesh(m) => BuiltShape::Mesh(m).part(0),
        _ => unreachable!(),
    };
    let ray = Ray::new(Vec3::new(0.2, 0.2, 1.0), -Vec3::Z);
    // cross(p0 - p2, p1 - p2) = +z for this counter-clockwise triangle.
    let n = mk(
        ParamSet::new().with("P", p.clone()),
        false,
        Transform::IDENTITY,
    )
    .intersect(&ray)
    .unwrap()
    .n;
    assert!((n - Vec3::Z).length() < 1e-6);
    let n = mk(
        ParamSet::new().with("P", p.clone()),
        true,
        Transform::IDENTITY,
    )
    .intersect(&ray)
    .unwrap()
    .n;
    assert!((n + Vec3::Z).length() < 1e-6);
    let mirror = Transform::scale(Vec3::new(-1.0, 1.0, 1.0)).unwrap();
    let r2 = Ray::new(Vec3::new(-0.2, 0.2, 1.0), -Vec3::Z);
    let n = mk(ParamSet::new().with("P", p.clone()), false, mirror)
        .intersect(&r2)
        .unwrap()
        .n;
    // The mirrored world winding gives -z; the handedness rule flips it
    // back (pbrt-v3's triangle rule).
    assert!((n - Vec3::Z).length() < 1e-6, "handedness swap: {n:?}");
    // With shading normals, n follows them regardless of ReverseOrientation.
    let ns = ParamData::Normal3(vec![[0.0, 0.0, -1.0]; 3]);
    let h = mk(
        ParamSet::new().with("P", p.clone()).with("N", ns),
        false,
        Transform::IDENTITY,
    )
    .intersect(&ray)
    .unwrap();
    assert!((h.n + Vec3::Z).length() < 1e-6 && (h.shading_n + Vec3::Z).length() < 1e-6);
    // uv interpolation and dp/du from "float uv".
    let h = mk(
        ParamSet::new()
            .with("P", p)
            .with("uv", f(&[0.0, 0.0, 2.0, 0.0, 0.0, 4.0])),
        false,
        Transform::IDENTITY,
    )
    .intersect(&ray)
    .unwrap();
    assert!(
        (h.uv[0] - 0.4).abs() < 1e-6 && (h.uv[1] - 0.8).abs() < 1e-6,
        "{:?}",
        h.uv
    );
    assert!((h.dpdu - Vec3::new(0.5, 0.0, 0.0)).length() < 1e-6);
    assert!((h.dpdv - Vec3::new(0.0, 0.25, 0.0)).length() < 1e-6);
    let _ = &mut w;
}

/// `dndu`, `dndv` predict how the shading normal changes between two
/// nearby hits: `n(b) − n(a) ≈ ∂n/∂u Δu + ∂n/∂v Δv`, with a second-order
/// remainder, for every shape under every transform and orientation, and
/// for a mesh with vertex normals.
#[test]
fn normal_derivatives_match_finite_differences() {
    let mut rng = Pcg::new(9);
    let check = |s: &dyn Shape, name: &str, rng: &mut Pcg| {
        let scale = s.bounds().diagonal().length();
        let mut checked = 0;
        for _ in 0..400 {
            let q = s.sample_area(rng.u2());
            let o = q.p + q.n * scale;
            let Some(a) = s.intersect(&Ray::new(o, q.p - o)) else {
                continue;
            };
            // A second point a small step away along the surface.
            let step = (a.dpdu * 1e-3 + a.dpdv * 7e-4).clamp_length_max(1e-3 * scale);
            let target = a.p + step;
            let Some(b) = s.intersect(&Ray::new(o, target - o)) else {
                continue;
            };
            let (du, dv) = (b.uv[0] - a.uv[0], b.uv[1] - a.uv[1]);
            if du.abs() > 0.01 || dv.abs() > 0.01 || a.n.dot(b.n) < 0.9 {
                continue; // across a seam of the parameterisation
            }
            let predicted = a.dndu * du + a.dndv * dv;
            let actual = b.shading_n - a.shading_n;
            let tol = 0.05 * actual.length() + 2e-5;
            assert!(
                (predicted - actual).length() <= tol,
                "{name}: predicted {predicted:?}, actual {actual:?} (du {du}, dv {dv})"
            );
            // The derivative of a unit normal is tangent to it.
            assert!(a.dndu.dot(a.shading_n).abs() <= 1e-3 * (1.0 + a.dndu.length()));
            checked += 1;
        }
        assert!(checked > 100, "{name}: only {checked} pairs checked");
    };
    for Case {
        shape: s,
        name,
        xname,
        reverse,
        ..
    } in cases(&[false, true])
    {
        check(
            s.as_ref(),
            &format!("{name} ({xname}, rev {reverse})"),
            &mut rng,
        );
    }
    // A triangle with vertex normals: the interpolated normal's derivative.
    let ps = ParamSet::new()
        .with(
            "P",
            ParamData::Point3(vec![[0.0, 0.0, 0.0], [2.0, 0.1, 0.0], [0.3, 1.5, 0.4]]),
        )
        .with(
            "N",
            ParamData::Normal3(vec![[0.3, 0.0, 1.0], [-0.2, 0.4, 1.0], [0.0, -0.5, 0.8]]),
        )
        .with("uv", f(&[0.0, 0.0, 1.0, 0.0, 0.2, 0.9]));
    let s = build("trianglemesh", ps.clone(), Transform::IDENTITY, false);
    check(s.as_ref(), "triangle with normals", &mut rng);
    // A BVH query may leave a mesh's normal derivatives out (renders
    // without bump mapping): zero, and every other field the same.
    let mut w = Vec::new();
    let mesh = create_shape(
        &desc("trianglemesh", ps, Transform::IDENTITY, false),
        &mut w,
    )
    .unwrap();
    let bvh = nyquist_scene::Bvh::build(std::slice::from_ref(&mesh));
    let ray = Ray::new(Vec3::new(0.7, 0.5, 3.0), Vec3::new(0.0, 0.0, -1.0));
    let full = bvh.intersect(&ray).unwrap();
    let lean = bvh
        .intersect_with(
            &ray,
            nyquist_scene::HitDetail {
                normal_derivatives: false,
                uv: true,
                dpdv: true,
            },
        )
        .unwrap();
    assert!(full.dndu != Vec3::ZERO && full.dndv != Vec3::ZERO);
    assert_eq!((lean.dndu, lean.dndv), (Vec3::ZERO, Vec3::ZERO));
    assert_eq!(
        nyquist_scene::SurfaceInteraction {
            dndu: full.dndu,
            dndv: full.dndv,
            ..lean
        },
        full
    );
    // Flat shapes have none.
    let flat = build("disk", ParamSet::new(), Transform::IDENTITY, false);
    let h = flat
        .intersect(&Ray::new(Vec3::new(0.3, 0.2, 1.0), -Vec3::Z))
        .unwrap();
    assert_eq!((h.dndu, h.dndv), (Vec3::ZERO, Vec3::ZERO));
}

/// A query may leave out what no material reads (`HitDetail`): the normal
/// derivatives, the quadrics' (u, v) and the sphere's dpdv are then zero
/// (each part back when asked for alone), and every other
/// field is what the full query gives, bit for bit, for every shape under
/// every transform and orientation.
#[test]
fn hit_detail_leaves_out_only_what_it_skips() {
    let mut rng = Pcg::new(21);
    for Case {
        shape: s,
        kind,
        name,
        xname,
        reverse,
        ..
    } in cases(&[false, true])
    {
        let scale = s.bounds().diagonal().length();
        let mut hits = 0;
        for _ in 0..200 {
            let q = s.sample_area(rng.u2());
            let o = q.p + q.n * scale;
            let ray = Ray::new(o, q.p - o);
            let Some(full) = s.intersect(&ray) else {
                continue;
            };
            assert_eq!(
                s.intersect_with(&ray, nyquist_scene::HitDetail::ALL),
                Some(full)
            );
            let lean = s
                .intersect_with(&ray, nyquist_scene::HitDetail::NONE)
                .unwrap();
            let quadric = kind != "trianglemesh";
            assert_eq!(
                lean,
                nyquist_scene::SurfaceInteraction {
                    uv: if quadric { [0.0; 2] } else { full.uv },
                    dpdv: if kind == "sphere" {
                        Vec3::ZERO
                    } else {
                        full.dpdv
                    },
                    dndu: lean.dndu,
                    dndv: lean.dndv,
                    ..full
                },
                "{name} ({xname}, rev {reverse})"
            );
            assert_eq!((lean.dndu, lean.dndv), (Vec3::ZERO, Vec3::ZERO), "{name}");
            let only_dpdv = nyquist_scene::HitDetail {
                dpdv: true,
                ..nyquist_scene::HitDetail::NONE
            };
            let with_dpdv = s.intersect_with(&ray, only_dpdv).unwrap();
            assert_eq!(with_dpdv.dpdv, full.dpdv, "{name} ({xname}, rev {reverse})");
            hits += 1;
        }
        assert!(hits > 100, "{name} ({xname}): only {hits} hits");
    }
}
