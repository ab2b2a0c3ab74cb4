//! Determinism across thread counts, cancellation, NaN/Inf handling,
//! resolution limits and located errors.

use crate::common;

use std::sync::Arc;
use std::sync::atomic::AtomicBool;

use glam::Vec3;
use nyquist_render::builder::{SceneBuilder, float, int, params, rgb, string};
use nyquist_render::image_io::encode_exr;
use nyquist_render::nyquist_scene::Transform;
use nyquist_render::nyquist_scene::params::{ParamData, SourceLoc};
use nyquist_render::nyquist_scene::scene_desc::NamedDesc;
use nyquist_render::{RenderError, RenderOptions, Scene, render};

/// Glass and mirror spheres on a checkerboard under an area light and a
/// distant light: every integrator path (specular recursion, MIS, arrays).
fn spheres(integrator: &str) -> SceneBuilder {
    let mut b = SceneBuilder::new();
    b.film(40, 24)
        .look_at(Vec3::new(2.0, 2.0, 5.0), Vec3::new(0.0, -0.4, 0.0), Vec3::Y)
        .perspective(35.0);
    b.sampler("random", params(&[("pixelsamples", int(4))]));
    b.filter("mitchell", params(&[]));
    b.integrator(integrator, params(&[("maxdepth", int(6))]));
    b.texture(
        "c",
        "spectrum",
        "checkerboard",
        params(&[("uscale", float(20.0)), ("vscale", float(20.0))]),
        Transform::IDENTITY,
    );
    let ground = b.material("matte", params(&[("Kd", ParamData::Texture("c".into()))]));
    b.shape(
        "trianglemesh",
        params(&[
            (
                "P",
                ParamData::Point3(vec![
                    [-10.0, -1.0, -10.0],
                    [10.0, -1.0, -10.0],
                    [10.0, -1.0, 10.0],
                    [-10.0, -1.0, 10.0],
                ]),
            ),
            ("indices", ParamData::Int(vec![0, 2, 1, 0, 3, 2])),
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
    let black = b.material("matte", params(&[("Kd", rgb(0.0, 0.0, 0.0))]));
    b.shape_full(
        "disk",
        params(&[("radius", float(1.0))]),
        Transform::translate(Vec3::new(0.0, 4.0, 0.0))
            .then_after(&Transform::rotate(90.0, Vec3::X).unwrap()),
        black,
        Some(params(&[("L", rgb(3.0, 3.0, 3.0)), ("nsamples", int(2))])),
        false,
    );
    b.light(
        "distant",
        params(&[
            ("from", ParamData::Point3(vec![[1.0, 3.0, 1.0]])),
            ("L", rgb(0.5, 0.5, 0.5)),
        ]),
        Transform::IDENTITY,
    );
    b
}

#[test]
fn images_are_bit_identical_for_one_two_and_four_threads() {
    for integrator in ["directlighting", "path", "whitted"] {
        let scene = Scene::build(&spheres(integrator).build()).unwrap();
        let mut exrs = Vec::new();
        for threads in [1, 2, 4] {
            let r = render(
                &scene,
                &RenderOptions {
                    threads: Some(threads),
                    seed: 7,
                    tile_size: 8,
                    ..Default::default()
                },
            )
            .unwrap();
            assert!(!r.partial);
            assert_eq!(r.stats.threads, threads);
            assert!(
                common::mean(&r.image) > 0.01,
                "{integrator}: image is black"
            );
            exrs.push((
                r.image.pixels.clone(),
                encode_exr(&r.image).unwrap(),
                r.stats.rays,
            ));
        }
        for e in &exrs[1..] {
            assert!(
                e.0 == exrs[0].0,
                "{integrator}: pixels differ between thread counts"
            );
            assert!(
                e.1 == exrs[0].1,
                "{integrator}: EXR bytes differ between thread counts"
            );
            assert_eq!(e.2, exrs[0].2, "{integrator}: ray counts differ");
        }
        // And across runs; a different seed changes the noise.
        let again = render(
            &scene,
            &RenderOptions {
                threads: Some(2),
                seed: 7,
                tile_size: 8,
                ..Default::default()
            },
        )
        .unwrap();
        assert!(again.image.pixels == exrs[0].0);
        let other = render(
            &scene,
            &RenderOptions {
                threads: Some(2),
                seed: 8,
                tile_size: 8,
                ..Default::default()
            },
        )
        .unwrap();
        assert!(other.image.pixels != exrs[0].0);
    }
}

#[test]
fn cancellation_returns_a_partial_image() {
    let scene = Scene::build(&spheres("path").build()).unwrap();
    let cancel = Arc::new(AtomicBool::new(true));
    let r = render(
        &scene,
        &RenderOptions {
            cancel: Some(cancel),
            ..Default::default()
        },
    )
    .unwrap();
    assert!(r.partial);
    assert_eq!(r.stats.tiles_done, 0);
    assert!(r.stats.tiles_total > 0);
    assert!(
        r.stats.summary().contains("INTERRUPTED"),
        "{}",
        r.stats.summary()
    );
    assert!(r.image.pixels.iter().all(|p| p[0] == 0.0));
}

#[test]
fn nan_and_infinite_radiance_is_discarded_and_counted() {
    let mut b = SceneBuilder::new();
    b.film(6, 4)
        .look_at(Vec3::new(0.0, 1.0, 0.0), Vec3::ZERO, Vec3::Z)
        .camera("orthographic", params(&[]));
    b.integrator("directlighting", params(&[]));
    let m = b.material("matte", params(&[]));
    b.shape(
        "trianglemesh",
        params(&[
            (
                "P",
                ParamData::Point3(vec![
                    [-9.0, 0.0, -9.0],
                    [9.0, 0.0, -9.0],
                    [9.0, 0.0, 9.0],
                    [-9.0, 0.0, 9.0],
                ]),
            ),
            ("indices", ParamData::Int(vec![0, 1, 2, 2, 3, 0])),
        ]),
        Transform::IDENTITY,
        m,
    );
    b.light(
        "point",
        params(&[
            ("from", ParamData::Point3(vec![[0.0, 2.0, 0.0]])),
            ("I", rgb(f64::INFINITY, 1.0, 1.0)),
        ]),
        Transform::IDENTITY,
    );
    let scene = Scene::build(&b.build()).unwrap();
    let r = render(&scene, &RenderOptions::default()).unwrap();
    assert_eq!(r.stats.discarded, r.stats.samples);
    assert!(r.stats.samples == 6 * 4 * 4);
    assert!(
        r.image
            .pixels
            .iter()
            .all(|p| p.iter().all(|v| v.is_finite()))
    );
    assert!(
        r.stats
            .summary()
            .contains("96 sample(s) with NaN/Inf radiance discarded"),
        "{}",
        r.stats.summary()
    );
}

#[test]
fn absurd_resolutions_are_refused_before_allocating() {
    let scene = Scene::build(&spheres("path").build()).unwrap();
    let e = render(
        &scene,
        &RenderOptions {
            resolution: Some([100_000, 100_000]),
            ..Default::default()
        },
    )
    .unwrap_err();
    assert!(matches!(e, RenderError::Limit { .. }));
    assert!(
        e.to_string()
            .contains("exceeds the limit of 16384 pixels per axis"),
        "{e}"
    );
    let e = render(
        &scene,
        &RenderOptions {
            spp: Some(0),
            ..Default::default()
        },
    )
    .unwrap_err();
    assert!(e.to_string().contains("at least 1"), "{e}");
}

/// A directive written at scene.pbrt:7:1 (the reader locates both the
/// directive and its parameter set).
fn located(kind: &str, p: nyquist_render::nyquist_scene::ParamSet) -> NamedDesc {
    let mut d = NamedDesc::new(kind).with_params(p);
    d.loc = Some(SourceLoc {
        file: Arc::new("scene.pbrt".into()),
        line: 7,
        column: 1,
    });
    d.params.loc = d.loc.clone();
    d
}

#[test]
fn errors_carry_the_directive_location() {
    let b = spheres("path");
    let mut d = b.build();
    d.sampler = located("nosuchsampler", params(&[]));
    let scene = Scene::build(&d).unwrap();
    let e = render(&scene, &RenderOptions::default()).unwrap_err();
    assert!(
        e.to_string()
            .starts_with("scene.pbrt:7:1: unknown sampler \"nosuchsampler\""),
        "{e}"
    );
    let f = located("cubic", params(&[("tau", float(2.0))]));
    let e = render(
        &scene,
        &RenderOptions {
            filter: Some(f),
            ..Default::default()
        },
    )
    .unwrap_err();
    assert!(
        e.to_string().starts_with("scene.pbrt:7:1: unknown filter"),
        "{e}"
    );
    // An unknown material parameter, located at the directive.
    let m = located("plastic", params(&[("Kdd", rgb(1.0, 0.0, 0.0))]));
    let mut d = b.build();
    d.materials[1].desc = m;
    let e = Scene::build(&d).unwrap_err();
    assert!(
        e.to_string()
            .starts_with("scene.pbrt:7:1: unknown parameter \"rgb Kdd\""),
        "{e}"
    );
    // A sampler parameter of the wrong type is reported by the sampler, at the directive.
    let s = located("random", params(&[("pixelsamples", string("many"))]));
    let mut d = b.build();
    d.sampler = s;
    let e = render(&Scene::build(&d).unwrap(), &RenderOptions::default()).unwrap_err();
    assert!(
        e.to_string().starts_with("scene.pbrt:7:1:") && e.to_string().contains("pixelsamples"),
        "{e}"
    );
}

#[test]
fn crop_window_renders_the_same_pixels() {
    let scene = Scene::build(&spheres("directlighting").build()).unwrap();
    let full = render(
        &scene,
        &RenderOptions {
            seed: 3,
            ..Default::default()
        },
    )
    .unwrap();
    let crop = render(
        &scene,
        &RenderOptions {
            seed: 3,
            crop_window: Some([0.25, 0.75, 0.5, 1.0]),
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(crop.pixel_bounds.min, [10, 12]);
    assert_eq!((crop.image.width, crop.image.height), (20, 12));
    // The same samples reach the cropped pixels (samples depend on pixel and
    // seed only); only the order of the tile sums differs (other tile origins).
    for y in 0..12 {
        for x in 0..20 {
            let (a, b) = (crop.image.get(x, y), full.image.get(x + 10, y + 12));
            for c in 0..3 {
                assert!(
                    (a[c] - b[c]).abs() <= 1e-5 * b[c].abs().max(1e-3),
                    "{a:?} vs {b:?}"
                );
            }
        }
    }
}

/// The best-candidate sampler tiles the image with its pattern, so a pixel
/// receives `pixel_sample_count()` samples (spp on average): the render loop
/// must take exactly those, no more and no fewer.
#[test]
fn best_candidate_pixels_take_their_real_sample_counts() {
    use nyquist_sampling::{ParamValue, SamplerContext, SamplerParams, create_sampler};
    let scene = Scene::build(&spheres("directlighting").build()).unwrap();
    let opts = RenderOptions {
        sampler: Some(NamedDesc::new("bestcandidate")),
        spp: Some(1),
        ..RenderOptions::default()
    };
    let result = render(&scene, &opts).unwrap();
    // The pixels that were sampled: the film plus the filter's reach.
    let b = result.pixel_bounds;
    let r = 2; // mitchell's radius
    let params = SamplerParams::new().with("pixelsamples", ParamValue::Int(1));
    let ctx = SamplerContext {
        resolution: [40, 24],
        seed: 0,
    };
    let mut s = create_sampler("bestcandidate", &params, ctx).unwrap();
    let mut expected = 0u64;
    let mut empty = 0;
    for y in b.min[1] - r..b.max[1] + r {
        for x in b.min[0] - r..b.max[0] + r {
            s.start_pixel([x, y]);
            expected += s.pixel_sample_count() as u64;
            empty += (s.pixel_sample_count() == 0) as u32;
        }
    }
    assert!(
        empty > 0,
        "at 1 spp some best-candidate pixels receive no sample"
    );
    assert_eq!(result.stats.samples, expected);
}
