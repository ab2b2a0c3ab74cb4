//! The render loop allocates nothing per sample: rendering a scene with 64
//! samples per pixel performs fewer than one more heap allocation per 1000
//! extra samples (plus 8) than with 1 (what is allocated per render, tile
//! or pixel does not depend on the sample count; a few buffers sized by it
//! grow a few more times). Checked with a counting global allocator,
//! on the shipped scenes (path tracing; direct lighting with sample arrays,
//! textures, a mesh, plastic, glass and mirror; the Mitchell and box filters;
//! the random, stratified and low-discrepancy samplers) and the shared
//! checkerboard (best-candidate sampler). A separate test binary with a
//! single test, so that no other test thread allocates meanwhile.
//!
//! The path tracer's `spatial` light choice (its default in scenes of up to
//! 64 lights) fills a per-voxel cache the first time a shading point falls
//! in a voxel: a few allocations per voxel, bounded by the grid (at most 64
//! voxels along the widest axis), not by the sample count, but growing with
//! it until the touched voxels are filled. Path-traced scenes are therefore
//! checked with `lightsamplestrategy "power"`, and the spatial cache on its
//! own: at most 3 allocations per voxel of the grid.

use std::alloc::{GlobalAlloc, Layout, System};
use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};

use nyquist_pbrt::{ParseOptions, parse_file};
use nyquist_render::nyquist_scene::params::{Param, ParamData};
use nyquist_render::nyquist_scene::scene_desc::NamedDesc;
use nyquist_render::{RenderOptions, Scene, render};

struct Counting;
static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Heap allocations and samples of one render of `scene` at `spp` (32×24
/// pixels, one thread), with `integrator` if given.
fn allocations(scene: &Scene, spp: u32, integrator: Option<&NamedDesc>) -> (usize, u64) {
    let opts = RenderOptions {
        resolution: Some([32, 24]),
        spp: Some(spp),
        threads: Some(1),
        integrator: integrator.cloned(),
        ..RenderOptions::default()
    };
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    let result = render(scene, &opts).expect("render");
    let after = ALLOCATIONS.load(Ordering::SeqCst);
    (after - before, result.stats.samples)
}

#[test]
fn rendering_does_not_allocate_per_sample() {
    // The counter sees allocations (so the test can fail).
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    let v: Vec<u64> = Vec::with_capacity(std::hint::black_box(10));
    assert!(ALLOCATIONS.load(Ordering::SeqCst) > before && v.capacity() >= 10);

    let shared = nyquist_scene::shared_folder();
    let mut files: Vec<PathBuf> = [
        "simple-open.pbrt",
        "soft-shadow-mesh.pbrt",
        "glass-mirror-spheres.pbrt",
        "checkerboard-horizon.pbrt",
    ]
    .iter()
    .map(|f| repo().join("scenes").join(f))
    .collect();
    let checkerboard = shared.join("scenes/checkerboard/pbrt-v1/checkerboard.pbrt");
    if checkerboard.is_file() {
        files.push(checkerboard);
    }
    for file in &files {
        let parsed = parse_file(file, &ParseOptions::default()).expect("parse");
        let scene = Scene::build(&parsed.scene).expect("build");
        // The path tracer with the light choice that has no per-voxel cache.
        let integrator = (parsed.scene.integrator.kind == "path").then(|| {
            let mut d = parsed.scene.integrator.clone();
            d.params.add(Param::new(
                "lightsamplestrategy",
                ParamData::Str(vec!["power".into()]),
                None,
            ));
            d
        });
        let integrator = integrator.as_ref();
        // Warm up what is built once per process (tables, the thread pool's first use).
        allocations(&scene, 1, integrator);
        let counts: Vec<(usize, u64)> = [1, 8, 64]
            .iter()
            .map(|&n| allocations(&scene, n, integrator))
            .collect();
        println!(
            "{}: (allocations, samples) at 1, 8, 64 spp: {counts:?}",
            file.display()
        );
        let (one, samples_one) = counts[0];
        let (many, samples_many) = counts[2];
        assert!(samples_many >= 63 * samples_one, "{}", file.display());
        // Buffers sized by the sample count (a sampler's per-pixel arrays, the
        // best-candidate pixel's entries) grow a few more times per tile, and the
        // one-thread pool's start varies by a few; one allocation per sample,
        // or even per 1000 samples, would exceed this bound.
        let bound = one + 8 + (samples_many - samples_one) as usize / 1000;
        assert!(
            many <= bound,
            "{}: {one} allocations at 1 spp ({samples_one} samples), {many} at 64 spp ({samples_many} samples)",
            file.display()
        );
    }
    // The spatial light choice's cache is bounded by its grid: the simple
    // open scene (2 emitting triangles) at 64 spp, against 1 spp, adds at most
    // 3 allocations per voxel of its 64-wide grid.
    let parsed = parse_file(
        repo().join("scenes/simple-open.pbrt"),
        &ParseOptions::default(),
    )
    .expect("parse");
    assert_eq!(parsed.scene.integrator.kind, "path");
    let scene = Scene::build(&parsed.scene).expect("build");
    // The file asks for the uniform choice (Mitsuba's, for tools/mitsuba-compare).
    let mut spatial = parsed.scene.integrator.clone();
    spatial.params.add(Param::new(
        "lightsamplestrategy",
        ParamData::Str(vec!["spatial".into()]),
        None,
    ));
    let (one, _) = allocations(&scene, 1, Some(&spatial));
    let (many, _) = allocations(&scene, 64, Some(&spatial));
    let b = scene.bounds().diagonal();
    let voxels: usize = (0..3)
        .map(|i| ((b[i] / b.max_element() * 64.0).round() as usize).max(1))
        .product();
    println!("spatial light cache: {one} allocations at 1 spp, {many} at 64 spp, {voxels} voxels");
    assert!(
        many > one,
        "the spatial cache fills as more voxels are touched"
    );
    assert!(
        many <= one + 3 * voxels,
        "{many} allocations at 64 spp for {voxels} voxels"
    );
}
