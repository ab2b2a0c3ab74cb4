//! A checkerboard image on a plane seen at a grazing angle, lit so that the
//! image shows the texture's value itself: far away, where a pixel covers
//! many checks, pbrt's EWA filter (and trilinear MIP-mapping) return the
//! checks' average 1/2, and bilinear lookups alias; nearer, EWA's
//! anisotropic footprint keeps the checks that trilinear blurs.

use glam::Vec3;
use nyquist_render::builder::{SceneBuilder, float, int, params, rgb, string};
use nyquist_render::nyquist_scene::Transform;
use nyquist_render::nyquist_scene::params::ParamData;
use nyquist_render::{Image, RenderOptions, Scene, render, write_image};

fn checks_exr(dir: &std::path::Path) -> std::path::PathBuf {
    let mut img = Image::new(64, 64, false);
    for y in 0..64 {
        for x in 0..64 {
            let v = ((x / 8 + y / 8) % 2) as f32;
            img.pixels[y * 64 + x] = [v, v, v, 1.0];
        }
    }
    let path = dir.join("checks.exr");
    write_image(&img, &path).unwrap();
    path
}

fn render_plane(texture: &std::path::Path, filter: &str) -> Image {
    let mut b = SceneBuilder::new();
    b.film(64, 48)
        .look_at(
            Vec3::new(0.0, -1.0, 0.3),
            Vec3::new(0.0, 10.0, 0.0),
            Vec3::Z,
        )
        .perspective(40.0);
    b.sampler(
        "stratified",
        params(&[
            ("xsamples", int(1)),
            ("ysamples", int(1)),
            ("jitter", ParamData::Bool(vec![false])),
        ]),
    );
    b.filter("box", params(&[]));
    b.integrator("directlighting", params(&[("maxdepth", int(1))]));
    b.texture(
        "checks",
        "spectrum",
        "imagemap",
        params(&[
            ("filename", string(texture.to_str().unwrap())),
            ("filter", string(filter)),
            ("uscale", float(100.0)),
            ("vscale", float(100.0)),
        ]),
        Transform::IDENTITY,
    );
    let m = b.material(
        "matte",
        params(&[("Kd", ParamData::Texture("checks".into()))]),
    );
    b.shape(
        "trianglemesh",
        params(&[
            (
                "P",
                ParamData::Point3(vec![
                    [-50.0, -2.0, 0.0],
                    [50.0, -2.0, 0.0],
                    [50.0, 98.0, 0.0],
                    [-50.0, 98.0, 0.0],
                ]),
            ),
            ("indices", ParamData::Int(vec![0, 1, 2, 0, 2, 3])),
            (
                "uv",
                ParamData::Float(vec![0.0, 0.0, 1.0, 0.0, 1.0, 1.0, 0.0, 1.0]),
            ),
        ]),
        Transform::IDENTITY,
        m,
    );
    // Straight down with L = π: the matte plane's radiance is its Kd.
    let pi = std::f64::consts::PI;
    b.light(
        "distant",
        params(&[
            ("L", rgb(pi, pi, pi)),
            ("from", ParamData::Point3(vec![[0.0, 0.0, 1.0]])),
            ("to", ParamData::Point3(vec![[0.0, 0.0, 0.0]])),
        ]),
        Transform::IDENTITY,
    );
    let scene = Scene::build(&b.build()).unwrap();
    render(&scene, &RenderOptions::default()).unwrap().image
}

/// Mean and standard deviation of the green channel over rows `rows`.
fn stats(img: &Image, rows: std::ops::Range<usize>) -> (f64, f64) {
    let v: Vec<f64> = rows
        .flat_map(|y| (0..img.width).map(move |x| (x, y)))
        .map(|(x, y)| img.get(x, y)[1] as f64)
        .collect();
    let m = v.iter().sum::<f64>() / v.len() as f64;
    let var = v.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / v.len() as f64;
    (m, var.sqrt())
}

#[test]
fn far_checks_filter_to_their_average_with_ewa_and_trilinear() {
    let dir = tempfile::tempdir().unwrap();
    let tex = checks_exr(dir.path());
    // The horizon is at the image's middle row (24); rows 25..29 are the
    // plane far away, where a pixel spans many checks.
    let far = 25..29;
    let mut seen = Vec::new();
    for filter in ["ewa", "trilinear", "bilinear"] {
        let img = render_plane(&tex, filter);
        let (m, sd) = stats(&img, far.clone());
        let (_, mid) = stats(&img, 31..37);
        eprintln!(
            "{filter}: far rows mean {m:.4}, deviation {sd:.4}; middle rows deviation {mid:.4}"
        );
        seen.push((m, sd, mid));
    }
    let (ewa, tri, bil) = (seen[0], seen[1], seen[2]);
    assert!((ewa.0 - 0.5).abs() < 0.02 && ewa.1 < 0.03, "ewa {ewa:?}");
    assert!(
        (tri.0 - 0.5).abs() < 0.02 && tri.1 < 0.03,
        "trilinear {tri:?}"
    );
    assert!(bil.1 > 0.2, "bilinear should alias: {bil:?}");
    // Nearer (rows 31..37), where the footprint is long along the view but
    // narrow across it, EWA keeps the checks that trilinear's isotropic
    // footprint blurs away (measured: deviation 0.145 against 0.010).
    assert!(
        ewa.2 > 2.0 * tri.2 && ewa.2 > 0.1,
        "ewa {ewa:?} vs trilinear {tri:?}"
    );
}

/// A scene's hits carry the quadrics' (u, v) when some material has a
/// texture (texture lookups read them): the sphere's own (u, v), bit for
/// bit. When every material is constant nothing reads them, and the hits
/// leave them zero (the sphere's angles cost an `atan2` and an `acos`).
#[test]
fn scene_hits_carry_uv_where_a_texture_reads_them() {
    use nyquist_render::nyquist_scene::{BuiltShape, Ray};
    for textured in [false, true] {
        let mut b = SceneBuilder::new();
        b.film(8, 8)
            .look_at(Vec3::new(0.0, 0.0, 5.0), Vec3::ZERO, Vec3::Y)
            .perspective(40.0);
        let kd = if textured {
            b.texture(
                "checks",
                "spectrum",
                "checkerboard",
                params(&[]),
                Transform::IDENTITY,
            );
            ParamData::Texture("checks".into())
        } else {
            rgb(0.5, 0.5, 0.5)
        };
        let m = b.material("matte", params(&[("Kd", kd)]));
        b.shape(
            "sphere",
            params(&[("radius", float(1.0))]),
            Transform::IDENTITY,
            m,
        );
        let scene = Scene::build(&b.build()).unwrap();
        let BuiltShape::Single(sphere) = &scene.shapes[0] else {
            panic!("the sphere is one shape");
        };
        let ray = Ray::new(Vec3::new(0.3, 0.2, 5.0), -Vec3::Z);
        let own = sphere.intersect(&ray).unwrap();
        let hit = scene.intersect(&ray).unwrap();
        assert!(own.uv[0] > 0.0 && own.uv[1] > 0.0, "{:?}", own.uv);
        let want = if textured { own.uv } else { [0.0; 2] };
        assert_eq!(
            hit.uv.map(f32::to_bits),
            want.map(f32::to_bits),
            "textured: {textured}"
        );
        assert_eq!(
            (hit.p, hit.n, hit.dpdu, hit.t),
            (own.p, own.n, own.dpdu, own.t)
        );
    }
}
