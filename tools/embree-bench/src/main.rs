//! nyquist's BVH against Embree 3 (issue 17 item 4): the same triangles and
//! the same rays — camera rays from the scene's camera, shadow rays from the
//! camera hits to a square light beside the model, and cosine-distributed
//! bounce rays from the camera hits — traced one at a time on one thread
//! through `nyquist_scene::Bvh` and through Embree (`rtcIntersect1` /
//! `rtcOccluded1`, device with one build thread). Prints build times,
//! rays/s of both, their ratio, and how many rays agree (same hit or miss,
//! same t within 1e-4 relative; for shadow rays the same answer).
//!
//! nyquist's nearest-hit figure includes computing the full surface
//! interaction of the nearest hit (what its renderer needs); Embree's
//! returns t, barycentrics and ids only.
//!
//! Usage (from tools/embree-bench; needs Debian's libembree-dev 3.13.5):
//!
//!     cargo run --release -- [--size 512] [--passes 3] [SCENE.pbrt[:LEVELS] ...]
//!
//! `:LEVELS` Loop-subdivides the scene's meshes of at least 10,000
//! triangles that many times more first, as `nyquist bench --subdivide`
//! does (the 1M-triangle case: the Killeroo at 2).

use std::path::PathBuf;
use std::sync::Arc;
use std::time::{Duration, Instant};

use embree3::{
    BufferUsage, Config, Device, Format, GeometryKind, IntersectContext, Ray as ERay, RayHit,
    Scene as EScene,
};
use glam::Vec3;
use nyquist_pbrt::{ParseOptions, parse_file};
use nyquist_scene::mesh::loop_subdiv::weld;
use nyquist_scene::shapes::loop_subdivision_of;
use nyquist_scene::warp::coordinate_system;
use nyquist_scene::{BuiltShape, Bvh, Camera, Ray, TriangleMesh, create_camera, create_shape};

/// Share of rays on which both must find the same hit (issue 17: 99.99 %);
/// below it, by the hit-point criterion of [`Agreement::point`], the bench
/// exits with 1.
const MIN_AGREEMENT: f64 = 0.9999;

/// A small deterministic generator (SplitMix64) for jitter and directions.
struct Rng(u64);
impl Rng {
    fn next_f32(&mut self) -> f32 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
        (z >> 40) as f32 / (1u64 << 24) as f32
    }
}

/// One mesh's world-space vertices (shared where their bits agree) and triangles.
fn indexed(mesh: &TriangleMesh) -> (Vec<Vec3>, Vec<u32>) {
    let corners: Vec<Vec3> = (0..mesh.triangle_count() as u32)
        .flat_map(|t| mesh.triangle_vertices(t))
        .collect();
    let all: Vec<u32> = (0..corners.len() as u32).collect();
    weld(&corners, &all)
}

struct Loaded {
    name: String,
    meshes: Vec<Arc<TriangleMesh>>,
    camera: nyquist_scene::scene_desc::CameraDesc,
}

fn load(arg: &str) -> Result<Loaded, String> {
    let (path, levels) = match arg.rsplit_once(':') {
        Some((p, l)) if l.parse::<u32>().is_ok() => (p, l.parse::<u32>().unwrap()),
        _ => (arg, 0),
    };
    let parsed = parse_file(path, &ParseOptions::default()).map_err(|e| e.to_string())?;
    let desc = parsed.scene;
    let mut warnings = Vec::new();
    let mut meshes = Vec::new();
    for sd in &desc.shapes {
        // The same rewrite as `nyquist bench --subdivide`.
        let finer = match levels {
            0 => None,
            l => loop_subdivision_of(sd, l, 10_000).map_err(|e| e.to_string())?,
        };
        let sd = finer.as_ref().unwrap_or(sd);
        if let BuiltShape::Mesh(m) = create_shape(sd, &mut warnings).map_err(|e| e.to_string())? {
            meshes.push(m);
        }
    }
    let name = PathBuf::from(path)
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    Ok(Loaded {
        name: if levels > 0 {
            format!("{name} (Loop x{levels})")
        } else {
            name
        },
        meshes,
        camera: desc.camera,
    })
}

