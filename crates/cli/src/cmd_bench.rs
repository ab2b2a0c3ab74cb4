//! `nyquist bench`: time reading, building and rendering scenes, count rays
//! by kind, measure peak memory and thread scaling; with `--compare PROGRAM`
//! run a pbrt binary the user has on the same files, alternately with
//! nyquist, and print the ratios of wall times.
//!
//! Every figure is a median over `--runs` runs (min and max shown where the
//! spread matters); 1-thread and all-threads renders alternate, as do
//! nyquist and the peer, so that a load that changes during the run hits
//! both alike.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

use nyquist_pbrt::{ParseOptions, parse_file};
use nyquist_render::{RenderOptions, RenderStats, Scene, render};
use nyquist_scene::shapes::loop_subdivision_of;
use nyquist_scene::{Bvh, SceneDescription};

/// The shared pbrt scenes the bench renders by default (relative to the
/// shared folder), one per scene family.
pub const SHARED_SCENES: &[&str] = &[
    "checkerboard/pbrt-v1/checkerboard.pbrt",
    "killeroo/pbrt-v3/killeroo-simple.pbrt",
    "buddha/pbrt-v3/buddha.pbrt",
    "spheres/pbrt-v3/spheres-differentials-texfilt.pbrt",
    "pbrt-v4/cornell-box/nyq-test.pbrt",
    "pbrt-v4/killeroos/nyq-test-simple.pbrt",
    "pbrt-v4/veach-mis/nyq-test.pbrt",
];

/// Arguments of `nyquist bench`.
#[derive(clap::Args, Debug)]
pub struct BenchArgs {
    /// Scene files or folders (every .pbrt file in a folder); default: the
    /// shipped scenes (scenes/) and, if present, the shared scenes listed in
    /// the README (../shared/scenes, or $NYQUIST_SHARED/scenes).
    pub scenes: Vec<PathBuf>,
    /// Longest side of the film in pixels (the aspect ratio is kept; a
    /// smaller film is not enlarged).
    #[arg(long, default_value_t = 256)]
    pub size: u32,
    /// Samples per pixel (default 8; with --full, the scene's own).
    #[arg(long)]
    pub spp: Option<u32>,
    /// Render at the scene's own resolution (and spp unless --spp is given).
    #[arg(long)]
    pub full: bool,
    /// Runs per configuration; figures are medians (min/max for ratios).
    #[arg(long, default_value_t = 3)]
    pub runs: usize,
    /// Threads of the "all threads" renders (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Skip the 1-thread renders (no scaling column).
    #[arg(long)]
    pub no_scaling: bool,
    /// A pbrt-v3 or pbrt-v4 binary: render each scene file as written with
    /// it and with `nyquist render`, alternately, and print the time ratios.
    #[arg(long, value_name = "PROGRAM")]
    pub compare: Option<PathBuf>,
    /// Also write the table as CSV (one row per scene, seconds and counts).
    #[arg(long)]
    pub csv: Option<PathBuf>,
    /// After each scene, bench it again with its meshes of at least 10,000
    /// triangles Loop-subdivided this many times (comma-separated, e.g.
    /// `1,2`: 4× and 16× the triangles), to see how time and memory grow
    /// with the triangle count. A level at which no mesh qualifies is skipped.
    #[arg(long, value_delimiter = ',', value_name = "LEVELS")]
    pub subdivide: Vec<u32>,
}

/// Meshes with fewer triangles than this are left alone by `--subdivide`.
pub const SUBDIVIDE_MIN_TRIANGLES: usize = 10_000;

/// One scene's measurements.
struct Row {
    name: String,
    resolution: [u32; 2],
    spp: u32,
    /// Primitives in the BVH.
    primitives: usize,
    /// Bytes of the meshes and the BVH.
    geometry_bytes: usize,
    read: Duration,
    /// Scene::build: shapes, textures, lights and the BVH.
    setup: Duration,
    bvh: Duration,
    /// All-threads renders.
    stats: RenderStats,
    render_all: Duration,
    render_one: Option<Duration>,
    peak_kib: Option<u64>,
    peak_is_process: bool,
}

