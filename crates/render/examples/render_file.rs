//! Renders a pbrt scene file with a chosen sampler (a minimal stand-in for
//! the CLI, for checking the renderer): prints the sample-array dimensions.
//! `cargo run --release -p nyquist-render --example render_file -- SCENE SAMPLER SPP OUT [DOWNSCALE]`
use nyquist_render::nyquist_scene::scene_desc::NamedDesc;
use nyquist_render::{RenderOptions, Scene, render, write_image};

fn main() {
    let a: Vec<String> = std::env::args().skip(1).collect();
    if a.len() < 4 {
        eprintln!("usage: render_file SCENE SAMPLER SPP OUT [DOWNSCALE]");
        std::process::exit(2);
    }
    let parsed = match nyquist_pbrt::parse_file(&a[0], &Default::default()) {
        Ok(p) => p,
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(1);
        }
    };
    let scene = match Scene::build(&parsed.scene) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(1);
        }
    };
    for w in &scene.warnings {
        eprintln!("warning: {w}");
    }
    let down: u32 = a.get(4).and_then(|s| s.parse().ok()).unwrap_or(1);
    let res = scene.film.resolution;
    let opts = RenderOptions {
        sampler: Some(NamedDesc::new(&a[1])),
        spp: a[2].parse().ok(),
        resolution: Some([res[0] / down, res[1] / down]),
        progress: std::io::IsTerminal::is_terminal(&std::io::stderr()),
        ..Default::default()
    };
    match render(&scene, &opts)
        .and_then(|r| write_image(&r.image, std::path::Path::new(&a[3])).map(|_| r))
    {
        Ok(r) => {
            eprintln!(
                "{} {} spp, {} / {}; arrays at dimensions {:?}",
                r.sampler,
                r.spp,
                r.filter,
                r.integrator,
                &r.array_dimensions[..r.array_dimensions.len().min(4)]
            );
            eprintln!("{}", r.stats.summary());
        }
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(1);
        }
    }
}
