//! BVH diagnostics on a mesh (e.g. the Buddha): build time, 8-wide nodes
//! and leaves tested per ray, and single-thread rays per second measured in
//! thread CPU time (less disturbed by other processes than wall-clock time).
//!
//! `cargo run --release -p nyquist-scene --example bvh_stats -- ../shared/scenes/meshes/buddha.obj`
use std::sync::Arc;

use glam::Vec3;
use nyquist_scene::mesh::obj::read_obj;
use nyquist_scene::shapes::{BuiltShape, TriangleMesh};
use nyquist_scene::{Bvh, Ray, Transform};

fn main() {
    let path = std::env::args().nth(1).expect("path to buddha.obj");
    let data = read_obj(std::path::Path::new(&path)).unwrap();
    let mesh = TriangleMesh::new(data, &Transform::IDENTITY, false).unwrap();
    let b = mesh.bounds();
    let shapes = vec![BuiltShape::Mesh(Arc::new(mesh))];
    let t = std::time::Instant::now();
    let bvh = Bvh::build(&shapes);
    println!("build {:?}, {} nodes", t.elapsed(), bvh.node_count());
    let c = b.centroid();
    let eye = c + Vec3::new(0.0, 0.0, 2.0 * b.diagonal().y);
    let light = c + Vec3::new(0.5, 1.0, 0.8) * b.diagonal().y;
    let (mut pn, mut pp, mut sn, mut sp, mut n, mut hits) = (0u64, 0u64, 0u64, 0u64, 0u64, 0u64);
    for y in 0..128 {
        for x in 0..128 {
            let target = c + Vec3::new(
                (x as f32 / 128.0 - 0.5) * b.diagonal().y,
                (0.5 - y as f32 / 128.0) * b.diagonal().y,
                0.0,
            );
            let r = Ray::new(eye, (target - eye).normalize());
            let (a, bb) = bvh.nearest_work(&r, false);
            pn += a as u64;
            pp += bb as u64;
            n += 1;
            if let Some(h) = bvh.intersect(&r) {
                hits += 1;
                let s = h.spawn_ray_to(light);
                let (a, bb) = bvh.nearest_work(&s, false);
                sn += a as u64;
                sp += bb as u64;
            }
        }
    }
    let mut prim = Vec::new();
    let mut shad = Vec::new();
    for y in 0..256 {
        for x in 0..256 {
            let target = c + Vec3::new(
                (x as f32 / 256.0 - 0.5) * b.diagonal().y,
                (0.5 - y as f32 / 256.0) * b.diagonal().y,
                0.0,
            );
            let r = Ray::new(eye, (target - eye).normalize());
            if let Some(h) = bvh.intersect(&r) {
                shad.push(h.spawn_ray_to(light));
            }
            prim.push(r);
        }
    }
    // CPU time of this thread (ns), robust to other processes on the machine.
    // (Linux: /proc/thread-self/schedstat; elsewhere wall-clock time.)
    let start = std::time::Instant::now();
    let cpu = || -> f64 {
        std::fs::read_to_string("/proc/thread-self/schedstat")
            .ok()
            .and_then(|s| s.split_whitespace().next()?.parse::<f64>().ok())
            .map(|ns| ns * 1e-9)
            .unwrap_or_else(|| start.elapsed().as_secs_f64())
    };
    for _ in 0..3 {
        let t = cpu();
        let mut k = 0;
        for _ in 0..10 {
            k += prim.iter().filter(|r| bvh.intersect(r).is_some()).count();
        }
        let e = cpu() - t;
        let t = cpu();
        let mut k2 = 0;
        for _ in 0..10 {
            k2 += shad.iter().filter(|r| bvh.intersect_p(r)).count();
        }
        let e2 = cpu() - t;
        let t = cpu();
        let mut k3 = 0;
        for _ in 0..10 {
            k3 += shad.iter().filter(|r| bvh.intersect(r).is_some()).count();
        }
        let e3 = cpu() - t;
        println!(
            "primary {:.2} Mrays/s ({k}), shadow {:.2} Mrays/s ({k2}), shadow-as-nearest {:.2} ({k3})",
            10.0 * prim.len() as f64 / e / 1e6,
            10.0 * shad.len() as f64 / e2 / 1e6,
            10.0 * shad.len() as f64 / e3 / 1e6
        );
    }
    {
        let r = shad[shad.len() / 2];
        let (nn, pp2) = bvh.nearest_work(&r, false);
        let t = cpu();
        let mut k = 0;
        for _ in 0..200000 {
            k += bvh.intersect(std::hint::black_box(&r)).is_some() as u32;
        }
        let e = cpu() - t;
        println!(
            "one ray repeated: {:.1} ns/ray, {nn} nodes {pp2} leaves -> {:.2} ns/node ({k})",
            e / 200000.0 * 1e9,
            e / 200000.0 * 1e9 / nn as f64
        );
    }
    println!(
        "primary: {:.1} nodes {:.1} leaves per ray; hits {hits}/{n}",
        pn as f64 / n as f64,
        pp as f64 / n as f64
    );
    println!(
        "shadow rays as nearest-hit queries: {:.1} nodes {:.1} leaves per ray",
        sn as f64 / hits as f64,
        sp as f64 / hits as f64
    );
}