/// Runs `nyquist bench`.
pub fn run(args: BenchArgs) -> Result<(), String> {
    if args.runs == 0 {
        return Err("--runs must be at least 1".into());
    }
    if args.size == 0 {
        return Err("--size must be at least 1".into());
    }
    if args.spp == Some(0) {
        return Err("--spp must be at least 1".into());
    }
    if args.threads == Some(0) {
        return Err("--threads must be at least 1".into());
    }
    if let Some(&l) = args.subdivide.iter().find(|&&l| l == 0 || l > 4) {
        return Err(format!(
            "--subdivide {l}: levels must be 1 to 4 (each level makes 4× the triangles; the scene as written is always benched)"
        ));
    }
    let files = scene_files(&args.scenes)?;
    if files.is_empty() {
        return Err(
            "no scene files found (give files or folders, or run from the repository)".into(),
        );
    }
    if let Some(program) = &args.compare {
        return compare(program, &files, &args);
    }
    let threads = args.threads.unwrap_or_else(available_threads);
    let spp = if args.full {
        args.spp
    } else {
        Some(args.spp.unwrap_or(8))
    };
    eprintln!(
        "nyquist bench: {} scene(s), {}, {}, {} run(s) each, {} thread(s){}",
        files.len(),
        if args.full {
            "scene resolution".to_string()
        } else {
            format!("longest side {} px", args.size)
        },
        match spp {
            Some(n) => format!("{n} spp"),
            None => "scene spp".to_string(),
        },
        args.runs,
        threads,
        if args.no_scaling { "" } else { " and 1 thread" }
    );
    let mut rows = Vec::new();
    for file in &files {
        let (desc, read) = read_scene(file, args.runs)?;
        let row = bench_scene(display_name(file), file, &desc, read, &args, spp, threads)?;
        eprintln!("  {}: done", row.name);
        rows.push(row);
        for &levels in &args.subdivide {
            let Some(finer) = subdivided(&desc, levels).map_err(|e| e.to_string())? else {
                eprintln!(
                    "  {}: no mesh of {SUBDIVIDE_MIN_TRIANGLES} triangles or more to subdivide",
                    display_name(file)
                );
                break;
            };
            let name = format!("{} (Loop ×{levels})", display_name(file));
            let row = bench_scene(name, file, &finer, read, &args, spp, threads)?;
            eprintln!("  {}: done", row.name);
            rows.push(row);
        }
    }
    let table = format_table(&rows, threads);
    crate::print_stdout(&table);
    if let Some(path) = &args.csv {
        write_atomic(path, &format_csv(&rows, threads))?;
    }
    Ok(())
}

/// Threads rayon's global pool uses (all cores).
fn available_threads() -> usize {
    std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1)
}

/// The scene files to run: the arguments (folders expanded to their .pbrt
/// files, sorted), or the default set.
fn scene_files(args: &[PathBuf]) -> Result<Vec<PathBuf>, String> {
    let mut files = Vec::new();
    if args.is_empty() {
        files.extend(pbrt_files_in(Path::new("scenes"))?);
        let shared = nyquist_scene::shared_folder().join("scenes");
        for rel in SHARED_SCENES {
            let p = shared.join(rel);
            if p.is_file() {
                files.push(p);
            }
        }
        return Ok(files);
    }
    for a in args {
        if a.is_dir() {
            files.extend(pbrt_files_in(a)?);
        } else if a.is_file() {
            files.push(a.clone());
        } else {
            return Err(format!("{}: no such file or folder", a.display()));
        }
    }
    Ok(files)
}