fn embree_scene<'a>(device: &Device, meshes: &[Arc<TriangleMesh>]) -> EScene<'a> {
    let mut scene = device.create_scene().expect("embree scene");
    for m in meshes {
        let (pos, idx) = indexed(m);
        let mut g = device
            .create_geometry(GeometryKind::TRIANGLE)
            .expect("embree geometry");
        g.set_new_buffer::<[f32; 3]>(BufferUsage::VERTEX, 0, Format::FLOAT3, 12, pos.len())
            .expect("vertex buffer")
            .copy_from_slice(&pos.iter().map(|p| p.to_array()).collect::<Vec<_>>());
        g.set_new_buffer::<[u32; 3]>(BufferUsage::INDEX, 0, Format::UINT3, 12, idx.len() / 3)
            .expect("index buffer")
            .copy_from_slice(
                &idx.chunks_exact(3)
                    .map(|c| [c[0], c[1], c[2]])
                    .collect::<Vec<_>>(),
            );
        let g = g.commit();
        scene.attach_geometry(&g);
    }
    scene.commit();
    scene
}

/// Rays of one kind, and whether they are shadow (any-hit) rays.
struct RaySet {
    kind: &'static str,
    rays: Vec<Ray>,
    shadow: bool,
}

fn make_rays(l: &Loaded, bvh: &Bvh, size: u32) -> Result<Vec<RaySet>, String> {
    let camera = create_camera(&l.camera, [size, size]).map_err(|e| e.to_string())?;
    let mut rng = Rng(17);
    let mut cam = Vec::new();
    for y in 0..size {
        for x in 0..size {
            let p = [x as f32 + rng.next_f32(), y as f32 + rng.next_f32()];
            if let Some((r, _)) = camera.generate_ray(p, [0.5, 0.5], 0.0) {
                cam.push(r);
            }
        }
    }
    let b = bvh.bounds();
    let ext = b.max - b.min;
    let light_c = b.max + ext * 0.1;
    let side = ext.length() * 0.2;
    let mut shadow = Vec::new();
    let mut bounce = Vec::new();
    for r in &cam {
        let Some(si) = bvh.intersect(r) else { continue };
        let target = light_c
            + Vec3::new(
                (rng.next_f32() - 0.5) * side,
                (rng.next_f32() - 0.5) * side,
                0.0,
            );
        shadow.push(si.spawn_ray_to(target));
        let n = if si.n.dot(r.d) > 0.0 { -si.n } else { si.n };
        let (s, t) = coordinate_system(n);
        let (u1, u2) = (rng.next_f32(), rng.next_f32());
        let (rad, phi) = (u1.sqrt(), 2.0 * std::f32::consts::PI * u2);
        let local = Vec3::new(rad * phi.cos(), rad * phi.sin(), (1.0 - u1).max(0.0).sqrt());
        bounce.push(si.spawn_ray(s * local.x + t * local.y + n * local.z));
    }
    Ok(vec![
        RaySet {
            kind: "camera",
            rays: cam,
            shadow: false,
        },
        RaySet {
            kind: "shadow",
            rays: shadow,
            shadow: true,
        },
        RaySet {
            kind: "bounce",
            rays: bounce,
            shadow: false,
        },
    ])
}

fn eray(r: &Ray) -> ERay {
    ERay::segment(r.o.to_array(), r.d.to_array(), 0.0, r.t_max)
}

/// How many rays of a set both find the same nearest hit (or the same
/// answer, for shadow rays), by two criteria.
#[derive(Clone, Copy)]
struct Agreement {
    /// The issue's: same t within 1e-4 relative (or both miss).
    t: usize,
    /// The same hit point within 1e-4 of its largest coordinate's
    /// magnitude (at least 1): on a ray that starts at coordinates of 400
    /// and hits at t = 0.1, one ulp of the coordinates is already 3e-4 of t.
    point: usize,
}

/// Best times of one ray set: nyquist's query, Embree's, and (nearest-hit
/// sets) nyquist's query that also builds the hit's surface interaction.
struct Times {
    nyquist: Duration,
    embree: Duration,
    with_interaction: Option<Duration>,
}

