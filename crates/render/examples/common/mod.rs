//! Command-line handling shared by the examples: `SAMPLER FILTER OUT [SPP]`.

use nyquist_render::nyquist_scene::scene_desc::NamedDesc;
use nyquist_render::{RenderOptions, Scene, render, write_image};

/// Renders `scene` with the sampler and filter named on the command line
/// and writes the image; prints the summary.
pub fn run(name: &str, scene: &Scene) {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.len() < 3 {
        eprintln!(
            "usage: cargo run -p nyquist-render --example {name} -- SAMPLER FILTER OUT.(png|exr) [SPP]"
        );
        eprintln!(
            "  samplers: {}",
            nyquist_sampling::sampler_infos()
                .iter()
                .map(|i| i.name)
                .collect::<Vec<_>>()
                .join(", ")
        );
        eprintln!(
            "  filters: {}",
            nyquist_render::filter_infos()
                .iter()
                .map(|i| i.name)
                .collect::<Vec<_>>()
                .join(", ")
        );
        std::process::exit(2);
    }
    let spp = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(16);
    let opts = RenderOptions {
        sampler: Some(NamedDesc::new(&args[0])),
        spp: Some(spp),
        filter: Some(NamedDesc::new(&args[1])),
        progress: std::io::IsTerminal::is_terminal(&std::io::stderr()),
        ..Default::default()
    };
    match render(scene, &opts)
        .and_then(|r| write_image(&r.image, std::path::Path::new(&args[2])).map(|_| r))
    {
        Ok(r) => {
            for w in &scene.warnings {
                eprintln!("warning: {w}");
            }
            eprintln!(
                "{name}: {} x {} spp with {} / {} / {} -> {}\n{}",
                r.image.width * r.image.height,
                r.spp,
                r.sampler,
                r.filter,
                r.integrator,
                args[2],
                r.stats.summary()
            );
        }
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(1);
        }
    }
}