/// The .pbrt files directly in `dir`, sorted by name (none if it does not exist).
fn pbrt_files_in(dir: &Path) -> Result<Vec<PathBuf>, String> {
    if !dir.is_dir() {
        return Ok(Vec::new());
    }
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(|e| format!("{}: {e}", dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.is_file() && p.extension().is_some_and(|e| e == "pbrt"))
        .collect();
    v.sort();
    Ok(v)
}

/// A short name for the table: the file's path below `scenes/`, else its last three components.
fn display_name(path: &Path) -> String {
    let comps: Vec<String> = path
        .components()
        .map(|c| c.as_os_str().to_string_lossy().into_owned())
        .collect();
    if let Some(i) = comps.iter().rposition(|c| c == "scenes") {
        return comps[i + 1..].join("/");
    }
    let n = comps.len();
    comps[n.saturating_sub(3)..].join("/")
}

/// The film resolution for the bench: the scene's, scaled down so that its
/// longest side is `size` (rounded, at least 1), unless `full`.
pub fn bench_resolution(scene: [u32; 2], size: u32, full: bool) -> [u32; 2] {
    let long = scene[0].max(scene[1]);
    if full || long <= size {
        return scene;
    }
    let s = size as f64 / long as f64;
    [
        ((scene[0] as f64 * s).round() as u32).max(1),
        ((scene[1] as f64 * s).round() as u32).max(1),
    ]
}

/// Resets the process's peak resident set (Linux `clear_refs` 5); false where unsupported.
fn reset_peak_memory() -> bool {
    std::fs::write("/proc/self/clear_refs", "5").is_ok()
}

/// The process's peak resident set in KiB (`VmHWM`), where the system tells it.
fn peak_memory_kib() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    line.split_whitespace().nth(1)?.parse().ok()
}

fn median(v: &mut [Duration]) -> Duration {
    v.sort();
    v[v.len() / 2]
}

/// Parses `file` `runs` times: its description and the median read time.
fn read_scene(file: &Path, runs: usize) -> Result<(SceneDescription, Duration), String> {
    let mut reads = Vec::new();
    let mut parsed = None;
    for _ in 0..runs {
        let t = Instant::now();
        let p = parse_file(file, &ParseOptions::default()).map_err(|e| e.to_string())?;
        reads.push(t.elapsed());
        parsed = Some(p);
    }
    Ok((parsed.expect("at least one run").scene, median(&mut reads)))
}

/// The scene with every mesh of at least [`SUBDIVIDE_MIN_TRIANGLES`]
/// triangles (instanced objects' too) replaced by its Loop subdivision of
/// `levels` levels; `None` if no mesh is that large.
fn subdivided(
    desc: &SceneDescription,
    levels: u32,
) -> Result<Option<SceneDescription>, nyquist_scene::ParamError> {
    let mut out = desc.clone();
    let mut changed = false;
    let shapes = out
        .shapes
        .iter_mut()
        .chain(out.objects.iter_mut().flat_map(|o| o.shapes.iter_mut()));
    for sd in shapes {
        if let Some(finer) = loop_subdivision_of(sd, levels, SUBDIVIDE_MIN_TRIANGLES)? {
            *sd = finer;
            changed = true;
        }
    }
    Ok(changed.then_some(out))
}

