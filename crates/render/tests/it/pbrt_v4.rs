//! The shared pbrt-v4 scenes (`shared/scenes/pbrt-v4/*/nyq-test*.pbrt`), read
//! by nyquist-pbrt and rendered at 16 spp with the file's own settings
//! (zsobol, pbrt-v4's Gaussian filter, path/volpath), against pbrt-v4's own
//! renders (`shared/references/pbrt-v4`, 512 spp, spectral): the whole-image
//! mean within 3 % and the 8×8-block mean relative L1 within 6 %, on grey
//! values clipped at 10 (the Cornell box's glass sphere throws caustic
//! fireflies). Renders are at the reference's resolution: at a lower one the
//! clipped pixels around the visible emitters (the spheres of veach-mis and
//! killeroo-simple, the Cornell box's lamp) would change the figures.

use crate::common;

use nyquist_render::compare::{BlockComparison, compare_blocks};
use nyquist_render::nyquist_scene::scene_desc::NamedDesc;
use nyquist_render::{RenderOptions, Scene, read_image, render};

/// Renders `scene` (relative to shared/scenes/pbrt-v4) at `1/scale` of its
/// resolution with `opts`, and compares with `reference`.
fn check(
    scene: &str,
    reference: &str,
    scale: u32,
    clip: f32,
    opts: RenderOptions,
) -> Option<BlockComparison> {
    let shared = common::shared();
    let path = shared.join("scenes/pbrt-v4").join(scene);
    let reference = shared.join("references/pbrt-v4").join(reference);
    if !path.exists() || !reference.exists() {
        eprintln!("shared pbrt-v4 scenes not found; skipping");
        return None;
    }
    let parsed = nyquist_pbrt::parse_file(&path, &Default::default()).unwrap();
    assert_eq!(parsed.version, nyquist_pbrt::PbrtVersion::V4);
    let scene_built = Scene::build(&parsed.scene).unwrap();
    let res = scene_built.film.resolution;
    let opts = RenderOptions {
        resolution: Some([res[0] / scale, res[1] / scale]),
        ..opts
    };
    let r = render(&scene_built, &opts).unwrap();
    let reference = read_image(&reference).unwrap();
    let c = compare_blocks(&r.image, &reference, 8, clip).unwrap();
    eprintln!(
        "{scene}: {} spp {} {} {}, {}x{}: mean {:+.2} %, 8x8-block relative L1 {:.2} %",
        r.spp,
        r.sampler,
        r.filter,
        r.integrator,
        r.image.width,
        r.image.height,
        100.0 * c.mean_error,
        100.0 * c.block_rel_l1
    );
    Some(c)
}

fn assert_within(c: Option<BlockComparison>, mean: f64, l1: f64) {
    if let Some(c) = c {
        assert!(
            c.mean_error.abs() < mean,
            "mean off by {:.2} %",
            100.0 * c.mean_error
        );
        assert!(
            c.block_rel_l1 < l1,
            "block L1 {:.2} %",
            100.0 * c.block_rel_l1
        );
    }
}

#[test]
fn cornell_box_matches_pbrt_v4() {
    let c = check(
        "cornell-box/nyq-test.pbrt",
        "cornell-box-ref.exr",
        1,
        10.0,
        Default::default(),
    );
    assert_within(c, 0.03, 0.06);
}

#[test]
fn killeroo_coated_gold_matches_pbrt_v4() {
    let c = check(
        "killeroos/nyq-test.pbrt",
        "killeroos-ref.exr",
        1,
        10.0,
        Default::default(),
    );
    assert_within(c, 0.03, 0.06);
}

#[test]
fn killeroo_simple_matches_pbrt_v4() {
    let c = check(
        "killeroos/nyq-test-simple.pbrt",
        "killeroos-simple-ref.exr",
        1,
        10.0,
        Default::default(),
    );
    assert_within(c, 0.03, 0.06);
}

#[test]
fn veach_mis_matches_pbrt_v4() {
    let c = check(
        "veach-mis/nyq-test.pbrt",
        "veach-mis-ref.exr",
        1,
        10.0,
        Default::default(),
    );
    assert_within(c, 0.03, 0.06);
}

/// Every sampler of nyquist renders a pbrt-v4 scene (the coated gold
/// Killeroo, no emitter in view, at 64×48 and 16 spp): the whole-image
/// mean is within 5 % of pbrt-v4's (the noise of so few samples allows no
/// closer).
#[test]
fn every_sampler_renders_a_pbrt_v4_scene() {
    for info in nyquist_sampling::sampler_infos() {
        let opts = RenderOptions {
            sampler: Some(NamedDesc::new(info.name)),
            spp: Some(16),
            ..Default::default()
        };
        let c = check(
            "killeroos/nyq-test.pbrt",
            "killeroos-ref.exr",
            4,
            10.0,
            opts,
        );
        let Some(c) = c else { return };
        assert!(
            c.mean_error.abs() < 0.05,
            "{}: mean off by {:.2} %",
            info.name,
            100.0 * c.mean_error
        );
    }
}

