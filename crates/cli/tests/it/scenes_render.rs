//! Every shared scene (../shared/scenes) and every shipped scene (scenes/)
//! parses, builds and renders at a small resolution with sane statistics:
//! no NaN or infinite pixel, and a mean radiance within a stated band of the
//! value recorded when this test was written (so a change in orientation,
//! light units, materials or textures shows up).

use std::path::PathBuf;

use nyquist_pbrt::{ParseOptions, parse_file};
use nyquist_render::{RenderOptions, Scene, render};
use nyquist_scene::shared_folder as shared;

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Renders `path` at `res` with 4 random samples per pixel and seed 7;
/// returns the mean of each channel.
fn mean_radiance(path: &PathBuf, res: [u32; 2]) -> [f64; 3] {
    let parsed = parse_file(path, &ParseOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    let scene = Scene::build(&parsed.scene).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let opts = RenderOptions {
        resolution: Some(res),
        spp: Some(4),
        sampler: Some(nyquist_scene::scene_desc::NamedDesc::new("random")),
        seed: 7,
        ..RenderOptions::default()
    };
    let result = render(&scene, &opts).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let img = &result.image;
    let mut sum = [0.0f64; 3];
    for y in 0..img.height {
        for x in 0..img.width {
            let p = img.get(x, y);
            for c in 0..3 {
                assert!(
                    p[c].is_finite(),
                    "{}: pixel ({x},{y}) is {:?}",
                    path.display(),
                    p
                );
                assert!(
                    p[c] >= 0.0,
                    "{}: negative pixel ({x},{y}) {:?}",
                    path.display(),
                    p
                );
                sum[c] += p[c] as f64;
            }
        }
    }
    let n = (img.width * img.height) as f64;
    [sum[0] / n, sum[1] / n, sum[2] / n]
}

/// Asserts each channel mean is within `rel` (relative) of `expected` (values
/// recorded from nyquist at the commit that added this test; the pbrt-v1
/// scenes were checked against pbrt-v1's own renders, see README),
/// with an absolute floor of 0.002 for nearly black channels.
fn assert_band(name: &str, got: [f64; 3], expected: [f64; 3], rel: f64) {
    for c in 0..3 {
        let tol = (expected[c].abs() * rel).max(0.002);
        assert!(
            (got[c] - expected[c]).abs() <= tol,
            "{name}: channel {c} mean {:.5} outside {:.5} ± {:.5} (all: {got:?})",
            got[c],
            expected[c],
            tol
        );
    }
}

macro_rules! scene_test {
    ($name:ident, $path:expr, $res:expr, $expected:expr) => {
        #[test]
        fn $name() {
            let got = mean_radiance(&$path, $res);
            println!("{}: {:?}", stringify!($name), got);
            assert_band(stringify!($name), got, $expected, 0.08);
        }
    };
}

scene_test!(
    checkerboard_v1,
    shared().join("scenes/checkerboard/pbrt-v1/checkerboard.pbrt"),
    [50, 50],
    [0.3959, 0.3959, 0.3959]
);
scene_test!(
    simple_v1,
    shared().join("scenes/checkerboard/pbrt-v1/simple.pbrt"),
    [50, 50],
    [0.1294, 0.0000, 0.1297]
);
scene_test!(
    spheres_over_plane_v1,
    shared().join("scenes/spheres/pbrt-v1/spheres-over-plane.pbrt"),
    [64, 38],
    [0.3082, 0.3082, 0.3082]
);
scene_test!(
    spheres_v2,
    shared().join("scenes/spheres/pbrt-v2/spheres-differentials-texfilt.pbrt"),
    [60, 30],
    [0.5503, 0.5503, 0.5503]
);
scene_test!(
    spheres_v3,
    shared().join("scenes/spheres/pbrt-v3/spheres-differentials-texfilt.pbrt"),
    [60, 30],
    [0.5465, 0.5465, 0.5465]
);
scene_test!(
    buddha_v1,
    shared().join("scenes/buddha/pbrt-v1/buddha.pbrt"),
    [32, 64],
    // bluepaint (pbrt-v1's measured material) since the v1gaps merge, was matte
    // [0.6373, 0.6626, 0.7385]; checked against pbrt-v1's render in nyquist-render's
    // references test buddha_with_bluepaint_matches_pbrt_v1.
    [0.5897, 0.6383, 0.7997]
);
scene_test!(
    arealight_sampling_v1,
    shared().join("scenes/buddha/pbrt-v1/arealight-sampling.pbrt"),
    [48, 48],
    [2.0925, 2.0977, 2.1132]
);
scene_test!(
    buddha_v3,
    shared().join("scenes/buddha/pbrt-v3/buddha.pbrt"),
    [30, 60],
    [0.4042, 0.3399, 0.3584]
);
scene_test!(
    killeroo_v1,
    shared().join("scenes/killeroo/pbrt-v1/killeroo-simple.pbrt"),
    [48, 48],
    [1.7475, 1.7485, 1.7962]
);
scene_test!(
    killeroo_v3,
    shared().join("scenes/killeroo/pbrt-v3/killeroo-simple.pbrt"),
    [48, 48],
    [1.8472, 1.8476, 1.9057]
);
scene_test!(
    shipped_checkerboard_horizon,
    repo().join("scenes/checkerboard-horizon.pbrt"),
    [64, 48],
    [0.5002, 0.5707, 0.7469]
);
scene_test!(
    shipped_glass_mirror_spheres,
    repo().join("scenes/glass-mirror-spheres.pbrt"),
    [80, 52],
    [0.1686, 0.1870, 0.2379]
);
scene_test!(
    shipped_soft_shadow_mesh,
    repo().join("scenes/soft-shadow-mesh.pbrt"),
    [64, 48],
    [0.1177, 0.1041, 0.1022]
);
scene_test!(
    shipped_simple_open,
    repo().join("scenes/simple-open.pbrt"),
    [64, 64],
    // Mitsuba 3.9.1 scalar_rgb's whole-image means of the same scene (tools/mitsuba-compare,
    // 512x512, 64 spp), an independent renderer's answer.
    MITSUBA_SIMPLE_OPEN
);

scene_test!(
    shipped_mesh_open,
    repo().join("scenes/mesh-open.pbrt"),
    [64, 64],
    // Mitsuba 3.9.1 scalar_rgb's whole-image means of the same scene (tools/mitsuba-compare
    // --scenes mesh-open, 512x512, 64 spp; nyquist's own render agreed within 0.2 %).
    [0.04826, 0.05580, 0.06826]
);

scene_test!(
    shipped_closed_box,
    repo().join("scenes/closed-box.pbrt"),
    [64, 64],
    // Mitsuba 3.9.1 scalar_rgb's whole-image means of the same room (tools/mitsuba-compare
    // --scenes closed-box, 512x512, 16 spp; nyquist's own render agreed within 0.04 %).
    [0.24369, 0.24364, 0.19734]
);

/// Whole-image channel means of `scenes/simple-open.pbrt` rendered by Mitsuba 3.9.1
/// `scalar_rgb` at 512×512 and 64 spp (`tools/mitsuba-compare`; nyquist's own render
/// agreed within 0.02 %).
const MITSUBA_SIMPLE_OPEN: [f64; 3] = [0.06233, 0.05096, 0.04813];