fn bench_scene(
    name: String,
    file: &Path,
    desc: &SceneDescription,
    read: Duration,
    args: &BenchArgs,
    spp: Option<u32>,
    threads: usize,
) -> Result<Row, String> {
    let peak_reset = reset_peak_memory();
    let mut setups = Vec::new();
    let mut scene = None;
    for _ in 0..args.runs {
        drop(scene.take());
        let t = Instant::now();
        let s = Scene::build(desc).map_err(|e| format!("{}: {e}", file.display()))?;
        setups.push(t.elapsed());
        scene = Some(s);
    }
    let scene = scene.expect("at least one run");
    let mut bvhs = Vec::new();
    for _ in 0..args.runs {
        let t = Instant::now();
        let bvh = Bvh::build(&scene.shapes);
        bvhs.push(t.elapsed());
        drop(bvh);
    }
    let resolution = bench_resolution(scene.film.resolution, args.size, args.full);
    let opts = |n: usize| RenderOptions {
        resolution: Some(resolution),
        spp,
        threads: Some(n),
        ..RenderOptions::default()
    };
    let mut all = Vec::new();
    let mut one = Vec::new();
    let mut stats = None;
    let mut spp_used = 0;
    for _ in 0..args.runs {
        if !args.no_scaling {
            let r = render(&scene, &opts(1)).map_err(|e| format!("{}: {e}", file.display()))?;
            one.push(r.stats.time);
        }
        let r = render(&scene, &opts(threads)).map_err(|e| format!("{}: {e}", file.display()))?;
        all.push(r.stats.time);
        spp_used = r.spp;
        if let Some(s) = &stats {
            let s: &RenderStats = s;
            if s.rays != r.stats.rays || s.samples != r.stats.samples {
                return Err(format!(
                    "{}: two renders of the same scene counted different rays or samples",
                    file.display()
                ));
            }
        }
        stats = Some(r.stats);
    }
    let mut stats = stats.expect("at least one run");
    let render_all = median(&mut all);
    stats.time = render_all;
    Ok(Row {
        name,
        resolution,
        spp: spp_used,
        primitives: scene.bvh.primitive_count(),
        geometry_bytes: geometry_bytes(&scene),
        read,
        setup: median(&mut setups),
        bvh: median(&mut bvhs),
        stats,
        render_all,
        render_one: (!one.is_empty()).then(|| median(&mut one)),
        peak_kib: peak_memory_kib(),
        peak_is_process: !peak_reset,
    })
}

/// Bytes of a scene's triangle meshes (each once) and its BVH.
fn geometry_bytes(scene: &Scene) -> usize {
    let mut meshes: Vec<*const nyquist_scene::shapes::TriangleMesh> = Vec::new();
    let mut bytes = scene.bvh.memory_bytes();
    for s in &scene.shapes {
        if let nyquist_scene::shapes::BuiltShape::Mesh(m) = s {
            let p = std::sync::Arc::as_ptr(m);
            if !meshes.contains(&p) {
                meshes.push(p);
                bytes += m.memory_bytes();
            }
        }
    }
    bytes
}

fn per_second(n: u64, t: Duration) -> f64 {
    let s = t.as_secs_f64();
    if s > 0.0 { n as f64 / s } else { 0.0 }
}

/// A count per second in millions, two decimals.
fn mega(n: u64, t: Duration) -> String {
    format!("{:.2}", per_second(n, t) / 1e6)
}

fn ms(t: Duration) -> String {
    format!("{:.1}", t.as_secs_f64() * 1e3)
}

