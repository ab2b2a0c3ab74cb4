//! The shared pbrt-v1 scenes, read by nyquist-pbrt and rendered here,
//! against pbrt-v1's own renders (`shared/references/pbrt-v1`, 64 spp):
//! block means, and the orientation of the image (pbrt-v1's LookAt is
//! mirrored relative to pbrt-v2 and later).

use crate::common;

use std::path::Path;

use nyquist_render::nyquist_scene::scene_desc::NamedDesc;
use nyquist_render::nyquist_scene::{SceneDescription, Transform};
use nyquist_render::{Image, RenderOptions, Scene, read_image, render};

fn load(scene: &str) -> (SceneDescription, Image) {
    let path = common::shared_file(&format!("scenes/{scene}"));
    let reference = common::shared_file(&format!(
        "references/pbrt-v1/{}-ld64.exr",
        Path::new(scene).file_stem().unwrap().to_string_lossy()
    ));
    let parsed = nyquist_pbrt::parse_file(&path, &nyquist_pbrt::ParseOptions::default()).unwrap();
    (parsed.scene, read_image(&reference).unwrap())
}

/// Mean of (r+g+b)/3 (`channel` `None`) or of one channel (`Some(0..3)`)
/// over `block`×`block` blocks of `img`, each channel clamped to [0, 1]
/// first (as displayed: the visible emitters, e.g. the Killeroo's light at
/// L = 2000, would otherwise decide the comparison).
fn channel_blocks(img: &Image, block: usize, channel: Option<usize>) -> Vec<f64> {
    let mut clamped = img.clone();
    for p in clamped.pixels.iter_mut() {
        for c in p.iter_mut().take(3) {
            *c = c.clamp(0.0, 1.0);
        }
    }
    let mut out = Vec::new();
    for by in 0..img.height / block {
        for bx in 0..img.width / block {
            let m = clamped.block_mean(bx * block, by * block, (bx + 1) * block, (by + 1) * block);
            out.push(match channel {
                Some(c) => m[c],
                None => (m[0] + m[1] + m[2]) / 3.0,
            });
        }
    }
    out
}

/// Relative RMS difference of block means and the ratio of the image means.
fn compare(ours: &Image, reference: &Image, block_ours: usize, block_ref: usize) -> (f64, f64) {
    compare_channel(ours, reference, block_ours, block_ref, None)
}

/// As [`compare`], of one channel or of the grey value.
fn compare_channel(
    ours: &Image,
    reference: &Image,
    block_ours: usize,
    block_ref: usize,
    channel: Option<usize>,
) -> (f64, f64) {
    let a = channel_blocks(ours, block_ours, channel);
    let b = channel_blocks(reference, block_ref, channel);
    assert_eq!(a.len(), b.len());
    let mb = b.iter().sum::<f64>() / b.len() as f64;
    let ma = a.iter().sum::<f64>() / a.len() as f64;
    let rms = (a
        .iter()
        .zip(&b)
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f64>()
        / a.len() as f64)
        .sqrt();
    (rms / mb, ma / mb)
}

fn mirrored(mut d: SceneDescription) -> SceneDescription {
    let s = Transform::scale(glam::Vec3::new(-1.0, 1.0, 1.0)).unwrap();
    d.camera.camera_to_world = d.camera.camera_to_world.then_after(&s);
    d
}

fn opts(scale: u32, full: [u32; 2], spp: u32) -> RenderOptions {
    RenderOptions {
        sampler: Some(NamedDesc::new("random")),
        spp: Some(spp),
        resolution: Some([full[0] / scale, full[1] / scale]),
        ..Default::default()
    }
}

#[test]
fn checkerboard_matches_pbrt_v1_and_its_orientation() {
    let (desc, reference) = load("checkerboard/pbrt-v1/checkerboard.pbrt");
    let scene = Scene::build(&desc).unwrap();
    let r = render(&scene, &opts(1, [200, 200], 16)).unwrap();
    let (rms, ratio) = compare(&r.image, &reference, 20, 20);
    let m = Scene::build(&mirrored(desc)).unwrap();
    let rm = render(&m, &opts(1, [200, 200], 16)).unwrap();
    let (rms_m, ratio_m) = compare(&rm.image, &reference, 20, 20);
    eprintln!(
        "checkerboard: block rel. RMS {rms:.4}, mean ratio {ratio:.4}; mirrored: {rms_m:.4}, {ratio_m:.4}"
    );
    assert!(rms < 0.05, "block means differ from pbrt-v1 by {rms}");
    assert!((ratio - 1.0).abs() < 0.02, "mean ratio {ratio}");
    assert!(
        rms_m > 3.0 * rms,
        "the mirrored image should not match: {rms_m} vs {rms}"
    );
}

