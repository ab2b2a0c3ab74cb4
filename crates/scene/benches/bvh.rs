//! BVH build and traversal on the 100,000-triangle Buddha
//! (`shared/scenes/meshes/buddha.obj`): rays per second for primary
//! (camera) rays and for shadow rays (`intersect_p`) towards a light.
//!
//! Run: `cargo bench -p nyquist-scene --bench bvh`

use std::sync::Arc;
use std::time::Duration;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use glam::Vec3;
use nyquist_scene::camera::{Camera, create_camera};
use nyquist_scene::mesh::obj::read_obj;
use nyquist_scene::params::ParamData;
use nyquist_scene::scene_desc::{CameraDesc, NamedDesc};
use nyquist_scene::shapes::{BuiltShape, TriangleMesh};
use nyquist_scene::shared_folder as shared;
use nyquist_scene::{Bvh, ParamSet, Ray, Transform};

/// Width and height of the benchmark image (one ray per pixel).
const RES: u32 = 256;

fn scene() -> (Vec<BuiltShape>, Vec<Ray>, Vec<Ray>) {
    let data = read_obj(&shared().join("scenes/meshes/buddha.obj")).expect("buddha.obj");
    let mesh = TriangleMesh::new(data, &Transform::IDENTITY, false).unwrap();
    let b = mesh.bounds();
    let shapes = vec![BuiltShape::Mesh(Arc::new(mesh))];
    // A camera framing the statue from the front.
    let c = b.centroid();
    let eye = c + Vec3::new(0.0, 0.0, 2.0 * b.diagonal().y);
    let w2c = Transform::look_at(eye, c, Vec3::Y).unwrap();
    let desc = CameraDesc {
        desc: NamedDesc::new("perspective")
            .with_params(ParamSet::new().with("fov", ParamData::Float(vec![30.0]))),
        camera_to_world: w2c.inverse(),
    };
    let cam = create_camera(&desc, [RES, RES]).unwrap();
    let mut primary = Vec::new();
    for y in 0..RES {
        for x in 0..RES {
            let (r, _) = cam
                .generate_ray([x as f32 + 0.5, y as f32 + 0.5], [0.5, 0.5], 0.0)
                .unwrap();
            primary.push(r);
        }
    }
    // Shadow rays from each primary hit to a point light above and in front.
    let bvh = Bvh::build(&shapes);
    let light = c + Vec3::new(0.5, 1.0, 0.8) * b.diagonal().y;
    let shadow = primary
        .iter()
        .filter_map(|r| bvh.intersect(r))
        .map(|h| h.spawn_ray_to(light))
        .collect();
    (shapes, primary, shadow)
}

fn bench(c: &mut Criterion) {
    let (shapes, primary, shadow) = scene();
    let bvh = Bvh::build(&shapes);
    let hits = primary
        .iter()
        .filter(|r| bvh.intersect(r).is_some())
        .count();
    let blocked = shadow.iter().filter(|r| bvh.intersect_p(r)).count();
    println!(
        "buddha: {} triangles, {} nodes; {} primary rays ({hits} hit), {} shadow rays ({blocked} blocked)",
        bvh.primitive_count(),
        bvh.node_count(),
        primary.len(),
        shadow.len()
    );

    let mut g = c.benchmark_group("bvh");
    g.sample_size(10).measurement_time(Duration::from_secs(8));
    g.throughput(Throughput::Elements(bvh.primitive_count() as u64));
    g.bench_function("build buddha (triangles/s)", |b| {
        b.iter(|| Bvh::build(std::hint::black_box(&shapes)))
    });
    g.finish();

    let mut g = c.benchmark_group("rays");
    g.sample_size(20).measurement_time(Duration::from_secs(5));
    g.throughput(Throughput::Elements(primary.len() as u64));
    g.bench_function("primary intersect (rays/s)", |b| {
        b.iter(|| {
            let mut n = 0u32;
            for r in &primary {
                if let Some(h) = bvh.intersect(r) {
                    n = n.wrapping_add(h.sub_index);
                }
            }
            n
        })
    });
    g.throughput(Throughput::Elements(shadow.len() as u64));
    g.bench_function("shadow intersect_p (rays/s)", |b| {
        b.iter(|| shadow.iter().filter(|r| bvh.intersect_p(r)).count())
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