/// Traces `set` `passes` times through both (nearest-hit rays through
/// nyquist's `intersect_hit`, the counterpart of `rtcIntersect1`, and
/// through its `intersect`); the best times and the agreement.
fn trace(set: &RaySet, bvh: &Bvh, scene: &EScene, passes: usize) -> (Times, Agreement) {
    let n = set.rays.len();
    let mut ny_t = vec![f32::NAN; n];
    let mut full_t = vec![f32::NAN; n];
    let mut em_t = vec![f32::NAN; n];
    let mut best = Times {
        nyquist: Duration::MAX,
        embree: Duration::MAX,
        with_interaction: (!set.shadow).then_some(Duration::MAX),
    };
    for _ in 0..passes {
        let t0 = Instant::now();
        if set.shadow {
            for (r, out) in set.rays.iter().zip(ny_t.iter_mut()) {
                *out = if bvh.intersect_p(r) { 1.0 } else { 0.0 };
            }
        } else {
            for (r, out) in set.rays.iter().zip(ny_t.iter_mut()) {
                *out = bvh.intersect_hit(r).map_or(f32::INFINITY, |h| h.t);
            }
        }
        best.nyquist = best.nyquist.min(t0.elapsed());
        if let Some(full) = &mut best.with_interaction {
            let t0 = Instant::now();
            for (r, out) in set.rays.iter().zip(full_t.iter_mut()) {
                // The whole interaction kept (`black_box`): once inlined, the
                // fields a distance alone does not read would be left unbuilt.
                *out = bvh
                    .intersect(r)
                    .map_or(f32::INFINITY, |si| std::hint::black_box(si).t);
            }
            *full = (*full).min(t0.elapsed());
        }
        let t0 = Instant::now();
        if set.shadow {
            let mut ctx = IntersectContext::incoherent();
            for (r, out) in set.rays.iter().zip(em_t.iter_mut()) {
                let mut er = eray(r);
                *out = if scene.occluded(&mut ctx, &mut er) {
                    1.0
                } else {
                    0.0
                };
            }
        } else {
            let mut ctx = if set.kind == "camera" {
                IntersectContext::coherent()
            } else {
                IntersectContext::incoherent()
            };
            for (r, out) in set.rays.iter().zip(em_t.iter_mut()) {
                let mut rh = RayHit::from(eray(r));
                scene.intersect(&mut ctx, &mut rh);
                *out = if rh.hit.is_valid() {
                    rh.ray.tfar
                } else {
                    f32::INFINITY
                };
            }
        }
        best.embree = best.embree.min(t0.elapsed());
    }
    if !set.shadow {
        // Both nyquist queries find the same hits.
        let same = ny_t.iter().zip(&full_t).filter(|(a, b)| a == b).count();
        assert_eq!(same, n, "intersect_hit and intersect disagree");
    }
    let same_t = |a: f32, b: f32| {
        a == b || (a.is_finite() && b.is_finite() && (a - b).abs() <= 1e-4 * a.abs().max(b.abs()))
    };
    let same_point = |r: &Ray, a: f32, b: f32| {
        if !(a.is_finite() && b.is_finite()) {
            return a == b;
        }
        let scale = (r.o + r.d * a).abs().max_element().max(1.0);
        (a - b).abs() * r.d.length() <= 1e-4 * scale
    };
    let mut agree = Agreement { t: 0, point: 0 };
    for ((r, &a), &b) in set.rays.iter().zip(&ny_t).zip(&em_t) {
        agree.t += same_t(a, b) as usize;
        agree.point += (same_t(a, b) || (!set.shadow && same_point(r, a, b))) as usize;
    }
    (best, agree)
}