#[test]
fn killeroo_matches_pbrt_v1() {
    let (desc, reference) = load("killeroo/pbrt-v1/killeroo-simple.pbrt");
    let scene = Scene::build(&desc).unwrap();
    let r = render(&scene, &opts(2, [300, 300], 4)).unwrap();
    let (rms, ratio) = compare(&r.image, &reference, 15, 30);
    let m = Scene::build(&mirrored(desc)).unwrap();
    let rm = render(&m, &opts(2, [300, 300], 4)).unwrap();
    let (rms_m, ratio_m) = compare(&rm.image, &reference, 15, 30);
    eprintln!(
        "killeroo: block rel. RMS {rms:.4}, mean ratio {ratio:.4}; mirrored: {rms_m:.4}, {ratio_m:.4}"
    );
    // 4 spp at half resolution: about 3% of the block RMS is noise.
    assert!(rms < 0.07, "block means differ from pbrt-v1 by {rms}");
    assert!((ratio - 1.0).abs() < 0.03, "mean ratio {ratio}");
    assert!(
        rms_m > 3.0 * rms,
        "the mirrored image should not match: {rms_m} vs {rms}"
    );
}

#[test]
fn spheres_over_plane_matches_pbrt_v1() {
    let (mut desc, reference) = load("spheres/pbrt-v1/spheres-over-plane.pbrt");
    // pbrt-v1 puts t = 0 at the image's top row (no flip); see textures::imagemap.
    for t in desc
        .textures
        .iter_mut()
        .filter(|t| t.desc.kind == "imagemap")
    {
        if !t.desc.params.contains("flipy") {
            t.desc
                .params
                .add(nyquist_render::nyquist_scene::params::Param::new(
                    "flipy",
                    nyquist_render::nyquist_scene::params::ParamData::Bool(vec![false]),
                    None,
                ));
        }
    }
    let scene = Scene::build(&desc).unwrap();
    // 638x383 -> 319x191 (the reference's last row is left out of the blocks).
    let r = render(&scene, &opts(2, [638, 383], 4)).unwrap();
    let (rms, ratio) = compare(&r.image, &reference, 11, 22);
    let m = Scene::build(&mirrored(desc.clone())).unwrap();
    let rm = render(&m, &opts(2, [638, 383], 4)).unwrap();
    let (rms_m, _) = compare(&rm.image, &reference, 11, 22);
    // The same with pbrt-v3's flipped image textures.
    for t in desc
        .textures
        .iter_mut()
        .filter(|t| t.desc.kind == "imagemap")
    {
        t.desc
            .params
            .add(nyquist_render::nyquist_scene::params::Param::new(
                "flipy",
                nyquist_render::nyquist_scene::params::ParamData::Bool(vec![true]),
                None,
            ));
    }
    let rf = render(&Scene::build(&desc).unwrap(), &opts(2, [638, 383], 4)).unwrap();
    let (rms_f, _) = compare(&rf.image, &reference, 11, 22);
    eprintln!(
        "spheres-over-plane: block rel. RMS {rms:.4}, mean ratio {ratio:.4}; mirrored: {rms_m:.4}; flipped texture: {rms_f:.4}"
    );
    // Known difference: pbrt-v1's render shows grey, noisy light under the
    // glass spheres where nyquist (and pbrt-v3's direct lighting) has black
    // shadows; mirror-sphere shadows, reflections, refractions and the
    // texture agree. Hence the wider tolerance here.
    assert!(rms < 0.18, "block means differ from pbrt-v1 by {rms}");
    assert!((ratio - 1.0).abs() < 0.08, "mean ratio {ratio}");
    assert!(
        rms_f > 1.5 * rms,
        "pbrt-v1 does not flip image textures: {rms_f} vs {rms}"
    );
    assert!(
        rms_m > 1.5 * rms,
        "the mirrored image should not match: {rms_m} vs {rms}"
    );
}

#[test]
fn buddha_with_bluepaint_matches_pbrt_v1() {
    let (desc, reference) = load("buddha/pbrt-v1/buddha.pbrt");
    // The unchanged scene (pbrt-v1's measured bluepaint, its lowdiscrepancy
    // sampler and box filter) at 16 spp, full resolution.
    let scene = Scene::build(&desc).unwrap();
    assert!(scene.warnings.is_empty(), "{:?}", scene.warnings);
    let r = render(
        &scene,
        &RenderOptions {
            spp: Some(16),
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(r.sampler, "lowdiscrepancy");
    assert_eq!((r.image.width, r.image.height), (256, 512));
    // Grey and per channel: the blue paint's colour is in the channels
    // (rendered as grey matte, the grey blocks were within 4.0 % but the red
    // channel's 16.5 % off).
    for (name, ch) in [
        ("grey", None),
        ("red", Some(0)),
        ("green", Some(1)),
        ("blue", Some(2)),
    ] {
        let (rms, ratio) = compare_channel(&r.image, &reference, 8, 8, ch);
        eprintln!("buddha {name}: 8x8 block rel. RMS {rms:.4}, mean ratio {ratio:.4}");
        // The tolerances are 3 % (mean) and 6 % (blocks); measured
        // 0.07 % and 0.31 % at most.
        assert!(
            rms < 0.02,
            "{name}: block means differ from pbrt-v1 by {rms}"
        );
        assert!((ratio - 1.0).abs() < 0.01, "{name}: mean ratio {ratio}");
    }
}
