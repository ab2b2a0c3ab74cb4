//! Renders a shared pbrt-v1 scene and writes it beside its pbrt-v1
//! reference as PNGs, with per-block ratios: a debugging aid for the
//! reference tests. `cargo run --release -p nyquist-render --example compare_ref -- killeroo/pbrt-v1/killeroo-simple.pbrt 4 /tmp/k`
use nyquist_render::nyquist_scene::scene_desc::NamedDesc;
use nyquist_render::{RenderOptions, Scene, read_image, render, write_image};

fn main() {
    let a: Vec<String> = std::env::args().skip(1).collect();
    let shared = nyquist_render::nyquist_scene::shared_folder();
    let scene_path = shared.join("scenes").join(&a[0]);
    let stem = scene_path
        .file_stem()
        .unwrap()
        .to_string_lossy()
        .to_string();
    let parsed = nyquist_pbrt::parse_file(&scene_path, &Default::default()).unwrap();
    let scene = Scene::build(&parsed.scene).unwrap();
    for w in &scene.warnings {
        eprintln!("warning: {w}");
    }
    let r = render(
        &scene,
        &RenderOptions {
            sampler: Some(NamedDesc::new("random")),
            spp: Some(a[1].parse().unwrap()),
            progress: true,
            ..Default::default()
        },
    )
    .unwrap();
    eprintln!("{}", r.stats.summary());
    write_image(
        &r.image,
        std::path::Path::new(&format!("{}_ours.png", a[2])),
    )
    .unwrap();
    write_image(
        &r.image,
        std::path::Path::new(&format!("{}_ours.exr", a[2])),
    )
    .unwrap();
    let reference = read_image(
        &shared
            .join("references/pbrt-v1")
            .join(format!("{stem}-ld64.exr")),
    )
    .unwrap();
    write_image(
        &reference,
        std::path::Path::new(&format!("{}_ref.png", a[2])),
    )
    .unwrap();
    if let Ok(c) = std::env::var("CROP") {
        let v: Vec<usize> = c.split(',').map(|x| x.parse().unwrap()).collect();
        for (img, tag) in [(&r.image, "ours"), (&reference, "ref")] {
            let (w, h) = (v[2] - v[0], v[3] - v[1]);
            let mut out = nyquist_render::Image::new(w * 4, h * 4, false);
            for y in 0..h * 4 {
                for x in 0..w * 4 {
                    out.pixels[y * w * 4 + x] = img.get(v[0] + x / 4, v[1] + y / 4);
                }
            }
            write_image(
                &out,
                std::path::Path::new(&format!("{}_{tag}_crop.png", a[2])),
            )
            .unwrap();
        }
    }
    let b = r.image.width / 8;
    for by in 0..r.image.height / b {
        let mut line = String::new();
        for bx in 0..8 {
            let o = r
                .image
                .block_mean(bx * b, by * b, (bx + 1) * b, (by + 1) * b);
            let f = reference.block_mean(bx * b, by * b, (bx + 1) * b, (by + 1) * b);
            line += &format!(
                "{:6.3}/{:6.3} ",
                (o[0] + o[1] + o[2]) / 3.0,
                (f[0] + f[1] + f[2]) / 3.0
            );
        }
        println!("{line}");
    }
}