/// The layered BSDF's random walks draw from hashes of their directions,
/// so a pbrt-v4 scene gives the same bits for any thread count.
#[test]
fn pbrt_v4_render_is_deterministic_across_threads() {
    let path = common::shared().join("scenes/pbrt-v4/killeroos/nyq-test.pbrt");
    if !path.exists() {
        return;
    }
    let parsed = nyquist_pbrt::parse_file(&path, &Default::default()).unwrap();
    let scene = Scene::build(&parsed.scene).unwrap();
    let run = |threads| {
        render(
            &scene,
            &RenderOptions {
                resolution: Some([32, 24]),
                spp: Some(4),
                threads: Some(threads),
                tile_size: 8,
                ..Default::default()
            },
        )
        .unwrap()
        .image
        .pixels
    };
    let a = run(1);
    assert!(a.iter().any(|p| p[0] > 0.0));
    assert!(a == run(3), "1 and 3 threads differ");
}

/// pbrt-v4's `infinite` light with an equal-area octahedral map: a map red
/// where its direction has z > 0 and blue below shows red looking along
/// +z and blue along −z.
#[test]
fn pbrt_v4_equal_area_environment_map_is_oriented() {
    use nyquist_render::lights::equal_area_square_to_sphere;
    let dir = tempfile::tempdir().unwrap();
    let n = 32;
    let mut img = nyquist_render::Image::new(n, n, false);
    for y in 0..n {
        for x in 0..n {
            let d = equal_area_square_to_sphere([
                (x as f32 + 0.5) / n as f32,
                (y as f32 + 0.5) / n as f32,
            ]);
            img.pixels[y * n + x] = if d.z > 0.0 {
                [2.0, 0.0, 0.0, 1.0]
            } else {
                [0.0, 0.0, 3.0, 1.0]
            };
        }
    }
    nyquist_render::write_image(&img, &dir.path().join("sky.exr")).unwrap();
    for (look, want) in [("0 0 1", [2.0, 0.0]), ("0 0 -1", [0.0, 3.0])] {
        let text = format!(
            "LookAt 0 0 0  {look}  0 1 0
             Camera \"perspective\" \"float fov\" [10]
             Film \"rgb\" \"integer xresolution\" [4] \"integer yresolution\" [4]
             Sampler \"zsobol\" \"integer pixelsamples\" [4]
             WorldBegin
             LightSource \"infinite\" \"string filename\" \"sky.exr\" \"float scale\" [1]"
        );
        let parsed =
            nyquist_pbrt::parse_str(&text, dir.path().join("env.pbrt"), &Default::default())
                .unwrap();
        let scene = Scene::build(&parsed.scene).unwrap();
        let r = render(&scene, &RenderOptions::default()).unwrap();
        let m = r.image.block_mean(0, 0, 4, 4);
        assert!(
            (m[0] - want[0]).abs() < 1e-3 && (m[2] - want[1]).abs() < 1e-3,
            "looking {look}: {m:?}"
        );
    }
}

/// `Film "rgb"`'s imaging ratio: exposure time (the camera's shutter
/// interval) × ISO / 100; pbrt-v3's `image` film has none.
#[test]
fn pbrt_v4_film_imaging_ratio() {
    let mean_of = |film: &str, camera: &str| {
        let text = format!(
            "LookAt 0 0 0  0 0 1  0 1 0
             Camera \"perspective\" \"float fov\" [10] {camera}
             Film {film} \"integer xresolution\" [4] \"integer yresolution\" [4]
             Sampler \"independent\" \"integer pixelsamples\" [4]
             WorldBegin
             LightSource \"infinite\" \"rgb L\" [0.5 0.5 0.5]"
        );
        let parsed =
            nyquist_pbrt::parse_str(&text, "/virtual/film.pbrt", &Default::default()).unwrap();
        let scene = Scene::build(&parsed.scene).unwrap();
        common::mean(&render(&scene, &RenderOptions::default()).unwrap().image)
    };
    let base = mean_of("\"rgb\"", "");
    assert!((base - 0.5).abs() < 1e-5, "{base}");
    assert!((mean_of("\"rgb\" \"float iso\" [400]", "") - 2.0).abs() < 1e-5);
    let half = mean_of(
        "\"rgb\"",
        "\"float shutteropen\" [0] \"float shutterclose\" [0.5]",
    );
    assert!((half - 0.25).abs() < 1e-5, "{half}");
    let v3 = mean_of(
        "\"image\"",
        "\"float shutteropen\" [0] \"float shutterclose\" [0.5]",
    );
    assert!((v3 - 0.5).abs() < 1e-5, "{v3}");
}