/// The table printed on stdout (Markdown, so it pastes into notes).
fn format_table(rows: &[Row], threads: usize) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "| scene | resolution | spp | primitives | B/prim | read ms | setup ms | BVH ms | render s ({threads} thr) | render s (1 thr) | scaling | Msamples/s | camera Mrays/s | shadow Mrays/s | secondary Mrays/s | peak MB |"
    );
    let _ = writeln!(
        out,
        "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
    );
    for r in rows {
        let t = r.render_all;
        let _ = writeln!(
            out,
            "| {} | {}x{} | {} | {} | {:.0} | {} | {} | {} | {:.3} | {} | {} | {} | {} | {} | {} | {} |",
            r.name,
            r.resolution[0],
            r.resolution[1],
            r.spp,
            r.primitives,
            r.geometry_bytes as f64 / r.primitives.max(1) as f64,
            ms(r.read),
            ms(r.setup),
            ms(r.bvh),
            t.as_secs_f64(),
            r.render_one
                .map(|d| format!("{:.3}", d.as_secs_f64()))
                .unwrap_or_else(|| "-".into()),
            r.render_one
                .map(|d| format!("{:.2}", d.as_secs_f64() / t.as_secs_f64().max(1e-9)))
                .unwrap_or_else(|| "-".into()),
            mega(r.stats.samples, t),
            mega(r.stats.rays.camera, t),
            mega(r.stats.rays.shadow, t),
            mega(r.stats.rays.secondary, t),
            r.peak_kib
                .map(|k| format!(
                    "{:.1}{}",
                    k as f64 / 1024.0,
                    if r.peak_is_process { "*" } else { "" }
                ))
                .unwrap_or_else(|| "-".into()),
        );
    }
    let _ = writeln!(
        out,
        "\nB/prim: bytes of the triangle meshes and the BVH per BVH primitive; read: parsing the file and its includes; setup: shapes, textures, lights and BVH; BVH: the BVH build alone;"
    );
    let _ = writeln!(
        out,
        "render: the tile loop (median of the runs); scaling: 1-thread time / {threads}-thread time; peak: the process's peak resident set while reading, building and rendering the scene{}.",
        if rows.iter().any(|r| r.peak_is_process) {
            " (* = since the process started: this system cannot reset the peak)"
        } else {
            ""
        }
    );
    out
}

/// The CSV written by `--csv`: seconds, counts and KiB, one row per scene.
fn format_csv(rows: &[Row], threads: usize) -> String {
    let mut out = String::from(
        "scene,width,height,spp,primitives,geometry_bytes,read_s,setup_s,bvh_s,render_s,render_1thread_s,threads,samples,camera_rays,shadow_rays,secondary_rays,samples_per_s,camera_rays_per_s,shadow_rays_per_s,secondary_rays_per_s,peak_kib\n",
    );
    for r in rows {
        let t = r.render_all;
        let _ = writeln!(
            out,
            "{},{},{},{},{},{},{:.6},{:.6},{:.6},{:.6},{},{},{},{},{},{},{:.1},{:.1},{:.1},{:.1},{}",
            r.name,
            r.resolution[0],
            r.resolution[1],
            r.spp,
            r.primitives,
            r.geometry_bytes,
            r.read.as_secs_f64(),
            r.setup.as_secs_f64(),
            r.bvh.as_secs_f64(),
            t.as_secs_f64(),
            r.render_one
                .map(|d| format!("{:.6}", d.as_secs_f64()))
                .unwrap_or_default(),
            threads,
            r.stats.samples,
            r.stats.rays.camera,
            r.stats.rays.shadow,
            r.stats.rays.secondary,
            per_second(r.stats.samples, t),
            per_second(r.stats.rays.camera, t),
            per_second(r.stats.rays.shadow, t),
            per_second(r.stats.rays.secondary, t),
            r.peak_kib.map(|k| k.to_string()).unwrap_or_default(),
        );
    }
    out
}

/// Writes `text` to `path` through a temporary file and a rename.
fn write_atomic(path: &Path, text: &str) -> Result<(), String> {
    let tmp = path.with_extension("csv.tmp");
    std::fs::write(&tmp, text).map_err(|e| format!("{}: {e}", tmp.display()))?;
    std::fs::rename(&tmp, path).map_err(|e| format!("{}: {e}", path.display()))
}

/// Wall time of one child process run to completion; its error output on failure.
fn time_process(mut cmd: Command) -> Result<Duration, String> {
    cmd.stdout(std::process::Stdio::null());
    cmd.stderr(std::process::Stdio::piped());
    let t = Instant::now();
    let out = cmd
        .output()
        .map_err(|e| format!("cannot run {:?}: {e}", cmd.get_program()))?;
    let elapsed = t.elapsed();
    if out.status.success() {
        Ok(elapsed)
    } else {
        let err = String::from_utf8_lossy(&out.stderr);
        let first = err
            .lines()
            .rev()
            .find(|l| !l.trim().is_empty())
            .unwrap_or("");
        Err(format!("{} ({first})", out.status))
    }
}