fn main() {
    let mut size = 512u32;
    let mut passes = 3usize;
    let mut work = false;
    let mut work_lines = Vec::new();
    let mut scenes = Vec::new();
    let mut args = std::env::args().skip(1);
    let count = |flag: &str, value: Option<String>| -> usize {
        match value.as_deref().map(str::parse::<usize>) {
            Some(Ok(n)) if n > 0 => n,
            _ => {
                eprintln!("{flag} needs a positive whole number, got {value:?}");
                std::process::exit(2)
            }
        }
    };
    while let Some(a) = args.next() {
        match a.as_str() {
            "--size" => size = count("--size", args.next()) as u32,
            "--passes" => passes = count("--passes", args.next()),
            "--work" => work = true,
            _ => scenes.push(a),
        }
    }
    if scenes.is_empty() {
        let shared = nyquist_scene::shared_folder().join("scenes");
        let shared = shared.display();
        scenes = vec![
            format!("{shared}/buddha/pbrt-v3/buddha.pbrt"),
            format!("{shared}/killeroo/pbrt-v3/killeroo-simple.pbrt"),
            format!("{shared}/killeroo/pbrt-v3/killeroo-simple.pbrt:2"),
        ];
    }
    let device = Device::with_config(Config {
        threads: 1,
        ..Config::default()
    })
    .expect("embree device (is libembree-dev installed?)");
    println!(
        "One thread, one ray at a time; {size}x{size} camera rays per scene, best of {passes} passes.\n"
    );
    println!(
        "| scene | triangles | build s nyquist | build s Embree | rays | count | nyquist Mrays/s | Embree Mrays/s | nyquist / Embree | with interaction Mrays/s | with interaction / Embree | same t | same point |"
    );
    println!("|---|---:|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|");
    let mut disagreements = Vec::new();
    for arg in &scenes {
        let l = match load(arg) {
            Ok(l) => l,
            Err(e) => {
                eprintln!("{arg}: {e}");
                std::process::exit(1);
            }
        };
        let shapes: Vec<BuiltShape> = l
            .meshes
            .iter()
            .map(|m| BuiltShape::Mesh(m.clone()))
            .collect();
        let tris: usize = l.meshes.iter().map(|m| m.triangle_count()).sum();
        let t0 = Instant::now();
        let bvh = Bvh::build(&shapes);
        let ny_build = t0.elapsed();
        let t0 = Instant::now();
        let escene = embree_scene(&device, &l.meshes);
        let em_build = t0.elapsed();
        let sets = make_rays(&l, &bvh, size).unwrap_or_else(|e| {
            eprintln!("{arg}: {e}");
            std::process::exit(1)
        });
        for set in &sets {
            if work && !set.shadow {
                let mut w = [[0u64; 2]; 2];
                for r in &set.rays {
                    for (k, by) in [false, true].into_iter().enumerate() {
                        let (n, l) = bvh.nearest_work(r, by);
                        w[k][0] += n as u64;
                        w[k][1] += l as u64;
                    }
                }
                let m = set.rays.len() as f64;
                work_lines.push(format!(
                    "{arg}, {} rays: per ray {:.2} nodes and {:.2} leaves tested in the tree's order, \
                     {:.2} and {:.2} nearest box first",
                    set.kind,
                    w[0][0] as f64 / m,
                    w[0][1] as f64 / m,
                    w[1][0] as f64 / m,
                    w[1][1] as f64 / m
                ));
            }
            let (times, agree) = trace(set, &bvh, &escene, passes);
            let (ny, em) = (times.nyquist, times.embree);
            if (agree.point as f64) < MIN_AGREEMENT * set.rays.len() as f64 {
                disagreements.push(format!(
                    "{} {} rays: only {} of {} find the same hit point",
                    l.name,
                    set.kind,
                    agree.point,
                    set.rays.len()
                ));
            }
            let n = set.rays.len() as f64;
            let rate = |d: Duration| n / d.as_secs_f64() / 1e6;
            let (full_rate, full_ratio) = match times.with_interaction {
                Some(f) => (
                    format!("{:.2}", rate(f)),
                    format!("{:.2}", f.as_secs_f64() / em.as_secs_f64()),
                ),
                None => ("".to_string(), "".to_string()),
            };
            println!(
                "| {} | {} | {:.3} | {:.3} | {} | {} | {:.2} | {:.2} | {:.2} | {} | {} | {:.4} % | {:.4} % |",
                l.name,
                tris,
                ny_build.as_secs_f64(),
                em_build.as_secs_f64(),
                set.kind,
                set.rays.len(),
                rate(ny),
                rate(em),
                ny.as_secs_f64() / em.as_secs_f64(),
                full_rate,
                full_ratio,
                100.0 * agree.t as f64 / n.max(1.0),
                100.0 * agree.point as f64 / n.max(1.0)
            );
        }
    }
    println!(
        "\nnyquist / Embree: time ratio (1 = as fast; above 1 nyquist is slower). Build times include Embree's \
         commit with one build thread. Nearest-hit rays: nyquist's intersect_hit returns what rtcIntersect1 does \
         (distance, primitive, barycentrics); `with interaction` is its intersect, which also builds the hit's \
         surface interaction (what its renderer uses)."
    );
    if !work_lines.is_empty() {
        println!("\nTraversal work of nyquist's nearest-hit queries (--work):");
        for l in &work_lines {
            println!("- {l}");
        }
    }
    if !disagreements.is_empty() {
        eprintln!(
            "nyquist and Embree disagree on more than {:.2} % of the rays:",
            100.0 * (1.0 - MIN_AGREEMENT)
        );
        for d in &disagreements {
            eprintln!("  {d}");
        }
        std::process::exit(1);
    }
}