/// min / median / max of `v`, three decimals.
fn spread(v: &mut [f64]) -> String {
    v.sort_by(f64::total_cmp);
    format!(
        "{:.3} / {:.3} / {:.3}",
        v[0],
        v[v.len() / 2],
        v[v.len() - 1]
    )
}

/// `--compare PROGRAM`: each scene file as written (its own resolution and
/// spp), rendered by `nyquist render` and by PROGRAM as whole processes
/// (reading included), alternating which goes first.
fn compare(program: &Path, files: &[PathBuf], args: &BenchArgs) -> Result<(), String> {
    let exe =
        std::env::current_exe().map_err(|e| format!("cannot find the nyquist binary: {e}"))?;
    let tmp = std::env::temp_dir().join(format!("nyquist-bench-{}", std::process::id()));
    std::fs::create_dir_all(&tmp).map_err(|e| format!("{}: {e}", tmp.display()))?;
    let ny_out = tmp.join("nyquist.exr");
    let peer_out = tmp.join("peer.exr");
    eprintln!(
        "nyquist bench --compare {}: {} scene(s) as written (their own resolution and spp), {} alternated run(s) each",
        program.display(),
        files.len(),
        args.runs
    );
    let mut out = String::new();
    let _ = writeln!(
        out,
        "| scene | nyquist s (median) | {} s (median) | nyquist / peer: min / median / max |",
        program
            .file_name()
            .map(|n| n.to_string_lossy())
            .unwrap_or_default()
    );
    let _ = writeln!(out, "|---|---:|---:|---|");
    for file in files {
        let nyquist_cmd = || {
            let mut c = Command::new(&exe);
            c.arg("render")
                .arg(file)
                .arg("-o")
                .arg(&ny_out)
                .arg("--quiet");
            if let Some(n) = args.threads {
                c.arg("--threads").arg(n.to_string());
            }
            c
        };
        let peer_cmd = || {
            let mut c = Command::new(program);
            c.arg("--quiet").arg("--outfile").arg(&peer_out);
            if let Some(n) = args.threads {
                c.arg("--nthreads").arg(n.to_string());
            }
            c.arg(file);
            c
        };
        let mut ny = Vec::new();
        let mut peer = Vec::new();
        let mut failure = None;
        for run in 0..args.runs {
            let (a, b) = if run % 2 == 0 {
                (time_process(nyquist_cmd()), time_process(peer_cmd()))
            } else {
                let b = time_process(peer_cmd());
                (time_process(nyquist_cmd()), b)
            };
            match (a, b) {
                (Ok(a), Ok(b)) => {
                    ny.push(a);
                    peer.push(b);
                }
                (Err(e), _) => {
                    failure = Some(format!("nyquist failed: {e}"));
                    break;
                }
                (_, Err(e)) => {
                    failure = Some(format!("peer failed: {e}"));
                    break;
                }
            }
        }
        let name = display_name(file);
        if let Some(f) = failure {
            let _ = writeln!(out, "| {name} | - | - | {f} |");
            eprintln!("  {name}: {f}");
            continue;
        }
        let mut ratios: Vec<f64> = ny
            .iter()
            .zip(&peer)
            .map(|(a, b)| a.as_secs_f64() / b.as_secs_f64().max(1e-9))
            .collect();
        let _ = writeln!(
            out,
            "| {name} | {:.3} | {:.3} | {} |",
            median(&mut ny).as_secs_f64(),
            median(&mut peer).as_secs_f64(),
            spread(&mut ratios)
        );
        eprintln!("  {name}: done");
    }
    let _ = writeln!(
        out,
        "\nWhole processes (reading, building, rendering, writing an EXR), runs alternated; ratio < 1: nyquist is faster."
    );
    let _ = std::fs::remove_dir_all(&tmp);
    crate::print_stdout(&out);
    Ok(())
}
